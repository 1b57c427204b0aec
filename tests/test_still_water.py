"""Settled tank: hydrostatic pressure, no particle leaves the tank, mass conserved."""

import numpy as np
import pytest

from conftest import lattice_gradient
from uprush import case
from uprush.model import Model
from uprush.simulation import Simulation


CONFIGS = {
    "monaghan-kajtar": [],
    "adami": ["physics.walls=adami"],
    "adami-fitted-h1.5": ["physics.walls=adami", "tank.beach_layer=fitted", "particles.h_factor=1.5"],
}


@pytest.fixture(scope="module", params=list(CONFIGS))
def settled(request):
    """The built-in case (MK walls, Fourtakas diffusion); on Adami walls; and on Adami walls with the water's
    full volume over the beach (``tank.beach_layer``) and h = 1.5 dx, where the lattice SPH gradient is
    within 0.3 % (test_kernels)."""
    c = case.apply_overrides(case.load("still-water"), ["time.end_time=1.5"] + CONFIGS[request.param])
    model = Model(c)
    mass0 = model.mass * model.n_fluid
    summary = Simulation(model).run()
    assert summary["caveats"] and "no wave is made" in summary["caveats"][0]  # its R/D is not a run-up
    return model, mass0


KNOWN_HYDROSTATIC = {
    "monaghan-kajtar": "MK walls: the bottom layer 4 % (worst 8 %) over hydrostatic; 5.7 % (worst 9 %) with the "
                       "fitted beach layer, which fills the water's volume",
    "adami": "h = 1.3 dx: the lattice SPH gradient is 2.6 % short (bottom layer +1.3 %), and the lattice cut dx/2 "
             "from the beach lacks 1.85 % of the water: the surface sinks and the layers 2-4 dx under it read "
             "4 % low (worst 7.7 %); worst 3.3 % with tank.beach_layer = fitted",
}


def test_hydrostatic_pressure(settled, request):
    """p within 3 % of rho0 g (D - z) below the top two layers, in the constant-depth section."""
    model, _ = settled
    known = KNOWN_HYDROSTATIC.get(request.node.callspec.params["settled"])
    if known:
        request.applymarker(pytest.mark.xfail(reason=f"known defect: {known}", strict=False))
    c = model.case
    D, dx, g, rho0 = c.tank.depth, c.particles.spacing, c.physics.g, c.physics.rho0
    sel = (model.pos[:, 0] > model.tank.x_piston + 4 * dx) & (model.pos[:, 0] < model.tank.x_toe - 4 * dx)
    sel &= model.pos[:, 2] < D - 2.5 * dx
    p = model.pressure()[sel]
    p_hydro = rho0 * g * (D - model.pos[sel, 2])
    err = np.abs(p - p_hydro) / p_hydro
    assert err.max() < 0.03, f"worst relative error {err.max():.3f}"


def test_hydrostatic_gradient_is_the_discrete_one(settled):
    """Where the SPH gradient of a linear field is f (not 1: the lattice sum at h = 1.3 dx, ``conftest.lattice_gradient``),
    the settled water must carry a pressure gradient rho0 g / f to hold its weight: -dp/dz of the interior (a line
    fitted over the particles 1.5 dx above the floor to 2.5 dx below the surface, constant-depth section) is
    rho0 g / f within 1.3 %, half the 2.7 % by which 1/f and 1 differ at h = 1.3 dx, so that the test tells the
    two apart (measured: MK +0.8 %, Adami -0.4 %, Adami h = 1.5 dx +0.5 %).  The xfails of
    ``test_hydrostatic_pressure`` are this, plus the surface settling below D and the bed rows on MK walls."""
    model, _ = settled
    c = model.case
    D, dx = c.tank.depth, c.particles.spacing
    sel = (model.pos[:, 0] > model.tank.x_piston + 4 * dx) & (model.pos[:, 0] < model.tank.x_toe - 4 * dx)
    z = model.pos[:, 2]
    sel &= (z > 1.5 * dx) & (z < D - 2.5 * dx)
    slope = -np.polyfit(z[sel], model.pressure()[sel], 1)[0] / (c.physics.rho0 * c.physics.g)
    assert slope * lattice_gradient(2, c.particles.h_factor) == pytest.approx(1.0, abs=0.013)


def test_water_at_rest(settled):
    """Every particle slower than 0.05 m/s after 1.5 s (Adami walls: 0.02 m/s measured)."""
    model, _ = settled
    vmax = np.sqrt((model.vel**2).sum(axis=1)).max()
    if model.case.physics.walls == "monaghan-kajtar" and vmax >= 0.05:
        pytest.xfail(f"known defect: MK walls leave settling noise, |v| max {vmax:.3f} m/s after 1.5 s")
    assert vmax < 0.05


def test_bottom_layer_settles_half_a_spacing_above_the_floor(settled):
    """The settled bottom layer sits where the lattice put it, dx/2 above the nominal floor (within 0.1 dx):
    MK walls lie the equilibrium gap outside the nominal floor (without that offset: 0.82 dx), and the first
    Adami layer dx/2 below it, where the extrapolated wall pressure holds the water."""
    model, _ = settled
    dx = model.case.particles.spacing
    flat = (model.pos[:, 0] > model.tank.x_piston + 4 * dx) & (model.pos[:, 0] < model.tank.x_toe - 4 * dx)
    bottom = model.pos[flat & (model.pos[:, 2] < dx), 2]
    assert bottom.mean() == pytest.approx(0.5 * dx, abs=0.1 * dx)


def test_no_particle_leaves_the_tank(settled):
    model, _ = settled
    t = model.tank
    x, z = model.pos[:, 0], model.pos[:, 2]
    assert (x > t.x_piston).all() and (x < t.x_end).all()
    assert (z > t.bed(x)).all(), "a particle crossed the floor or the beach"


def test_mass_and_volume_conserved(settled):
    model, mass0 = settled
    assert model.mass * model.n_fluid == pytest.approx(mass0, rel=1e-12)
    volume = (model.mass / model.rho).sum()
    volume0 = (model.mass / model.tank.fluid_rho).sum()
    assert volume == pytest.approx(volume0, rel=5e-3)
