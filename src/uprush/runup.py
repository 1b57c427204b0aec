"""Run-up gauge of Shadloo et al.: the furthest-up-the-beach fluid particle that has
at least N neighbours (N ~ 10) is the shoreline; the run-up is its **vertical**
height above still water (the paper says "y-position"; its vertical axis is z).

Requiring N neighbours excludes spray and single particles left on the beach.

The model's settled shoreline does not sit exactly at z = D: the walls lie at the
equilibrium gap outside the nominal tank (``boundary.equilibrium_gap``), but the
near-wall layers settle a little and the shoreline particle is a particle centre
(within about 0.3 dx of D measured).  ``rest_referenced``
measures the run-up from the shoreline's own height when the paddle starts
instead, which removes that resolution-dependent offset; the summary reports both.
"""

import numba as nb
import numpy as np


@nb.njit(cache=True)
def shoreline_particle(pos, nnb, nmin):
    """Index of the attached fluid particle with the largest x (-1 if none)."""
    best = -1
    bx = -np.inf
    for i in range(pos.shape[0]):
        if nnb[i] >= nmin and pos[i, 0] > bx:
            bx = pos[i, 0]
            best = i
    return best


class RunupGauge:
    """Keeps the shoreline and the maximum run-up R with its time, counted from the paddle start
    (the start-up transient of the lattice can throw the shoreline up the beach while settling)."""

    def __init__(self, depth: float, min_neighbours: int, t_start: float = 0.0):
        self.depth = depth
        self.nmin = min_neighbours
        self.t_start = t_start
        self.R = -np.inf
        self.t_R = float("nan")
        self.x_R = float("nan")
        self.last = (float("nan"), float("nan"))

    def update(self, t, pos, nnb):
        """Measure the shoreline now; return (x, z) of the shoreline particle."""
        i = shoreline_particle(pos, nnb, self.nmin)
        if i < 0:
            return self.last
        x, z = float(pos[i, 0]), float(pos[i, 2])
        self.last = (x, z)
        if t >= self.t_start and z - self.depth > self.R:
            self.R, self.t_R, self.x_R = z - self.depth, t, x
        return x, z


def rest_referenced(t, z, t_start):
    """(R, t_R, z_rest): the run-up above the shoreline's height at the paddle start.

    ``t``, ``z``: shoreline samples (nan where none); z_rest is the last sample at or
    before ``t_start``; R the largest z - z_rest after it.  nan where undefined.
    """
    t, z = np.asarray(t, dtype=float), np.asarray(z, dtype=float)
    before = np.flatnonzero((t <= t_start + 1e-12) & np.isfinite(z))
    after = np.flatnonzero((t > t_start) & np.isfinite(z))
    if not before.size or not after.size:
        return float("nan"), float("nan"), float("nan")
    z_rest = float(z[before[-1]])
    k = after[np.argmax(z[after])]
    return float(z[k] - z_rest), float(t[k]), z_rest
