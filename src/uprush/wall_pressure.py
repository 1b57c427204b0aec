"""Generalized wall boundary condition of Adami, Hu & Adams (2012, J. Comput. Phys. 231, 7057).

The wall is several layers of particles on the fluid's lattice spacing dx, the first
dx/2 outside the nominal wall, deep enough (``n_layers``: 2 for h = 1.3 dx) that a
fluid particle at rest dx/2 off the wall has a full kernel support.  Each wall particle w takes the
pressure that continues the fluid's hydrostatics into the wall (Adami Eq. 27),

    p_w = [ sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf ] / sum_f W_wf,   r_wf = r_w - r_f,

over its fluid neighbours f, a_w being the wall's acceleration (the piston's), and
the density of that pressure by the inverse Tait law.  It then enters the fluid's
momentum and continuity equations as a neighbour of mass m = the fluid's,

    dv_i/dt += -m (p_i/rho_i^2 + p_w/rho_w^2) grad_i W_iw,   d rho_i/dt += m (v_i - v_w) . grad_i W_iw,

and, with density diffusion on, in the diffusion term with its density rho_w (the
walls complete the kernel support of the Laplacian, and a particle that leaves
the wall as spray relaxes to rho_w instead of expanding without bound by the wall
continuity term).  So the wall pushes exactly as hard as the water against it presses: a deep column
and a thin run-up film both rest dx/2 above the wall instead of where a fixed
Monaghan-Kajtar force balances their weight.  A wall particle with no fluid
neighbours, or one whose extrapolated pressure is negative, gets p_w = 0, so the
wall never pulls water onto itself (a choice of ours; Adami et al. do not clamp).
No-slip comes from the viscous term with the wall velocity, as for the MK wall.
"""

import numba as nb
import numpy as np

from . import params as P
from .kernels import wendland_w
from .neighbours import offset


@nb.njit(parallel=True, fastmath=P.FASTMATH, cache=True)
def extrapolate(wpos, wacc, pos, rho, p, first, end, idx, prm, prw, wrho):
    """p_w / rho_w^2 and rho_w of every wall particle into ``prw`` and ``wrho`` (Adami Eq. 27, clamped at p_w >= 0).

    ``first``, ``end``, ``idx``: the rows of the wall-to-fluid Verlet list; ``wacc``: (n_wall, 3) wall accelerations.
    """
    h = prm[P.H]
    alpha = prm[P.ALPHA]
    gz = prm[P.GZ]
    rho0 = prm[P.RHO0]
    b = prm[P.TAIT_B]
    r2max = 4.0 * h * h
    for k in nb.prange(wpos.shape[0]):
        sw = 0.0
        sp = 0.0
        sx = 0.0
        sy = 0.0
        sz = 0.0
        for q in range(first[k], end[k]):
            j = idx[q]
            dx, dy, dz, r2 = offset(wpos[k, 0], wpos[k, 1], wpos[k, 2], pos, j)
            if r2 >= r2max:
                continue
            w = wendland_w(r2**0.5, h, alpha)
            sw += w
            sp += p[j] * w
            rw = rho[j] * w
            sx += rw * dx
            sy += rw * dy
            sz += rw * dz
        pw = 0.0
        if sw > 0.0:
            pw = (sp - wacc[k, 0] * sx - wacc[k, 1] * sy + (gz - wacc[k, 2]) * sz) / sw
        if pw < 0.0:
            pw = 0.0
        rw = rho0 * (1.0 + pw / b) ** (1.0 / 7.0)
        prw[k] = pw / (rw * rw)
        wrho[k] = rw


@nb.njit(inline="always", cache=True)
def pressure_force(dx, dy, dz, r2, r, F, pri, prw, prm):
    """Acceleration of a fluid particle from one wall particle: -m (p_i/rho_i^2 + p_w/rho_w^2) grad_i W_iw."""
    s = -prm[P.WALL_MASS] * (pri + prw) * F
    return s * dx, s * dy, s * dz


@nb.njit(inline="always", cache=True)
def continuity(F, vr, prm):
    """Wall term of the continuity equation, m F (v_i - v_w) . r_iw."""
    return prm[P.WALL_MASS] * F * vr


def n_layers(dx: float, h: float) -> int:
    """Wall layers a fluid particle resting dx/2 off the wall reaches: those within 2h of it, at
    distances dx, 2dx, ... (2 for h = 1.3 dx; a third, 3 dx away, would feel no fluid)."""
    return max(1, int(np.ceil(2.0 * h / dx - 1.0 - 1e-9)))
