"""Command line: ``uprush run``, ``cases``, ``show`` (one case); ``study``, ``studies``,
``report`` (the paper's studies).

Exit codes: 0 done, 1 a study with a failed or unfinished case (its other cases ran), 2 bad input (case file, options,
output directory: nothing was
written), 3 the run went unstable (``summary.json`` says why), 4 the output could not
be written (disk full, permissions), 130 interrupted (a checkpoint was written; a second interrupt stops at once
and keeps the last one).
Errors print one line per problem and no traceback unless ``--debug``.
"""

from __future__ import annotations

import contextlib
import errno
import json
import signal
from pathlib import Path
from typing import List, Optional

import typer

from . import case as case_mod
from . import __version__, checkpoint, rundir

app = typer.Typer(add_completion=False, no_args_is_help=True, help="SPH simulation of solitary-wave run-up.")
_debug = {"on": False}


@app.callback()
def main(debug: bool = typer.Option(False, "--debug", help="show Python tracebacks on errors")):
    """uprush: weakly compressible SPH of solitary waves running up plane beaches."""
    _debug["on"] = debug


def _fail(code: int, message: str):
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


@contextlib.contextmanager
def _errors():
    """Map every expected failure to a message and an exit code (see the module docstring)."""
    from .simulation import InstabilityError, Interrupted

    try:
        yield
    except typer.Exit:
        raise
    except KeyboardInterrupt:  # a second Ctrl-C (or TERM) before the first one's checkpoint, or one before stepping
        _fail(130, "stopped at once (a second interrupt, or one before the time stepping began); the last "
                   "checkpoint written, if any, is kept: `uprush run --resume DIR` continues from it")
    except Exception as err:
        if _debug["on"]:
            raise
        if isinstance(err, case_mod.CaseError):
            _fail(2, str(err))
        from .study import StudyError

        if isinstance(err, (rundir.RunDirError, checkpoint.CheckpointError, StudyError)):
            _fail(2, str(err))
        if isinstance(err, InstabilityError):
            _fail(3, f"{err}\n  the last good particles are in last_good.vtu; summary.json has status 'failed'")
        if isinstance(err, Interrupted):
            _fail(130, f"{err}; continue with `uprush run --resume {err.path.parent}`")
        if isinstance(err, OSError):
            hint = {errno.ENOSPC: "free some disk space, then resume with `uprush run --resume DIR`",
                    errno.EACCES: "choose a directory you can write to with --out",
                    errno.EROFS: "choose a writable directory with --out"}.get(err.errno, "")
            _fail(4, f"cannot write {err.filename or 'output'}: {err.strerror or err}" + (f"; {hint}" if hint else ""))
        raise


def _load(case: str, settings: list[str]):
    """The case with its overrides and its derived numbers, every cross-field problem raised before any work."""
    c = case_mod.apply_overrides(case_mod.load(case), settings or [])
    resolved = case_mod.resolve(c)
    for w in case_mod.caveats(c, resolved):
        typer.echo(f"uprush: warning: {w}")
    return c, resolved


