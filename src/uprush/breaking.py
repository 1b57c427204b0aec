"""Wave-breaking detector: an overturning free surface.

A wave breaks when its front overturns: a jet of water is thrown forward and
there is air *under* water.  At every sample the fluid is rasterised on columns of
width 2 dx (per strip across the tank in 3-D, the width tiled by strips at least 2 dx
wide) and cells of height dx; a column has overturned if, going down from its top, it
holds at least ``min_jet`` occupied cells (the jet), then an empty gap of at least
``min_gap`` cells, then fluid again above the bed.  Only particles with at least 4 fluid neighbours (part of the body,
not spray) count, and the tank up to a depth ahead of the paddle's furthest position is ignored.

A run is classified from the first overturning time t_b and the time of maximum
run-up t_R of the *body of water* (``runup``: the body gauge):

* ``none``      no overturning,
* ``runup``     t_b <= t_R: the wave breaks while running up,
* ``washback``  t_b > t_R: it breaks in the backwash.

The paper's gauge is not used for t_R: where the run-up film breaks into beads that
creep on up the beach (BP4 at d/dx = 30: its R +87 % over the body's), its maximum
comes late, and a break in the backwash of the body would be classed ``runup``.

Theory gives two limits of the same form (Eqs. 19-20 of Shadloo et al.):

* H/D > 0.479 cot(beta)^(-10/9): the wave breaks in the backwash;
* H/D > 0.8183 cot(beta)^(-10/9): it breaks already during run-up
  (Synolakis 1987).

Shadloo et al. attribute the two constants the other way round; but the
lower threshold must be the washback one, since the laboratory data of the
1:19.85 beach break in backwash from H/D = 0.044 and during run-up from 0.055
(both above both limits, 0.017 and 0.030, in the same order).

Fully nonlinear potential-flow computations of solitary waves on plane slopes
(Grilli, Svendsen & Subramanya 1997, J. Waterw. Port Coast. Ocean Eng. 123,
102-112) classify the *incoming* wave by the slope parameter

    S0 = 1.521 tan(beta) / sqrt(H/D):

no breaking for S0 > 0.37, surging 0.30-0.37, plunging 0.025-0.30, spilling
below.  On the paper's steep beaches it predicts no breaking during run-up at
all (S0 >= 0.63 on 20 deg for any solitary wave, H/D <= 0.78), where the paper
reports run-up breaking from H/D = 0.6; a wave that runs up unbroken can still
break in its backwash, which S0 does not describe.
"""

import numba as nb
import numpy as np

MIN_BODY_NEIGHBOURS = 4


def washback_limit(beta_deg):
    """H/D = 0.479 cot(beta)^(-10/9): above it a wave breaks in the backwash."""
    return 0.479 * (1.0 / np.tan(np.radians(beta_deg))) ** (-10.0 / 9.0)


def runup_breaking_limit(beta_deg):
    """H/D = 0.8183 cot(beta)^(-10/9) (Synolakis 1987): above it a wave breaks during run-up."""
    return 0.8183 * (1.0 / np.tan(np.radians(beta_deg))) ** (-10.0 / 9.0)


def slope_parameter(beta_deg, height_ratio):
    """S0 = 1.521 tan(beta) / sqrt(H/D) of Grilli et al. (1997)."""
    return 1.521 * np.tan(np.radians(beta_deg)) / np.sqrt(height_ratio)


def grilli_type(beta_deg, height_ratio) -> str:
    """Breaker type of the incoming wave from S0 (Grilli et al. 1997): none, surging, plunging or spilling."""
    s0 = slope_parameter(beta_deg, height_ratio)
    return "none" if s0 > 0.37 else "surging" if s0 > 0.30 else "plunging" if s0 > 0.025 else "spilling"


def grilli_limit(beta_deg, s0):
    """H/D at which S0 equals ``s0`` on a beach of angle beta: (1.521 tan(beta) / s0)^2."""
    return (slope_parameter(beta_deg, 1.0) / s0) ** 2


