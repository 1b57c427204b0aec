# uprush: the two set-up commands of the README, plus benchmarks.
PY ?= python3
VENV ?= .venv
BIN = $(VENV)/bin

.PHONY: demo test bench setup validate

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

# a study with a failed case exits 1; the leading '-' carries on, and the report lists the failure
validate: setup      ## the slow tests, the 2-D versions of the four studies and their report, into runs/validate
	-$(BIN)/python -m pytest -q -m slow
	-$(BIN)/uprush study bp4 --dim 2 --out runs/validate/bp4-2d --no-progress
	-$(BIN)/uprush study convergence --dim 2 --out runs/validate/convergence-2d --no-progress
	-$(BIN)/uprush study viscosity --dim 2 --out runs/validate/viscosity-2d --no-progress
	-$(BIN)/uprush study parameter --dim 2 --out runs/validate/parameter-2d --no-progress
	$(BIN)/uprush report runs/validate