@app.command()
def run(
    case: Optional[str] = typer.Argument(None, help="built-in case name (see `uprush cases`) or path to a TOML "
                                         "case file"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output directory [default: runs/<case name>]"),
    set_: List[str] = typer.Option([], "--set", "-s", help="override a field, e.g. --set wave.height_ratio=0.2"),
    threads: Optional[int] = typer.Option(None, "--threads", "-t", min=1, help="numba threads [default: all cores]"),
    progress: bool = typer.Option(True, help="show a progress bar"),
    checkpoint_every: str = typer.Option(
        "10min", "--checkpoint-every", help="checkpoint interval: simulated seconds ('0.5s') or wall minutes "
        "('10min'); 'off' for none (a checkpoint is still written at the end and on Ctrl-C)"),
    resume: Optional[Path] = typer.Option(None, "--resume",
                                          help="continue the run in this directory from its checkpoint"),
    overwrite: bool = typer.Option(False, "--overwrite", help="replace the results of another case in --out"),
):
    """Run one case and write summary.json, timeseries.csv, particle snapshots, paddle.png and checkpoint.h5."""
    with _errors():
        try:
            every = checkpoint.Every.parse(checkpoint_every)
        except ValueError as err:
            _fail(2, str(err))
        if resume is not None:
            if case is not None or set_ or out is not None:
                _fail(2, "--resume DIR continues the case stored in DIR: give no CASE, --set or --out with it")
            _resume(resume, every, threads, progress)
            return
        if case is None:
            _fail(2, "missing CASE: a built-in case name (see `uprush cases`) or a TOML file")
        c, _ = _load(case, set_)
        out = out or Path("runs") / c.name
        try:
            rundir.check(out, c, overwrite)  # a directory it refuses is left as it was
        except rundir.AlreadyComplete as err:
            _report_finished(out, str(err))
            return
        with rundir.exclusive(out, log=typer.echo):  # one process per run directory
            try:
                rundir.claim(out, c, overwrite)  # again, now that no other run can start here
            except rundir.AlreadyComplete as err:
                _report_finished(out, str(err))
                return
            _run_new(c, out, every, threads, progress)


def _run_new(c, out: Path, every, threads, progress):
    _set_threads(threads)
    from .model import Model
    from .simulation import Simulation

    typer.echo(f"uprush: case {c.name} ({c.dim}-D), {_threads()} thread(s), output in {out}")
    model = Model(c)
    typer.echo(f"  {model.n_fluid} fluid + {model.n_wall} wall particles, end time {model.resolved.end_time:.3f} s")
    out.mkdir(parents=True, exist_ok=True)
    from .output import atomic_write_text

    atomic_write_text(out / rundir.CASE_FILE, c.to_toml())
    _report(Simulation(model, out_dir=out, progress=progress, checkpoint_every=every).run())


def _resume(out: Path, every, threads, progress):
    ckpt = out / checkpoint.FILENAME
    if not ckpt.exists():
        hint = ("the run stopped before its first checkpoint: start it again with the `uprush run` command "
                "that began it" if (out / rundir.CASE_FILE).exists() else "was the run started with this uprush?")
        _fail(2, f"--resume {out}: no {checkpoint.FILENAME} there ({hint})")
    with rundir.exclusive(out, log=typer.echo):  # one process per run directory
        _resume_held(out, every, threads, progress)


def _resume_held(out: Path, every, threads, progress):
    from .model import Model
    from .simulation import Simulation

    ckpt = out / checkpoint.FILENAME
    _set_threads(threads)
    version = checkpoint.written_by(ckpt)
    if version != __version__:
        typer.echo(f"uprush: warning: the checkpoint was written by uprush {version}, this is {__version__}: the run "
                   "goes on with this version's code (derived numbers such as c0 and K are recomputed), so it need not "
                   "match an uninterrupted run of either")
    sim = Simulation.resume(out, Model, progress=progress, checkpoint_every=every)
    if caveat := sim.thread_caveat():
        typer.echo(f"uprush: warning: {caveat}")
    m = sim.model
    if m.t >= m.resolved.end_time - 1e-12 and rundir.status(out) == "completed":
        _report_finished(out, f"{out} is already complete (t = {m.t:.3f} s)")
        return
    typer.echo(f"uprush: resuming case {m.case.name} ({m.case.dim}-D) at t = {m.t:.4f} s (step {m.steps}), "
               f"{_threads()} thread(s), output in {out}")
    _report(sim.run())


def _set_threads(threads):
    import numba

    if threads:
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))


def _threads():
    import numba

    return numba.get_num_threads()


def _report_finished(out: Path, message: str):
    """Say why nothing runs, then report the finished run's summary."""
    typer.echo(f"uprush: {message}")
    _report(json.loads((out / "summary.json").read_text()))


def _report(s: dict):
    from .output import number

    def f(key, fmt):
        return number(s.get(key), fmt)

    typer.echo(
        f"  R/D = {f('R_over_D', '.4f')} (body of water {f('R_over_D_body', '.4f')}; run-up law "
        f"{f('runup_law_R_over_D', '.4f')}, linear theory {f('linear_theory_R_over_D', '.4f')}) at t = "
        f"{f('t_runup_s', '.3f')} s; "
        f"breaking: {s['breaking']}; u_max = {f('u_max', '.3f')} m/s; omega_max = {f('omega_max', '.1f')} 1/s"
    )
    typer.echo(f"  {s['steps']} steps in {f('wall_s', '.1f')} s, "
               f"{f('particle_steps_per_s', '.4g')} particle-steps/s")
    for caveat in s.get("run_caveats", []):
        typer.echo(f"uprush: warning: {caveat}")


