# The README's two commands: `make repro` and `make test`. Both create .venv if missing and
# install the pinned dependencies first, so they work on a fresh clone.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

export DVC_NO_ANALYTICS := 1
export MPLBACKEND := Agg

.PHONY: setup repro test test-other-cpu test-fast lint params ui clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

# The learning experiment as DVC stages (default: parametric, one-pump, delta_theta).
repro: setup
	test -d .git || git init -q
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/dvc repro

# The test suite, slow end-to-end tests included, then its numerics-sensitive part again as on
# another CPU (CI runs exactly this; docs/testing.md). Both on one pytest worker per core.
WORKERS ?= $(shell nproc 2>/dev/null || echo 2)

test: setup
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python -m pytest -q -n $(WORKERS)
	$(MAKE) --no-print-directory test-other-cpu

test-other-cpu: setup
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python tests/other_cpu.py \
		$(BIN)/python -m pytest -q -n $(WORKERS) -m numerics

test-fast: setup
	PATH=$(abspath $(BIN)):$$PATH $(BIN)/python -m pytest -q -n $(WORKERS) -m "not slow"

# The MLflow UI over outputs/, wherever the project now is; prints the URL of the runs view.
# `make ui HOST=0.0.0.0` listens on every interface (no login: docs/tracking.md). HOST is set
# with `=`, so only the command line changes it, never an exported HOST in the environment.
HOST = 127.0.0.1
PORT ?= 5000

ui: setup
	$(BIN)/python -m pipeline.ui --host $(HOST) --port $(PORT)

lint: setup
	$(BIN)/ruff check .

# params.yaml (conf/ composed) and dvc.yaml (pipeline/steps/sequence.py), both generated.
params: setup
	$(BIN)/python -m pipeline.dvc_params
	$(BIN)/python -m pipeline.dvcfile

# Ignored outputs only: the committed metrics and plot data stay (make repro rewrites them).
# Staging folders a killed run left go wherever they are (their files may match committed paths).
clean:
	find outputs -name '.*.staging.*' -prune -exec rm -rf {} +
	git clean -qfdX outputs
	rm -rf .dvc/tmp .dvc/cache
