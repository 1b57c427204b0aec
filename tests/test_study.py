"""Studies on dask: the same numbers as one-by-one runs, nothing lost when a worker or the whole
study is killed, finished cases never recomputed, a report produced, batch job scripts as submitted."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import numpy as np
import pytest
import tomli_w
from typer.testing import CliRunner

from uprush import rundir, study
from uprush.cli import app

from conftest import TINY

UPRUSH = [sys.executable, "-m", "uprush.cli"]


def _study(tmp: Path, heights, name="tiny4", paper=None) -> Path:
    short = {**TINY, "time": {"end_time": 1.0}, "output": {"snapshot_interval": 0.5}}
    (tmp / "tiny.toml").write_text(tomli_w.dumps(short))
    spec = {"name": name, "kind": "parameter", "base": "tiny.toml",
            "case": [{"set": {"wave.height_ratio": h}, **({"paper": {"R_over_D": paper}} if paper else {})}
                     for h in heights]}
    path = tmp / f"{name}.toml"
    path.write_text(tomli_w.dumps(spec))
    return path


def _table(out: Path) -> dict:
    import pandas as pd

    df = pd.read_parquet(out / "table.parquet")
    assert len(df) == len(set(df["label"])), "a case is duplicated"
    return dict(zip(df["label"], df["R_over_D"]))


def _run_study(path, out, *extra):
    """The study in a subprocess that acts on SIGINT: a shell without job control starts its background
    commands with SIGINT ignored (POSIX), and a CI run in the background would pass that on."""
    return subprocess.Popen(UPRUSH + ["study", str(path), "--out", str(out), "--no-progress", "--workers", "2",
                                      "--threads", "1", "--checkpoint-every", "0.1s", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


@pytest.fixture(scope="module")
def four(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("study")
    return _study(tmp, [0.2, 0.25, 0.3, 0.35])


@pytest.fixture(scope="module")
def one_by_one(four, tmp_path_factory):
    """The four cases run one after the other with `uprush run`, one numba thread each.

    Fresh processes, as a user would run them: a long-lived process (this pytest run) can have had
    its floating-point mode changed by a library it loaded (flush-to-zero), which moves results in
    the 11th digit.
    """
    spec, where = study.load(four)
    plan = study.plan(spec, 2, where)
    out = tmp_path_factory.mktemp("serial")
    results = {}
    for p in plan.cases:
        path = out / f"{p.key}.toml"
        path.write_text(p.case.to_toml())
        subprocess.run(UPRUSH + ["run", str(path), "--out", str(out / p.key), "--threads", "1", "--no-progress"],
                       check=True, capture_output=True)
        results[p.label] = json.loads((out / p.key / "summary.json").read_text())["R_over_D"]
    return results


@pytest.fixture(scope="module")
def on_cluster(four, tmp_path_factory):
    out = tmp_path_factory.mktemp("cluster") / "s"
    proc = _run_study(four, out, "--report")
    log, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, log
    return out, log


def test_cluster_gives_the_same_table_as_one_by_one(on_cluster, one_by_one):
    out, log = on_cluster
    assert "local cluster: 2 worker(s) x 1 numba thread(s)" in log
    assert _table(out) == one_by_one  # bitwise equal R/D
    assert (out / "table.csv").read_text().count("\n") == 5


def test_rerun_skips_finished_cases_and_status_shows_them(four, on_cluster):
    out, _ = on_cluster
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("cases/*/summary.json")}
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(out), "--no-progress"])
    assert res.exit_code == 0, res.output
    assert "4 done already, 0 to run" in res.output
    assert stamps == {p: p.stat().st_mtime_ns for p in out.glob("cases/*/summary.json")}
    res = CliRunner().invoke(app, ["study", "--status", str(out)])
    assert res.exit_code == 0 and "4 done, 0 running, 0 failed, 0 pending" in res.output


def test_forecast_times_the_pending_cases_by_the_finished_ones(four, on_cluster, tmp_path):
    """--forecast runs nothing: a finished case shows the wall time it took, a pending one its cost
    (``study.estimated_cost``) over the median rate (cost per wall second) of the finished ones, and the
    study the longest-first schedule of those on the workers; with no finished case it says how to get one.
    The study logs the total of the cases it runs before it starts them."""
    import os
    import shutil

    from uprush import forecast

    out, _ = on_cluster
    part = tmp_path / "part"
    shutil.copytree(out, part)
    spec, where = study.load(four)
    plan = study.plan(spec, 2, where)
    *gone, kept = plan.cases  # three to run, timed by the one left
    for p in gone:
        shutil.rmtree(study.case_dir(part, p))
    rate = (study.estimated_cost(kept.case)
            / json.loads((study.case_dir(part, kept) / "summary.json").read_text())["wall_s"])
    a, b, c = sorted((study.estimated_cost(p.case) / rate for p in gone), reverse=True)
    stamps = {p: p.stat().st_mtime_ns for p in part.rglob("*")}
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(part), "--forecast", "--workers", "1"])
    assert res.exit_code == 0, res.output
    assert stamps == {p: p.stat().st_mtime_ns for p in part.rglob("*")}  # nothing ran, nothing written
    assert res.output.count("(ran)") == 1 and res.output.count("pending ") == 3
    assert f"the 1 finished case(s) of {part} ran {rate / 1e6:.3g} M estimated fluid particle-steps" in res.output
    h = forecast._hours
    assert f"to run: {h(a + b + c)} on 1 worker(s) ({h(a + b + c)} of case time, timed by the 1 finished" in res.output

    res = CliRunner().invoke(app, ["study", str(four), "--out", str(tmp_path / "new"), "--forecast"])
    assert res.exit_code == 0 and "no finished case" in res.output and "--only LABEL" in res.output
    assert not (tmp_path / "new").exists()
    res = CliRunner().invoke(app, ["study", "parameter", "--out", str(tmp_path / "p"), "--forecast"])
    assert res.exit_code == 0 and "skipped  HD0.019_beta2.884_D0.31 " in res.output  # as --status lists them
    res = CliRunner().invoke(app, ["study", "bp4", "--out", str(part), "--forecast"])  # another study's store
    assert res.exit_code == 2 and "holds the 2-D study" in res.output

    one, other = plan.cases[:2]  # a running study times what is left by the cases it has finished itself
    now = forecast.Forecast(out, plan, [other], timed_by=frozenset({one.key}))
    wall = json.loads((study.case_dir(out, one) / "summary.json").read_text())["wall_s"]
    assert now.timed_now and now.calibration == (study.estimated_cost(one.case) / wall, 1)
    assert forecast.Forecast(out, plan, [other]).calibration[1] == 4

    smallest = min(gone, key=lambda p: study.estimated_cost(p.case))  # the study run on it logs its forecast
    proc = _run_study(four, part, "--only", smallest.label)
    log, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, log
    assert f"forecast: {h(c)} on {min(2, os.cpu_count() or 1)} worker(s) ({h(c)} of case time, timed by the 1 " in log


def test_a_skipped_case_states_the_spacing_that_resolves_it_and_its_cost():
    """Table 2's 1:19.85 cases (H = 6 mm) are skipped at the study's spacing; ``study.resolving`` gives the
    largest spacing whose physics ``case.check`` accepts, one spacing per wave height (Δ = H, to the three digits
    it prints, rounded down so that the printed value is accepted): 1 % coarser is refused.  The cost is that
    tank's size, and with a rate (particle-steps per wall second) its size over it."""
    from uprush import case as case_mod
    from uprush import forecast

    spec, where = study.load("parameter")
    c = study.plan(spec, 2, where).unresolved["HD0.019_beta2.884_D0.31"]
    assert case_mod.check(c)
    fine = study.resolving(c)
    H = c.wave.height_ratio * c.tank.depth
    unit = 1e-5  # the third significant digit of H = 0.00589 m
    assert 0.0 <= H - fine.particles.spacing <= unit * (1 + 1e-9) and not case_mod.check(fine)
    assert case_mod.check(study._override(fine, {"particles.spacing": 1.01 * H}, c.name))
    particles, steps = study.estimated_size(fine)
    text = forecast.cost_of_resolving(c, (particles * steps / 7200.0, 3))
    assert "particles.spacing = 0.00588 m (D/Δ = 52.7, 2.64x finer)" in text
    printed = float(text.split("particles.spacing = ")[1].split(" m")[0])
    assert not case_mod.check(study._override(c, {"particles.spacing": printed}, c.name))
    assert text.endswith(", 2.0 h on one worker at the median rate of the 3 finished case(s)")
    assert "on one worker" not in forecast.cost_of_resolving(c)


