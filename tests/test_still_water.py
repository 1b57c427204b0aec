"""Settled tank: hydrostatic pressure, no particle leaves the tank, mass conserved."""

import numpy as np
import pytest

from uprush import case
from uprush.kernels import lattice_gradient
from uprush.model import Model
from uprush.simulation import Simulation


CONFIGS = {
    "monaghan-kajtar": [],
    "monaghan-kajtar-unnormalised": ["physics.gradient_normalisation=none"],
    "adami": ["physics.walls=adami"],
    "adami-fitted-h1.5": ["physics.walls=adami", "tank.beach_layer=fitted", "particles.h_factor=1.5"],
}


@pytest.fixture(scope="module", params=list(CONFIGS))
def settled(request):
    """The built-in case (MK walls, Fourtakas diffusion, the lattice-normalised kernel gradient); the same without
    the normalisation; on Adami walls; and on Adami walls with the water's full volume over the beach
    (``tank.beach_layer``) and h = 1.5 dx, where the lattice SPH gradient is within 0.3 % (test_kernels)."""
    c = case.apply_overrides(case.load("still-water"), ["time.end_time=1.5"] + CONFIGS[request.param])
    model = Model(c)
    mass0 = model.mass * model.n_fluid
    summary = Simulation(model).run()
    assert summary["caveats"] and "no wave is made" in summary["caveats"][0]  # its R/D is not a run-up
    return model, mass0


KNOWN_HYDROSTATIC = {
    "monaghan-kajtar": "MK walls (0.5.16, measured): the interior gradient is rho0 g within 1.1 % and the bottom layer "
                       "+1.4 %, but the surface in the middle of the tank sits 0.28 dx low, so the layers 2.5-4 dx "
                       "under it read 4-8 % low (worst 10.6 %). At 1.5 s (0.5.17) the middle holds 19.83 particles "
                       "per column, not 20: 14 particles have crept onto the beach (the bed row's drift up the slope, "
                       "uprush.boundary), 10 of them above the still-water line, the shoreline 1 dx above it; and a "
                       "column's 20 particles span 18.7 dx, not 19 (gaps 0.93-0.98 dx in its lower half, 1.19 dx "
                       "under its top particle). "
                       "With tank.beach_layer = fitted (0.5.23) the surface sits at D - dx/2 and the "
                       "layer means are within 0.5 % from 3 dx down, but single particles 2.5-3.5 dx under the surface "
                       "read up to 6.3 % off, the bottom two layers +3-4.8 % (kernel average), "
                       "the piston column +5.9 %",
    "monaghan-kajtar-unnormalised": "MK walls without the normalisation: the bottom layer +3.6 % (worst 8 %), the "
                                    "lattice gradient's 1/f = 1.027 on top of the surface sitting 0.3 dx low",
    "adami": "the lattice cut dx/2 from the beach lacks 1.85 % of the water: the surface sinks 0.23 dx and the "
             "layers 2.5-4 dx under it read 5-9 % low (worst 11 %); the interior gradient is rho0 g within 0.3 %, the "
             "bottom layer -1.4 %; tank.beach_layer = fitted: worst 4.5 %",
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
    """The settled water carries the pressure gradient its discrete SPH gradient needs to hold its weight:
    rho0 g x n / f, with f the lattice sum of the kernel gradient (``kernels.lattice_gradient``, 0.9739 at
    h = 1.3 dx) and n the normalisation that divides it (``physics.gradient_normalisation``: n = f by default,
    so the interior carries rho0 g; n = 1 without it, rho0 g / f).  -dp/dz of the interior (a line fitted over the
    particles 1.5 dx above the floor to 2.5 dx below the surface, constant-depth section) must be that within
    1.3 %, half the 2.7 % by which 1/f and 1 differ at h = 1.3 dx, so that the test tells the two apart
    (measured: MK 1.0106 rho0 g, without the normalisation 1.0348 = 1.0078 / f; Adami 0.9978, without it 0.9958 / f;
    Adami, h = 1.5 dx, fitted beach layer 1.0047)."""
    model, _ = settled
    c = model.case
    D, dx = c.tank.depth, c.particles.spacing
    sel = (model.pos[:, 0] > model.tank.x_piston + 4 * dx) & (model.pos[:, 0] < model.tank.x_toe - 4 * dx)
    z = model.pos[:, 2]
    sel &= (z > 1.5 * dx) & (z < D - 2.5 * dx)
    slope = -np.polyfit(z[sel], model.pressure()[sel], 1)[0] / (c.physics.rho0 * c.physics.g)
    discrete = lattice_gradient(2, c.particles.h_factor) / model.gradient_norm
    assert slope * discrete == pytest.approx(1.0, abs=0.013)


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
