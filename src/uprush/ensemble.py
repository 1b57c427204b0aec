"""Realisations of one case: the mean and spread of their results.

SPH particles are chaotic: a change far below any physical length (the last bits of a sum that another
thread count or CPU orders differently, or the 1e-6 dx shift of ``particles.realisation``) grows until
the run-up gauge, which follows one particle, and the maxima land elsewhere: a few per cent of R/D
between runs of the same physics.  One run is one draw.  The mean of n realisations estimates the
case's value with the standard error s / sqrt(n), s being their sample standard deviation; a
difference of two means has the standard error sqrt(s_a^2 / n_a + s_b^2 / n_b).

``merge`` turns a study's table rows (``study.row``, one per run) into one row per case: the mean of
the finished realisations in every result column of ``MEAN_KEYS``, with ``realisations`` (how many
finished), ``realisations_planned``, ``realisations_failed``, ``R_over_D_sd`` and ``R_over_D_values``;
the breaking regime is the one most of them found (a tie: realisation 0's; ``breaking_votes`` has the count of
each).  The other columns (``key``: the run whose files Fig. 5 and the profiles show) are realisation 0's, or its
first finished realisation's, but for where the first breaking was (``PER_RUN_KEYS``), which is one run's and has no
mean: it is left out (None) of a case with more than one finished realisation.
"""

from __future__ import annotations

import math
import statistics
from collections import Counter

#: result columns a case's row gives as the mean over its finished realisations
MEAN_KEYS = ("R_over_D", "t_runup_s", "R_over_D_rest", "R_over_D_body", "shoreline_rest_offset_m", "u_max",
             "t_u_max_s", "omega_max", "t_omega_max_s", "t_break_s", "steps", "sim_time_s", "wall_s",
             "wall_s_per_sim_s", "particle_steps_per_s")
#: result columns of one run that neither average nor stand for the case: None once two or more realisations finished
PER_RUN_KEYS = ("x_break_m", "break_strips_overturned", "break_strips_total")


def finite(v) -> bool:
    """A number that is neither a bool nor inf or nan (a result column's value, None where there is none)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def merge(rows: list[dict]) -> list[dict]:
    """One row per case (``group``), in the order the cases first appear (see the module docstring)."""
    groups: dict[str, list[dict]] = {}
    for r in rows:
        groups.setdefault(r.get("group") or r["label"], []).append(r)
    return [_merged(label, members) for label, members in groups.items()]


def _merged(label: str, members: list[dict]) -> dict:
    done = [m for m in members if m["status"] == "done"]
    failed = sum(m["status"] == "failed" for m in members)
    first = min(members, key=lambda m: m.get("realisation") or 0)
    r = dict(done[0] if done else first)
    r.update(label=label, realisations=len(done), realisations_planned=len(members), realisations_failed=failed)
    if not done:
        statuses = {m["status"] for m in members}
        r["status"] = next(s for s in ("running", "failed", "pending") if s in statuses)
        return r
    for k in MEAN_KEYS:
        vals = [m[k] for m in done if finite(m.get(k))]
        r[k] = statistics.fmean(vals) if vals else None
    if len(done) > 1:
        r.update(dict.fromkeys(PER_RUN_KEYS))
    values = [m["R_over_D"] for m in done if finite(m.get("R_over_D"))]
    r["R_over_D_values"] = values
    r["R_over_D_sd"] = statistics.stdev(values) if len(values) > 1 else None
    votes = Counter(m.get("breaking") for m in done)
    r["breaking"] = votes.most_common(1)[0][0]
    r["breaking_votes"] = dict(votes)
    r["wall_reflections"] = sum(m.get("wall_reflections") or 0 for m in done)
    return r


def standard_error(r: dict) -> float | None:
    """Standard error of a merged row's mean R/D, or None with fewer than two realisations."""
    sd, n = r.get("R_over_D_sd"), len(r.get("R_over_D_values") or [])
    return sd / math.sqrt(n) if sd is not None and n > 1 else None


def difference_error(a: dict, b: dict) -> float | None:
    """Standard error of mean R/D(a) - mean R/D(b), or None unless both have two realisations or more."""
    ea, eb = standard_error(a), standard_error(b)
    return math.hypot(ea, eb) if ea is not None and eb is not None else None
