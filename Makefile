# Two entry points (see README): `make run` and `make test`. Both create .venv when it is missing.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
export MUJOCO_GL ?= egl
JOBS   ?= $(shell nproc 2>/dev/null || echo 1)

.PHONY: run test install dev lint clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

$(VENV)/.installed: pyproject.toml | $(PY)
	$(PY) -m pip install -q -e .
	touch $@

$(VENV)/.installed-dev: pyproject.toml | $(PY)
	$(PY) -m pip install -q -e '.[dev]'
	touch $@ $(VENV)/.installed

install: $(VENV)/.installed
dev: $(VENV)/.installed-dev

run: install
	$(VENV)/bin/sitrobot run tasks/paper.toml --jobs $(JOBS)

test: dev
	$(PY) -m pytest -q -n 2

lint: dev
	$(VENV)/bin/ruff check .

clean:
	rm -rf $(VENV) results .pytest_cache .hypothesis
