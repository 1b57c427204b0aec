"""Repulsive boundary particles of Monaghan & Kajtar (2009).

A wall is a line (2-D) or sheet (3-D) of particles at spacing dx/beta.  Each
wall particle k pushes fluid particle a with the central force per unit mass

    f_ak = K / beta^(d-1) * r_ak / |r_ak|^2 * W_b(|r_ak|, h) * 2 m_k / (m_a + m_k),

W_b being the Monaghan-Kajtar boundary function (``kernels.boundary_kernel``).
Dividing by beta^(d-1) keeps the force per unit wall area independent of the
wall-particle density.  Wall particles carry the same mass as fluid particles
in the force (m_k = m_a, so the mass factor is one).

K (a velocity squared) is chosen so that the initial state is in equilibrium:
the bottom fluid layer, half a spacing above a flat wall, must be held against
gravity and the one-sided pressure force of the water above it (about g D / dx),

    K = (g - a_p,z) / sum_k [ (dx/2) W_b(r_k) / (beta^(d-1) r_k^2) ]

over the wall particles k under it (``hydrostatic_k``).  The case multiplies it
by ``physics.wall_k_factor`` (default 2 in 2-D): the normal force of a line of wall
particles saturates as a fluid particle approaches it (sum_k z/r_k^2 -> pi/ds for
z -> 0), so with the bare hydrostatic K the strongest push a wall can give is
barely more than the hydrostatic load, and the start-up transient at the
sawtooth steps where lattice rows end on a mild beach drove particles through it
(the 1:19.85 beach at d/dx = 20-30, and the D/dx = 20 beach toe).  Twice the
hydrostatic K holds them; the bottom layer then settles 0.82 dx above the wall
particles (``equilibrium_gap`` at h = 1.3 dx and two wall particles per spacing).

A moving flow loads a wall with its stagnation pressure rho u^2 / 2 on top of the
hydrostatic rho g D, and the hydrostatic K alone let breaking jets and backwash
(H/D >= 0.5 on 20-30 deg beaches, u ~ 4 m/s) through the beach.  With
``physics.wall_k_dynamic`` (default) K is at least 1 + u_ref^2 / (2 g D) times the
hydrostatic value, u_ref being the largest expected speed (``case.resolve``), so
the wall holds both loads; the larger of this and ``wall_k_factor`` is used.

In 3-D a *sheet* of wall particles pushes less the closer a particle comes: in the
continuum limit its normal force is ~ z ln(h^2 / z^2), which peaks near z = dx/2
and vanishes at the sheet, so the hydrostatic equilibrium sits at the top of the
force curve and the start-up compression at the beach pushed particles through
(3-D, dx <= 0.025 m; a denser sheet does not help).  The 3-D default factor is
therefore 3, which holds that start-up with the bottom layer 1.05 dx above the sheet.
Any K above the hydrostatic value holds the bottom layer further off than dx/2
(``equilibrium_gap``); the tank lays the wall particles that much less dx/2 outside
the nominal walls, so the settled water fills the nominal tank.
No-slip comes from the viscous term evaluated with the wall velocity; with the laminar or
SPS model that is nu = 1e-6 m^2/s, so the walls are nearly free-slip.  Monaghan & Kajtar
also apply the artificial viscosity between fluid and wall particles, which
``physics.wall_friction`` (its alpha, default 0) adds to the wall term.

Measured on the demo tank (2-D, 20 deg, D/dx = 20), released after 1 s of settling with
no wave: the bed layer on the beach, which relaxes to a row 0.6 dx off the slope, is
pushed up the slope by 0.4 m/s^2 (12 % of g sin(beta)): the SPH pressure force there
supports 112 % of gravity's along-slope part, 0.44 m/s^2 of it from the zeroth-order
term -p_i/rho_i^2 sum_j m_j grad W_ij of a row against the lattice above it.
With free-slip walls nothing resists it: the
row slides up at 0.2-0.28 m/s and returns seaward at the surface near the shoreline,
and the tank never comes to rest (kinetic energy 1-2 J; the wave carries ~30 J).
A wall friction of 0.1 holds the row but not the water (0.5-0.9 J) and takes a quarter
off the demo's run-up (R/D 0.199 against 0.261), so it is not the default.
Two other remedies were measured and dropped (0.5.2, same release test, 3 s of damped
settling, kinetic energy 1.0-1.2 J at t = 5-7 s without them): water over the beach laid on a
lattice aligned with the slope (the row is then parallel to the rows above it): 1.0-1.1 J, the
same; and K proportional to the load, K_g + K_h (D - z_i) (K_g holds gravity, K_h the one-sided
pressure at the particle's still-water depth, 1/34 of the constant K at the shoreline): the bed
row slides *down* the slope at 0.25 m/s instead (1.0-1.2 J), the shoreline settles 1.5 cm low,
and with the wave the thin run-up film, held by K_g alone, went through the beach.  (K from the
particle's own pressure is unstable: moving towards the wall lowers p_i and so the push, by
~c0^2 / (g D) ~ 100 times the geometric stiffness; the tank gained 40 J in 1 s.)
"""

