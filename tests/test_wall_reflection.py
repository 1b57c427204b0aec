"""Impermeable walls: a particle that gets through the wall force is reflected off the wall plane
(``wall_reflection``)."""

import numpy as np
import pytest

from conftest import TINY
from uprush import case
from uprush.model import Model
from uprush.simulation import InstabilityError, Simulation
from uprush.wall_reflection import planes, reflect


def _tank(dim, **extra):
    c = case.from_dict({**TINY, "dim": dim, **extra})
    return Model(c)


@pytest.mark.parametrize("dim", [2, 3])
def test_specular_reflection_off_every_wall(dim):
    """A particle 1 mm behind each wall plane, moving into it, comes back 1 mm in front with its normal velocity
    relative to the wall reversed: tangential velocity and the kinetic energy in the wall's frame unchanged (1e-12)."""
    model = _tank(dim)
    tank = model.tank
    u_piston = 0.7
    walls = planes(tank, dim, tank.x_piston + 0.05, u_piston)
    rng = np.random.default_rng(1)
    pos, vel = [], []
    y = 0.5 * tank.width if dim == 3 else 0.0
    # a point of the water near each wall (floor, beach, piston, side walls); the foot of its normal on the plane
    near = [(tank.x_toe - 0.1, y, 0.05), (tank.x_toe + 0.3, y, 0.3 * tank.tan_beta + 0.05),
            (tank.x_piston + 0.1, y, 0.1),
            (tank.x_toe - 0.1, 0.05, 0.1), (tank.x_toe - 0.1, tank.width - 0.05, 0.1)]
    for (n, c, un), inside in zip(zip(walls[:, :3], walls[:, 3], walls[:, 4]), np.array(near)):
        on = inside - (n @ inside - c) * n
        pos.append(on - 1e-3 * n)
        v = rng.normal(size=3) if dim == 3 else np.array([*rng.normal(size=1), 0.0, *rng.normal(size=1)])
        vel.append(v - (abs(v @ n) + 0.5 + un) * n)  # into the wall, faster than it
    pos, vel = np.array(pos), np.array(vel)
    vel0 = vel.copy()
    count, worst, speed = reflect(pos, vel, walls, tank.height, tank.x_end)
    assert count == len(walls)
    for k, (n, c, un) in enumerate(zip(walls[:, :3], walls[:, 3], walls[:, 4])):
        assert n @ pos[k] - c == pytest.approx(1e-3, abs=1e-12)
        rel0, rel = vel0[k] - un * n, vel[k] - un * n
        assert rel @ n == pytest.approx(-(rel0 @ n), abs=1e-12)
        np.testing.assert_allclose(rel - (rel @ n) * n, rel0 - (rel0 @ n) * n, atol=1e-12)
        assert rel @ rel == pytest.approx(rel0 @ rel0, rel=1e-12)
    assert speed == pytest.approx(max(-((vel0[k] - walls[k, 4] * walls[k, :3]) @ walls[k, :3])
                                      for k in range(len(walls))))
    assert worst in range(len(walls))


def test_particles_in_the_water_or_over_the_tank_are_untouched():
    """No particle of the settled lattice lies behind a wall plane; one above the top of the tank or past the end of
    the beach (overtopping, which the simulation diagnoses) is left where it is."""
    model = _tank(2)
    pos, vel = model.pos.copy(), model.vel.copy() + 0.3
    assert reflect(pos, vel, model.walls, model.tank.height, model.tank.x_end)[0] == 0
    np.testing.assert_array_equal(pos, model.pos)
    for over in ([model.tank.x_end - 0.1, 0.0, model.tank.height + 0.01], [model.tank.x_end + 0.1, 0.0, 0.5]):
        v = np.array([[1.0, 0.0, -1.0]])
        assert reflect(np.array([over]), v, model.walls, model.tank.height, model.tank.x_end)[0] == 0


