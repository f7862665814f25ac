# Set-up is part of every target: a fresh clone needs only `make reproduce` or `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: reproduce test lint bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $(STAMP)

reproduce: $(STAMP)
	$(BIN)/gyrodyn reproduce all --out reproduction

test: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	$(BIN)/python -m pytest

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_monodromy.py
	$(BIN)/python benchmarks/bench_chart.py
	$(BIN)/python benchmarks/bench_memory.py

clean:
	rm -rf $(VENV) reproduction
