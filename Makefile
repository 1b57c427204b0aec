# uprush: the two set-up commands of the README, plus benchmarks.
PY ?= python3
VENV ?= .venv
BIN = $(VENV)/bin

.PHONY: demo test bench setup

$(BIN)/uprush: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q -e '.[test]'
	touch $(BIN)/uprush

setup: $(BIN)/uprush

demo: setup          ## set up and run the 2-D demo case into runs/demo
	$(BIN)/uprush run demo --out runs/demo

test: setup          ## set up and run the test suite
	$(BIN)/python -m pytest -q

bench: setup         ## 3-D throughput benchmark (particle-steps/s, pair interactions/s)
	$(BIN)/python benchmarks/bench_forces.py