def test_resolve_plans_each_unresolved_case_at_the_spacing_that_resolves_it(tmp_path):
    """With ``resolve`` the parameter study skips nothing: its two 1:19.85 cases (H = 5.89 and 6.12 mm) are planned
    at ``study.resolving``'s spacing, which ``case.check`` accepts and which is within a rounding unit of H, as the
    very cases ``--set particles.spacing=...`` ran (the same keys: a store holding those runs finds them); every
    other case keeps its key.  A store that was asked to resolve keeps asking."""
    from uprush import case as case_mod

    spec, where = study.load("parameter")
    plain = study.plan(spec, 2, where)
    fine = study.plan(study.with_resolve(spec, True, tmp_path / "new", 2), 2, where)
    assert len(plain.skipped) == 2 and fine.skipped == []
    refined = {p.label: p for p in fine.cases if p.refined}
    assert set(refined) == {label for label, _ in plain.skipped}
    assert {p.key for p in plain.cases} == {p.key for p in fine.cases if not p.refined}
    for label, p in refined.items():
        c = p.case
        H = c.wave.height_ratio * c.tank.depth
        assert not case_mod.check(c) and 0.0 <= H - c.particles.spacing <= 1e-5 * (1 + 1e-9)
        assert p.paper["R_over_D"] > 0  # a numerical override: the paper's number still applies
        by_set = study.plan(study.with_settings(spec, [f"particles.spacing={c.particles.spacing!r}"], where), 2, where)
        assert p.key == next(q.key for q in by_set.cases if q.label == label)
    study.claim(tmp_path / "s", study.with_resolve(spec, True, tmp_path / "s", 2), 2, where)
    assert study.with_resolve(spec, False, tmp_path / "s", 2).resolve
    assert not study.with_resolve(spec, False, tmp_path / "other", 2).resolve


def test_resolve_runs_the_unresolved_case_in_the_same_store(tmp_path):
    """A wave under one spacing (H = 18 mm at Δ = 20 mm) is skipped, with the spacing ``--resolve`` would run it
    at; with ``--resolve`` it runs there, beside the case at the study's spacing, and its row, ``--status``, a
    later run without the flag and the report all keep it."""
    path = _study(tmp_path, [0.2, 0.09], name="tinyres")
    proc = _run_study(path, tmp_path / "plain", "--forecast")
    log, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, log
    assert "skipped  HD0.09 " in log and "resolving it (--resolve) takes particles.spacing = 0.018 m" in log
    out = tmp_path / "s"
    proc = _run_study(path, out, "--resolve", "--only", "HD0.09", "--report")
    log, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, log
    assert "HD0.09: at particles.spacing = 0.018, the spacing that resolves it" in log and "skipped" not in log
    import pandas as pd

    df = pd.read_parquet(out / "table.parquet").set_index("label")
    assert df.loc["HD0.09", "status"] == "done" and df.loc["HD0.09", "spacing_m"] == 0.018
    assert bool(df.loc["HD0.09", "refined"]) and not bool(df.loc["HD0.2", "refined"])
    assert df.loc["HD0.2", "status"] == "pending" and df.loc["HD0.2", "spacing_m"] == 0.02
    summary = json.loads(next(out.glob("cases/*/summary.json")).read_text())
    assert summary["resolved"]["h"] == pytest.approx(1.3 * 0.018)  # the run itself was at the finer spacing
    res = CliRunner().invoke(app, ["study", "--status", str(out)])
    assert res.exit_code == 0 and "1 done, 0 running, 0 failed, 1 pending" in res.output and "skipped" not in res.output
    res = CliRunner().invoke(app, ["study", str(path), "--out", str(out), "--only", "HD0.09", "--no-progress"])
    assert res.exit_code == 0 and "1 done already, 0 to run" in res.output, res.output
    report = (out / "report" / "report.md").read_text()
    assert ("1 run at the spacing that resolves them, finer than the study's (--resolve): HD0.09 at Δ = 0.018 m"
            in report)


def test_forecast_schedule_threads_and_interrupted_cases(four, tmp_path):
    """The schedule hands durations out in the order given, each to the worker that frees first; the rate leaves
    out cases run with another thread count; an interrupted case needs what its checkpoint leaves."""
    import h5py

    from uprush import case as case_mod
    from uprush import checkpoint, forecast

    assert forecast.makespan([5, 4, 3, 3, 3], 2) == 10  # (5, 3), (4, 3, 3)
    assert forecast.makespan([1, 1, 4], 2) == 5 and forecast.makespan([4, 1, 1], 2) == 4  # the order matters
    spec, where = study.load(four)
    p = study.plan(spec, 2, where).cases[0]
    cost = study.estimated_cost(p.case)
    rows = [({"status": "done", "wall_s": cost / r, "threads": t}, p.case)
            for r, t in ((1.0, 1), (3.0, 2), (2.0, None))]
    assert forecast.rate(rows) == (2.0, 3)
    assert forecast.rate(rows, threads=1) == (1.5, 2)  # the case of 2 threads left out; None: not recorded
    d = study.case_dir(tmp_path, p)
    d.mkdir(parents=True)
    with h5py.File(d / checkpoint.FILENAME, "w") as f:
        f.create_group("model").attrs["t"] = 0.25 * case_mod.resolve(p.case).end_time
    assert checkpoint.time_of(d / checkpoint.FILENAME) == pytest.approx(0.25 * case_mod.resolve(p.case).end_time)
    assert forecast._left(tmp_path, p, "running") == pytest.approx(0.75)
    assert forecast._left(tmp_path, p, "pending") == 1.0


