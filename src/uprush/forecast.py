"""How long a study will take: each case's cost from its size, the wall time per unit of cost from the
cases of the same results store that have finished.

A case's cost is counted in particle-steps, ``study.estimated_cost``: the fluid particles of its tank
times its steps (end time over the acoustic time step).  What a particle-step costs depends on the
machine, the dimension, the physics and the thread count, so the forecast takes it from the store:
each finished case's rate is its cost over its measured wall time, and the forecast uses their median.
On this 2-core machine the rates of one store agreed to within 15 % of their median (the 33 cases of the
2-D parameter study: 0.69-0.93 M per s about 0.81; the three 3-D convergence levels, 2 threads,
Δ = 0.03-0.02 m: 0.354-0.364), so the forecast holds for cases run as those were.

The study runs its cases longest first on ``workers`` workers; the wall time of the whole is that
schedule's (each case goes to the worker that frees first).
"""

from __future__ import annotations

import heapq
from pathlib import Path

import numpy as np

from . import case as case_mod
from . import checkpoint
from . import study as study_mod


def rate(rows_and_cases) -> tuple[float, int] | None:
    """(median cost per wall second, how many cases) over the finished (row, case) pairs; None if none."""
    rates = [study_mod.estimated_cost(c) / r["wall_s"] for r, c in rows_and_cases
             if r["status"] == "done" and r.get("wall_s")]
    return (float(np.median(rates)), len(rates)) if rates else None


def makespan(durations, workers: int) -> float:
    """Wall time of running ``durations`` longest first, each on the worker that frees first."""
    free = [0.0] * max(1, workers)
    for d in sorted(durations, reverse=True):
        heapq.heapreplace(free, free[0] + d)
    return max(free)


def _hours(s: float) -> str:
    return f"{s / 3600:.1f} h" if s >= 5400 else f"{s / 60:.0f} min"


def _todo(out: Path, p: study_mod.PlannedCase, status: str) -> float:
    """The fraction of a case still to run: 1, or what its checkpoint leaves of an interrupted one."""
    if status != "running":
        return 1.0
    t = checkpoint.time_of(study_mod.case_dir(out, p) / checkpoint.FILENAME)
    return 1.0 - (t or 0.0) / case_mod.resolve(p.case).end_time


def _store(out: Path, plan: study_mod.Plan):
    rows = {p.key: study_mod.row(p, study_mod.case_dir(out, p)) for p in plan.cases}
    return rows, rate([(rows[p.key], p.case) for p in plan.cases])


def eta(out: Path, plan: study_mod.Plan, todo: list[study_mod.PlannedCase], workers: int) -> str | None:
    """One line for a study about to run the unfinished cases ``todo``: their case time and the study's
    wall time, timed by the store's finished cases; None if none has finished."""
    rows, calib = _store(Path(out), plan)
    if not calib or not todo:
        return None
    left = [_todo(Path(out), p, rows[p.key]["status"]) * study_mod.estimated_cost(p.case) / calib[0] for p in todo]
    return (f"forecast: {_hours(makespan(left, workers))} on {workers} worker(s) ({_hours(sum(left))} of case time, "
            f"timed by the {calib[1]} finished case(s))")


def lines(name: str, out: Path, plan: study_mod.Plan, chosen: list[study_mod.PlannedCase], workers: int) -> list[str]:
    """The forecast of the ``chosen`` cases of study ``name``'s ``plan`` for the store at ``out`` (it may not
    exist yet), in words."""
    out = Path(out)
    rows, calib = _store(out, plan)
    table, left = [], []
    for p in chosen:
        r = rows[p.key]
        particles, steps = study_mod.estimated_size(p.case)
        cost = particles * steps
        if r["status"] == "done":
            wall = f"{_hours(r['wall_s'])} (ran)"
        elif calib:
            todo = _todo(out, p, r["status"])
            left.append(todo * cost / calib[0])
            wall = _hours(left[-1]) + (" left" if todo < 1.0 else "")
        else:
            wall = "?"
        table.append(f"  {r['status']:8s} {p.label:28s} Δ = {p.case.particles.spacing:<7g} "
                     f"{particles:9.3g} fluid  {steps:8.3g} steps  {cost / 1e9:8.3g} G particle-steps  {wall}")
    head = [f"study {name}: {len(chosen)} case(s), {sum(rows[p.key]['status'] == 'done' for p in chosen)} "
            f"done; cost = fluid particles x steps, estimated from each tank"]
    if not calib:
        return head + table + [f"  no finished case in {out} to time a particle-step on this machine by: run one "
                               "small case first (--only LABEL), then ask again"]
    tail = [f"  a particle-step costs what it cost the {calib[1]} finished case(s) of {out}: "
            f"{calib[0] / 1e6:.3g} M per wall second (their median; each case with the threads it ran on)"]
    if left:
        tail.append(f"  to run: {_hours(sum(left))} of case time, {_hours(makespan(left, workers))} on "
                    f"{workers} worker(s), longest first")
    return head + table + tail
