"""Density diffusion (delta-SPH) of Molteni & Colagrossi (2009).

    D_i = delta h c0 sum_j (m_j / rho_j) 2 (rho_i - rho_j) (r_ij . grad_i W_ij) / (r_ij^2 + eta^2),

a Brookshaw Laplacian of density added to the continuity equation to damp
high-frequency pressure noise.  Off by default (Shadloo et al. used none);
``none`` below is the compiled stand-in that costs nothing.
"""

import numba as nb

from . import params as P


@nb.njit(inline="always", cache=True)
def molteni_colagrossi(r2, F, rho_i, rho_j, m_j, prm):
    """Molteni-Colagrossi diffusive flux of pair (i, j)."""
    h = prm[P.H]
    return prm[P.DELTA] * h * prm[P.C0] * (m_j / rho_j) * 2.0 * (rho_i - rho_j) * F * r2 / (r2 + 0.01 * h * h)


@nb.njit(inline="always", cache=True)
def none(r2, F, rho_i, rho_j, m_j, prm):
    """No density diffusion."""
    return 0.0