def test_a_particle_shot_through_the_floor_stays_in_the_tank():
    """A particle of the bottom layer given 8 m/s into the floor is reflected (the MK force of this tank stops one at
    4 m/s, not at 6: measured): the run completes, no fluid particle is behind a wall at any sample, and the summary
    counts the reflections and says so in a caveat."""
    model = _tank(2, time={"end_time": 0.05})
    flat = np.flatnonzero(model.pos[:, 0] < model.tank.x_toe - 0.1)
    i = flat[np.argmin(model.pos[flat, 2])]
    model.vel[i] = [0.0, 0.0, -8.0]
    seen = []

    def behind(sim):
        m = sim.model
        seen.append(float((m.pos[:, 2] - m.tank.wall_bed(m.pos[:, 0])).min()))

    sim = Simulation(model, callbacks=[behind])
    summary = sim.run()
    assert summary["wall_reflections"] >= 1
    assert summary["t_first_reflection_s"] < 0.05
    assert any("reflected at the wall" in c for c in summary["caveats"])
    assert summary["run_caveats"] == [c for c in summary["caveats"] if "reflected at the wall" in c]
    assert min(seen) >= 0.0


def test_a_wall_that_cannot_hold_the_water_stops_the_run():
    """With K a twentieth of its hydrostatic value the bottom layer sinks through the floor's force: the reflections
    outnumber the limit and the run stops with a wall-crossing diagnosis that names the remedy."""
    c = case.from_dict({**TINY, "physics": {**TINY["physics"], "wall_k_factor": 0.05, "wall_k_dynamic": False}})
    with pytest.raises(InstabilityError) as err:
        Simulation(Model(c)).run()
    d = err.value.diagnosis
    assert d["quantity"] == "wall crossing"
    assert "reflections" in d["detail"] and "wall_k_factor" in d["detail"]


@pytest.mark.parametrize("dim, walls", [(2, "monaghan-kajtar"), (3, "monaghan-kajtar"), (2, "adami")])
def test_the_planes_are_those_of_the_wall_particles(dim, walls):
    """Independently of ``planes``: every floor, beach, piston and side-wall particle the tank lays lies on one of the
    planes (to 1e-9 m; MK walls are continued past the corners, behind the other walls) or, for Adami's outer layers,
    behind them; every fluid particle lies in front of all of them by at least a quarter spacing."""
    model = _tank(dim, physics={**TINY["physics"], "walls": walls})
    w = model.walls
    s_wall = model.wpos @ w[:, :3].T - w[:, 3]  # signed distance of each wall particle from each plane
    inner = np.abs(s_wall).min(axis=1) < 1e-9
    assert inner.sum() > 0.5 * len(model.wpos) if walls == "monaghan-kajtar" else inner.sum() > 0.2 * len(model.wpos)
    assert (s_wall.min(axis=1)[~inner] < 0).all()  # the rest: behind a wall, none floating in the water
    s_fluid = model.pos @ w[:, :3].T - w[:, 3]
    assert s_fluid.min() > 0.25 * TINY["particles"]["spacing"]


def test_a_particle_behind_the_moving_piston_comes_back_with_it():
    """Mid-stroke, a particle 1 mm behind the piston, slower than it, is put 1 mm in front and given the velocity
    2 u_p - u (its velocity relative to the piston reversed)."""
    model = _tank(2)
    t = model.wave.t_start + 0.5 * model.wave.duration
    xp, up = model.paddle(t)
    assert up > 0.05
    flat = model.pos[:, 0] < model.tank.x_toe - 0.1  # the water the paddle has pushed: moved with it, none behind it
    model.pos[flat, 0] += xp - model.tank.x_piston
    i = int(np.argmin(model.pos[:, 0]))
    model.pos[i, 0] = xp - model.tank.wall_offset - 1e-3
    model.vel[i] = [0.2 * up, 0.0, 0.0]
    model._reflect(t)
    assert model.pos[i, 0] == pytest.approx(xp - model.tank.wall_offset + 1e-3, abs=1e-12)
    assert model.vel[i, 0] == pytest.approx(1.8 * up, rel=1e-12)
    assert model.reflections == 1 and model.first_reflection_t == t
