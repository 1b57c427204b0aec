"""Repulsive boundary particles of Monaghan & Kajtar (2009).

A wall is a line (2-D) or sheet (3-D) of particles at spacing dx/beta.  Each
wall particle k pushes fluid particle a with the central force per unit mass

    f_ak = K / beta^(d-1) * r_ak / |r_ak|^2 * W_b(|r_ak|, h) * 2 m_k / (m_a + m_k),

W_b being the Monaghan-Kajtar boundary function (``kernels.boundary_kernel``).
Dividing by beta^(d-1) keeps the force per unit wall area independent of the
wall-particle density.  Wall particles carry the same mass as fluid particles
in the force (m_k = m_a, so the mass factor is one).

K (a velocity squared) is chosen so that the initial state is in equilibrium:
the bottom fluid layer, half a spacing above a flat wall, must carry the weight
of the water column, an acceleration g D / dx, so

    K = (g D / dx) / sum_k [ (dx/2) W_b(r_k) / (beta^(d-1) r_k^2) ]

over the wall particles k under it (``hydrostatic_k``).  A stronger K pushes
the fluid off the walls at start and sets the whole tank sloshing.
No-slip comes from the viscous term evaluated with the wall velocity.
"""

import numpy as np
import numba as nb

from . import params as P
from .kernels import boundary_kernel


@nb.njit(inline="always", cache=True)
def monaghan_kajtar(dx, dy, dz, r2, r, prm):
    """Acceleration of a fluid particle from one wall particle at offset (dx, dy, dz)."""
    s = prm[P.MK_K] * boundary_kernel(r, prm[P.H]) / r2
    return s * dx, s * dy, s * dz


def hydrostatic_k(dim: int, dx: float, h: float, beta_w: float, depth: float, g: float) -> float:
    """K that holds a hydrostatic column of ``depth`` with its bottom layer at dx/2 from a flat wall."""
    ds = dx / beta_w
    # wall lattice (spacing ds) under a fluid particle at height dx/2, half a fluid spacing off a wall particle
    k = np.arange(-int(4 * h / ds) - 2, int(4 * h / ds) + 3) * ds
    offsets = [k + 0.5 * dx] if dim == 2 else np.meshgrid(k + 0.5 * dx, k + 0.5 * dx, indexing="ij")
    rho2 = sum(o**2 for o in offsets).ravel()
    z = 0.5 * dx
    r = np.sqrt(rho2 + z * z)
    wb = np.array([boundary_kernel(ri, h) for ri in r])
    support = (z * wb / (r * r)).sum() / beta_w ** (dim - 1)
    return g * depth / dx / support
