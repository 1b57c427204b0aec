"""Density diffusion (delta-SPH) added to the continuity equation to damp high-frequency pressure noise.

Molteni & Colagrossi (2009), a Brookshaw Laplacian of density:

    D_i = delta h c0 sum_j (m_j / rho_j) 2 (rho_i - rho_j) (r_ij . grad_i W_ij) / (r_ij^2 + eta^2),  eta^2 = 0.01 h^2.

In still water it diffuses the hydrostatic density gradient wherever the kernel is
truncated (at the bed and the surface), so the bottom layer loses density (measured
-6 % in pressure).  Fourtakas et al. (2019, Comput. Fluids 190, 346) diffuse only the
dynamic part, replacing rho_i - rho_j by

    (rho_i - rho_j) - (rho^H_i - rho^H_j),   rho^H_j - rho^H_i = rho0 [(1 + rho0 g z_ij / B)^(1/gamma) - 1],

z_ij = z_i - z_j, which vanishes for a fluid at hydrostatic rest; it is the form used when
diffusion is on (``physics.diffusion_form``).  Off by default (Shadloo et al. used none; the
built-in cases switch it on); ``none`` below is the compiled stand-in that costs nothing.
"""

import numba as nb

from . import params as P


@nb.njit(inline="always", cache=True)
def molteni_colagrossi(r2, dz, F, rho_i, rho_j, m_j, prm):
    """Molteni-Colagrossi diffusive flux of pair (i, j)."""
    h = prm[P.H]
    return prm[P.DELTA] * h * prm[P.C0] * (m_j / rho_j) * 2.0 * (rho_i - rho_j) * F * r2 / (r2 + 0.01 * h * h)


@nb.njit(inline="always", cache=True)
def tait_root_minus_one(x):
    """(1 + x)^(1/7) - 1 by its Taylor series to x^3: relative error below 3e-5 for |x| < 0.05 (a pair
    within 2h has |x| = 7 g |z_ij| / c0^2, which ``case.check`` keeps below 0.05).  The power itself,
    or a branch to it, doubled a step's cost (measured; likely by keeping the pair loop scalar)."""
    return x * (1.0 / 7.0 + x * (-3.0 / 49.0 + x * (13.0 / 343.0)))


@nb.njit(inline="always", cache=True)
def fourtakas(r2, dz, F, rho_i, rho_j, m_j, prm):
    """Fourtakas diffusive flux of pair (i, j): Molteni-Colagrossi on the density less its hydrostatic part."""
    h = prm[P.H]
    rho0 = prm[P.RHO0]
    dyn = rho_i - rho_j + rho0 * tait_root_minus_one(-rho0 * prm[P.GZ] * dz / prm[P.TAIT_B])
    return prm[P.DELTA] * h * prm[P.C0] * (m_j / rho_j) * 2.0 * dyn * F * r2 / (r2 + 0.01 * h * h)


@nb.njit(inline="always", cache=True)
def none(r2, dz, F, rho_i, rho_j, m_j, prm):
    """No density diffusion."""
    return 0.0


FORMS = {"fourtakas": fourtakas, "molteni-colagrossi": molteni_colagrossi}