def test_results_of_an_older_version_are_found_by_their_case(four, on_cluster, tmp_path):
    """A case directory named by another key (an older uprush hashed the case without the fields added
    since) holding the same resolved case is found by content: the re-run skips it and the table keeps it."""
    import shutil

    out, _ = on_cluster
    old = tmp_path / "s"
    shutil.copytree(out, old)
    for k, d in enumerate(sorted((old / "cases").iterdir())):
        d.rename(d.with_name(f"0000000000000{k:03d}"))
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(old), "--no-progress"])
    assert res.exit_code == 0, res.output
    assert "4 done already, 0 to run" in res.output
    assert _table(old) == _table(out)
    assert len(list((old / "cases").iterdir())) == 4


def test_wave_extremes_of_an_older_summary_are_taken_after_the_paddle_start(four, on_cluster, tmp_path):
    """Summaries written before 0.5.5 took u_max and omega_max over the settling too; the table takes them
    from the samples after the paddle start instead, as a summary of now does (and the exact linear run-up,
    which summaries carry since 0.5.32, from the case)."""
    import shutil

    import pandas as pd

    out, _ = on_cluster
    old = tmp_path / "s"
    shutil.copytree(out, old)
    for d in (old / "cases").iterdir():
        f = d / "summary.json"
        s = json.loads(f.read_text())
        for k in ("u_max_settling", "omega_max_settling", "linear_theory_R_over_D"):
            del s[k]
        s["u_max"] = s["omega_max"] = 99.0  # what a start-up splash would have left
        f.write_text(json.dumps(s))
    (old / "table.parquet").unlink()
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(old), "--no-progress"])
    assert res.exit_code == 0, res.output
    cols = ["label", "u_max", "t_u_max_s", "omega_max", "t_omega_max_s", "linear_theory_R_over_D"]
    new = pd.read_parquet(old / "table.parquet")[cols].sort_values("label").reset_index(drop=True)
    now = pd.read_parquet(out / "table.parquet")[cols].sort_values("label").reset_index(drop=True)
    pd.testing.assert_frame_equal(new, now, rtol=1e-12)
    for d in (out / "cases").iterdir():
        ts = pd.read_csv(d / "timeseries.csv")
        s = json.loads((d / "summary.json").read_text())
        after = ts["t"] >= s["resolved"]["paddle_start"]
        assert s["u_max"] == pytest.approx(ts["u_max"][after].max(), rel=1e-12)


def test_breaking_regime_is_taken_against_the_body_of_waters_runup_time(four, on_cluster, tmp_path):
    """A break after the body of water's run-up peak is in the washback even where beads kept the paper gauge
    climbing past it (summaries before 0.5.6 classed it ``runup`` against the paper gauge's later t_R); one
    before it is in the run-up."""
    import shutil

    import pandas as pd

    out, _ = on_cluster
    old = tmp_path / "s"
    shutil.copytree(out, old)
    expected = {}
    for k, d in enumerate(sorted((old / "cases").iterdir())):
        f = d / "summary.json"
        s = json.loads(f.read_text())
        s["t_break_s"] = s["t_runup_body_s"] + (0.01 if k % 2 == 0 else -0.01)
        s["t_runup_s"] = s["t_break_s"] + 0.5  # the beads' late maximum
        s["breaking"] = "runup"  # the rule against the paper gauge
        f.write_text(json.dumps(s))
        expected[d.name] = "washback" if k % 2 == 0 else "runup"
    (old / "table.parquet").unlink()
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(old), "--no-progress"])
    assert res.exit_code == 0, res.output
    table = pd.read_parquet(old / "table.parquet")
    assert dict(zip(table["key"], table["breaking"])) == expected


def test_a_finished_case_is_not_run_again(four, on_cluster, tmp_path):
    """run_case on a finished case (dask recomputing a result a dead worker held) returns its summary's result
    and leaves its files as they are."""
    import shutil

    from uprush import sweep

    out, _ = on_cluster
    spec, where = study.load(four)
    p = study.plan(spec, 2, where).cases[0]
    d = tmp_path / "case"
    shutil.copytree(study.case_dir(out, p), d)
    stamps = {f: f.stat().st_mtime_ns for f in d.rglob("*")}
    s = json.loads((d / "summary.json").read_text())
    res = sweep.run_case(p.case.to_toml(), str(d), 1)
    assert res == {k: s.get(k) for k in sweep.RESULT_KEYS} and res["status"] == "completed"
    assert {f: f.stat().st_mtime_ns for f in d.rglob("*")} == stamps


def test_a_study_with_an_unfinished_case_does_not_exit_0(four, tmp_path, monkeypatch):
    """If the cluster hands back fewer finished cases than were chosen (as a worker dying at the wrong moment
    once did), the study names them and exits 1, not 0 with holes in its table."""
    from uprush import sweep

    monkeypatch.setattr(sweep, "run", lambda out, plan, *a, **k: study.table(out, plan))  # runs nothing
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(tmp_path / "s"), "--no-progress",
                                   "--only", "HD0.2", "--only", "HD0.3"])
    assert res.exit_code == 1, res.output
    assert "NOT FINISHED: HD0.2, HD0.3 (in the table without results)" in res.output


def test_a_second_study_in_a_store_in_use_is_refused(four, tmp_path):
    """While one process runs a study in a store, another `uprush study` there is refused before any work, naming
    the holder; once the holder is gone the store is free again (the lock is the system's, released with it)."""
    import os

    out = tmp_path / "s"
    with rundir.exclusive(out, "study"):
        res = CliRunner().invoke(app, ["study", str(four), "--out", str(out), "--no-progress", "--only", "HD0.2"])
        assert res.exit_code == 2, res.output
        assert f"another uprush process is running in it (uprush study, pid {os.getpid()} on " in res.output
        assert not (out / study.STUDY_FILE).exists() and not (out / "cases").exists()
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(out), "--no-progress", "--only", "HD0.2",
                                   "--workers", "1"])
    assert res.exit_code == 0, res.output
    spec, where = study.load(four)
    p = next(q for q in study.plan(spec, 2, where).cases if q.label == "HD0.25")
    held = study.case_dir(out, p)
    with rundir.exclusive(held):  # a user's `uprush run --resume` of this case, say: the study leaves it alone
        res = CliRunner().invoke(app, ["study", str(four), "--out", str(out), "--no-progress", "--only", "HD0.25",
                                       "--workers", "1"])
        assert res.exit_code == 1, res.output
        assert "HD0.25: not run: --out " in res.output and "(uprush run, pid " in res.output
        assert "NOT FINISHED: HD0.25" in res.output and [f.name for f in held.iterdir()] == [".lock"]
    theirs = tmp_path / "theirs"  # a folder of someone's files: refused, and left as it was
    theirs.mkdir()
    (theirs / "notes.txt").write_text("mine")
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(theirs), "--no-progress"])
    assert res.exit_code == 2 and "is not empty and holds no uprush study" in res.output, res.output
    assert [p.name for p in theirs.iterdir()] == ["notes.txt"]


def test_cost_estimate_orders_cases_as_they_ran(four, on_cluster):
    """The estimate a study uses to start its costliest cases first is within a factor 1.5 of the
    fluid particle-steps the cases took."""
    out, _ = on_cluster
    spec, where = study.load(four)
    for p in study.plan(spec, 2, where).cases:
        s = json.loads((study.case_dir(out, p) / "summary.json").read_text())
        assert 1 / 1.5 < study.estimated_cost(p.case) / (s["n_fluid"] * s["steps"]) < 1.5


