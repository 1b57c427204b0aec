"""Rates of change of the fluid particles: continuity, momentum and wall forces.

Continuity (Shadloo et al. Eq. 14) and momentum (Eq. 15, with the pressure term
carrying the minus sign of -grad(p)/rho, which the paper drops):

    d rho_i / dt = sum_j m_j v_ij . grad_i W_ij  [+ density diffusion]
    d v_i / dt   = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij
                   + viscous terms + wall forces + g.

Every kernel gradient here is divided by the lattice sum f of ``kernels.lattice_gradient`` when
``physics.gradient_normalisation = "lattice"`` (the slot ``GRAD_ALPHA`` carries alpha / f): the
constant form of the normalised gradient of Randles & Libersky (1996) and Bonet & Lok (1999), which
makes the SPH gradient of a linear field on the particle lattice exact.

``build_rates`` is a factory: it compiles one loop per (viscosity, diffusion)
choice, so the inner loop calls the chosen physics directly with no model
branches (the GPUSPH approach of compile-time model selection).  The per-pair
physics lives in plain ``njit`` functions in ``viscosity``, ``boundary`` and
``density_diffusion`` and is shared by every driver.
"""

import functools

import numba as nb

from . import boundary, density_diffusion, pair_sums, viscosity, wall_pressure
from . import params as P
from .kernels import wendland_f
from .neighbours import offset

VISCOSITY = {"artificial": viscosity.artificial, "laminar": viscosity.laminar, "sps": viscosity.sps}
# Wall particles carry no SPS stress: against walls the SPS model uses the laminar term.
WALL_VISCOSITY = {"artificial": viscosity.artificial, "laminar": viscosity.laminar, "sps": viscosity.laminar}
# wall models: (force on a fluid particle from one wall particle, wall term of the continuity equation)
WALLS = {
    "monaghan-kajtar": (boundary.monaghan_kajtar, boundary.no_continuity),
    "adami": (wall_pressure.pressure_force, wall_pressure.continuity),
}


def with_wall_friction(wall_visc):
    """The wall viscous term ``wall_visc`` plus Monaghan & Kajtar (2009)'s artificial viscosity against wall
    particles, of coefficient ``physics.wall_friction`` (their no-slip term)."""

    @nb.njit(inline="always")
    def visc(i, k, dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_k, m_k, tau, prm):
        ax, ay, az = wall_visc(i, k, dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_k, m_k, tau, prm)
        bx, by, bz = viscosity.monaghan_pi(dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_k, m_k, prm[P.ALPHA_WALL], prm)
        return ax + bx, ay + by, az + bz

    return visc


