"""Adami walls and Fourtakas density diffusion against first principles."""

import numpy as np
import pytest

from uprush import case, eos, wall_pressure
from uprush import params as P
from uprush.density_diffusion import fourtakas, molteni_colagrossi
from uprush.kernels import wendland_alpha, wendland_f
from uprush.model import Model
from uprush.neighbours import CellGrid, bin_particles, neighbour_list

DX, H, RHO0, C0, G, D = 0.02, 0.026, 1000.0, 20.0, 9.81, 0.2


def _prm():
    b = eos.tait_b(RHO0, C0)
    return P.pack(h=H, alpha=wendland_alpha(2, H), mass=RHO0 * DX * DX, wall_mass=RHO0 * DX * DX, c0=C0, rho0=RHO0,
                  delta=0.1, gz=-G, tait_b=b), b


def _wall_pressure(fluid, p, rho, wall, wacc):
    prm, b = _prm()
    grid = CellGrid.covering(np.minimum(fluid.min(0), wall.min(0)), np.maximum(fluid.max(0), wall.max(0)), H, 2)
    _, order, start = bin_particles(fluid, grid)
    rows = neighbour_list(wall, fluid[order], start, grid, 2.0 * H, False).rows
    prw, wrho = np.zeros(len(wall)), np.zeros(len(wall))
    wall_pressure.extrapolate(wall, wacc, fluid[order], rho[order], p[order], *rows, prm, prw, wrho)
    assert wrho == pytest.approx(eos.density(prw * wrho**2, RHO0, b), rel=1e-12)
    # back from p / rho_w^2 to p_w: p = rho0 (1 + p/B)^(2/7) prw, solved by fixed point
    pw = prw * RHO0**2
    for _ in range(50):
        pw = prw * eos.density(pw, RHO0, b) ** 2
    return pw


def _lattice(nx, nz, z0):
    x, z = np.meshgrid(DX * (np.arange(nx) + 0.5), z0 + DX * np.arange(nz), indexing="ij")
    return np.column_stack([x.ravel(), np.zeros(x.size), z.ravel()])


def test_wall_pressure_continues_the_hydrostatic_column():
    """Under still water of depth D, p_w = rho0 g (D - z_w) at each wall layer (Adami Eq. 27 is exact for a
    linear pressure and uniform density; the Tait densities, 1e-3 apart, bound the error at 1e-3)."""
    fluid = _lattice(40, int(D / DX), 0.5 * DX)
    wall = _lattice(40, 2, -1.5 * DX)
    b = eos.tait_b(RHO0, C0)
    p = RHO0 * G * (D - fluid[:, 2])
    rho = eos.density(p, RHO0, b)
    pw = _wall_pressure(fluid, p, rho, wall, np.zeros_like(wall))
    mid = (wall[:, 0] > 4 * DX) & (wall[:, 0] < 36 * DX)
    assert pw[mid] == pytest.approx(RHO0 * G * (D - wall[mid, 2]), rel=1e-3)


def test_wall_pressure_is_never_negative_and_carries_the_piston_acceleration():
    """A wall under water at negative pressure pushes with p_w = 0; a piston accelerating into water at rest
    (zero pressure, no gravity along x) takes p_w = a rho d, d the mean distance of its fluid neighbours."""
    fluid = _lattice(10, 10, 0.5 * DX)
    wall = _lattice(10, 1, -0.5 * DX)
    rho = np.full(len(fluid), RHO0)
    assert (_wall_pressure(fluid, np.full(len(fluid), -500.0), rho, wall, np.zeros_like(wall)) == 0.0).all()
    # a vertical piston at x = -dx/2, accelerating in +x, fluid columns at x > 0; gravity along z has
    # no effect on the wall row at a fluid particle's height
    piston = np.column_stack([np.full(5, -0.5 * DX), np.zeros(5), 0.5 * DX + DX * np.arange(3, 8)])
    a = np.zeros_like(piston)
    a[:, 0] = 2.0
    pw = _wall_pressure(fluid, np.zeros(len(fluid)), rho, piston, a)
    # the fluid neighbours lie dx or 2dx ahead of the piston, so the W-weighted mean distance is between
    assert (2.0 * RHO0 * DX < pw).all() and (pw < 2.0 * RHO0 * 2 * DX).all()