def test_only_runs_the_chosen_cases(four, one_by_one, tmp_path):
    """--only PATTERN runs the matching cases (the same numbers); the table lists the rest as pending."""
    label = sorted(one_by_one)[0]
    out = tmp_path / "s"
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(out), "--no-progress", "--workers", "1",
                                   "--only", label])
    assert res.exit_code == 0, res.output
    assert "4 case(s), 1 chosen by --only, 0 done already, 1 to run" in res.output
    import pandas as pd

    df = pd.read_parquet(out / "table.parquet").set_index("label")
    assert df.loc[label, "status"] == "done" and df.loc[label, "R_over_D"] == one_by_one[label]
    assert (df.drop(index=label)["status"] == "pending").all()
    bad = CliRunner().invoke(app, ["study", str(four), "--out", str(tmp_path / "t"), "--only", "nothing*"])
    assert bad.exit_code == 2 and "--only 'nothing*' matches no case; allowed labels:" in bad.output
    assert not (tmp_path / "t").exists()  # refused before any work


def _running_cases(out: Path) -> list[Path]:
    return [d for d in out.glob("cases/*") if (d / "checkpoint.h5").exists() and not (d / "summary.json").exists()]


def test_killed_worker_case_is_rerun_nothing_lost(four, one_by_one, tmp_path):
    out = tmp_path / "s"
    proc = _run_study(four, out)
    deadline = time.monotonic() + 300
    while len(_running_cases(out)) < 2:  # both workers are mid-case
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.05)
    workers = [c for c in psutil.Process(proc.pid).children(recursive=True) if "spawn" in " ".join(c.cmdline())]
    assert workers, "no worker processes found"
    workers[0].send_signal(signal.SIGKILL)
    log, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, log
    assert _table(out) == one_by_one  # the killed case was re-run (resumed) to the same result
    assert all(f"] {label}: R/D" in log for label in one_by_one)


def test_cases_finished_on_a_killed_worker_are_kept(four, one_by_one, tmp_path):
    """A worker that dies takes the results it held in memory with it; the study must not let dask recompute
    a case that already finished there (that wiped its files and left it half-done in the table)."""
    out = tmp_path / "s"
    proc = _run_study(four, out)
    deadline = time.monotonic() + 300
    while not (list(out.glob("cases/*/summary.json")) and _running_cases(out)):  # one case done, one mid-way
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.05)
    done = {p: p.stat().st_mtime_ns for p in out.glob("cases/*/summary.json")}
    workers = [w for w in psutil.Process(proc.pid).children(recursive=True) if "spawn" in " ".join(w.cmdline())]
    assert len(workers) == 2, workers
    for w in workers:
        w.send_signal(signal.SIGKILL)
    log, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, log
    assert _table(out) == one_by_one, log
    assert {p: p.stat().st_mtime_ns for p in done} == done  # the finished cases were not run again


def _early(out: Path) -> list[Path]:
    """Running cases whose last checkpoint is in the first 0.3 s of their 1 s."""
    from uprush import checkpoint

    times = {d: checkpoint.time_of(d / "checkpoint.h5") for d in _running_cases(out)}
    return [d for d, t in times.items() if t is not None and t <= 0.3]


def test_interrupted_study_keeps_finished_cases(tmp_path, one_by_one):
    """Ctrl-C keeps the finished cases and stops the running ones at their next step, each with a checkpoint
    (not run on to their end, nor killed back to their last periodic checkpoint); the same command goes on."""
    from uprush import checkpoint

    path = _study(tmp_path, [0.2, 0.25, 0.3, 0.35], name="tiny4")
    out = tmp_path / "s"
    proc = _run_study(path, out)
    deadline = time.monotonic() + 300
    while not (list(out.glob("cases/*/summary.json")) and _early(out)):
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.02)
    mid = _early(out)[0]
    proc.send_signal(signal.SIGINT)
    first, _ = proc.communicate(timeout=120)
    assert proc.returncode == 130, first
    done = {p: p.stat().st_mtime_ns for p in out.glob("cases/*/summary.json")
            if json.loads(p.read_text())["status"] == "completed"}
    assert done
    assert f"interrupted: {4 - len(done)} of the 4 case(s) to run unfinished" in first, first
    assert json.loads((mid / "summary.json").read_text())["status"] == "interrupted", first
    assert checkpoint.time_of(mid / "checkpoint.h5") < 1.0  # stopped mid-way, not run on to the end
    assert not (out / ".stop").exists()
    proc = _run_study(path, out)
    log, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, log
    assert f"{len(done)} done already" in log
    for p, stamp in done.items():
        assert p.stat().st_mtime_ns == stamp  # not recomputed
    assert _table(out) == one_by_one


def test_failing_case_is_recorded_and_does_not_stop_the_study(tmp_path):
    path = _study(tmp_path, [0.2], name="bad")
    spec = __import__("tomllib").loads(path.read_text())
    spec["case"].append({"label": "blowup", "set": {"wave.height_ratio": 0.25, "time.fixed_dt": 0.003}})
    path.write_text(tomli_w.dumps(spec))
    out = tmp_path / "s"
    res = CliRunner().invoke(app, ["study", str(path), "--out", str(out), "--no-progress", "--workers", "1"])
    assert res.exit_code == 1  # the study finished, with a failure
    status = CliRunner().invoke(app, ["study", "--status", str(out)])
    assert "1 done" in status.output and "1 failed" in status.output
    line = next(ln for ln in status.output.splitlines() if "blowup" in ln)
    assert "failed" in line and ("density" in line or "time step" in line)
    # the report lists the failed run with its diagnosis
    assert CliRunner().invoke(app, ["report", str(out)]).exit_code == 0
    md = (out / "report" / "report.md").read_text()
    listed = next(ln for ln in md.splitlines() if ln.startswith("* `blowup`"))
    assert "density" in listed or "time step" in listed


def test_smoke_study_report(on_cluster):
    """`uprush study --report` writes the report after the cases (one command), and `uprush report` writes it again."""
    out, log = on_cluster
    assert f"report: {out / 'report' / 'report.md'}" in log
    # an empty store has nothing to time a forecast by; after each case, what is left is timed by this run's cases
    assert "  forecast: " not in log
    first = log.index("  [1/4] ")
    assert "  forecast of the 3 case(s) left: " in log[first:] and "timed by the 1 case(s) this run finished)" in log
    # (the last case may be done on disk before the third one's result comes back: then nothing is left to forecast)
    assert "case(s) left" not in log[log.index("  [4/4] "):]
    first = (out / "report" / "report.md").read_text()
    res = CliRunner().invoke(app, ["report", str(out)])
    assert res.exit_code == 0, res.output
    md = (out / "report" / "report.md").read_text()
    assert md == first
    assert "Parameter study" in md and "(2-D)" in md
    assert "Cases beyond Table 2" in md and "Grilli S0 = 0.37" in md  # the smoke cases have no paper values
    from uprush import __version__
    from uprush.simulation import CODE_COMMIT

    assert f"Run by uprush {__version__} ({CODE_COMMIT}): 4 runs." in md  # which code made the numbers
    for png in ("fig3_runup_2d.png", "fig4_loglog_2d.png", "regimes_2d.png"):
        assert (out / "report" / png).stat().st_size > 5000
        assert png in md


