# Two commands from a fresh clone (Python >= 3.11 with venv; Mesa EGL for videos, Debian:
# `apt-get install python3-venv libegl1 libegl-mesa0 libgl1-mesa-dri`; see README "Quick start"):
#   make reproduce   set up .venv, then run every mode: results/REPORT.md, results.json, MP4s, contact sheet
#   make test        set up .venv, then run the test suite (what .ci/run calls)
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: reproduce test readme clean

reproduce: $(STAMP)
	$(BIN)/beamloco reproduce

test: $(STAMP)
	$(BIN)/python -m pytest -q

# after `make reproduce`: rewrite the README's generated results table and frames (assets/frame_*.png)
readme: $(STAMP)
	$(BIN)/python scripts/make_readme_table.py

# (re)install when .venv is missing or pyproject.toml changed
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test,plot]'
	touch $(STAMP)

clean:
	rm -rf $(VENV) results
