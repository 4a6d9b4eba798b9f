# Two entry points (see README): `make run` and `make test`. Both build .venv from the committed lock
# (requirements.lock) when it is missing or older than the lock.
PYTHON     ?= python3
VENV       ?= .venv
PY         := $(VENV)/bin/python
UV         := $(VENV)/bin/uv
# uv installs the lock; this version bootstraps it (the lock pins the same one, so sync keeps it).
UV_VERSION := 0.13.15
JOBS       ?= $(shell nproc 2>/dev/null || echo 1)
LATEST     ?= .venv-latest

.PHONY: run test install lint typecheck lock test-latest clean browser dist
# A bare `make` installs (the README says so); without this the first rule, the uv bootstrap, would run.
.DEFAULT_GOAL := install

$(UV):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check uv==$(UV_VERSION)

# `uv pip sync` makes the venv hold exactly the locked versions (it removes anything else).
# --compile-bytecode and compileall write the .pyc files once here: where PYTHONDONTWRITEBYTECODE is set
# (as on the team's machine) every process would otherwise compile numpy, scipy, dm_control, mink and
# sitrobot from source again, ~1.5 s of CPU per process (each experiment worker, each CLI test).
$(VENV)/.installed: requirements.lock pyproject.toml | $(UV)
	$(UV) pip sync -q --compile-bytecode --python $(PY) --require-hashes requirements.lock
	$(UV) pip install -q --python $(PY) --no-deps -e .
	$(PY) -m compileall -q sitrobot >/dev/null
	touch $@

install: $(VENV)/.installed

run: install
	$(VENV)/bin/sitrobot run tasks/paper.toml --jobs $(JOBS)

test: lint browser
	$(PY) -m pytest -q -n 2

# An sdist and a wheel in dist/, by uv's build front end (PEP 517, through setuptools): the wheel holds the
# MJCF models, the specs and the console's assets (sitrobot/_data links to models/ and tasks/), so
# `pip install dist/sitrobot-*.whl` runs everything from any folder. twine checks the metadata PyPI reads.
dist: install
	rm -rf dist
	$(UV) build --python $(PY) --out-dir dist
	$(PY) -m twine check --strict dist/*

# Headless Chromium for the console's browser tests (Debian's chromium + chromium-driver): installed when
# missing and this is root with apt-get, else nothing (the browser tests then skip, or fail under CI=true).
browser:
	@if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    export DEBIAN_FRONTEND=noninteractive; \
	    apt-get install -y -q chromium chromium-driver \
	      || { apt-get update -q && apt-get install -y -q chromium chromium-driver; } \
	      || echo "make browser: could not install chromium chromium-driver"; \
	  else \
	    echo "make browser: chromium or chromedriver missing and apt-get is not usable here (not root)"; \
	  fi; \
	fi

# ruff, then mypy on sitrobot/ (its settings: pyproject.toml [tool.mypy])
lint: install
	$(VENV)/bin/ruff check .
	$(VENV)/bin/mypy

# Regenerate the lock from pyproject.toml's lower bounds: the newest versions they allow today (--upgrade:
# uv would otherwise keep the versions already in the output file), for
# every platform and Python >= 3.11, with hashes. Run `make test-latest` first (see README).
lock: | $(UV)
	$(UV) pip compile pyproject.toml --all-extras --universal --python-version 3.11 \
	    --generate-hashes --no-header --upgrade -o requirements.lock

# The newest versions the lower bounds allow, in a venv of their own, against the whole test suite:
# upstream drift shows here before a refreshed lock passes it on to users. The build system's own
# requirements ([build-system] requires) go in too: the wheel test builds without isolation, and a new
# venv's seeded setuptools is older than pyproject.toml asks.
test-latest:
	rm -rf $(LATEST)
	$(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install -q --disable-pip-version-check uv==$(UV_VERSION)
	$(LATEST)/bin/uv pip install -q --python $(LATEST)/bin/python --refresh -e '.[dev,envs,dask]' \
	    $$($(PYTHON) -c 'import tomllib; print(" ".join(tomllib.load(open("pyproject.toml", "rb"))["build-system"]["requires"]))')
	$(LATEST)/bin/uv pip list --python $(LATEST)/bin/python
	$(LATEST)/bin/python -m pytest -q -n 2

clean:
	rm -rf $(VENV) $(LATEST) results dist build .pytest_cache .hypothesis .mypy_cache
