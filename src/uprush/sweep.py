"""Running a study's cases on dask.distributed: a local cluster by default, an existing
scheduler (``scheduler``), or a batch system through dask-jobqueue (``cluster = "slurm" | "pbs"``).

Each case is one task, ``run_case``, that a worker runs in the case's own directory
of the results store (see ``study``): it writes the case's files atomically and,
if the case was started before (a killed worker, an interrupted study), resumes it
from its checkpoint; a finished case is never run again (``run_case`` returns what its
``summary.json`` says).  The study lets go of each result as it arrives, so that dask
does not recompute the results a dying worker held.
A case that raises is recorded as failed, with its message, and does not stop the study.
If a worker dies mid-case, the scheduler gives the task to another worker (dask's
``allowed-failures``), which resumes it.  An interrupted study (Ctrl-C, or a batch system's
TERM) asks its running cases to stop through a file in the store (``STOP_FILE``, which every
worker sees, as it sees the store): each stops at its next step with a checkpoint, and the
study waits for them before it closes the cluster, so no case loses the work since its last
periodic checkpoint.

Workers run one case at a time, each with ``threads`` numba threads: on a local
cluster the default is ``workers x threads <= cores`` (``local_workers``; more ``--workers`` share the cores).
"""

from __future__ import annotations

import json
import logging
import math
import os
import threading
import time
import traceback
from asyncio import CancelledError
from dataclasses import dataclass
from pathlib import Path

from . import checkpoint, forecast, output, rundir
from . import study as study_mod

#: what a worker reports back (the full summary is in the case directory)
RESULT_KEYS = ("status", "R_over_D", "breaking", "steps", "wall_s", "error")
#: in the study's store while an interrupted study stops its running cases
STOP_FILE = ".stop"
#: how long an interrupted study waits for its running cases to checkpoint and stop (s)
STOP_WAIT_S = 300.0


def run_case(case_toml: str, directory: str, threads: int, checkpoint_every: str = "2min",
             stop_file: str | None = None) -> dict:
    """Run (or resume) one case in ``directory``; never raises for a failing case.  Once ``stop_file`` exists the
    case stops at its next step with a checkpoint (status ``interrupted``; a case not yet started does not start).
    The case holds its directory while it runs (``rundir.exclusive``): one that another process holds is not run."""
    d = Path(directory)
    if study_mod.case_status(d) == "done":  # dask recomputing a result a dead worker held: the files have it
        return finished_result(d)
    if stop_file and Path(stop_file).exists():
        return {"status": "interrupted", "error": "the study was stopped before this case started"}
    try:
        with rundir.exclusive(d, "study case", log=logging.getLogger("uprush.case").warning):
            return _run_held(d, case_toml, threads, checkpoint_every, stop_file)
    except rundir.RunDirError as err:  # a user's `uprush run --resume` of this very case, say
        return {"status": "interrupted", "error": f"not run: {err}"}


def _run_held(d: Path, case_toml: str, threads: int, checkpoint_every: str, stop_file: str | None) -> dict:
    """``run_case`` in the case directory ``d``, which this process holds."""
    import numba

    from . import case as case_mod
    from .model import Model
    from .simulation import InstabilityError, Interrupted, Simulation

    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    every = checkpoint.Every.parse(checkpoint_every)
    watch = None
    try:
        if rundir.resumable(d) and study_mod.case_status(d) == "running":
            sim = Simulation.resume(d, Model, checkpoint_every=every)
        else:
            d.mkdir(parents=True, exist_ok=True)
            rundir.clear(d)
            (d / "error.json").unlink(missing_ok=True)
            c = case_mod.from_toml(case_toml)
            output.atomic_write_text(d / rundir.CASE_FILE, case_toml)
            sim = Simulation(Model(c), out_dir=d, checkpoint_every=every)
        sim.callbacks.append(_ProgressLog(d.name, sim.model.case.name, sim.model.resolved.end_time))
        watch = _StopWatch(Path(stop_file), sim) if stop_file else None
        s = sim.run()
    except Interrupted as err:  # summary.json says interrupted; the checkpoint resumes it
        return {"status": "interrupted", "error": str(err)}
    except InstabilityError as err:  # summary.json already says failed, and why
        return {"status": "failed", "error": str(err)}
    except Exception as err:  # noqa: BLE001 - any failure of one case is recorded, the study goes on
        msg = f"{type(err).__name__}: {err}"
        output.write_json(d / "error.json", {"status": "failed", "error": msg, "traceback": traceback.format_exc()})
        return {"status": "failed", "error": msg}
    finally:
        if watch:
            watch.close()
    return _result(s)


