"""Shepard density filter: every N steps each fluid density is re-initialised by the zeroth-order
(Shepard 1968) corrected SPH sum over its fluid neighbours and itself,

    rho_i <- sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij = sum_j V_j rho_j W_ij / sum_j V_j W_ij,

which reproduces a uniform density exactly, also where the kernel is truncated (at a wall or the
free surface), and removes the particle-scale density noise that the continuity equation
accumulates (Colagrossi & Landrieu 2003, J. Comput. Phys. 191, 448, who discuss it beside their
first-order MLS filter).  GPUSPH, the code Shadloo et al. ran, has it, and GPUSPH's own
solitary-wave example of that time runs SPS with a Shepard filter every 20 steps
(``shepardfreq = 20``); the paper does not say which stabiliser it used.

Where the kernel is truncated the plain filter also averages the hydrostatic density gradient:
at the bed it replaces a particle's density by that of the lighter water above it, at the
surface by that of the heavier water below, and the water at rest is jolted at every pass
(measured: the demo tank holds 2.8 J of kinetic energy when the paddle starts, 0.13 J with
delta-SPH).  ``shepard-dynamic`` averages, like Fourtakas et al. (2019) for delta-SPH, only the
density less its hydrostatic part: neighbour j's estimate of rho_i is

    rho_j + (rho^H_i - rho^H_j),   rho^H_i - rho^H_j = -rho0 [(1 + rho0 g z_ij / B)^(1/gamma) - 1],

so water at hydrostatic rest is a fixed point of the filter.  Chosen by ``physics.density_filter``,
an alternative to ``density_diffusion``.  Wall particles take no part: MK walls carry no density,
and the Adami wall density is extrapolated from the fluid's.
"""

import numba as nb

from . import params as P
from .density_diffusion import tait_root_minus_one
from .kernels import wendland_w
from .neighbours import offset


@nb.njit(parallel=True, fastmath=P.FASTMATH, cache=True)
def shepard_density(pos, rho, first, end, idx, prm, hydrostatic, out):
    """Fill ``out`` with the Shepard-filtered density of every fluid particle (equal masses cancel);
    ``hydrostatic`` = 1 filters the density less its hydrostatic part, 0 the density itself."""
    h = prm[P.H]
    alpha = prm[P.ALPHA]
    rho0 = prm[P.RHO0]
    scale = -rho0 * prm[P.GZ] / prm[P.TAIT_B]  # rho0 g / B
    r2max = 4.0 * h * h
    w0 = wendland_w(0.0, h, alpha)
    for i in nb.prange(pos.shape[0]):
        num = w0
        den = w0 / rho[i]
        for q in range(first[i], end[i]):
            j = idx[q]
            _, _, dz, r2 = offset(pos[i, 0], pos[i, 1], pos[i, 2], pos, j)
            if r2 >= r2max:
                continue
            v = wendland_w(r2**0.5, h, alpha) / rho[j]
            num += v * (rho[j] - hydrostatic * rho0 * tait_root_minus_one(scale * dz))
            den += v
        out[i] = num / den
