"""Shepard density filter: exact for a uniform density, also at a free surface; it removes particle-scale noise."""

import numpy as np
import pytest

from conftest import lattice

from uprush import params as P
from uprush.density_filter import shepard_density
from uprush.eos import tait_b
from uprush.kernels import wendland_alpha
from uprush.neighbours import CellGrid, bin_particles, neighbour_list


def _block(dim, n=12, dx=0.02):
    """A lattice block of n^dim particles (a free surface on every side), sorted by cell, and its lists."""
    pos = lattice(dim, n, dx)
    h = 1.3 * dx
    grid = CellGrid.covering(pos.min(axis=0), pos.max(axis=0), h, dim)
    _, order, start = bin_particles(pos, grid)
    pos = pos[order]
    rows = neighbour_list(pos, pos, start, grid, 2.0 * h, True).rows
    prm = P.pack(h=h, alpha=wendland_alpha(dim, h), rho0=1000.0, gz=-9.81, tait_b=tait_b(1000.0, 20.0))
    return pos, rows, prm


@pytest.mark.parametrize("dim", [2, 3])
def test_uniform_density_is_kept_everywhere(dim):
    """A uniform density is a fixed point of the filter, to round-off, at the block's edges and corners too
    (where the plain sum sum_j m_j W_ij reads 38 % low in 2-D, 51 % in 3-D)."""
    pos, rows, prm = _block(dim)
    rho = np.full(len(pos), 1003.7)
    out = np.empty_like(rho)
    shepard_density(pos, rho, *rows, prm, 0.0, out)
    np.testing.assert_allclose(out, 1003.7, rtol=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_particle_scale_noise_is_removed(dim):
    """A checkerboard of +-1 % (the shortest wave the lattice holds) loses over 80 % of its amplitude in the
    interior in one pass; the mean is kept to 1e-4."""
    pos, rows, prm = _block(dim)
    idx = np.rint(pos / 0.02).astype(int).sum(axis=1)
    noise = np.where(idx % 2 == 0, 1.0, -1.0) * 10.0
    rho = 1000.0 + noise
    out = np.empty_like(rho)
    shepard_density(pos, rho, *rows, prm, 0.0, out)
    lo, hi = pos.min(axis=0) + 0.06, pos.max(axis=0) - 0.06
    inner = (np.all((pos >= lo) | (np.ptp(pos, axis=0) == 0), axis=1)
             & np.all((pos <= hi) | (np.ptp(pos, axis=0) == 0), axis=1))
    assert inner.sum() > 10
    amplitude = np.abs(out[inner] - 1000.0).max()
    assert amplitude < 0.2 * 10.0
    assert out.mean() == pytest.approx(1000.0, rel=1e-4)


@pytest.mark.parametrize("dim", [2, 3])
def test_dynamic_filter_keeps_water_at_hydrostatic_rest(dim):
    """A block at hydrostatic density, rho = rho0 (1 + rho0 g (z_top - z) / B)^(1/7) (c0 = 20 m/s), is a fixed
    point of ``shepard-dynamic`` (within 1e-5 in density, 0.2 % of the bottom's hydrostatic pressure: the
    hydrostatic difference is taken about rho0, as in Fourtakas et al.; measured 4.3e-6), while the plain filter
    takes over 2 % of the bottom layer's hydrostatic excess rho - rho0 (its pressure) at each pass (measured
    2.5 %: it averages in the lighter water above)."""
    pos, rows, prm = _block(dim)
    b = prm[P.TAIT_B]
    z = pos[:, 2]
    rho = 1000.0 * (1.0 + 1000.0 * 9.81 * (z.max() - z) / b) ** (1.0 / 7.0)
    out = np.empty_like(rho)
    shepard_density(pos, rho, *rows, prm, 1.0, out)
    np.testing.assert_allclose(out, rho, rtol=1e-5)
    shepard_density(pos, rho, *rows, prm, 0.0, out)
    bottom = z == z.min()
    assert np.all(rho[bottom] - out[bottom] > 0.02 * (rho[bottom] - 1000.0))


def test_a_restored_run_filters_at_the_same_steps(tiny_case):
    """The filter runs every filter_interval steps counted by the model's step counter, which a checkpoint
    keeps: a model restored at step 30 (between passes at 20 and 40) continues bit for bit."""
    from uprush import case
    from uprush.model import Model

    c = case.apply_overrides(case.from_dict(tiny_case), [
        "physics.density_diffusion=false", "physics.density_filter=shepard-dynamic"])
    dt = 2e-4
    a = Model(c)
    for _ in range(30):
        a.step(dt)
    b = Model(c)
    b.set_state({k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in a.state().items()})
    for _ in range(30):
        a.step(dt)
        b.step(dt)
    assert a.steps == b.steps == 60
    for name in ("pos", "vel", "rho"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    plain = Model(case.apply_overrides(c, ["physics.density_filter=none"]))
    for _ in range(60):
        plain.step(dt)
    assert not np.array_equal(plain.rho, a.rho)  # the filter did act