class _StopWatch:
    """A thread that asks ``sim`` to stop (``Simulation.request_stop``: at its next step, with a checkpoint) once
    ``flag`` exists; it looks every ``every`` seconds until ``close``."""

    def __init__(self, flag: Path, sim, every: float = 0.2):
        self.flag, self.sim, self.every = flag, sim, every
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._watch, name="uprush-stop-watch", daemon=True)
        self.thread.start()

    def _watch(self):
        while not self.done.wait(self.every):
            if self.flag.exists():
                self.sim.request_stop()
                return

    def close(self):
        self.done.set()
        self.thread.join()


def _result(summary: dict) -> dict:
    """What ``run_case`` returns of a case's summary."""
    return {k: summary.get(k) for k in RESULT_KEYS}


def finished_result(d: Path) -> dict:
    """What ``run_case`` returns, read from a finished case's ``summary.json``."""
    return _result(json.loads((Path(d) / "summary.json").read_text()))


class _ProgressLog:
    """Per-case progress in the worker's log (and so in the terminal of a local cluster): every 10 %."""

    def __init__(self, key, name, end):
        self.log = logging.getLogger("uprush.case")
        self.key, self.name, self.end = key, name, end
        self.next = 0.1
        self.start = time.perf_counter()

    def __call__(self, sim):
        frac = sim.model.t / self.end
        if frac >= self.next:
            self.next = math.floor(frac * 10 + 1e-9) / 10 + 0.1
            self.log.warning("case %s [%s]: t = %.3f / %.3f s (%.0f %%), %.0f s wall", self.name, self.key,
                             sim.model.t, self.end, 100 * frac, time.perf_counter() - self.start)


@dataclass
class ClusterOptions:
    """Where the cases run.  Local: ``workers`` processes (default: cores // threads)."""

    scheduler: str | None = None  # address of a running dask scheduler
    cluster: str | None = None  # "slurm" or "pbs" (dask-jobqueue)
    workers: int | None = None  # local workers, or batch jobs
    threads: int = 1  # numba threads per case
    queue: str | None = None
    walltime: str = "04:00:00"
    cores: int | None = None  # cores per batch job (default: threads)
    memory: str = "8GB"  # memory per batch job
    account: str | None = None


