"""Runs that crash, are killed or interrupted lose nothing: checkpoints resume bit for bit,
instabilities stop with a diagnosis, output directories of other runs are not clobbered."""

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import tomli_w
from typer.testing import CliRunner

from uprush import rundir
from uprush.cli import app

UPRUSH = [sys.executable, "-m", "uprush.cli"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory, tiny_case):
    d = tmp_path_factory.mktemp("tiny")
    path = d / "tiny.toml"
    path.write_text(tomli_w.dumps(tiny_case))
    return path


@pytest.fixture(scope="module")
def uninterrupted(tiny):
    out = tiny.parent / "whole"
    subprocess.run(UPRUSH + ["run", str(tiny), "--out", str(out), "--no-progress", "--threads", "2",
                             "--checkpoint-every", "0.1s"], check=True, capture_output=True)
    return out


def _final_state(out: Path):
    with h5py.File(out / "checkpoint.h5") as f:
        model = {k: f["model"][k][()] for k in f["model"]}
        model.update(dict(f["model"].attrs))
        rows = f["simulation"]["rows"][()]
    return model, rows


def _assert_same_run(a: Path, b: Path):
    ma, ra = _final_state(a)
    mb, rb = _final_state(b)
    assert ma.keys() == mb.keys()
    for k in ma:
        # bitwise: same steps, same arithmetic (nan where a time has not happened, the first wall reflection's)
        assert np.array_equal(ma[k], mb[k], equal_nan=np.issubdtype(np.asarray(ma[k]).dtype, np.floating)), k
    assert np.array_equal(ra, rb, equal_nan=True)
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    assert sa["status"] == sb["status"] == "completed"
    # the same text, integer columns included (a resumed run wrote its droplet count as 0.0 before 0.5.7)
    assert (a / "timeseries.csv").read_text() == (b / "timeseries.csv").read_text()
    assert sa["R_over_D"] == sb["R_over_D"] and sa["steps"] == sb["steps"]


