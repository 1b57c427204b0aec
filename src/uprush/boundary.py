"""Repulsive boundary particles of Monaghan & Kajtar (2009).

A wall is a line (2-D) or sheet (3-D) of particles at spacing dx/beta.  Each
wall particle k pushes fluid particle a with the central force per unit mass

    f_ak = K / beta^(d-1) * r_ak / |r_ak|^2 * W_b(|r_ak|, h) * 2 m_k / (m_a + m_k),

W_b being the Monaghan-Kajtar boundary function (``kernels.boundary_kernel``).
Dividing by beta^(d-1) keeps the force per unit wall area independent of the
wall-particle density.  Wall particles carry the same mass as fluid particles
in the force (m_k = m_a, so the mass factor is one); K has units of velocity
squared and is set from the flow's speed scale (``case.Resolved.mk_k``).
No-slip comes from the viscous term evaluated with the wall velocity.
"""

import numba as nb

from . import params as P
from .kernels import boundary_kernel


@nb.njit(inline="always", cache=True)
def monaghan_kajtar(dx, dy, dz, r2, r, prm):
    """Acceleration of a fluid particle from one wall particle at offset (dx, dy, dz)."""
    s = prm[P.MK_K] * boundary_kernel(r, prm[P.H]) / r2
    return s * dx, s * dy, s * dz