@app.command()
def study(
    name: Optional[str] = typer.Argument(None, help="built-in study (convergence, parameter, viscosity, bp4) or "
                                         "TOML file"),
    dim: int = typer.Option(2, "--dim", min=2, max=3, help="run the 2-D or the 3-D version"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="study directory [default: runs/<study>-<dim>d]"),
    status: Optional[Path] = typer.Option(None, "--status",
                                          help="show done / running / failed cases of this study directory"),
    workers: Optional[int] = typer.Option(None, "--workers", min=1, help="local workers, or batch jobs with --cluster "
                                          "[default: cores // threads; with --cluster, 1 job]"),
    threads: int = typer.Option(1, "--threads", "-t", min=1, help="numba threads per case"),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="address of a running dask scheduler"),
    cluster: Optional[str] = typer.Option(None, "--cluster", help="submit workers as batch jobs: slurm or pbs "
                                          "(needs the 'cluster' extra: dask-jobqueue)"),
    queue: Optional[str] = typer.Option(None, "--queue", help="batch queue / partition"),
    walltime: str = typer.Option("04:00:00", "--walltime", help="batch job wall time"),
    cores: Optional[int] = typer.Option(None, "--cores", help="cores per batch job [default: --threads]"),
    memory: str = typer.Option("8GB", "--memory", help="memory per batch job"),
    account: Optional[str] = typer.Option(None, "--account", help="batch account / project"),
    job_script: bool = typer.Option(False, "--job-script",
                                    help="print the batch job script --cluster would submit, and stop"),
    checkpoint_every: str = typer.Option("2min", "--checkpoint-every", help="checkpoint interval of each case"),
    only: Optional[list[str]] = typer.Option(None, "--only", help="run only the cases whose label matches this "
                                             "shell pattern (repeatable), e.g. 'HD0.*_D0.2'; the table lists all"),
    settings: Optional[list[str]] = typer.Option(None, "--set", help="override for every case, section.key=value "
                                                 "(repeatable, TOML values), e.g. physics.walls=adami; kept in "
                                                 "DIR/study.toml with the study's own [set]"),
    realisations: Optional[int] = typer.Option(None, "--realisations", "-n", min=1, max=100, help="run every chosen "
                                               "case N times, realisation 0 (the lattice as built) and 1 .. N-1 "
                                               "(particles.realisation, labels <label>_r<k>); the report gives their "
                                               "mean and spread; the store keeps the most ever asked in its table "
                                               "and report [default: the study's, 1 for the built-in ones]"),
    resolve: bool = typer.Option(False, "--resolve", help="run each case the study's spacing cannot resolve (a "
                                 "wave under one spacing) at the largest spacing that does, one per wave height, "
                                 "in place of skipping it; kept in DIR/study.toml (--forecast says what it costs)"),
    progress: bool = typer.Option(True, help="show the study progress bar"),
    forecast: bool = typer.Option(False, "--forecast", help="print each chosen case's size and, timed by the "
                                  "finished cases of DIR, its wall time and the study's; run nothing"),
    report: bool = typer.Option(False, "--report", help="then write DIR/report/report.md, as `uprush report DIR`"),
    validation: Optional[Path] = typer.Option(None, "--validation", help="laboratory data folder for --report "
                                              "[default: $UPRUSH_VALIDATION, else the nearest shared/validation]"),
):
    """Run a study (a base case and the cases to vary) on dask; finished cases are never re-run."""
    from . import study as study_mod
    from . import sweep
    from . import validation as validation_mod

    with _errors():
        if status is not None:
            if not (status / study_mod.STUDY_FILE).exists():
                _fail(2, f"--status {status}: no {study_mod.STUDY_FILE} there")
            for line in sweep.status_lines(status):
                typer.echo(line)
            return
        if name is None:
            _fail(2, "missing NAME: a built-in study (see `uprush studies`) or a study TOML file")
        if cluster not in (None, "slurm", "pbs"):
            _fail(2, f"--cluster = {cluster!r}: allowed: slurm, pbs")
        opts = sweep.ClusterOptions(scheduler=scheduler, cluster=cluster, workers=workers, threads=threads,
                                    queue=queue, walltime=walltime, cores=cores, memory=memory, account=account)
        if job_script:
            if not cluster:
                _fail(2, "--job-script needs --cluster slurm|pbs")
            jq = sweep.jobqueue_cluster(opts)
            typer.echo(jq.job_script())
            jq.close()
            return
        try:
            checkpoint.Every.parse(checkpoint_every)
        except ValueError as err:
            _fail(2, str(err))
        spec, where = study_mod.load(name)
        other = study_mod.experiment_overrides(spec, study_mod.parse_settings(settings or []), where)
        spec = study_mod.with_settings(spec, settings or [], where)
        out = out or Path("runs") / "-".join([spec.name, f"{dim}d", *([study_mod.label(other)] if other else [])])
        spec, runs = study_mod.with_realisations(spec, realisations, out, dim)
        spec = study_mod.with_resolve(spec, resolve, out, dim)
        plan = study_mod.plan(spec, dim, where)
        chosen = study_mod.select(plan, only or [], runs)  # a pattern that matches nothing fails before any work
        if forecast:
            from . import forecast as forecast_mod

            study_mod.check_store(out, spec, dim, where)  # what the study would refuse, the forecast refuses
            f = forecast_mod.Forecast(out, plan, chosen, threads)
            for line in f.lines(spec.name, None if scheduler else sweep.concurrency(opts)):
                typer.echo(line)
            return
        if report:
            try:
                lab = validation_mod.find(validation)
            except FileNotFoundError as err:
                _fail(2, str(err))
            if lab is None and spec.kind == "bp4":
                _fail(2, "--report: the bp4 study's report compares with the laboratory data, and none was found; "
                         "give --validation PATH (the folder with the Synolakis 1987 files) or set $UPRUSH_VALIDATION")
        study_mod.check_store(out, spec, dim, where)  # a store it refuses is left as it is, .lock and all
        with rundir.exclusive(out, "study", log=typer.echo):  # one study process per store (claim checks it again)
            study_mod.claim(out, spec, dim, where)
            typer.echo(f"uprush study {spec.name} ({dim}-D) into {out}")
            if other:
                typer.echo(f"  --set {', '.join(other)}: another experiment than the one the paper's numbers are "
                           f"for; the table and the report leave them out")
            signal.signal(signal.SIGTERM, signal.default_int_handler)  # a batch system's TERM stops it like Ctrl-C
            try:
                rows = sweep.run(out, plan, opts, checkpoint_every=checkpoint_every, progress=progress, log=typer.echo,
                                 only=only or [], realisations=runs)
            except KeyboardInterrupt:
                raise typer.Exit(130) from None
            failed = [r for r in rows if r["status"] == "failed"]
            keys = {p.key for p in chosen}
            unfinished = [r["label"] for r in rows if r.get("key") in keys and r["status"] not in ("done", "failed")]
            typer.echo(f"  table: {out / 'table.csv'} ({len(rows)} rows, {len(failed)} failed)")
            if unfinished:
                typer.echo(f"  NOT FINISHED: {', '.join(unfinished)} (in the table without results); run the same "
                           "command again to finish them")
            if report:
                from . import report as report_mod

                typer.echo(f"  report: {report_mod.build(out, lab)}")  # the folder found before the cases ran
            if failed or unfinished:
                raise typer.Exit(1)


