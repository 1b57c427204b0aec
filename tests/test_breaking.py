"""Breaking: the overturning detector on made-up free surfaces, and the theoretical limits."""

import numpy as np
import pytest

from uprush import breaking

DX = 0.02


def _lattice(x0, x1, z0, z1):
    x, z = np.meshgrid(np.arange(x0, x1, DX) + DX / 2, np.arange(z0, z1, DX) + DX / 2, indexing="ij")
    return np.column_stack([x.ravel(), np.zeros(x.size), z.ravel()])


def _detect(pos):
    det = breaking.BreakingDetector(DX, 0.0, 2.0, 0.0, 1.0)
    det.update(1.0, pos, np.full(len(pos), 20))
    return det


def test_a_flat_layer_and_a_steep_front_do_not_overturn():
    layer = _lattice(0.0, 1.0, 0.0, 0.2)
    step = np.vstack([layer, _lattice(0.0, 0.5, 0.2, 0.4)])  # a bore front: vertical, no air under water
    assert _detect(layer).t_break is None
    assert _detect(step).t_break is None


def test_a_jet_over_air_is_found_where_it_is():
    """A 4 dx thick jet 4 dx above the water (the plunging lip of a breaker) is found at its x, top at z 0.35."""
    water = _lattice(0.0, 1.0, 0.0, 0.2)
    jet = _lattice(0.6, 0.8, 0.28, 0.36)
    det = _detect(np.vstack([water, jet]))
    assert det.t_break == 1.0
    x, z = det.where
    assert 0.6 <= x <= 0.8 and z == pytest.approx(0.35, abs=DX)
    assert det.regime(t_runup=2.0) == "runup" and det.regime(t_runup=0.5) == "washback"


def test_a_lattice_gap_at_the_side_wall_is_not_air():
    """3-D, W = 6.5 column widths (0.39 m at dx = 0.03 m): strips narrower than 2 dx are not made at the side wall.
    A flat layer, its last line of particles across (y = W - dx/2) missing three cells under its top two (a lattice
    gap, the water beside it intact) is no overturning; before 0.5.22 the 1-particle-wide last strip read it as a jet
    over air (the 3-D H/D 0.7 run on 20 deg, classed runup at 4.76 s by two particles at the side wall). A jet over
    air across the whole width is still found."""
    dx, W = 0.03, 0.39
    x, y, z = np.meshgrid(np.arange(0.0, 1.0, dx) + dx / 2, np.arange(0.0, W - 1e-9, dx) + dx / 2,
                          np.arange(0.0, 0.3, dx) + dx / 2, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    top = pos[:, 2].max()
    under_top = (np.abs(pos[:, 0] - 0.5) < 2 * dx) & (pos[:, 2] < top - 1.5 * dx) & (pos[:, 2] > top - 5 * dx)
    layer = pos[~(under_top & (pos[:, 1] > W - dx))]
    det = breaking.BreakingDetector(dx, 0.0, 1.0, W, 1.0)
    det.update(1.0, layer, np.full(len(layer), 20))
    assert det.t_break is None
    jet = pos[~under_top]
    det = breaking.BreakingDetector(dx, 0.0, 1.0, W, 1.0)
    det.update(1.0, jet, np.full(len(jet), 20))
    assert det.t_break == 1.0 and abs(det.where[0] - 0.5) < 2 * dx
    assert det.strips == [6, 6] and det.strip_y == pytest.approx((0.0, W / 6))  # across the width, 6 strips of 0.065


def test_the_strip_of_a_local_overturning_is_recorded():
    """3-D: a jet over air in the third of four 2 dx strips (W = 8 dx) is found there alone, strip y = [4, 6] dx;
    in 2-D there are no strips across the tank: the span is None and the count [1, 1]."""
    W = 8 * DX
    x, y, z = np.meshgrid(np.arange(0.0, 1.0, DX) + DX / 2, np.arange(0.0, W - 1e-9, DX) + DX / 2,
                          np.arange(0.0, 0.3, DX) + DX / 2, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    top = pos[:, 2].max()
    under_top = (np.abs(pos[:, 0] - 0.5) < 2 * DX) & (pos[:, 2] < top - 1.5 * DX) & (pos[:, 2] > top - 5 * DX)
    pos = pos[~(under_top & (pos[:, 1] > 4 * DX) & (pos[:, 1] < 6 * DX))]
    det = breaking.BreakingDetector(DX, 0.0, 1.0, W, 1.0)
    det.update(1.0, pos, np.full(len(pos), 20))
    assert det.strips == [1, 4] and det.strip_y == pytest.approx((4 * DX, 6 * DX))
    det = _detect(np.vstack([_lattice(0.0, 1.0, 0.0, 0.2), _lattice(0.6, 0.8, 0.28, 0.36)]))
    assert det.strips == [1, 1] and det.strip_y is None


def test_spray_does_not_count():
    """Particles with fewer than 4 fluid neighbours (spray) above the water are not a jet."""
    water = _lattice(0.0, 1.0, 0.0, 0.2)
    spray = _lattice(0.6, 0.8, 0.28, 0.36)
    pos = np.vstack([water, spray])
    nnb = np.r_[np.full(len(water), 20), np.full(len(spray), 2)]
    det = breaking.BreakingDetector(DX, 0.0, 2.0, 0.0, 1.0)
    det.update(1.0, pos, nnb)
    assert det.t_break is None


def test_limits():
    """Eqs. 19-20 on the 1:19.85 beach give 0.017 and 0.030 (breaking docstring); Grilli's S0 inverts its limit,
    and no solitary wave (H/D <= 0.78) reaches S0 = 0.37 on a 20 degree beach."""
    beta = np.degrees(np.arctan(1 / 19.85))
    assert breaking.washback_limit(beta) == pytest.approx(0.0173, abs=5e-4)
    assert breaking.runup_breaking_limit(beta) == pytest.approx(0.0296, abs=5e-4)
    for b in (5.0, 20.0):
        hd = breaking.grilli_limit(b, 0.3)
        assert breaking.slope_parameter(b, hd) == pytest.approx(0.3, rel=1e-12)
    assert breaking.grilli_limit(20.0, 0.37) > 0.78
    assert breaking.grilli_type(20.0, 0.7) == "none"
    assert breaking.grilli_type(5.0, 0.4) == "plunging"
