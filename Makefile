# Two commands for a fresh machine (Python >= 3.11 with venv; Mesa EGL for videos: Debian `libegl1 libgl1-mesa-dri`).
#   make reproduce   set up .venv and run the main job (results/REPORT.md, results.json, videos, contact sheet)
#   make test        set up .venv and run the test suite
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: reproduce test clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e ".[test,plot]"
	touch $(STAMP)

reproduce: $(STAMP)
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/beamloco reproduce

test: $(STAMP)
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/python -m pytest -q

clean:
	rm -rf $(VENV) results
