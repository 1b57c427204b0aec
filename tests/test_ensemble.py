"""Realisations of a case (``particles.realisation``) and their mean and spread (``ensemble``)."""

import math
import statistics

import numpy as np
import pytest
import tomli_w
from typer.testing import CliRunner

from conftest import TINY
from uprush import case, ensemble, study
from uprush.cli import app
from uprush.model import Model
from uprush.simulation import Simulation


def _model(k, **extra):
    return Model(case.from_dict({**TINY, "particles": {**TINY["particles"], "realisation": k}, **extra}))


def test_a_realisation_moves_the_lattice_by_a_millionth_of_a_spacing():
    """Realisation 0 is the lattice as built; k > 0 moves each fluid particle by at most 1e-6 dx per coordinate (and
    at least half of that for some), never across the tank in 2-D (y = 0); the same k gives the same shift, another k
    another one."""
    def by_id(m):
        return m.pos[np.argsort(m.ids)]  # the model sorts its particles by cell

    lattice = by_id(_model(0))
    dx = TINY["particles"]["spacing"]
    shift = by_id(_model(3)) - lattice
    assert np.abs(shift).max() <= 1e-6 * dx * (1 + 1e-9) and np.abs(shift).max() > 0.5e-6 * dx
    assert not shift[:, 1].any()
    np.testing.assert_array_equal(by_id(_model(3)), lattice + shift)
    assert not np.array_equal(by_id(_model(4)), lattice + shift)


def test_realisations_are_other_draws_of_the_same_run_up():
    """Three realisations of the tiny case run up to different R/D (the particles are chaotic: the shift of 1e-6 dx
    grows to a different shoreline particle), all within 10 % of their mean: the same physics.  (Measured: the demo's
    realisations 0, 1, 2 give 0.2694, 0.2826, 0.2745.)"""
    runs = [Simulation(_model(k)).run()["R_over_D"] for k in range(3)]
    assert len(set(runs)) == 3
    mean = statistics.fmean(runs)
    assert all(abs(r - mean) < 0.1 * mean for r in runs), runs


def test_a_realisations_shift_grows_while_the_water_settles():
    """The settling's damping does not erase a realisation: in the demo tank the 1e-6 dx shift has grown at least a
    thousandfold (median over the particles) after 1 s of the 3 s wait, so each realisation meets the paddle in
    another settled state.  (Measured, 0.5.31: median 0.0085 dx at 1 s, 0.19 dx at the paddle start; in BP4's tank
    0.05 dx at its start.)"""
    moved = []
    for k in (0, 1):
        m = Model(case.apply_overrides(case.load("demo"), [f"particles.realisation={k}"]))
        Simulation(m).run(end_time=1.0)
        moved.append(m.pos[np.argsort(m.ids)])
    dx = case.load("demo").particles.spacing
    assert np.median(np.linalg.norm(moved[1] - moved[0], axis=1)) > 1e3 * Model.REALISATION_SHIFT * dx


def _row(label, k, status="done", R=None, breaking="none", group=None):
    return {"label": label if k == 0 else f"{label}_r{k}", "group": group or label, "realisation": k,
            "key": f"{label}{k}",
            "status": status, "R_over_D": R, "u_max": None if R is None else 2 * R, "breaking": breaking,
            "spacing_m": 0.01}


def test_merge_gives_the_mean_and_spread_of_the_finished_realisations():
    """Mean and sample standard deviation by hand (0.27, 0.28, 0.29: 0.28 and 0.01), the regime most runs found, a case
    whose runs have not finished keeps its status, and the standard error of a difference is the hypot of the two."""
    rows = [_row("a", 0, R=0.27), {**_row("a", 1, R=0.28, breaking="washback"), "x_break_m": 2.5}, _row("a", 2, R=0.29),
            {**_row("b", 0, R=0.5), "x_break_m": 2.7}, _row("b", 1, status="failed"), _row("c", 0, status="pending"),
            _row("c", 1, status="running"), _row("d", 0, R=0.4), _row("d", 1, R=0.44)]
    a, b, c, d = ensemble.merge(rows)
    assert a["label"] == "a" and a["realisations"] == 3 and a["realisations_planned"] == 3
    assert a["R_over_D"] == pytest.approx(0.28, abs=1e-12) and a["R_over_D_sd"] == pytest.approx(0.01, abs=1e-12)
    assert a["u_max"] == pytest.approx(0.56, abs=1e-12)
    assert a["breaking"] == "none" and a["breaking_votes"] == {"none": 2, "washback": 1}
    assert ensemble.standard_error(a) == pytest.approx(0.01 / math.sqrt(3))
    assert a["x_break_m"] is None and b["x_break_m"] == 2.7  # one run's breaking place: kept for a single finished run
    assert (b["status"] == "done" and b["realisations"] == 1 and b["realisations_failed"] == 1
            and b["R_over_D_sd"] is None)
    assert ensemble.standard_error(b) is None and ensemble.difference_error(a, b) is None
    assert c["status"] == "running" and c["realisations"] == 0
    # d: s = 0.04 / sqrt 2, standard error s / sqrt 2 = 0.02
    assert ensemble.difference_error(a, d) == pytest.approx(math.hypot(0.01 / math.sqrt(3), 0.02))


