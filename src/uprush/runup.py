"""Run-up gauge of Shadloo et al.: the furthest-up-the-beach fluid particle that has
at least N neighbours (N ~ 10) is the shoreline; the run-up is its **vertical**
height above still water (the paper says "y-position"; its vertical axis is z).

Requiring N neighbours excludes spray and single particles left on the beach.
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
    """Keeps the shoreline time series and the maximum run-up R with its time."""

    def __init__(self, depth: float, min_neighbours: int):
        self.depth = depth
        self.nmin = min_neighbours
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
        if z - self.depth > self.R:
            self.R, self.t_R, self.x_R = z - self.depth, t, x
        return x, z