@nb.njit(cache=True)
def overturned_column(pos, nnb, dx, x_min, x_max, y_max, z_max, min_jet, min_gap):
    """(x, z, y0, y1, strips_hit, strips) of the first overturned column (smallest x, then smallest y): its centre
    x, the top of its jet z, the span [y0, y1] of its strip across the tank (nan in 2-D), how many of the ``strips``
    strips hold an overturned column anywhere, and their number (1 in 2-D); (nan, nan, nan, nan, 0, strips) if none."""
    cw = 2.0 * dx  # column width: wide enough that lattice disorder leaves no false gaps
    nx = int((x_max - x_min) / cw) + 1
    # strips across the tank (3-D) at least cw wide, tiling the width: a last strip narrower than cw (W = 0.39 m at
    # dx = 0.03 m left one 0.03 m wide at the side wall) holds one particle across, and a lattice gap in it read as air
    ny = max(1, int(y_max / cw))
    wy = y_max / ny if y_max > 0.0 else 1.0
    nz = int(z_max / dx) + 1
    occ = np.zeros((nx, ny, nz), dtype=np.bool_)
    for i in range(pos.shape[0]):
        if nnb[i] < MIN_BODY_NEIGHBOURS:
            continue
        ix = int((pos[i, 0] - x_min) / cw)
        iy = min(int(pos[i, 1] / wy), ny - 1)
        iz = int(pos[i, 2] / dx)
        if 0 <= ix < nx and 0 <= iy < ny and 0 <= iz < nz:
            occ[ix, iy, iz] = True
    hit = np.zeros(ny, dtype=np.bool_)
    x_b, z_b, strip = np.nan, np.nan, -1
    for ix in range(nx):
        for iy in range(ny):
            iz = nz - 1
            while iz >= 0 and not occ[ix, iy, iz]:
                iz -= 1
            top = iz
            while iz >= 0 and occ[ix, iy, iz]:
                iz -= 1
            jet = top - iz
            gap_top = iz
            while iz >= 0 and not occ[ix, iy, iz]:
                iz -= 1
            gap = gap_top - iz
            if top >= 0 and iz >= 0 and jet >= min_jet and gap >= min_gap:
                hit[iy] = True
                if strip < 0:
                    x_b, z_b, strip = x_min + (ix + 0.5) * cw, (top + 0.5) * dx, iy
    y0 = strip * wy if strip >= 0 and y_max > 0.0 else np.nan
    return x_b, z_b, y0, y0 + wy, int(hit.sum()), ny


def regime(t_break, t_runup) -> str:
    """``none`` (t_break None), ``runup`` (t_break <= t_runup) or ``washback``."""
    if t_break is None:
        return "none"
    return "runup" if t_break <= t_runup else "washback"


class BreakingDetector:
    """Records the first overturning of a run: its time, place (x, z), the span [y0, y1] of its strip across the
    tank (3-D; None in 2-D) and how many of the strips overturned in that sample (a lone strip at a side wall is
    worth a look; a real breaker overturns across the width)."""

    def __init__(self, dx, x_min, x_max, width, z_max, min_jet=2, min_gap=3):
        self.args = (dx, x_min, x_max, width, z_max, min_jet, min_gap)
        self.t_break = None
        self.where = None
        self.strip_y = None
        self.strips = None  # [overturned, in all]

    def update(self, t, pos, nnb):
        if self.t_break is not None:
            return
        x, z, y0, y1, hit, ny = overturned_column(pos, nnb, *self.args)
        if np.isfinite(x):
            self.t_break, self.where = t, (float(x), float(z))
            self.strips = [int(hit), int(ny)]
            self.strip_y = (float(y0), float(y1)) if np.isfinite(y0) else None

    def regime(self, t_runup):
        return regime(self.t_break, t_runup)