def test_a_study_plans_realisations_of_every_case_and_keeps_the_first_in_its_store():
    """With realisations = 3 each case has runs <label>, <label>_r1, <label>_r2 (particles.realisation 0, 1, 2);
    realisation 0 is the case of a study without realisations (the same key: its results are found), --only LABEL
    picks all three, and a store remembers how many it ran."""
    spec, where = study.load("convergence")
    one = study.plan(spec, 2, where)
    three = study.plan(spec.model_copy(update={"realisations": 3}), 2, where)
    assert len(three.cases) == 3 * len(one.cases)
    by_label = {p.label: p for p in three.cases}
    for p in one.cases:
        assert by_label[p.label].key == p.key
        for k in (1, 2):
            q = by_label[f"{p.label}_r{k}"]
            assert q.group == p.label and q.realisation == k and q.key != p.key
    assert [p.label for p in study.select(three, ["dx0.01"])] == ["dx0.01", "dx0.01_r1", "dx0.01_r2"]


def test_the_store_remembers_its_realisations(tmp_path):
    """A store keeps the most realisations it was asked for in its plan (table, report); a run makes those asked."""
    spec, where = study.load("convergence")
    out = tmp_path / "s"
    study.claim(out, spec.model_copy(update={"realisations": 4}), 2, where)
    planned, run = study.with_realisations(spec, None, out, 2)
    assert (planned.realisations, run) == (4, 1)  # a run without --realisations runs realisation 0, lists all four
    planned, run = study.with_realisations(spec, 2, out, 2)
    assert (planned.realisations, run) == (4, 2)
    planned, run = study.with_realisations(spec, 6, out, 2)
    assert (planned.realisations, run) == (6, 6)
    planned, run = study.with_realisations(spec, None, tmp_path / "new", 2)
    assert (planned.realisations, run) == (1, 1)
    three = study.plan(spec.model_copy(update={"realisations": 3}), 2, where)
    assert [p.label for p in study.select(three, ["dx0.01"], 2)] == ["dx0.01", "dx0.01_r1"]


def test_report_of_realisations(tmp_path):
    """A convergence study of the tiny case at two spacings, two realisations each (`--realisations 2`): the table
    lists each run; the report gives each level the mean of its runs, their spread and the standard error of the
    finest levels' difference."""
    short = {**TINY, "time": {"end_time": 0.8}, "output": {"snapshot_interval": 0.4}}
    (tmp_path / "tiny.toml").write_text(tomli_w.dumps(short))
    spec = {"name": "tinyconv", "kind": "convergence", "base": "tiny.toml",
            "case": [{"set": {"particles.spacing": dx}} for dx in (0.025, 0.02)]}
    (tmp_path / "tinyconv.toml").write_text(tomli_w.dumps(spec))
    out = tmp_path / "s"
    res = CliRunner().invoke(app, ["study", str(tmp_path / "tinyconv.toml"), "--out", str(out), "--no-progress",
                                   "--workers", "1", "--realisations", "2", "--report"])
    assert res.exit_code == 0, res.output
    assert "study: 4 case(s), 0 done already, 4 to run" in res.output
    import pandas as pd

    df = pd.read_parquet(out / "table.parquet").set_index("label")
    assert sorted(df.index) == ["dx0.02", "dx0.025", "dx0.025_r1", "dx0.02_r1"]
    assert (df["status"] == "done").all()
    md = (out / "report" / "report.md").read_text()
    assert "Each case's numbers are the mean of its finished realisations" in md
    assert "| runs | R/D sd | R/D of each run |" in md
    mean = df.loc[["dx0.02", "dx0.02_r1"], "R_over_D"].mean()
    assert f"{mean:.4g}" in md
    assert "the means of 2 and 2 realisations: the standard error of the difference is" in md
