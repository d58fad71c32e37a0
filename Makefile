# The two commands of the README: `make run` (set up, run the main job on a shipped spec) and
# `make test` (set up, run the whole test suite). Both create .venv/ and reuse it while it is
# up to date with pyproject.toml.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
MAIN_SPEC ?= specs/gear1-bilevel-mass.yaml
PYTEST_ARGS ?=
# what ruff checks and formats (examples/ once it exists); mypy checks the package (pyproject.toml: tool.mypy)
LINT_PATHS := pivotspec tests benchmarks $(wildcard examples)

.PHONY: setup run lint format test bench figures clean

$(STAMP): pyproject.toml
	$(PYTHON) -c 'import sys; assert sys.version_info >= (3, 11), "pivotspec needs Python >= 3.11"'
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(STAMP)

setup: $(STAMP)

run: $(STAMP)
	$(BIN)/pivotspec compile-solve $(MAIN_SPEC)

# ruff's default rules, the formatter's style and mypy, with zero findings, before the suite
lint: $(STAMP)
	$(BIN)/ruff check $(LINT_PATHS)
	$(BIN)/ruff format --check $(LINT_PATHS)
	$(BIN)/mypy pivotspec

format: $(STAMP)
	$(BIN)/ruff format $(LINT_PATHS)

test: $(STAMP) lint
	$(BIN)/python -m pytest -n 2 --dist loadfile -q $(PYTEST_ARGS)

bench: $(STAMP)
	$(BIN)/python benchmarks/mpec_bench.py
	$(BIN)/python benchmarks/solve_bench.py
	$(BIN)/python benchmarks/replay_bench.py
	$(BIN)/python benchmarks/batch_bench.py

# the README's figures (docs/figures/): solve the shipped gear-1 mass-robust spec, replay it once, draw its report
figures: $(STAMP)
	$(BIN)/python docs/make_figures.py

clean:
	rm -rf $(VENV) *.egg-info