def test_fourtakas_diffusion_vanishes_in_hydrostatic_water():
    """The Fourtakas flux of a pair in hydrostatic equilibrium is zero to first order; the Molteni-Colagrossi
    flux of the same pair is not: it diffuses the hydrostatic gradient.  Fourtakas' hydrostatic density
    difference is taken about p = 0, rho0 [(1 + rho0 g z_ij / B)^(1/7) - 1], while the Tait one about p_i is
    smaller by the factor (1 + p/B)^(-6/7), so the residual is (6/7) p/B of the MC flux to first order
    (p/B ~ 0.02 here; the bound p/B, p the larger of the pair, leaves room for the O((p/B)^2) terms)."""
    prm, b = _prm()
    r = 0.8 * H
    for dz in (-r, -0.3 * r, 0.5 * r, r):
        zi, zj = 0.1, 0.1 - dz  # dz = z_i - z_j
        rho_i, rho_j = (eos.density(RHO0 * G * (D - z), RHO0, b) for z in (zi, zj))
        F = wendland_f(r, H, prm[P.ALPHA])
        mc = molteni_colagrossi(r * r, dz, F, rho_i, rho_j, prm[P.MASS], prm)
        assert abs(mc) > 0.0
        p = RHO0 * G * (D - min(zi, zj))
        assert abs(fourtakas(r * r, dz, F, rho_i, rho_j, prm[P.MASS], prm)) < p / b * abs(mc)


def test_adami_walls_are_nested_layers_a_spacing_apart():
    """Two floor layers (h = 1.3 dx) at z = -dx/2, -3dx/2, and no two wall particles closer than 0.9 dx
    anywhere (corners included)."""
    c = case.apply_overrides(case.load("demo"), ["physics.walls=adami"])
    m = Model(c)
    t, dx = m.tank, c.particles.spacing
    assert t.wall_offset == pytest.approx(0.5 * dx)
    floor = m.wpos[(m.wpos[:, 0] > t.x_piston + 3 * dx) & (m.wpos[:, 0] < t.x_toe - 3 * dx)]
    assert sorted(set(np.round(floor[:, 2] / dx, 9))) == [-1.5, -0.5]
    from scipy.spatial import cKDTree

    d, _ = cKDTree(m.wpos).query(m.wpos, k=2)
    assert d[:, 1].min() > 0.9 * dx


def test_adami_walls_in_3d_leave_no_doubled_particles():
    """3-D: the piston's layers slide between the side walls' layers (no particle within 0.4 dx of another;
    the closest pairs, ~0.48 dx, are where the side walls' lattice meets the sloping beach) and every
    fluid particle more than 2h under the surface has a full neighbourhood (wall particles included: at
    least 2/3 of the median count within 2h)."""
    c = case.apply_overrides(case.load("paper-nonbreaking"),
                             ["physics.walls=adami", "particles.spacing=0.04", "wave.height_ratio=0.15"])
    m = Model(c)
    from scipy.spatial import cKDTree

    d, _ = cKDTree(m.wpos).query(m.wpos, k=2)
    assert d[:, 1].min() > 0.4 * c.particles.spacing
    allp = cKDTree(np.vstack([m.pos, m.wpos]))
    deep = m.pos[m.pos[:, 2] < c.tank.depth - 2.0 * m.resolved.h]
    n = np.array([len(x) for x in allp.query_ball_point(deep, 2.0 * m.resolved.h)])
    assert n.min() >= 2 / 3 * np.median(n)


def test_spray_leaving_an_adami_wall_stays_in_the_density_band():
    """A lone particle (no fluid neighbours) leaving the wall at 1 m/s expands by the wall continuity term; the
    wall density-diffusion term pulls it towards rho_w, so it leaves the wall's reach (2.6 dx in 0.026 s) above
    the 0.8 rho0 at which a run stops (measured 0.85; without density diffusion 0.78, the BP4 failure)."""
    from uprush.forces import build_rates

    prm, b = _prm()
    prm[P.NU] = 1e-6
    wall = np.array([[x, 0.0, z] for z in (-0.5 * DX, -1.5 * DX) for x in DX * np.arange(-6, 7)])
    nw = len(wall)
    for diffusion, survives in (("molteni-colagrossi", True), (None, False)):
        rates = build_rates("laminar", diffusion, "adami")
        pos, vel, rho = np.array([[0.0, 0.0, 0.5 * DX]]), np.array([[0.0, 0.0, 1.0]]), np.array([RHO0])
        prw, wrho, drho, acc, nnb = (np.zeros(nw), np.zeros(nw), np.zeros(1), np.zeros((1, 3)),
                                     np.zeros(1, dtype=np.int64))
        dt = 1e-5
        for _ in range(int(2.0 * H / dt)):
            p = eos.pressure(rho, RHO0, b)
            wall_pressure.extrapolate(wall, np.zeros_like(wall), pos, rho, p, np.zeros(nw, dtype=np.int64),
                                      np.ones(nw, dtype=np.int64), np.zeros(1, dtype=np.int32), prm, prw, wrho)
            rates(pos, vel, rho, p / rho**2, np.zeros((1, 6)), np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64),
                  np.zeros(1, dtype=np.int32), wall, np.zeros_like(wall), prw, wrho, np.zeros(1, dtype=np.int64),
                  np.array([nw], dtype=np.int64), np.arange(nw, dtype=np.int32), prm, np.empty((1, 1, 5)),
                  drho, acc, nnb)
            rho, pos = rho + dt * drho, pos + dt * vel
        assert (rho[0] > 0.8 * RHO0) == survives, rho[0] / RHO0


