"""Free-surface profiles and the BP4 time origin, against exact answers."""

import math

import numpy as np
import pytest

from uprush import case, profiles
from uprush.model import Model


@pytest.fixture(scope="module")
def bp4():
    return Model(case.load("bp4"))


def test_still_water_profile_is_flat(bp4):
    """The initial lattice's surface is the still-water level: eta = 0 over the constant depth, to within
    the amount the top layer (centre + dx/2 is the surface) is thicker than dx: the column's mean
    compression, about g D / (2 c0^2) = 0.3 % of dx here."""
    m = bp4
    dx = m.case.particles.spacing
    x, eta = profiles.surface_profile(m.pos, np.full(m.n_fluid, 99), 3, dx, m.tank.D, m.tank.x_end)
    flat = (x > m.tank.x_piston + 0.05) & (x < m.tank.x_toe)
    compression = m.case.physics.g * m.tank.D / (2.0 * m.resolved.c0**2)
    assert np.nanmax(np.abs(eta[flat])) < compression * dx


def test_lab_coordinates(bp4):
    """x/d is measured offshore from the initial shoreline; the toe is at x/d = cot(beta) = 19.85."""
    xd, _ = profiles.to_lab([bp4.tank.x_toe, bp4.tank.x_shore], [0.0, 0.0], bp4.tank)
    assert xd == pytest.approx([19.85, 0.0], abs=5e-3)  # the case gives beta to 5 digits: cot = 19.847


def test_time_origin_puts_the_crest_L_seaward_of_the_toe(bp4):
    """At the lab's t = 0 the crest (moving at C from the paddle's mid-stroke at t_mid) is L off the toe."""
    w, tank = bp4.wave, bp4.tank
    t0 = profiles.time_origin(w, tank)
    crest = tank.x_piston + 0.5 * w.stroke + w.celerity * (t0 - w.t_mid)
    assert tank.x_toe - crest == pytest.approx(math.acosh(math.sqrt(20)) / w.k, rel=1e-12)


def test_rms_error():
    x = np.linspace(-5, 20, 200)
    eta = 0.1 * np.exp(-x**2)
    assert profiles.rms_error(x, eta, x[::7], eta[::7], 19.85) == (pytest.approx(0.0, abs=1e-12), 29)
    assert profiles.rms_error(x, eta + 0.01, x[::7], eta[::7], 19.85)[0] == pytest.approx(0.01, rel=1e-9)
    assert math.isnan(profiles.rms_error(x, eta, x + 100, eta, 19.85)[0])


def test_rms_error_counts_a_lab_tongue_the_model_does_not_reach():
    """Where the model has no water on the beach its surface is the dry bed, eta/d = -(x/d)/cot(beta): a lab
    tongue 0.05 d above the bed over x/d in [-3, -1] that the model lacks gives an RMS of 0.05 over those points."""
    cot = 19.85
    x = np.linspace(-5, 20, 251)
    bed = np.where(x < cot, -x / cot, -1.0)
    lab = bed + 0.05
    model = np.where(x >= -1.0, lab, np.nan)  # the model's water ends at x/d = -1
    tongue = (x >= -3.0) & (x < -1.0)
    err, used = profiles.rms_error(x, model, x[tongue], lab[tongue], cot)
    assert used == tongue.sum() and err == pytest.approx(0.05, rel=1e-9)