import numpy as np
import numba as nb

from . import params as P
from .kernels import boundary_kernel


@nb.njit(inline="always", cache=True)
def monaghan_kajtar(dx, dy, dz, r2, r, F, pri, prw, prm):
    """Acceleration of a fluid particle from one wall particle at offset (dx, dy, dz); the same
    signature as ``wall_pressure.pressure_force`` (F, p_i/rho_i^2 and p_w/rho_w^2 are unused here)."""
    s = prm[P.MK_K] * boundary_kernel(r, prm[P.H]) / r2
    return s * dx, s * dy, s * dz


@nb.njit(inline="always", cache=True)
def no_continuity(F, vr, prm):
    """MK walls carry no density: they add nothing to the continuity equation."""
    return 0.0


def hydrostatic_k(
    dim: int, dx: float, h: float, beta_w: float, depth: float, g: float, rho0: float, b: float,
    gradient_norm: float = 1.0
) -> float:
    """K that holds the bottom layer of a hydrostatic lattice in equilibrium at dx/2 above a flat wall.

    The bottom particle feels gravity and the pressure force of its (one-sided) lattice
    neighbours, a_p = -sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij / f with Tait
    densities of the hydrostatic column (f = ``gradient_norm``, the lattice normalisation of the
    kernel gradient, 1 without it); the wall must supply g - a_p,z.
    """
    from . import eos
    from .kernels import wendland_alpha, wendland_f

    n = int(2 * h / dx) + 2
    z0 = 0.5 * dx
    # fluid lattice above the wall, around the particle at (0, z0)
    lat = np.arange(-n, n + 1) * dx
    layers = z0 + np.arange(0, n + 1) * dx
    if dim == 2:
        X, Z = np.meshgrid(lat, layers, indexing="ij")
        rel = [X.ravel(), Z.ravel() - z0]
    else:
        X, Y, Z = np.meshgrid(lat, lat, layers, indexing="ij")
        rel = [X.ravel(), Y.ravel(), Z.ravel() - z0]
    rj = np.sqrt(sum(c**2 for c in rel))
    zj = rel[-1] + z0
    alpha = wendland_alpha(dim, h)
    m = rho0 * dx**dim
    pj = rho0 * g * (depth - zj)
    rhoj = eos.density(pj, rho0, b)
    Pj = pj / rhoj**2
    Pi = Pj[np.argmin(rj)]
    F = np.array([wendland_f(r, h, alpha) for r in rj])
    a_pz = -(m * (Pi + Pj) * F * (-rel[-1])).sum() / gradient_norm  # r_i - r_j has z component -(z_j - z0)
    return (g - a_pz) / wall_support(z0, dim, dx, h, beta_w)


def wall_support(z: float, dim: int, dx: float, h: float, beta_w: float) -> float:
    """sum_k z W_b(r_k) / (beta^(d-1) r_k^2): the normal MK force per unit K on a particle
    at height z above a flat wall of spacing dx/beta (half a fluid spacing off a wall particle)."""
    ds = dx / beta_w
    k = np.arange(-int(4 * h / ds) - 2, int(4 * h / ds) + 3) * ds
    offsets = [k + 0.5 * dx] if dim == 2 else np.meshgrid(k + 0.5 * dx, k + 0.5 * dx, indexing="ij")
    rho2 = sum(o**2 for o in offsets).ravel()
    r = np.sqrt(rho2 + z * z)
    wb = np.array([boundary_kernel(ri, h) for ri in r])
    return float((z * wb / (r * r)).sum() / beta_w ** (dim - 1))


def equilibrium_gap(dim: int, dx: float, h: float, beta_w: float, factor: float) -> float:
    """Height above a flat wall at which the bottom layer settles when K = factor x ``hydrostatic_k``.

    The load (gravity and the one-sided pressure force) does not change when the
    water column moves up rigidly, so the gap z solves
    wall_support(z) = wall_support(dx/2) / factor on the falling side of the force
    curve (dx/2 <= z < 2h).  ``tank.build_tank`` lays the walls this much less
    dx/2 outside the nominal bed, so the settled water fills the nominal geometry.
    """
    from scipy.optimize import brentq

    if factor <= 1.0:
        return 0.5 * dx
    target = wall_support(0.5 * dx, dim, dx, h, beta_w) / factor
    return float(brentq(lambda z: wall_support(z, dim, dx, h, beta_w) - target, 0.5 * dx, 2.0 * h, xtol=1e-9 * dx))
