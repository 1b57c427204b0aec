"""How long a study will take: each case's cost from its size, the wall time per unit of cost from the
cases of the same results store that have finished.

A case's cost is counted in particle-steps, ``study.estimated_cost``: the fluid particles of its tank
times its steps (end time over the acoustic time step).  What a particle-step costs depends on the
machine, the dimension, the physics and the thread count, so the forecast takes it from the store:
each finished case's rate is its cost over its measured wall time, and the forecast uses their median,
over the cases run with the thread count asked for where their summaries record it.  In 0.5.12 the rates
of one store agreed to within 15 % of their median on a 2-core machine (the 33 cases of the 2-D
parameter study: 0.69-0.93 M per s about 0.81; the three 3-D Table 1 levels: 0.354-0.364).

The study hands its cases to ``workers`` workers in order of decreasing cost (``study.longest_first``),
each to the worker that frees first; the wall time of the whole is that schedule's.  A running study
forecasts what is left again after each case, timed by the cases it has finished itself: the machine's
speed drifts (±40 % in a day on the 2-core machine of 0.5.12), and they measure it as it is now.
"""

from __future__ import annotations

import heapq
import statistics
from pathlib import Path

from . import case as case_mod
from . import checkpoint
from . import study as study_mod


def rate(rows_and_cases, threads: int | None = None) -> tuple[float, int] | None:
    """(median cost per wall second, how many cases) over the finished (row, case) pairs, leaving out those
    whose summary records another thread count than ``threads``; None if none is left."""
    rates = [study_mod.estimated_cost(c) / r["wall_s"] for r, c in rows_and_cases
             if r["status"] == "done" and r.get("wall_s") and threads in (None, r.get("threads") or threads)]
    return (statistics.median(rates), len(rates)) if rates else None


def makespan(durations, workers: int) -> float:
    """Wall time of ``durations`` handed out in the order given, each to the worker that frees first."""
    free = [0.0] * max(1, workers)
    for d in durations:
        heapq.heapreplace(free, free[0] + d)
    return max(free)


def _hours(s) -> str:
    if s is None:
        return "?"
    return f"{s / 3600:.1f} h" if s >= 5400 else f"{s / 60:.0f} min" if s >= 90 else f"{s:.0f} s"


def _round(x: float) -> str:
    """x to two significant digits, its thousands apart: 79 000."""
    return f"{float(f'{x:.2g}'):,.0f}".replace(",", " ")


def cost_of_resolving(c: case_mod.Case, calibration: tuple[float, int] | None = None) -> str:
    """What a case skipped as unresolved would take at the spacing that resolves it (``study.resolving``): its
    size, and with a ``calibration`` (``rate``) its wall time on one worker at that rate, a particle-step of the
    large tank taken to cost what one of the finished cases did."""
    fine = study_mod.resolving(c)
    if fine is None:
        return "a finer spacing does not mend it"
    dx, D = fine.particles.spacing, fine.tank.depth
    particles, steps = study_mod.estimated_size(fine)
    text = (f"resolving it (--resolve) takes particles.spacing = {dx:.3g} m (D/Δ = {D / dx:.3g}, "
            f"{c.particles.spacing / dx:.3g}x finer): about {_round(particles)} fluid particles x {_round(steps)} "
            f"steps = {particles * steps / 1e9:.3g} G particle-steps")
    if calibration:
        text += (f", {_hours(particles * steps / calibration[0])} on one worker at the median rate of the "
                 f"{calibration[1]} finished case(s)")
    return text


def skipped_line(label: str, why: str, c: case_mod.Case, calibration: tuple[float, int] | None = None) -> str:
    """A skipped case's line in ``--forecast`` and ``--status``: why, and what resolving it takes."""
    return f"  skipped  {label:28s} {why}; {cost_of_resolving(c, calibration)}"