@pytest.mark.parametrize("kind, expected", [
    ("slurm", ["#SBATCH -p short", "#SBATCH -t 01:30:00", "#SBATCH --cpus-per-task=4", "#SBATCH --mem=",
               "NUMBA_NUM_THREADS=4", "--nthreads 1"]),
    ("pbs", ["#PBS -q short", "walltime=01:30:00", "select=1:ncpus=4:mem=16GB", "NUMBA_NUM_THREADS=4",
             "--nthreads 1"]),
])
def test_jobqueue_script(kind, expected, four):
    res = CliRunner().invoke(app, ["study", str(four), "--cluster", kind, "--queue", "short", "--walltime",
                                   "01:30:00", "--cores", "4", "--threads", "4", "--memory", "16GB", "--job-script"])
    assert res.exit_code == 0, res.output
    for text in expected:
        assert text in res.output


def test_bad_study_file_is_refused(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('name = "x"\nbase = "demo"\n[[case]]\nset = { "wave.heigth_ratio" = 0.1 }\n')
    res = CliRunner().invoke(app, ["study", str(path), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2 and "wave.heigth_ratio" in res.output and not (tmp_path / "o").exists()


def test_report_without_its_lab_data_is_refused_before_any_work(tmp_path, monkeypatch):
    """--report on a study whose report needs the laboratory data fails at once, naming the folder looked in."""
    monkeypatch.setenv("UPRUSH_VALIDATION", str(tmp_path / "nowhere"))
    res = CliRunner().invoke(app, ["study", "bp4", "--out", str(tmp_path / "o"), "--report"])
    assert res.exit_code == 2 and "nowhere: no synolakis1987_runup_cot19.85.csv there" in res.output
    assert not (tmp_path / "o").exists()


def test_existing_scheduler(tmp_path, one_by_one, four):
    """--scheduler ADDRESS runs the cases on a cluster someone else started."""
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        out = tmp_path / "s"
        proc = _run_study(four, out, "--scheduler", address := cluster.scheduler_address)
        log, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, log
    assert f"scheduler {address}" in log
    assert _table(out) == one_by_one


def test_set_overrides_every_case_and_is_kept_with_the_study(tmp_path, four):
    """--set reaches every planned case and the stored study.toml (so report and resume see it); a bad key or
    value is refused before any work, naming the field and the allowed values."""
    spec, where = study.load(four)
    spec = study.with_settings(spec, ["physics.walls=adami", "physics.diffusion_form=fourtakas"])
    plan = study.plan(spec, 2, where)
    assert {(p.case.physics.walls, p.case.physics.diffusion_form) for p in plan.cases} == {("adami", "fourtakas")}
    study.claim(tmp_path / "s", spec, 2, where)
    stored, _ = study.read_study_file(tmp_path / "s")
    assert stored.set["physics.walls"] == "adami"
    res = CliRunner().invoke(app, ["study", str(four), "--set", "physics.walls=adam", "--out", str(tmp_path / "o")])
    assert res.exit_code == 2 and "physics.walls" in res.output and "'adami'" in res.output
    assert not (tmp_path / "o").exists()


def test_set_wins_over_the_studys_per_dimension_settings():
    """--set particles.spacing=0.03 reaches every 3-D parameter case, although the study file sets the
    spacing in [dim3] (0.02 m); before 0.5.3 the study's value won silently."""
    spec, where = study.load("parameter")
    assert spec.dim3["particles.spacing"] == 0.02
    spec = study.with_settings(spec, ["particles.spacing=0.03"])
    plan = study.plan(spec, 3, where)
    assert {p.case.particles.spacing for p in plan.cases} == {0.03}
    assert {p.case.particles.spacing for p in study.plan(spec, 2, where).cases} == {0.03}


def test_set_of_the_experiment_drops_the_papers_numbers(tmp_path):
    """--set wave.height_ratio=0.65 on the convergence study runs another wave than Table 1's, so its cases lose
    the paper's numbers (the report would otherwise set H/D = 0.65 beside the paper's H/D = 0.1), and a store of
    Table 1 refuses it; the study's own value, or a numerical or model override, keeps them.  The bp4 study, the
    laboratory's beach, refuses another experiment."""
    spec, where = study.load("convergence")
    assert all(c.paper.get("R_over_D") for c in spec.case)
    for kept in (["particles.h_factor=1.5"], ["physics.viscosity=laminar"], ["wave.height_ratio=0.1"]):
        assert all(c.paper.get("R_over_D") for c in study.with_settings(spec, kept).case)
    for key, value in {"tank.depth": 0.2, "tank.beach_angle_deg": 25.0, "wave.height_ratio": 0.65}.items():
        other = study.with_settings(spec, [f"{key}={value}"])
        assert study.experiment_overrides(spec, {key: value}) == {key: value}
        plan = study.plan(other, 2, where)
        assert plan.cases and not any(p.paper for p in plan.cases)
    study.claim(tmp_path / "t1", spec, 2, where)
    with pytest.raises(study.StudyError, match="HD0.65"):
        study.claim(tmp_path / "t1", study.with_settings(spec, ["wave.height_ratio=0.65"]), 2, where)
    study.claim(tmp_path / "t1", study.with_settings(spec, ["physics.walls=adami"]), 2, where)
    bp4, _ = study.load("bp4")
    with pytest.raises(study.StudyError, match="tank.beach_angle_deg.*laboratory"):
        study.with_settings(bp4, ["tank.beach_angle_deg=5"])


def test_a_set_that_would_take_finished_cases_out_of_a_store_is_refused(four, tmp_path):
    """A store's finished cases stay in its plan: the same study with another override for every case (the
    spacing, here) plans other cases, and is refused while the store holds a finished case it would drop,
    naming the override's old and new values; an override no case has finished under yet, the store's own
    values, a study file with a case added and ``--resolve`` are accepted."""
    spec, where = study.load(four)
    out = tmp_path / "s"
    study.claim(out, spec, 2, where)
    finer = study.with_settings(spec, ["particles.spacing=0.01"])
    study.check_store(out, finer, 2, where)  # nothing finished yet: nothing to lose
    p = study.plan(spec, 2, where).cases[0]
    d = study.case_dir(out, p)
    d.mkdir(parents=True)
    (d / "summary.json").write_text(json.dumps({"status": "completed"}))
    with pytest.raises(study.StudyError, match=r"holds 1 finished case\(s\) of this study run with particles.spacing "
                       r"= the case default \(HD0.2\); with particles.spacing = 0.01 it plans other cases"):
        study.check_store(out, finer, 2, where)
    study.claim(out, spec, 2, where)  # the store's own values
    more = spec.model_copy(update={"case": [*spec.case, study.StudyCase(set={"wave.height_ratio": 0.15})]})
    study.claim(out, more, 2, where)
    study.claim(out, study.with_resolve(more, True, out, 2), 2, where)
    res = CliRunner().invoke(app, ["study", str(four), "--out", str(out), "--set", "particles.spacing=0.01",
                                   "--forecast"])
    assert res.exit_code == 2 and "choose another directory" in res.output


def test_set_of_a_varied_key_is_refused():
    """--set of a key the study varies (the convergence grid's spacing, the parameter cases' H/D) would run
    every case with one value under labels naming others: refused, naming the key."""
    for name, key in [("convergence", "particles.spacing=0.02"), ("parameter", "wave.height_ratio=0.2")]:
        spec, _ = study.load(name)
        with pytest.raises(study.StudyError, match=key.split("=")[0]):
            study.with_settings(spec, [key])


def test_study_file_of_an_older_version_keeps_the_defaults_of_then(tmp_path):
    """A study.toml written before 0.5.1 (no version in it) is read with the settling damping it meant
    (0.1 s, the default then), so its report finds its results; one written now records the version and
    plans with today's default (None: the critical damping, case.seiche_damping_time)."""
    import tomllib

    path = _study(tmp_path, [0.2, 0.3])
    base = tomllib.loads((tmp_path / "tiny.toml").read_text())
    del base["wave"]["settle_damping"]
    (tmp_path / "tiny.toml").write_text(tomli_w.dumps(base))
    spec, where = study.load(path)
    study.claim(tmp_path / "s", spec, 2, where)
    data = tomllib.loads((tmp_path / "s" / study.STUDY_FILE).read_text())
    assert data["uprush"] == __import__("uprush").__version__
    now, _ = study.read_study_file(tmp_path / "s")
    assert {p.case.wave.settle_damping for p in study.plan(now, 2, where).cases} == {None}
    del data["uprush"]
    (tmp_path / "s" / study.STUDY_FILE).write_text(tomli_w.dumps(data))
    old, _ = study.read_study_file(tmp_path / "s")
    assert {p.case.wave.settle_damping for p in study.plan(old, 2, where).cases} == {0.1}


def test_froude_similarity_pairs_cases_that_differ_only_in_depth():
    """R/D = f(H/D, beta): the report sets side by side the cases that differ only in D, with the spread
    (max - min) / mean of the model's and of the paper's values; a (H/D, beta) run at one depth is left out."""
    from uprush import report

    rows = [dict(H_over_D=0.2, beta_deg=20.0, depth_m=0.4, R_over_D=0.4922, paper_R_over_D=0.6172),
            dict(H_over_D=0.2, beta_deg=20.0, depth_m=0.2, R_over_D=0.5, paper_R_over_D=0.4645),
            dict(H_over_D=0.1, beta_deg=10.0, depth_m=0.4, R_over_D=0.25, paper_R_over_D=0.3)]
    md = "\n".join(report.similarity(rows))
    line = next(ln for ln in md.splitlines() if ln.startswith("| 0.2 "))
    assert "0.2 / 0.4" in line and "0.5 / 0.4922" in line and "0.4645 / 0.6172" in line
    assert "| 1.572 |" in line and "| 28.23 |" in line  # 0.0078 / 0.4961, 0.1527 / 0.5409
    assert "| 0.1 " not in md
    assert report.similarity(rows[2:]) == []


def test_against_law_divides_by_eq18_per_beach():
    """Each beach's (and depth's) mean R/D / law (Eq. 18: 2.831 sqrt(cot beta) (H/D)^1.25) for model and paper;
    a case that
    breaks during run-up, where the law does not hold, is left out."""
    from uprush import report
    from uprush.linear_runup import linear_runup
    from uprush.tank import runup_law

    # the law's value that the lab data's note quotes (shared/validation/runup_law_check.md:
    # R/d = 0.0861 at H/d = 0.0185
    # on the 1:19.85 beach)
    assert runup_law(0.0185, np.degrees(np.arctan(1 / 19.85))) == pytest.approx(0.0861, abs=5e-5)
    law = runup_law(0.2, 30.0)
    rows = [dict(H_over_D=0.2, beta_deg=30.0, depth_m=0.4, R_over_D=0.9 * law, paper_R_over_D=1.3 * law,
                 breaking="none"),
            dict(H_over_D=0.1, beta_deg=30.0, depth_m=0.4, R_over_D=1.1 * runup_law(0.1, 30.0),
                 paper_R_over_D=1.1 * runup_law(0.1, 30.0), breaking="washback"),
            dict(H_over_D=0.6, beta_deg=30.0, depth_m=0.4, R_over_D=9.0, paper_R_over_D=9.0, breaking="runup")]
    md = "\n".join(report.against_law(rows))
    line = next(ln for ln in md.splitlines() if ln.startswith("| 30 "))
    assert "| 0.4 | 0.1 0.2 | 1 | 0.9 | 1.1 | 1.2 | 1.1 | 1.3 |" in line
    # then model and paper over the exact linear theory (uprush.linear_runup), the mean of the two cases' ratios:
    # both are under the run-up breaking limit on 30 deg (0.444)
    exact = [linear_runup(0.1, 30.0), linear_runup(0.2, 30.0)]
    model = np.mean([1.1 * runup_law(0.1, 30.0) / exact[0], 0.9 * law / exact[1]])
    paper = np.mean([1.1 * runup_law(0.1, 30.0) / exact[0], 1.3 * law / exact[1]])
    assert line.endswith(f"| 1.3 | 0.1 0.2 | {model:.4g} | {paper:.4g} |")
    assert report.against_law(rows[2:]) == []
    # on 10 deg the limit is 0.119: H/D 0.2 counts against the law, not against the theory
    mild = [dict(r, beta_deg=10.0, R_over_D=0.5, paper_R_over_D=0.6) for r in rows[:2]]
    line = next(ln for ln in "\n".join(report.against_law(mild)).splitlines() if ln.startswith("| 10 "))
    assert line.startswith("| 10 | 0.4 | 0.1 0.2 |")
    assert line.endswith(f"| 0.1 | {0.5 / linear_runup(0.1, 10.0):.4g} | {0.6 / linear_runup(0.1, 10.0):.4g} |")
    above = [dict(r, beta_deg=10.0, H_over_D=0.2) for r in rows[:1]]
    assert "\n".join(report.against_law(above)).splitlines()[-1].endswith("| – | – | – |")


def test_fig3_draws_the_theory_where_it_holds_and_sizes_its_axis_by_the_runs():
    """The dashed linear theory stops at the run-up breaking limit (Eq. 20: 0.444 on 30 deg, 0.0546 on 5 deg); the
    axis ends at 1.25 times the largest finite run-up of model or paper."""
    from uprush import report
    from uprush.breaking import runup_breaking_limit
    from uprush.linear_runup import linear_runup

    for beta in (30.0, 5.0):
        hd, r = report.theory_curve(beta)
        assert hd[-1] == pytest.approx(runup_breaking_limit(beta), rel=1e-12)
        assert r[-1] == pytest.approx(linear_runup(hd[-1], beta), rel=1e-12)
    done = [dict(R_over_D=0.5), dict(R_over_D=float("nan"))]
    assert report.runup_axis_top(done, [dict(paper_R_over_D=0.8), dict(paper_R_over_D=None)]) == pytest.approx(1.0)
    assert report.runup_axis_top(done, []) == pytest.approx(0.625)


def test_growth_exponent_fits_each_beach_and_the_lab():
    """R/D = a (H/D)^b per beach and depth: a model growing as the law (b = 5/4) and a paper growing as 2 (H/D)^0.9
    give those coefficients and exponents (to the table's four digits); a beach with two heights, or with only run-up
    breakers, is left out; the lab's non-breaking 1:19.85 runs (shared/validation) grow with b = 1.01, as
    shared/validation/runup_law_check.md finds."""
    from uprush import report, validation
    from uprush.tank import runup_law

    rows = [dict(H_over_D=h, beta_deg=25.0, depth_m=0.4, R_over_D=runup_law(h, 25.0), paper_R_over_D=2.0 * h**0.9,
                 breaking="none") for h in (0.1, 0.15, 0.2)]
    rows += [dict(H_over_D=h, beta_deg=10.0, depth_m=0.4, R_over_D=1.0, paper_R_over_D=1.0, breaking="none")
             for h in (0.1, 0.2)]
    rows += [dict(H_over_D=h, beta_deg=5.0, depth_m=0.4, R_over_D=h, paper_R_over_D=h, breaking="runup")
             for h in (0.1, 0.2, 0.3)]
    md = "\n".join(report.growth(rows, None))
    line = next(ln for ln in md.splitlines() if ln.startswith("| 25 "))
    a25 = 2.831 * np.sqrt(1 / np.tan(np.radians(25.0)))
    assert line == report._md_table(["x"] * 7, [[25.0, 0.4, "0.1 0.15 0.2", a25, 1.25, 2.0, 0.9]]).splitlines()[-1]
    assert "| 10 " not in md and "| 5 " not in md and "laboratory" not in md
    assert report.growth(rows[3:], None) == []
    vfolder = validation.find()
    if vfolder is None:
        pytest.skip("no validation data (shared/validation)")
    md = "\n".join(report.growth(rows, validation.runup(vfolder)))
    assert "29 non-breaking runs" in md and "b = **1.01**" in md


def test_1985_cases_are_set_against_the_laboratorys_own_runs():
    """Table 2's H/D 0.021 case (D = 0.2914 m, the 1:19.85 beach) is Synolakis (1987)'s run at d = 29.14 cm, R/d 0.076
    (shared/validation/synolakis1987_runup_cot19.85.csv): a model at 0.0707 reads -7.0 % of it, the paper's 0.1246
    +63.9 %; a case on another beach, or without the lab data, adds nothing."""
    from uprush import report, validation

    beta = float(np.degrees(np.arctan(1 / 19.85)))
    rows = [dict(H_over_D=0.021, beta_deg=round(beta, 3), depth_m=0.2914, spacing_m=0.00611, R_over_D=0.0707,
                 paper_R_over_D=0.1246),
            dict(H_over_D=0.2, beta_deg=20.0, depth_m=0.4, spacing_m=0.02, R_over_D=0.5, paper_R_over_D=0.6)]
    assert report.against_lab(rows, None) == []
    vfolder = validation.find()
    if vfolder is None:
        pytest.skip("no validation data (shared/validation)")
    lab = validation.runup(vfolder)
    md = "\n".join(report.against_lab(rows, lab))
    line = next(ln for ln in md.splitlines() if ln.startswith("| 0.021 "))
    assert "| 0.0707 | 0.1246 | 0.076 | 1 | -6.974 | 63.95 |" in line, line
    assert "| 0.2 " not in md
    assert report.against_lab(rows[1:], lab) == []


def test_2d_against_3d_pairs_the_cases_both_studies_finished():
    """The report sets each case that a 2-D and a 3-D study of one kind both finished with the same physics side
    by side (3-D vs 2-D, above D and from each run's settled shoreline, and each vs the paper, in % of the
    reference), and puts the finest 3-D level against the
    2-D Richardson limit; a case whose physics differs (here: the wall model) is left out."""
    from types import SimpleNamespace as NS

    from uprush import case as case_mod
    from uprush import report

    base = case_mod.load("paper-nonbreaking")

    def study_of(kind, dim, rows, overrides=()):
        cases = {r["label"]: case_mod.apply_overrides(base, [f"dim={dim}", f"particles.spacing={r['spacing_m']}",
                                                             *overrides]) for r in rows}
        return NS(spec=NS(kind=kind), dim=dim, done=rows, case_of=lambda r: NS(case=cases[r["label"]]))

    def row(label, dx, rd, paper=None, breaking="none", rest=None):
        return dict(label=label, spacing_m=dx, R_over_D=rd, paper_R_over_D=paper, breaking=breaking, R_over_D_rest=rest)

    # 2-D levels on R/D = 0.29 - 0.5 dx^2 (order 2), so the Richardson limit is 0.29
    conv2 = study_of("convergence", 2, [row(f"dx{dx:g}", dx, 0.29 - 0.5 * dx**2, rest=0.25)
                                        for dx in (0.03, 0.02, 0.01)])
    conv3 = study_of("convergence", 3, [row("dx0.03", 0.03, 0.3, 0.25), row("dx0.02", 0.02, 0.2784, 0.32, rest=0.2)])
    par2 = study_of("parameter", 2, [row("HD0.65", 0.02, 1.8, breaking="washback"), row("HD0.3", 0.02, 0.75)])
    par3 = study_of("parameter", 3, [row("HD0.65", 0.03, 1.98, breaking="runup")])
    adami3 = study_of("parameter", 3, [row("HD0.3", 0.03, 0.8)], ['physics.walls="adami"'])
    pairs, limit = report._dimension_pairs([conv2, par2, conv3, par3, adami3])
    assert [(a["label"], b["spacing_m"]) for a, b in pairs] == [("dx0.03", 0.03), ("dx0.02", 0.02), ("HD0.65", 0.03)]
    assert limit[0] == pytest.approx(0.29, rel=1e-9) and limit[1]["label"] == "dx0.02"
    md = "\n".join(report.dimensions(pairs, limit))
    line = next(ln for ln in md.splitlines() if ln.startswith("| dx0.02 "))
    # 2-D 0.2898; 3-D 0.2784: -3.934 % of it; from rest 0.25 and 0.2: -20 %; paper 0.32: 2-D -9.438 %, 3-D -13 %
    assert "| 0.2898 | 0.02 | 0.2784 | -3.934 | 0.25 | 0.2 | -20 | 0.32 | -9.438 | -13 | none / none |" in line
    assert "| HD0.65 | 0.02 | 1.8 | 0.03 | 1.98 | 10 | – | – | – | – | – | – | washback / runup |" in md
    assert "R/D(Δ → 0) = 0.2900" in md and "(Δ = 0.02 m, R/D 0.2784) is -4.00 % from it" in md
    assert report.dimensions(*report._dimension_pairs([conv2, par2])) == []  # no 3-D study: no section


def test_resolution_pairs_one_case_at_two_spacings():
    """The report sets a case that two studies of one kind and dimension finished at two spacings side by side,
    coarser first, and counts the Table 2 cases with H >= 4 dx at the coarser spacing within 20 % at each; a case
    whose physics differs otherwise (here: the viscosity) or that ran at the same spacing in both is left out."""
    from types import SimpleNamespace as NS

    from uprush import case as case_mod
    from uprush import report

    base = case_mod.load("paper-nonbreaking")

    def study_of(rows, overrides=()):
        cases = {r["label"]: case_mod.apply_overrides(base, ["dim=2", f"particles.spacing={r['spacing_m']}",
                                                             f"wave.height_ratio={r['H_over_D']}", *overrides])
                 for r in rows}
        return NS(spec=NS(kind="parameter"), dim=2, done=rows, case_of=lambda r: NS(case=cases[r["label"]]))

    def row(label, hd, dx, rd, paper, breaking="none"):
        return dict(label=label, dim=2, H_over_D=hd, depth_m=0.4, spacing_m=dx, R_over_D=rd, paper_R_over_D=paper,
                    breaking=breaking)

    coarse = study_of([row("HD0.2", 0.2, 0.02, 0.48, 0.62), row("HD0.4", 0.4, 0.02, 1.0, 1.35, "washback"),
                       row("HD0.1", 0.1, 0.02, 0.27, 0.32), row("D0.2", 0.2, 0.01, 0.50, 0.46)])
    fine = study_of([row("HD0.2", 0.2, 0.01, 0.52, 0.62), row("HD0.4", 0.4, 0.01, 1.12, 1.35, "washback"),
                     row("HD0.1", 0.1, 0.01, 0.28, 0.32), row("D0.2", 0.2, 0.01, 0.50, 0.46)])
    laminar = study_of([row("HD0.2", 0.2, 0.005, 0.6, 0.62)], ["physics.viscosity=laminar"])
    pairs = report._spacing_pairs([fine, laminar, coarse])
    assert [(a["label"], a["spacing_m"], b["spacing_m"]) for a, b in pairs] == [
        ("HD0.1", 0.02, 0.01), ("HD0.2", 0.02, 0.01), ("HD0.4", 0.02, 0.01)]
    md = "\n".join(report.resolution(pairs))
    # 0.48 -> 0.52: +8.333 %; paper 0.62: -22.58 % and -16.13 %
    assert "| 2-D | HD0.2 | 0.02 | 0.48 | 0.01 | 0.52 | 8.333 | 0.62 | -22.58 | -16.13 | none / none |" in md
    # H >= 4 dx at 0.02 m: HD0.2 (22.58 -> 16.13 %) and HD0.4 (25.93 -> 17.04 %); HD0.1 spans 2 dx
    assert ("**2**; within 20 % of Table 2 **0** at the coarser spacing and **2** at the finer; "
            "mean |diff| 24.3 % and **16.6 %**, max 25.9 % and 17.0 %.") in md
    assert report.resolution(report._spacing_pairs([coarse])) == []


def test_ladder_extrapolates_one_case_at_three_spacings():
    """A case finished at D/dx = 20, 40 and 80 with R/D = 1.5 - 4 dx^2 / D^2 (exact second order) gets its change
    per refinement (+0.50 %, +0.13 %), order 2, Richardson limit 1.5 and the finest level's grid convergence index
    1.25 |e21 / phi1| / (2^2 - 1) = 0.0521 %; a case at two spacings, or linked to the others by no pair (other
    physics, here the laminar rows of the same label), makes no ladder of its own."""
    from uprush import report

    def row(label, n, rd):
        return dict(label=label, dim=2, depth_m=0.4, spacing_m=0.4 / n, R_over_D=rd, paper_R_over_D=None,
                    breaking="none")

    sps = [row("HD0.65", n, 1.5 - 4.0 / n**2) for n in (20, 40, 80)]
    two = [row("HD0.2", 20, 0.50), row("HD0.2", 40, 0.52)]
    laminar = [row("HD0.65", n, 1.0 - 1.0 / n) for n in (20, 40)]
    pairs = [(sps[0], sps[1]), (sps[1], sps[2]), (sps[0], sps[2]), (two[0], two[1]), (laminar[0], laminar[1])]
    lines = [ln for ln in "\n".join(report.ladders(pairs)).splitlines() if ln.startswith("| 2-D")]
    assert len(lines) == 1
    cells = [c.strip() for c in lines[0].split("|")[1:-1]]
    assert cells[:6] == ["2-D", "HD0.65", "paper's", "20 / 40 / 80", "1.49 / 1.498 / 1.499", "+0.5 / +0.1"]
    order, limit, gci = map(float, cells[6:9])
    assert order == pytest.approx(2.0, rel=1e-3) and limit == pytest.approx(1.5, rel=1e-3)
    assert gci == pytest.approx(100 * 1.25 * (0.0025 - 0.000625) / (1.5 - 0.000625) / 3, rel=1e-3)
    assert report.ladders(pairs[3:]) == []


def test_report_sets_apart_two_studies_of_one_kind_and_dimension(on_cluster, tmp_path):
    """Two parameter studies of one dimension in one report folder (say, at two spacings) get headings and
    figure files of their own, named by their directories."""
    import shutil

    from uprush import report

    out, _ = on_cluster
    for name in ("coarse", "fine dx"):
        shutil.copytree(out, tmp_path / name, ignore=shutil.ignore_patterns("report"))
    md = report.build(tmp_path).read_text()
    assert "## Parameter study (Table 2, Figs 3-5), 2-D, coarse" in md
    assert "## Parameter study (Table 2, Figs 3-5), 2-D, fine dx" in md
    for png in ("fig3_runup_2d_coarse.png", "fig3_runup_2d_fine-dx.png", "regimes_2d_fine-dx.png"):
        assert f"]({png})" in md and (tmp_path / "report" / png).stat().st_size > 5000
    assert "## Resolution" not in md  # the same cases at the same spacing: no pair


def test_power_fit_recovers_a_power_law():
    """Eq. 22's form fitted to R/D = 3.149 (H/D)^0.51 (the paper's Eq. 22) gives its coefficient and exponent
    to 1e-10."""
    from uprush.report import power_fit

    rows = [{"H_over_D": h, "R_over_D": 3.149 * h**0.51} for h in (0.3, 0.45, 0.6, 0.7)]
    a, b = power_fit(rows, "R_over_D")
    assert a == pytest.approx(3.149, rel=1e-10) and b == pytest.approx(0.51, rel=1e-10)


def test_table2_keeps_its_columns_under_their_headers_with_realisations():
    """Table 2 (``report.table2``): every row as long as the header, the paper's R/D, Eq. 18 and the linear theory
    under their own headings whether or not a case has several realisations (which insert two columns)."""
    from uprush import report
    from uprush.linear_runup import linear_runup
    from uprush.tank import runup_law

    def row(hd, beta, n):
        return dict(H_over_D=hd, beta_deg=beta, depth_m=0.4, spacing_m=0.02, R_over_D=0.5, R_over_D_rest=0.49,
                    paper_R_over_D=0.6, breaking="none", status="done", realisations=n, realisations_planned=n,
                    R_over_D_sd=0.01 if n > 1 else None)

    for rows in ([row(0.2, 30.0, 1), row(0.3, 20.0, 1)], [row(0.2, 30.0, 3), row(0.3, 20.0, 1)]):
        header, table, diffs = report.table2(rows)
        assert all(len(t) == len(header) for t in table)
        for r, t in zip(rows, table):
            cell = dict(zip(header, t))
            assert cell["paper R/D"] == 0.6 and cell["diff %"] == pytest.approx(100 * (0.5 - 0.6) / 0.6)
            assert cell["law (Eq. 18)"] == runup_law(r["H_over_D"], r["beta_deg"])
            assert cell["linear theory"] == linear_runup(r["H_over_D"], r["beta_deg"])
        assert ("runs" in header) == (rows[0]["realisations_planned"] > 1)
        assert [a for a, _ in diffs] == pytest.approx([100 / 6, 100 / 6])
