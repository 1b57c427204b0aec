"""Initial state and wall placement against first principles: a settled Tait column, the MK equilibrium gap."""

import numpy as np
import pytest
from scipy.integrate import quad

from uprush import boundary, case, eos
from uprush.model import Model
from uprush.tank import hydrostatic_column


def test_hydrostatic_column_is_the_settled_tait_column():
    """Layer heights integrate dz/dM = 1/rho(p(M)) with p = g x (mass above), the column fills D exactly,
    and each layer's density is the Tait density of the weight above it."""
    D, n, rho0, c0, g = 0.4, 20, 1000.0, 20.0, 9.81
    b = eos.tait_b(rho0, c0)
    z, rho, m = hydrostatic_column(D, n, rho0, b, g)
    m_tot = n * m

    def height(M):
        return quad(lambda s: 1.0 / eos.density(g * (m_tot - s), rho0, b), 0.0, M, epsabs=1e-14)[0]

    mk = (np.arange(n) + 0.5) * m
    assert z == pytest.approx([height(M) for M in mk], rel=1e-10)
    assert height(m_tot) == pytest.approx(D, rel=1e-10)
    assert rho == pytest.approx(eos.density(g * (m_tot - mk), rho0, b), rel=1e-12)
    assert m > rho0 * D / n  # compressed water: more mass than rho0 D per unit area


def test_equilibrium_gap_balances_the_wall_force():
    """At the gap the MK force per unit K is the hydrostatic one divided by the K factor."""
    dx, h = 0.02, 0.026
    for dim in (2, 3):
        s_half = boundary.wall_support(0.5 * dx, dim, dx, h, 2.0)
        for factor in (2.0, 3.0):
            z = boundary.equilibrium_gap(dim, dx, h, 2.0, factor)
            assert 0.5 * dx < z < 2.0 * h
            assert boundary.wall_support(z, dim, dx, h, 2.0) == pytest.approx(s_half / factor, rel=1e-8)
        assert boundary.equilibrium_gap(dim, dx, h, 2.0, 1.0) == 0.5 * dx


def test_walls_lie_the_gap_outside_the_nominal_tank():
    """Floor particles at z = -offset, the fluid's bottom layer half a spacing above the nominal floor."""
    m = Model(case.load("demo"))
    t = m.tank
    o = m.resolved.wall_offset
    assert o == pytest.approx(boundary.equilibrium_gap(2, t.dx, m.resolved.h, 2.0, 2.0) - 0.5 * t.dx, rel=1e-12)
    floor = m.wpos[(m.wpos[:, 0] > t.x_piston) & (m.wpos[:, 0] < t.x_toe)]
    assert floor[:, 2] == pytest.approx(-o, abs=1e-12)
    flat = m.pos[:, 0] < t.x_toe
    assert m.pos[flat, 2].min() == pytest.approx(0.5 * t.dx, rel=1e-2)


@pytest.mark.parametrize("dim", [2, 3])
def test_fitted_beach_layer_fills_the_water_volume(dim):
    """tank.beach_layer = "fitted": the particles' volume sum m/rho equals the still water's (flat section
    plus the wedge over the beach, times W in 3-D) within two particles' volume (the lattice meets the sloping
    beach at random offsets); the lattice cut dx/2 from the beach lacks about a layer dx/2 thick along it.
    No particle closer than dx/2 to the beach or above D."""
    D, dx, beta = 0.4, 0.02, 20.0
    tb = np.tan(np.radians(beta))
    got = {}
    for layer in ("lattice", "fitted"):
        c = case.from_dict({"name": "t", "dim": dim, "tank": {"depth": D, "beach_angle_deg": beta, "l1": 1.0,
                                                              "width": 0.1, "beach_layer": layer},
                            "particles": {"spacing": dx}})
        m = Model(c)
        t = m.tank
        area = D * (t.x_toe - t.x_piston) + 0.5 * D * D / tb
        water = area * (0.1 if dim == 3 else 1.0)
        got[layer] = (m.mass / m.rho).sum() / water
        x, z = m.pos[:, 0], m.pos[:, 2]
        normal = z * np.cos(np.radians(beta)) - (x - t.x_toe) * np.sin(np.radians(beta))
        assert (normal[x > t.x_toe] >= 0.5 * dx - 1e-9).all() and (z <= D).all()
    wedge_lack = 0.5 * dx * D / np.sin(np.radians(beta)) / (D * 1.0 + 0.5 * D * D / tb)
    assert got["fitted"] == pytest.approx(1.0, abs=2 * dx * dx / area)
    assert 1.0 - got["lattice"] == pytest.approx(wedge_lack, rel=0.5)


@pytest.mark.parametrize("width, dx, columns", [(0.13, 0.03, 4), (0.3, 0.025, 12), (0.4, 0.02, 20)])
def test_3d_width_is_whole_columns_that_the_water_fills(width, dx, columns):
    """The 3-D width is rounded to whole spacings and the side walls follow it: the lattice's columns reach
    dx/2 from both walls, so no water is missing across the tank (before 0.5.6 a part column was dropped,
    2.5 % of the water at W = 0.4, dx = 0.03, and floating point dropped one of W = 0.3, dx = 0.025's 12)."""
    c = case.from_dict({"name": "t", "dim": 3, "tank": {"depth": 0.4, "beach_angle_deg": 20.0, "l1": 0.6,
                                                        "width": width}, "particles": {"spacing": dx}})
    m = Model(c)
    t, o = m.tank, m.resolved.wall_offset
    ys = np.unique(m.pos[:, 1].round(9))
    assert len(ys) == columns and t.width == pytest.approx(columns * dx, rel=1e-12)
    assert ys[0] == pytest.approx(0.5 * dx, rel=1e-9) and ys[-1] == pytest.approx(t.width - 0.5 * dx, rel=1e-9)
    for y_wall in (-o, t.width + o):  # the side walls (the floor and beach overhang them by a kernel reach)
        assert (np.abs(m.wpos[:, 1] - y_wall) < 1e-12).sum() > 100


def test_a_rounded_length_is_not_rounded_again():
    """tank.l1 = 2.3 at dx = 0.02 (2.3 / 0.02 = 114.99999999999999): the tank is 2.30 m long, as the resolved
    case says (before 0.5.6 the tank builder rounded it up to 2.32 m)."""
    c = case.from_dict({"name": "t", "dim": 2, "tank": {"depth": 0.4, "beach_angle_deg": 20.0, "l1": 2.3},
                        "particles": {"spacing": 0.02}})
    m = Model(c)
    assert m.tank.l1 == pytest.approx(m.resolved.l1, rel=1e-12) and m.tank.l1 == pytest.approx(2.3, rel=1e-12)
