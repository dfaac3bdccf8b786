# Two commands from a fresh clone (Python >= 3.11 with venv; Mesa EGL for videos, Debian:
# `apt-get install python3-venv libegl1 libegl-mesa0 libgl1-mesa-dri`; see README "Quick start"):
#   make reproduce   set up .venv from the lock, then run every mode: results/REPORT.md, results.json, MP4s
#   make test        set up .venv from the lock, then run the test suite (what .ci/run calls)
# More:
#   make rl          add the learning extra from the lock (PyTorch CPU build, Stable-Baselines3, CMA-ES) for
#                    scripts/train.py, scripts/optimize_gait.py and their tests (skipped without it); .ci/run does this
#   make cluster     add the cluster extra from the lock (Ray) for --executor ray and its tests; .ci/run does this
#   make warp        add the warp extra from the lock (MuJoCo Warp, warp-lang) for make_vec(..., device=...) and its
#                    tests on Warp's CPU device; .ci/run does this
#   make lock        re-resolve requirements/lock*.txt to the newest releases, keeping requirements/pins.txt
#   make test-latest the suite on the newest releases (no lock), in .venv-latest: drift shows before the lock moves
#   make versions    every mode's headline metrics under the lock and under the newest MuJoCo, side by side
#                    (beamloco study mujoco-versions: docs/mujoco-versions.md)
#   make docs        the docs site (mkdocs.yml, docs/) built with --strict into site/ (.ci/run does this)
#   make gallery     an animated preview of every mode's paper gait: docs/gallery/<Mode>.webp and docs/gallery.md
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
RL_STAMP := $(VENV)/.installed-rl
CLUSTER_STAMP := $(VENV)/.installed-cluster
WARP_STAMP := $(VENV)/.installed-warp
LATEST := .venv-latest
LOCKER := .venv-lock

LOCK    := requirements/lock.txt
LOCK_RL := requirements/lock-rl.txt
LOCK_CLUSTER := requirements/lock-cluster.txt
LOCK_WARP := requirements/lock-warp.txt
PINS    := requirements/pins.txt
# PyTorch's CPU build comes from PyTorch's own index (plain `torch` on PyPI is a CUDA build of several GB).  The
# index is passed only where it answers: on a closed network the wheel must lie in a pip find-links folder.
TORCH_INDEX ?= https://download.pytorch.org/whl/cpu
TORCH_PIN    = $(shell grep '^torch==' $(PINS))
TORCH_FLAG   = $(shell $(PYTHON) -c "import sys, urllib.request as u; u.urlopen(sys.argv[1], timeout=5)" \
                 "$(TORCH_INDEX)/torch/" 2>/dev/null && echo --extra-index-url $(TORCH_INDEX))
COMPILE = $(LOCKER)/bin/pip-compile -q --allow-unsafe --strip-extras --no-emit-index-url --no-emit-find-links \
          --upgrade -c $(PINS)

.PHONY: reproduce test readme docs gallery rl cluster warp lock test-latest latest-install versions clean

reproduce: $(STAMP)
	$(BIN)/beamloco reproduce

test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto   # pytest-xdist: one worker per core

# after `make reproduce`: rewrite the README's generated results table and frames (assets/frame_*.png)
readme: $(STAMP)
	$(BIN)/beamloco readme

# the docs site, strict: a broken link, a missing page or a docstring mkdocstrings cannot read fails the build.
# `python -m mkdocs`, not .venv/bin/mkdocs: that script's folder holds the `beamloco` console script, which the API
# reference's loader (griffe) would take for the package; NO_MKDOCS_2_WARNING silences Material's end-of-life banner.
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/python -m mkdocs build --strict --site-dir site

# every registered mode's paper gait as a small animated preview (docs/gallery/), and docs/gallery.md
gallery: $(STAMP)
	$(BIN)/python -m beamloco.gallery

# (re)install when .venv is missing or the lock changed: exactly the lock's releases, then beamloco itself
$(STAMP): pyproject.toml $(LOCK)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q -r $(LOCK)
	$(BIN)/python -m pip install -q --no-deps -e .
	$(BIN)/python -m beamloco.versions --check $(LOCK)
	touch $(STAMP)

rl: $(RL_STAMP)

$(RL_STAMP): $(STAMP) $(LOCK_RL)
	$(BIN)/python -m pip install -q --no-deps $(TORCH_FLAG) "$(TORCH_PIN)"
	$(BIN)/python -m pip install -q -r $(LOCK_RL)
	$(BIN)/python -m beamloco.versions --check $(LOCK_RL)
	touch $(RL_STAMP)

cluster: $(CLUSTER_STAMP)

# Ray and its own dependencies, resolved within the learning lock (every shared package at lock-rl.txt's release)
$(CLUSTER_STAMP): $(RL_STAMP) $(LOCK_CLUSTER)
	$(BIN)/python -m pip install -q -r $(LOCK_CLUSTER)
	$(BIN)/python -m beamloco.versions --check $(LOCK_CLUSTER)
	touch $(CLUSTER_STAMP)

warp: $(WARP_STAMP)

# MuJoCo Warp and warp-lang (a ~150 MB wheel), resolved within the learning lock (its torch, CPU build)
$(WARP_STAMP): $(RL_STAMP) $(LOCK_WARP)
	$(BIN)/python -m pip install -q -r $(LOCK_WARP)
	$(BIN)/python -m beamloco.versions --check $(LOCK_WARP)
	touch $(WARP_STAMP)

lock: $(PINS) pyproject.toml
	test -x $(LOCKER)/bin/pip-compile || { $(PYTHON) -m venv $(LOCKER) && $(LOCKER)/bin/pip install -q pip-tools==7.7.0; }
	$(COMPILE) --extra test --extra plot --extra dm --extra docs -o $(LOCK) pyproject.toml
	$(COMPILE) $(TORCH_FLAG) -c $(LOCK) --extra test --extra plot --extra dm --extra docs --extra rl -o $(LOCK_RL) \
	    pyproject.toml requirements/torch.in
	$(COMPILE) -c $(LOCK_RL) --extra cluster -o $(LOCK_CLUSTER) pyproject.toml
	$(COMPILE) -c $(LOCK_RL) --extra warp -o $(LOCK_WARP) pyproject.toml

# the newest release of everything (PyTorch: the lock's CPU build), beside the lock's .venv
test-latest: latest-install
	$(LATEST)/bin/python -m pytest -q -n auto

versions: $(STAMP) latest-install
	$(BIN)/beamloco study mujoco-versions --lock-python $(BIN)/python --latest-python $(LATEST)/bin/python

latest-install:
	test -x $(LATEST)/bin/python || $(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install -q --no-deps $(TORCH_FLAG) "$(TORCH_PIN)"
	$(LATEST)/bin/python -m pip install -q --upgrade --upgrade-strategy eager -e '.[test,plot,dm,rl,cluster,warp]' "$(TORCH_PIN)"
	$(LATEST)/bin/python -m beamloco.versions

clean:
	rm -rf $(VENV) $(LATEST) $(LOCKER) results site