@functools.cache
def build_rates(model: str, diffusion: str | None, walls: str = "monaghan-kajtar", wall_friction: bool = False):
    """Compile the rate loop for viscosity ``model``, density diffusion of form ``diffusion`` (None: off)
    and wall model ``walls``, with (``wall_friction``) or without the wall artificial viscosity.

    The returned function fills ``drho``, ``acc`` (gravity included) and ``nnb``
    (fluid neighbours within 2h) for the fluid particles, given the fluid and wall
    arrays, the pairs j > i of the fluid-fluid Verlet list (``idx[nhalf[i]:nend[i]]``,
    ``neighbours.half_start``: each fluid pair is evaluated once, ``pair_sums``, into the
    per-chunk buffer ``buf``; j gets minus i's pressure and viscous terms, the fluid particles having
    one mass) and the fluid-wall list (``widx[wfirst[i]:wend[i]]``,
    ``neighbours.neighbour_list``);
    ``pr`` is p/rho^2 of the fluid, ``wpr`` and ``wrho`` p/rho^2 and rho of the wall particles (read by the
    Adami wall only: its pressure force, continuity and density-diffusion terms).
    """
    visc = VISCOSITY[model]
    wall_visc = with_wall_friction(WALL_VISCOSITY[model]) if wall_friction else WALL_VISCOSITY[model]
    diff = density_diffusion.FORMS[diffusion] if diffusion else density_diffusion.none
    wall_diff = diff if walls == "adami" else density_diffusion.none  # MK walls carry no density
    wall_force, wall_continuity = WALLS[walls]

    @nb.njit(parallel=True, fastmath=P.FASTMATH)
    def rates(pos, vel, rho, pr, tau, nhalf, nend, nidx,
              wpos, wvel, wpr, wrho, wfirst, wend, widx, prm, buf, drho, acc, nnb):
        h = prm[P.H]
        grad_alpha = prm[P.GRAD_ALPHA]  # alpha / f: the lattice-normalised kernel gradient (kernels.lattice_gradient)
        m = prm[P.MASS]
        mw = prm[P.WALL_MASS]
        r2max = 4.0 * h * h
        n = pos.shape[0]
        nchunks = buf.shape[0]
        for c in nb.prange(nchunks):
            pair_sums.clear(buf, c)
            b = buf[c]
            for start in range(c * pair_sums.BLOCK, n, nchunks * pair_sums.BLOCK):  # blocks dealt out in turn
                for i in range(start, min(start + pair_sums.BLOCK, n)):
                    xi = pos[i, 0]
                    yi = pos[i, 1]
                    zi = pos[i, 2]
                    vxi = vel[i, 0]
                    vyi = vel[i, 1]
                    vzi = vel[i, 2]
                    rhoi = rho[i]
                    pri = pr[i]
                    dr = 0.0
                    ax = 0.0
                    ay = 0.0
                    az = 0.0
                    count = 0.0
                    # the pairs j > i: each term of i, then the same pair seen from j
                    for q in range(nhalf[i], nend[i]):
                        j = nidx[q]
                        dx, dy, dz, r2 = offset(xi, yi, zi, pos, j)
                        if r2 >= r2max:
                            continue
                        r = r2**0.5
                        F = wendland_f(r, h, grad_alpha)
                        dvx, dvy, dvz, _ = offset(vxi, vyi, vzi, vel, j)
                        rhoj = rho[j]
                        vr = dvx * dx + dvy * dy + dvz * dz
                        sp = -m * (pri + pr[j]) * F
                        dr += m * F * vr + diff(r2, dz, F, rhoi, rhoj, m, prm)
                        vx, vy, vz = visc(i, j, dx, dy, dz, r2, F, dvx, dvy, dvz, rhoi, rhoj, m, tau, prm)
                        ax += sp * dx + vx
                        ay += sp * dy + vy
                        az += sp * dz + vz
                        count += 1.0
                        b[j, 0] += m * F * vr + diff(r2, -dz, F, rhoj, rhoi, m, prm)
                        b[j, 1] -= vx + sp * dx  # the viscous term is odd in the pair (``viscosity``)
                        b[j, 2] -= vy + sp * dy
                        b[j, 3] -= vz + sp * dz
                        b[j, 4] += 1.0
                    for q in range(wfirst[i], wend[i]):
                        k = widx[q]
                        dx, dy, dz, r2 = offset(xi, yi, zi, wpos, k)
                        if r2 >= r2max:
                            continue
                        r = r2**0.5
                        F = wendland_f(r, h, grad_alpha)
                        dvx, dvy, dvz, _ = offset(vxi, vyi, vzi, wvel, k)
                        dr += wall_continuity(F, dvx * dx + dvy * dy + dvz * dz, prm)
                        dr += wall_diff(r2, dz, F, rhoi, wrho[k], mw, prm)
                        fx, fy, fz = wall_force(dx, dy, dz, r2, r, F, pri, wpr[k], prm)
                        vx, vy, vz = wall_visc(i, k, dx, dy, dz, r2, F, dvx, dvy, dvz, rhoi, rhoi, mw, tau, prm)
                        ax += fx + vx
                        ay += fy + vy
                        az += fz + vz
                    b[i, 0] += dr
                    b[i, 1] += ax
                    b[i, 2] += ay
                    b[i, 3] += az
                    b[i, 4] += count
        gz = prm[P.GZ]
        for i in nb.prange(n):
            drho[i] = pair_sums.total(buf, i, 0)
            acc[i, 0] = pair_sums.total(buf, i, 1)
            acc[i, 1] = pair_sums.total(buf, i, 2)
            acc[i, 2] = gz + pair_sums.total(buf, i, 3)
            nnb[i] = int(pair_sums.total(buf, i, 4))

    return rates