def test_tait_root_series_matches_the_power():
    """The Fourtakas hydrostatic density difference's (1 + x)^(1/7) - 1 within 3e-5 of the power (relative)
    over |x| < 0.05, the range case.check allows."""
    import numpy as np

    from uprush.density_diffusion import tait_root_minus_one

    for x in np.concatenate([np.linspace(-0.05, 0.05, 4001), [1e-9, -1e-9]]):
        exact = (1.0 + x) ** (1.0 / 7.0) - 1.0
        assert abs(tait_root_minus_one(x) - exact) <= 3e-5 * abs(exact)


def test_wall_friction_opposes_sliding_relative_to_the_wall():
    """Monaghan & Kajtar's wall artificial viscosity (``physics.wall_friction``): a lone particle sliding at
    0.5 m/s along an MK wall (spacing dx/2, 0.6 dx above it, the bed layer's height on the demo's beach) is
    slowed over eight wall spacings: with alpha_w = 0.1 it loses more than 1 % of its speed, and the
    tangential force never pushes it forward; without the term (laminar nu = 1e-6 only) it loses less
    than a tenth of that; and a particle moving with the wall (the piston) feels none (the term sees only relative
    velocity)."""
    from uprush.forces import build_rates

    prm, _ = _prm()
    prm[P.NU] = 1e-6
    prm[P.MK_K] = 0.0  # the normal repulsion is not under test: the particle is held at its height
    prm[P.ALPHA_WALL] = 0.1
    ds = 0.5 * DX
    wall = np.array([[x, 0.0, 0.0] for x in ds * np.arange(-40, 41)])
    nw = len(wall)

    def slide(friction, wall_u):
        rates = build_rates("laminar", None, "monaghan-kajtar", friction)
        pos, vel, rho = np.array([[0.0, 0.0, 0.6 * DX]]), np.array([[0.5, 0.0, 0.0]]), np.array([RHO0])
        wvel = np.zeros_like(wall)
        wvel[:, 0] = wall_u
        drho, acc, nnb = np.zeros(1), np.zeros((1, 3)), np.zeros(1, dtype=np.int64)
        dt, pushed = 1e-5, 0.0
        for _ in range(int(8 * ds / 0.5 / dt)):
            rates(pos, vel, rho, np.zeros(1), np.zeros((1, 6)), np.zeros(1, dtype=np.int64),
                  np.zeros(1, dtype=np.int64),
                  np.zeros(1, dtype=np.int32), wall, wvel, np.zeros(nw), np.full(nw, RHO0), np.zeros(1, dtype=np.int64),
                  np.array([nw], dtype=np.int64), np.arange(nw, dtype=np.int32), prm, np.empty((1, 1, 5)),
                  drho, acc, nnb)
            pushed = max(pushed, acc[0, 0] * np.sign(vel[0, 0] - wall_u))
            vel[0, 0] += dt * acc[0, 0]
            pos[0, 0] += dt * vel[0, 0]
        return vel[0, 0], pushed

    u, pushed = slide(True, 0.0)
    assert u < 0.99 * 0.5 and pushed <= 0.0, (u, pushed)
    u_laminar, _ = slide(False, 0.0)
    assert 0.5 - u_laminar < 0.1 * (0.5 - u), (u_laminar, u)
    u, _ = slide(True, 0.5)
    assert abs(u - 0.5) < 1e-12, u
