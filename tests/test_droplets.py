"""Detached droplets: the connected pieces of the fluid, and the density check that tolerates them."""

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from uprush import case, droplets
from uprush.model import Model
from uprush.simulation import InstabilityError, Simulation


def test_full_support_counts_a_lattice_inside_2h():
    """pi (2.6)^2 = 21.2 particles in 2-D, (4/3) pi 2.6^3 = 73.6 in 3-D (h = 1.3 dx); a lattice count agrees to +-3."""
    assert droplets.full_support(1.3, 2) == 21 and droplets.full_support(1.3, 3) == 73
    g = np.arange(-4, 5)
    x, z = np.meshgrid(g, g)
    assert abs(int((x**2 + z**2 < 2.6**2).sum()) - 21) <= 3


@pytest.mark.parametrize("seed", [0, 1])
def test_piece_sizes_match_connected_components(seed):
    """Union-find over a Verlet list gives the component sizes of scipy's graph search."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0.0, 1.0, (400, 3))
    pos[:, 1] = 0.0
    radius = 0.06
    pairs = cKDTree(pos).query_pairs(1.5 * radius, output_type="ndarray")  # a list with a skin, as the model's
    both = np.concatenate([pairs, pairs[:, ::-1]])
    both = both[np.argsort(both[:, 0], kind="stable")]
    end = np.cumsum(np.bincount(both[:, 0], minlength=len(pos)))
    first, idx = end - np.bincount(both[:, 0], minlength=len(pos)), both[:, 1].astype(np.int32)
    near = np.linalg.norm(pos[pairs[:, 0]] - pos[pairs[:, 1]], axis=1) < radius
    a, b = pairs[near].T
    _, label = connected_components(coo_matrix((np.ones(len(a)), (a, b)), shape=(len(pos),) * 2), directed=False)
    want = np.bincount(label)[label]
    assert np.array_equal(droplets.piece_sizes(pos, first, end, idx, radius), want)
    assert want.min() == 1 and want.max() > 21  # both lone particles and a large piece occur


def _sim(tiny_case):
    model = Model(case.Case.model_validate(tiny_case))
    sim = Simulation(model)
    sim.sample(model.stable_dt())
    return model, sim


def _spray_pair(model, rho_ratio):
    """Two particles (the first two) half a spacing apart, 0.1 m above the water, at rest, at rho_ratio rho0."""
    dx = model.tank.dx
    top = model.pos[:, 2].max() + 0.1
    x0 = 0.5 * (model.pos[:, 0].min() + model.pos[:, 0].max())
    for k in (0, 1):
        model.pos[k] = [x0 + 0.5 * k * dx, 0.0, top]
        model.vel[k] = 0.0
        model.rho[k] = rho_ratio * 1000.0
    ids = model.ids[:2].copy()
    model._rebuild()  # sorts the particles by cell
    return ids


def test_compressed_spray_is_given_the_air_pressure_and_falls_freely(tiny_case):
    """A spray pair at 1.3 rho0 (p = 5.3 B, which would throw the two apart at ~c0) has rho0 after the step, so the
    next evaluation gives it gravity alone: a = (0, 0, -g) to round-off
    (at rest, p = 0, no neighbour but each other)."""
    model = Model(case.Case.model_validate(tiny_case))
    ids = _spray_pair(model, 1.3)
    model.evaluate(model.pos, model.vel, model.rho, model.t)
    model.step(model.stable_dt())
    pair = np.flatnonzero(np.isin(model.ids, ids))
    assert model.spray_resets == 2
    assert np.array_equal(model.rho[pair], [1000.0, 1000.0])
    model.vel[pair] = 0.0
    model.evaluate(model.pos, model.vel, model.rho, model.t)
    assert model.acc[pair] == pytest.approx(np.array([[0.0, 0.0, -9.81]] * 2), abs=1e-9)


def test_spray_in_the_band_and_the_body_out_of_it_keep_their_density(tiny_case):
    """Only droplets outside the band are released: a pair at 1.1 rho0 keeps its continuity density, and so
    does a particle of the body at 0.7 rho0 (the simulation stops on it)."""
    model = Model(case.Case.model_validate(tiny_case))
    ids = _spray_pair(model, 1.1)
    deep = int(np.argmin(model.pos[:, 2]))
    model.rho[deep] = 0.7 * 1000.0
    who = model.ids[deep]
    model.step(model.stable_dt())
    assert model.spray_resets == 0
    assert model.rho[np.isin(model.ids, ids)] == pytest.approx([1100.0, 1100.0], rel=0.02)
    assert model.rho[model.ids == who][0] < 800.0  # still outside the band (delta-SPH has moved it a little)


def test_a_droplet_out_of_the_density_band_is_counted_not_fatal(tiny_case):
    """Four particles thrown 0.1 m above the water at 0.7 rho0 (as spray pairs up and flies apart in a
    backwash) are counted in the time series; the run goes on."""
    model, sim = _sim(tiny_case)
    dx = model.tank.dx
    top = model.pos[:, 2].max() + 0.1
    x0 = 0.5 * (model.pos[:, 0].min() + model.pos[:, 0].max())
    for k, (a, b) in enumerate([(0, 0), (1, 0), (0, 1), (1, 1)]):
        model.pos[k] = [x0 + 0.5 * a * dx, 0.0, top + 0.5 * b * dx]
        model.rho[k] = 0.7 * 1000.0
    model._rebuild()
    sim.sample(model.stable_dt())
    assert sim.rows[-1][sim.header.index("droplets_out_of_band")] == 4
    assert sim.summary()["droplets_out_of_band_max"] == 4


def test_a_particle_of_the_body_out_of_the_band_stops_the_run(tiny_case):
    model, sim = _sim(tiny_case)
    deep = int(np.argmin(model.pos[:, 2]))
    model.rho[deep] = 0.7 * 1000.0
    who = model.ids[deep]
    with pytest.raises(InstabilityError) as err:
        sim.sample(model.stable_dt())
    reason = err.value.diagnosis
    assert reason["quantity"] == "density" and f"worst id {who} rho/rho0 = 0.7" in reason["detail"]
    assert f"in a body of {model.n_fluid} particles" in reason["detail"]