def local_workers(opts: ClusterOptions) -> int:
    cores = os.cpu_count() or 1
    return opts.workers or max(1, cores // max(1, opts.threads))


def concurrency(opts: ClusterOptions) -> int:
    """How many cases run at once at full speed, locally or as batch jobs (a scheduler's workers are its own):
    the local workers, but no more than cores // threads, or the batch jobs asked for (default 1)."""
    if opts.cluster:
        return opts.workers or 1
    return min(local_workers(opts), max(1, (os.cpu_count() or 1) // max(1, opts.threads)))


def jobqueue_cluster(opts: ClusterOptions):
    """A dask-jobqueue cluster: one single-process worker per job, running one case at a time."""
    try:
        import dask_jobqueue
    except ImportError:
        raise RuntimeError("--cluster needs dask-jobqueue: pip install 'uprush[cluster]'") from None
    cores = opts.cores or opts.threads
    # one dask thread per worker (one case at a time), but the job books all the cores for numba
    booking = ({"job_cpu": cores} if opts.cluster == "slurm"
               else {"resource_spec": f"select=1:ncpus={cores}:mem={opts.memory}"})
    cls = {"slurm": dask_jobqueue.SLURMCluster, "pbs": dask_jobqueue.PBSCluster}[opts.cluster]
    return cls(
        cores=1, processes=1, memory=opts.memory, queue=opts.queue, walltime=opts.walltime, account=opts.account,
        job_script_prologue=[f"export NUMBA_NUM_THREADS={cores}", "export OMP_NUM_THREADS=1"], **booking,
    )


def client_for(opts: ClusterOptions):
    """A dask ``Client`` for the options, and what it is, in words."""
    from dask.distributed import Client, LocalCluster

    if opts.scheduler:
        return Client(opts.scheduler), f"scheduler {opts.scheduler}, {opts.threads} numba thread(s) per case"
    if opts.cluster:
        cluster = jobqueue_cluster(opts)
        jobs = opts.workers or 1
        cluster.scale(jobs=jobs)
        return Client(cluster), f"{opts.cluster} cluster, {jobs} job(s), {opts.threads} numba thread(s) per case"
    n = local_workers(opts)
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0")
    cores = os.cpu_count() or 1
    return Client(cluster), (f"local cluster: {n} worker(s) x {opts.threads} numba thread(s) = {n * opts.threads} "
                             f"of {cores} cores")


def run(out: Path, plan: study_mod.Plan, opts: ClusterOptions, checkpoint_every: str = "2min", progress=True,
        log=print, only: list[str] = (), realisations: int | None = None):
    """Run every unfinished case of ``plan`` (or of those whose label matches a pattern of ``only``)
    into the store at ``out``; return the table rows of the whole plan."""
    from dask.distributed import as_completed

    out = Path(out)
    planned = plan.cases
    for label, why in plan.skipped:
        log(f"  skipped {label}: {why}; {forecast.cost_of_resolving(plan.unresolved[label])}")
    for p in planned:
        if p.refined and p.realisation == 0:
            log(f"  {p.label}: at particles.spacing = {p.case.particles.spacing:g}, the spacing that resolves it "
                "(the study's resolve)")
    chosen = study_mod.select(plan, list(only), realisations)
    todo = study_mod.longest_first([p for p in chosen if study_mod.case_status(study_mod.case_dir(out, p)) != "done"])
    picked = f", {len(chosen)} chosen by --only" if only else ""
    if len(chosen) < len(study_mod.select(plan, list(only))):
        picked += f" (realisations 0 .. {realisations - 1} of each; the store holds more, which its table lists)"
    log(f"study: {len(planned)} case(s){picked}, {len(chosen) - len(todo)} done already, {len(todo)} to run")
    if todo:
        stop = out / STOP_FILE
        stop.unlink(missing_ok=True)  # left by a study stopped harder than _stop_running_cases allows
        client, what = client_for(opts)
        log(f"  running on {what}; dashboard: {client.dashboard_link or 'off'}")
        _log_forecast(out, plan, todo, opts, client, log)
        # Ctrl-C stops the study here, and the study stops the cases (_stop_running_cases), not the signal mid-write;
        # the local workers ignore TERM too, which a batch job running the study sends to all its processes
        client.run(_ignore_interrupts, not (opts.scheduler or opts.cluster))
        futures = {}
        try:
            for k, p in enumerate(todo):
                futures[client.submit(run_case, p.case.to_toml(), str(study_mod.case_dir(out, p)), opts.threads,
                                      checkpoint_every, str(stop), key=f"case-{p.label}-{p.key}", pure=False,
                                      priority=len(todo) - k)] = p
            bar = _Bar(len(todo)) if progress else None
            start = time.perf_counter()
            returned, finished = set(), set()  # keys of the cases back from the workers; of those that completed
            for i, fut in enumerate(as_completed(futures), 1):
                p = futures.pop(fut)
                try:
                    res = fut.result()
                except Exception as err:  # noqa: BLE001 - e.g. the worker died more than allowed-failures times
                    d = study_mod.case_dir(out, p)
                    if study_mod.case_status(d) == "done":  # it died after the case had finished
                        res = finished_result(d)
                    else:
                        res = {"status": "failed", "error": f"{type(err).__name__}: {err}"}
                        output.write_json(d / "error.json", res)
                fut.release()  # else a worker that dies later takes the result with it and dask runs the case again
                msg = (f"R/D = {output.number(res['R_over_D'])}, breaking {res['breaking']}"
                       if res["status"] == "completed"
                       else str(res.get("error")) if res["status"] == "interrupted"
                       else f"FAILED: {res.get('error')}")
                log(f"  [{i}/{len(todo)}] {p.label}: {msg}  ({time.perf_counter() - start:.0f} s)")
                returned.add(p.key)
                if res["status"] == "completed":
                    finished.add(p.key)
                left = [q for q in todo if q.key not in returned]
                if left and finished:
                    _log_forecast(out, plan, left, opts, client, log, frozenset(finished))
                if bar:
                    bar.advance()
            if bar:
                bar.close()
        except KeyboardInterrupt:
            _stop_running_cases(stop, list(futures), log)
            left = sum(study_mod.case_status(study_mod.case_dir(out, p)) != "done" for p in todo)
            log(f"  interrupted: {left} of the {len(todo)} case(s) to run unfinished; run the same command again "
                "to continue (started cases resume from their checkpoints)")
            raise
        finally:
            cluster = client.cluster
            client.close()
            if cluster is not None:
                cluster.close()
            stop.unlink(missing_ok=True)
    return study_mod.table(out, plan)


def _stop_running_cases(stop: Path, outstanding: list, log):
    """After Ctrl-C: write ``stop`` so that the running cases stop at their next step with a checkpoint (and the
    queued ones do not start), and wait up to ``STOP_WAIT_S`` for them to come back; a second Ctrl-C stops the
    wait (the cases then keep their last periodic checkpoint)."""
    from dask.distributed import wait

    output.atomic_write_text(stop, "the study was interrupted: running cases stop at their next step\n")
    log("  stopping: each running case stops at its next step with a checkpoint (Ctrl-C again to stop at once)")
    try:
        wait(outstanding, timeout=STOP_WAIT_S)
    except (KeyboardInterrupt, CancelledError, Exception) as err:  # noqa: BLE001 - timeout or not, the study stops
        why = "" if isinstance(err, KeyboardInterrupt) else f" ({type(err).__name__}: {err})"
        log(f"  not waiting any longer{why}: a case still running resumes from its last periodic checkpoint")


def _log_forecast(out, plan, todo, opts, client, log, finished: frozenset[str] = frozenset()):
    """Log the forecast (``forecast``) of the cases ``todo``, if the store has finished cases to time it by (those
    of this run, ``finished``, if any); a store it cannot read is the study's to report, not the forecast's."""
    workers = len(client.scheduler_info()["workers"]) if opts.scheduler else concurrency(opts)
    try:
        total = forecast.Forecast(out, plan, todo, opts.threads, finished).total(max(1, workers))
    except (OSError, ValueError, KeyError) as err:
        total = f"none ({type(err).__name__}: {err})"
    if total:
        log(f"  forecast{f' of the {len(todo)} case(s) left' if finished else ''}: {total}")


def _ignore_interrupts(term: bool):
    """On a worker: ignore SIGINT, and SIGTERM if ``term`` (the study's own local workers; the nanny ends them
    with SIGKILL)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if term:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)


class _Bar:
    """One rich bar for the study: cases done and ETA."""

    def __init__(self, total):
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

        self.p = Progress(TextColumn("[bold]study"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
        self.p.start()
        self.task = self.p.add_task("study", total=total)

    def advance(self):
        self.p.advance(self.task)

    def close(self):
        self.p.stop()


def status_lines(out: Path) -> list[str]:
    """done / running / failed / pending of every case in a study directory, failures with their error."""
    spec, dim = study_mod.read_study_file(out)
    plan = study_mod.plan(spec, dim, where=Path(out))
    planned = plan.cases
    rows = [study_mod.row(p, study_mod.case_dir(out, p)) for p in planned]
    counts = {s: sum(r["status"] == s for r in rows) for s in ("done", "running", "failed", "pending")}
    lines = [f"study {spec.name} ({dim}-D) in {out}: " + ", ".join(f"{n} {s}" for s, n in counts.items())]
    for r in rows:
        extra = ""
        if r["status"] == "done":
            extra = (f"R/D = {output.number(r['R_over_D'])}, breaking {r['breaking']}, "
                     f"{output.number(r['wall_s'], '.0f')} s")
        elif r["status"] == "failed":
            extra = str(r["error"])
        elif r["status"] == "running":
            extra = _checkpoint_time(study_mod.case_dir(out, next(q for q in planned if q.key == r["key"])))
        lines.append(f"  {r['status']:8s} {r['label']:28s} {extra}")
    lines += [forecast.skipped_line(label, why, plan.unresolved[label]) for label, why in plan.skipped]
    return lines


def _checkpoint_time(d: Path) -> str:
    t = checkpoint.time_of(d / checkpoint.FILENAME)
    return "started, no checkpoint yet" if t is None else f"checkpoint at t = {t:.3f} s"