@app.command()
def report(
    directory: Path = typer.Argument(..., help="a study directory, or a folder of study directories"),
    validation: Optional[Path] = typer.Option(None, "--validation", help="laboratory data folder [default: "
                                              "$UPRUSH_VALIDATION, else the nearest shared/validation]"),
):
    """Write DIRECTORY/report/report.md with the paper's tables and figures beside the results."""
    from . import report as report_mod

    with _errors():
        if not directory.is_dir():
            _fail(2, f"{directory}: not a directory")
        try:
            path = report_mod.build(directory, validation)
        except FileNotFoundError as err:
            _fail(2, str(err))
        typer.echo(f"report: {path}")


@app.command()
def studies():
    """List the built-in studies."""
    from . import study as study_mod

    for n in study_mod.builtin_names():
        spec, _ = study_mod.load(n)
        typer.echo(f"{n:14s} {len(spec.case) or 1:3d} case(s)  {spec.description}")


@app.command()
def cases():
    """List the built-in cases."""
    for name in case_mod.builtin_names():
        c = case_mod.load(name)
        typer.echo(
            f"{name:20s} {c.dim}-D  H/D = {c.wave.height_ratio:<6g} beta = {c.tank.beach_angle_deg:<5g} "
            f"D = {c.tank.depth:<6g} dx = {c.particles.spacing:<6g} viscosity = {c.physics.viscosity}"
        )


@app.command()
def show(
    case: str = typer.Argument(..., help="built-in case name or TOML file"),
    set_: List[str] = typer.Option([], "--set", "-s", help="override a field"),
    resolved: bool = typer.Option(False, "--resolved", help="also print the derived numbers (h, c0, tank sizes)"),
):
    """Print the fully resolved case as TOML."""
    with _errors():
        c, derived = _load(case, set_)
        typer.echo(c.to_toml())
        if resolved:
            from .linear_runup import linear_runup
            theory = {"linear_theory_R_over_D": linear_runup(c.wave.height_ratio, c.tank.beach_angle_deg)}
            typer.echo(json.dumps({**derived.as_dict(), **theory}, indent=2, default=float))


if __name__ == "__main__":
    app()
