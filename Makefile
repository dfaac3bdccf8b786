# Two commands from a fresh clone (Python >= 3.11 with venv; Mesa EGL for videos, Debian:
# `apt-get install python3-venv libegl1 libegl-mesa0 libgl1-mesa-dri`; see README "Quick start"):
#   make reproduce   set up .venv, then run every mode: results/REPORT.md, results.json, MP4s, contact sheet
#   make test        set up .venv, then run the test suite (what .ci/run calls)
#   make rl          add the learning extra (PyTorch CPU build, Stable-Baselines3, CMA-ES) for scripts/train.py,
#                    scripts/optimize_gait.py and their tests (skipped without it); .ci/run does this first
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

RL_STAMP := $(VENV)/.installed-rl
# a CPU build of PyTorch (a plain `torch` pulls a CUDA build of several GB); on machines without that file on disk:
#   make rl TORCH="torch --index-url https://download.pytorch.org/whl/cpu"
TORCH ?= torch==2.13.0

.PHONY: reproduce test readme rl clean

reproduce: $(STAMP)
	$(BIN)/beamloco reproduce

test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto   # pytest-xdist: one worker per core

# after `make reproduce`: rewrite the README's generated results table and frames (assets/frame_*.png)
readme: $(STAMP)
	$(BIN)/python scripts/make_readme_table.py

# (re)install when .venv is missing or pyproject.toml changed
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test,plot,dm]'
	touch $(STAMP)

rl: $(RL_STAMP)

$(RL_STAMP): $(STAMP)
	$(BIN)/python -m pip install -q $(TORCH)
	$(BIN)/python -m pip install -q -e '.[rl]'
	touch $(RL_STAMP)

clean:
	rm -rf $(VENV) results
