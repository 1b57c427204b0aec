# uprush: the two set-up commands of the README, plus benchmarks.
PY ?= python3
VENV ?= .venv
BIN = $(VENV)/bin
CORES ?= $(shell $(PY) -c 'import os; print(os.cpu_count() or 1)')

.PHONY: demo test bench setup validate validate-3d validate-fine validate-breaking validate-realisations

$(BIN)/uprush: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q -e '.[test]'
	touch $(BIN)/uprush

setup: $(BIN)/uprush

demo: setup          ## set up and run the 2-D demo case into runs/demo
	$(BIN)/uprush run demo --out runs/demo

test: setup          ## set up, lint (ruff) and run the test suite
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/python -m pytest -q

bench: setup         ## 3-D throughput benchmark (particle-steps/s, pair interactions/s)
	$(BIN)/python benchmarks/bench_forces.py

# a study with a failed case exits 1; the leading '-' carries on, and the report lists the failure.
# Table 1's two finest levels run three times each: its criterion (< 3 %) is on their means, since one draw at
# Delta = 0.01 m spreads by 4 % (0.5.32: three draws 0.2966, 0.2725, 0.2872; 16 min 41 s for the four extra runs)
validate: setup      ## the slow tests, the 2-D versions of the four studies and their report, into runs/validate
	-$(BIN)/python -m pytest -q -m slow
	-$(BIN)/uprush study bp4 --dim 2 --out runs/validate/bp4-2d --no-progress
	-$(BIN)/uprush study convergence --dim 2 --out runs/validate/convergence-2d --no-progress
	-$(BIN)/uprush study convergence --dim 2 --realisations 3 --only dx0.015 --only dx0.01 \
		--out runs/validate/convergence-2d --no-progress
	-$(BIN)/uprush study viscosity --dim 2 --out runs/validate/viscosity-2d --no-progress
	-$(BIN)/uprush study parameter --dim 2 --out runs/validate/parameter-2d --no-progress
	$(BIN)/uprush report runs/validate

# the 3-D runs of the example report but Table 1's Delta = 0.02 m level (1.7 h more: add --only dx0.02): Table 1's two
# coarsest levels, Table 2's H/D 0.2, 0.3 and the breakers 0.65 (Fig. 5) and 0.7 (beta 20, Delta 0.03 m), one case at a
# time on every core (0.5.22 on 2 cores: 1014 + 2558 s, then 1378 + 1366 + 926 s for H/D 0.7, 0.65, 0.3, 2 h 3 min from
# the clone with set-up, stopped before H/D 0.2, which took 837 s in 0.5.19: about 2 h 20 min in all);
# `uprush study ... --forecast` with the same options says how long on this machine; the report then covers 2-D and 3-D
validate-3d: setup   ## 3-D Table 1 (dx 0.03, 0.025 m), H/D 0.2, 0.3, 0.65 and 0.7 on 20 deg into runs/validate, then the report
	-$(BIN)/uprush study convergence --dim 3 --only dx0.03 --only dx0.025 --out runs/validate/convergence-3d \
		--workers 1 --threads $(CORES) --no-progress
	-$(BIN)/uprush study parameter --dim 3 --only 'HD0.[23]_beta20_D0.4' --only 'HD0.65_beta20_D0.4' \
		--only HD0.7_beta20_D0.4 --set particles.spacing=0.03 \
		--out runs/validate/parameter-3d --workers 1 --threads $(CORES) --no-progress
	$(BIN)/uprush report runs/validate

# Table 2's acceptance set (H >= 4 Delta at the study's Delta = 0.02 m, 11 cases) again at D/Delta = 40 (Delta = 0.01 m, at which
# the study already runs its two D = 0.2 m cases, 4 min); the report then sets each case beside its Delta = 0.02 m run (section Resolution);
# 0.5.24 on 2 cores: 1 h 17 min, 10 of the 11 within 20 % of Table 2
validate-fine: setup ## Table 2's 11 acceptance cases at Delta = 0.01 m into runs/validate, then the report
	-$(BIN)/uprush study parameter --set particles.spacing=0.01 --only 'HD0.2_*' --only 'HD0.25_*' \
		--only 'HD0.3_beta20*' --only 'HD0.35_*' --only 'HD0.4_beta20*' \
		--out runs/validate/parameter-2d-dx0.01 --no-progress
	$(BIN)/uprush report runs/validate

# the 5 deg beach's breakers at D/Delta = 40 (Delta = 0.01 m; at the study's 20 they break only in the backwash), with
# snapshots every 0.1 s for the report's close-up of the first breaking (Fig. 5); one core each: H/D 0.5 breaks during
# run-up (c12871e, 4768 s on one thread beside other runs), H/D 0.3 and 0.4 in the washback
# (1eea405, 3558 s; eaddd80, 4255 s)
validate-breaking: setup ## H/D 0.3, 0.4 and 0.5 on 5 deg at Delta = 0.01 m into runs/validate, then the report
	-$(BIN)/uprush study parameter --set particles.spacing=0.01 --set output.snapshot_interval=0.1 \
		--only 'HD0.[345]_beta5_D0.4' --out runs/validate/parameter-2d-5deg-dx0.01 --no-progress
	$(BIN)/uprush report runs/validate

# more realisations of the runs `make validate` made (its runs are realisation 0, not re-run): Table 1 three per level,
# BP4 H/d = 0.3 five, Table 2's acceptance set three (47 min of runs on 2 cores in 0.5.15); the report then gives every
# case the mean of its runs, with their spread (README: Studies, Realisations)
validate-realisations: setup ## Table 1 x3, BP4 H/d 0.3 x5, Table 2's acceptance set x3 into runs/validate, then the report
	-$(BIN)/uprush study convergence --dim 2 --realisations 3 --out runs/validate/convergence-2d --no-progress
	-$(BIN)/uprush study bp4 --dim 2 --realisations 5 --only Hd0.3 --out runs/validate/bp4-2d --no-progress
	-$(BIN)/uprush study parameter --dim 2 --realisations 3 --only 'HD0.2_*' --only 'HD0.25_*' \
		--only 'HD0.3_beta20*' --only 'HD0.35_*' --only 'HD0.4_beta20*' --out runs/validate/parameter-2d --no-progress
	$(BIN)/uprush report runs/validate