def _left(out: Path, p: study_mod.PlannedCase, status: str) -> float:
    """The fraction of a case still to run: 1, or what its checkpoint leaves of an interrupted one."""
    if status != "running":
        return 1.0
    t = checkpoint.time_of(study_mod.case_dir(out, p) / checkpoint.FILENAME)
    return 1.0 - (t or 0.0) / case_mod.resolve(p.case).end_time


class Forecast:
    """The store at ``out`` (it may not exist yet) read for the ``chosen`` cases of ``plan``: ``rows`` (by key),
    ``calibration`` (``rate``) and ``seconds``, the wall time each unfinished chosen case still needs
    (None without calibration), in the order the study hands them out."""

    def __init__(self, out: Path, plan: study_mod.Plan, chosen: list[study_mod.PlannedCase], threads: int | None = None,
                 timed_by: frozenset[str] = frozenset()):
        self.out = Path(out)
        self.chosen = chosen
        self.skipped, self.unresolved = plan.skipped, plan.unresolved
        self.rows = {p.key: study_mod.row(p, study_mod.case_dir(self.out, p)) for p in plan.cases}
        pairs = [(self.rows[p.key], p.case) for p in plan.cases]
        # the cases a running study has finished time the machine as it runs now (its speed drifts): they alone, if any
        now = rate([(r, c) for r, c in pairs if r["key"] in timed_by], threads)
        self.timed_now = now is not None
        self.calibration = now or rate(pairs, threads)
        todo = study_mod.longest_first([p for p in chosen if self.rows[p.key]["status"] != "done"])
        self.seconds = {p.key: (_left(self.out, p, self.rows[p.key]["status"]) * study_mod.estimated_cost(p.case)
                                / self.calibration[0]) if self.calibration else None for p in todo}

    def total(self, workers: int) -> str | None:
        """'X on N worker(s) (Y of case time ...)', or None if there is nothing to run or no calibration."""
        left = list(self.seconds.values())
        if not left or not self.calibration:
            return None
        return (f"{_hours(makespan(left, workers))} on {workers} worker(s) ({_hours(sum(left))} of case time, "
                f"timed by the {self.calibration[1]} "
                f"{'case(s) this run finished' if self.timed_now else 'finished case(s)'})")

    def lines(self, name: str, workers: int | None) -> list[str]:
        """The forecast in words: a line per chosen case, then the rate and the total on ``workers``
        (None: not known here)."""
        done = sum(self.rows[p.key]["status"] == "done" for p in self.chosen)
        out = [f"study {name}: {len(self.chosen)} case(s), {done} done; cost = fluid particles x steps, "
               "estimated from each tank"]
        for p in self.chosen:
            r = self.rows[p.key]
            particles, steps = study_mod.estimated_size(p.case)
            if r["status"] == "done":
                wall = f"{_hours(r.get('wall_s'))} (ran)"
            else:
                s = self.seconds[p.key]
                wall = _hours(s) + (" left" if r["status"] == "running" and s is not None else "")
            out.append(f"  {r['status']:8s} {p.label:28s} Δ = {p.case.particles.spacing:<7g} {particles:9.3g} fluid  "
                       f"{steps:8.3g} steps  {particles * steps / 1e9:8.3g} G particle-steps  {wall}")
        out += [skipped_line(label, why, self.unresolved[label], self.calibration) for label, why in self.skipped]
        if not self.calibration:
            return out + [f"  no finished case in {self.out} (with this thread count) to time a particle-step on "
                          "this machine by: run one small case first (--only LABEL), then ask again"]
        out.append(f"  the {self.calibration[1]} finished case(s) of {self.out} ran {self.calibration[0] / 1e6:.3g} M "
                   "estimated fluid particle-steps per wall second (their median)")
        if not self.seconds:
            return out + ["  nothing to run"]
        if workers is None:
            return out + [f"  to run: {_hours(sum(self.seconds.values()))} of case time; the scheduler's workers "
                          "are not known here"]
        return out + [f"  to run: {self.total(workers)}"]