def _start(tiny, out):
    return subprocess.Popen(UPRUSH + ["run", str(tiny), "--out", str(out), "--no-progress", "--threads", "2",
                                      "--checkpoint-every", "0.1s"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _wait_for_checkpoint(proc, out, t_min):
    """Wait until the running case has checkpointed past t_min (simulated seconds)."""
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        try:
            with h5py.File(out / "checkpoint.h5", "r") as f:
                if f["model"].attrs["t"] >= t_min:
                    return
        except (OSError, KeyError):
            pass
        time.sleep(0.1)
    raise TimeoutError("no checkpoint")


def test_killed_run_resumes_to_the_same_final_state(tiny, uninterrupted):
    out = tiny.parent / "killed"
    proc = _start(tiny, out)
    _wait_for_checkpoint(proc, out, 0.5)  # the paddle is moving
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (out / "summary.json").exists()
    res = subprocess.run(UPRUSH + ["run", "--resume", str(out), "--no-progress", "--threads", "2"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "resuming case tiny" in res.stdout
    _assert_same_run(out, uninterrupted)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_stops_with_a_checkpoint_and_resumes(tiny, uninterrupted, sig):
    """Ctrl-C, or the TERM a batch system sends at the end of a job's wall time."""
    out = tiny.parent / f"interrupted-{sig.name}"
    proc = _start(tiny, out)
    _wait_for_checkpoint(proc, out, 0.3)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert b"--resume" in err
    assert json.loads((out / "summary.json").read_text())["status"] == "interrupted"
    # a plain re-run would throw the work away: refused
    res = subprocess.run(UPRUSH + ["run", str(tiny), "--out", str(out)], capture_output=True, text=True)
    assert res.returncode == 2 and "unfinished run" in res.stderr
    res = subprocess.run(UPRUSH + ["run", "--resume", str(out), "--no-progress", "--threads", "2"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    _assert_same_run(out, uninterrupted)


def test_second_interrupt_stops_at_once_with_code_130(tiny, tmp_path, monkeypatch):
    """A second Ctrl-C stops at once, raising KeyboardInterrupt wherever the run is (the first waits for the step
    boundary and its checkpoint): exit 130 with a message, not click's 'Aborted!' and 1."""
    from uprush.simulation import Simulation

    def second_ctrl_c(self, *args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(Simulation, "run", second_ctrl_c)
    result = CliRunner().invoke(app, ["run", str(tiny), "--out", str(tmp_path / "twice"), "--no-progress"])
    assert result.exit_code == 130, result.output
    assert "Aborted" not in result.output and "--resume" in result.output


def test_injected_instability_stops_with_a_diagnosis(tiny, tmp_path):
    out = tmp_path / "unstable"
    result = CliRunner().invoke(app, ["run", str(tiny), "--out", str(out), "--no-progress",
                                      "--set", "time.fixed_dt=0.003"])  # 6x the stable step
    assert result.exit_code == 3
    assert "unstable at t =" in result.output and "step" in result.output and "id " in result.output
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "failed"
    assert s["reason"]["quantity"] in ("time step", "density", "position", "wall crossing") and s["reason"]["step"] > 0
    assert (out / "last_good.vtu").stat().st_size > 0 and s["last_good_t_s"] <= s["reason"]["t"]


def test_particle_through_the_beach_stops_the_run(tiny_case):
    """A fluid particle put under the beach is reported as a wall crossing, with where it is."""
    from uprush import case
    from uprush.model import Model
    from uprush.simulation import InstabilityError, Simulation

    model = Model(case.Case.model_validate(tiny_case))
    sim = Simulation(model)
    sim.sample(model.stable_dt())  # a clean sample passes
    x = 0.5 * (model.tank.x_toe + model.tank.x_end)
    model.pos[7] = [x, 0.0, 0.5 * float(model.tank.bed(x))]  # halfway down into the beach
    moved = model.ids[7]  # sampling may re-sort the particles (fresh neighbour lists)
    with pytest.raises(InstabilityError) as err:
        sim.sample(model.stable_dt())
    reason = err.value.diagnosis
    assert reason["quantity"] == "wall crossing"
    assert f"id {moved} at" in reason["detail"] and "crossed a wall since t = 0 s" in reason["detail"]
    assert "wall_k_factor" in reason["detail"]


def test_particle_over_the_top_of_the_beach_asks_for_a_higher_tank(tiny_case):
    """Past the back wall at the top of the beach, the wall crossing is an overtopping run-up: the message
    names tank.height."""
    from uprush import case
    from uprush.model import Model
    from uprush.simulation import InstabilityError, Simulation

    model = Model(case.Case.model_validate(tiny_case))
    sim = Simulation(model)
    sim.sample(model.stable_dt())
    t = model.tank
    model.pos[7] = [t.x_end + t.wall_offset + t.dx, 0.0, t.height]
    with pytest.raises(InstabilityError) as err:
        sim.sample(model.stable_dt())
    assert err.value.diagnosis["quantity"] == "wall crossing"
    assert f"raise tank.height (now {t.height:.4g} m)" in err.value.diagnosis["detail"]


def test_directory_of_another_case_is_refused(tiny, uninterrupted):
    result = CliRunner().invoke(app, ["run", str(tiny), "--out", str(uninterrupted), "--set", "wave.height_ratio=0.25"])
    assert result.exit_code == 2
    assert "different case" in result.output and "wave.height_ratio: 0.2 -> 0.25" in result.output


def test_foreign_directory_is_refused_and_overwrite_keeps_foreign_files(tiny, tmp_path):
    (tmp_path / "thesis.tex").write_text("precious")
    args = ["run", str(tiny), "--out", str(tmp_path), "--no-progress", "--set", "time.max_steps=3"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2 and "holds no uprush run" in result.output
    result = CliRunner().invoke(app, args + ["--overwrite"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "thesis.tex").read_text() == "precious" and (tmp_path / "summary.json").exists()


def test_disk_full_gives_a_clear_message(tiny, tmp_path, monkeypatch):
    def full(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr("uprush.output.os.fsync", full)
    result = CliRunner().invoke(app, ["run", str(tiny), "--out", str(tmp_path / "o"), "--no-progress"])
    assert result.exit_code == 4
    assert "No space left on device" in result.output and "Traceback" not in result.output
    assert not [p for p in (tmp_path / "o").rglob("*") if ".tmp" in p.name], "a temporary file was left behind"


def test_resume_of_a_finished_run_does_nothing(uninterrupted):
    before = (uninterrupted / "summary.json").read_text()
    result = CliRunner().invoke(app, ["run", "--resume", str(uninterrupted), "--no-progress"])
    assert result.exit_code == 0 and "already complete" in result.output
    assert (uninterrupted / "summary.json").read_text() == before


def test_rerun_over_a_finished_run_reports_it_and_runs_nothing(tiny, uninterrupted):
    """The same case into the directory of its finished run: the run is reported and kept (before 0.5.6 it was
    cleared and run again)."""
    before = {p: p.stat().st_mtime_ns for p in uninterrupted.rglob("*") if p.is_file()}
    result = CliRunner().invoke(app, ["run", str(tiny), "--out", str(uninterrupted), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert "already holds this case's finished run" in result.output and "R/D" in result.output
    assert before == {p: p.stat().st_mtime_ns for p in uninterrupted.rglob("*") if p.is_file()}


def test_failed_run_is_kept_unless_overwritten(tiny, uninterrupted, tmp_path):
    out = tmp_path / "failed"
    out.mkdir()
    (out / "case.toml").write_text((uninterrupted / "case.toml").read_text())
    (out / "summary.json").write_text(json.dumps({"status": "failed", "reason": {"quantity": "density"}}))
    result = CliRunner().invoke(app, ["run", str(tiny), "--out", str(out), "--no-progress"])
    assert result.exit_code == 2 and "failed run of this case" in result.output and "--overwrite" in result.output
    assert json.loads((out / "summary.json").read_text())["status"] == "failed"


def test_a_second_run_in_a_directory_in_use_is_refused(tiny, uninterrupted, tmp_path):
    """While one process runs in a directory (here: holds it, ``rundir.exclusive``), a second `uprush run` there is
    refused, naming the holder, and leaves the first one's files alone (a run before its first checkpoint would
    otherwise be cleared and run beside it); so is `--resume`; and `--resume` of no directory creates none."""
    out = tmp_path / "busy"
    args = ["run", str(tiny), "--out", str(out), "--no-progress", "--set", "time.max_steps=3"]
    assert CliRunner().invoke(app, args).exit_code == 0
    for name in ("summary.json", "checkpoint.h5"):  # as a run still before its first checkpoint
        (out / name).unlink()
    with rundir.exclusive(out):
        stamps = {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
        result = CliRunner().invoke(app, args)
        assert result.exit_code == 2, result.output
        assert f"another uprush process is running in it (uprush run, pid {os.getpid()} on " in result.output
        assert {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()} == stamps
    with rundir.exclusive(uninterrupted):
        result = CliRunner().invoke(app, ["run", "--resume", str(uninterrupted), "--no-progress"])
        assert result.exit_code == 2 and "another uprush process is running in it (uprush run," in result.output
    result = CliRunner().invoke(app, ["run", "--resume", str(tmp_path / "none"), "--no-progress"])
    assert result.exit_code == 2 and not (tmp_path / "none").exists()
    assert CliRunner().invoke(app, args).exit_code == 0  # free again: the run starts again, as before


def test_run_stopped_before_its_first_checkpoint_starts_again(tiny, uninterrupted, tmp_path):
    """Killed before its first checkpoint, a run leaves its case file and snapshots but nothing to resume from:
    --resume says to start it again, and the same command does (the run is deterministic: nothing is lost)."""
    out = tmp_path / "early"
    args = ["run", str(tiny), "--out", str(out), "--no-progress", "--set", "time.max_steps=3"]
    assert CliRunner().invoke(app, args).exit_code == 0
    for name in ("summary.json", "checkpoint.h5", "timeseries.csv"):  # what a kill before the first checkpoint lacks
        (out / name).unlink()
    assert list((out / "particles").glob("*.vtu"))
    assert rundir.status(out) == "started" and not rundir.resumable(out)
    result = CliRunner().invoke(app, ["run", "--resume", str(out), "--no-progress"])
    assert result.exit_code == 2 and "before its first checkpoint" in result.output
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert json.loads((out / "summary.json").read_text())["status"] == "completed"


def test_resume_after_the_final_checkpoint_adds_no_sample(uninterrupted, tmp_path):
    """Killed between its final checkpoint and summary.json, a resumed run writes the same time series and
    snapshots (before 0.5.6 it sampled and wrote a snapshot at the end time a second time)."""
    import shutil

    out = tmp_path / "late"
    shutil.copytree(uninterrupted, out)
    (out / "summary.json").unlink()
    result = CliRunner().invoke(app, ["run", "--resume", str(out), "--no-progress"])
    assert result.exit_code == 0, result.output
    a, b = (np.genfromtxt(d / "timeseries.csv", delimiter=",", skip_header=1) for d in (out, uninterrupted))
    assert a.shape == b.shape and np.array_equal(a, b, equal_nan=True)  # (a resumed run writes 0 as 0.0)
    assert (out / "particles.pvd").read_text() == (uninterrupted / "particles.pvd").read_text()
    assert sorted(p.name for p in (out / "particles").iterdir()) == sorted(
        p.name for p in (uninterrupted / "particles").iterdir())


def test_resume_of_another_versions_checkpoint_warns(uninterrupted, tmp_path):
    """A checkpoint written by another uprush is resumed with a warning that names both versions."""
    import shutil

    out = tmp_path / "old"
    shutil.copytree(uninterrupted, out)
    (out / "summary.json").unlink()
    with h5py.File(out / "checkpoint.h5", "r+") as f:
        f.attrs["uprush"] = "0.4.0"
    result = CliRunner().invoke(app, ["run", "--resume", str(out), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert "written by uprush 0.4.0, this is" in result.output


def test_resume_on_another_thread_count_warns_and_says_so_in_the_summary(uninterrupted, tmp_path):
    """The rate loop's sums depend on the thread count in the last bits (``pair_sums``): a run begun on 2 threads
    and resumed on 1 is warned about, and its summary lists both legs and carries the caveat."""
    import shutil

    import numba

    out = tmp_path / "other-threads"
    shutil.copytree(uninterrupted, out)
    (out / "summary.json").unlink()
    before = numba.get_num_threads()
    try:
        result = CliRunner().invoke(app, ["run", "--resume", str(out), "--no-progress", "--threads", "1"])
    finally:
        numba.set_num_threads(before)
    assert result.exit_code == 0, result.output
    assert "warning: resumed on another numba thread count (2, then 1 threads)" in result.output
    s = json.loads((out / "summary.json").read_text())
    assert s["numba_threads"] == [2, 1]
    assert any("another numba thread count" in c for c in s["caveats"])
    assert json.loads((uninterrupted / "summary.json").read_text())["numba_threads"] == [2]
