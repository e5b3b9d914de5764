# All targets set themselves up on a fresh machine: .venv is created and the
# package installed (with its extras) on first use, and again whenever
# pyproject.toml changes.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: all report test lint pytest docs bench simulate table1 clean

all: test

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,docs,distributed]'
	touch $(STAMP)

report: $(STAMP)
	MPLBACKEND=Agg $(BIN)/fopid-uam report --studies --out report

test: lint pytest docs

lint: $(STAMP)
	$(BIN)/ruff check .

pytest: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest -q

docs: $(STAMP)
	MPLBACKEND=Agg $(BIN)/sphinx-build -W --keep-going -q -b html docs docs/_build/html
	$(BIN)/python docs/check_offline.py docs/_build/html

table1: $(STAMP)
	$(BIN)/fopid-uam table1 --variant all

simulate: $(STAMP)
	MPLBACKEND=Agg $(BIN)/fopid-uam simulate --plot report/figs

bench: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python benchmarks/run.py --json benchmarks/results.json

clean:
	rm -rf $(VENV) docs/_build report .pytest_cache .ruff_cache
