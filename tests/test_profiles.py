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


def test_secondary_profiles_are_read_in_the_lab_frame():
    """The digitised H/d = 0.28 profiles (Basilisk's beach.c; shared/validation) come in the frame of the NTHMP
    files, x/d from the initial shoreline positive offshore: at t* = 10 the wave, on the lower beach (between the
    shoreline, x/d = 0, and the toe, 19.85), has its crest at H/d = 0.28 within 0.01 d,
    and by t* = 40-45 its tongue has run up
    the beach (x/d < 0) to 0.40-0.50 d above still water (the snapshots reach 0.425 d; the lab's maximum run-up of
    waves of H/d 0.26-0.30 is 0.49-0.55 d, synolakis1987_runup_cot19.85.csv, between the snapshots)."""
    from uprush import validation

    vfolder = validation.find()
    if vfolder is None:
        pytest.skip("no validation data (shared/validation)")
    p = validation.profiles(vfolder, 0.28)
    assert p["source"] != "lab" and "secondary" in p["note"]
    assert sorted(set(p["t_star"])) == [10.0 + 5 * k for k in range(12)]
    first = p["t_star"] == 10.0
    assert p["x_over_d"][first].max() < 19.85 and p["x_over_d"][first].min() > 0.0
    assert p["eta_over_d"][first].max() == pytest.approx(0.28, abs=0.01)
    late = (p["t_star"] >= 40.0) & (p["t_star"] <= 45.0)
    assert 0.40 < (-p["x_over_d"][late] / 19.85).max() < 0.50
    assert validation.profiles(vfolder, 0.3)["note"] == "" and validation.profiles(vfolder, 0.25) is None


def test_report_compares_every_snapshot_with_the_lab(tmp_path):
    """The report's profile section: one row and one panel per t* (12 of them in two columns), and the RMS
    error of a model surface 0.01 d above the lab points at every t* is 0.01 d; a secondary source says so."""
    from types import SimpleNamespace as NS

    from uprush import output, report

    stars = [10.0 + 5 * k for k in range(12)]
    x = np.linspace(-10.0, 25.0, 141)
    lab = {"t_star": np.repeat(stars, 20), "x_over_d": np.tile(np.linspace(0.5, 19.0, 20), 12),
           "source": "lab, digitised (test)", "note": "a secondary source"}
    lab["eta_over_d"] = 0.05 * np.sin(lab["x_over_d"])
    rows = [[ts, 0.0, 0.0, xd, 0.05 * math.sin(xd) + 0.01] for ts in stars for xd in x]
    output.write_csv(tmp_path / "profiles.csv", ["t_star", "t", "x", "x_over_d", "eta_over_d"], rows)
    md = report._profiles(NS(tag="2-D", slug="2d"), {"H_over_D": 0.28, "beta_deg": 2.8844}, tmp_path / "profiles.csv",
                          lab, tmp_path)
    table = [ln for ln in md.splitlines() if ln.startswith("| ") and ln[2].isdigit()]
    assert len(table) == 12 and "a secondary source" in md
    assert all(float(ln.split("|")[4]) == pytest.approx(0.01, abs=2e-4) for ln in table)  # interpolated sin: 1e-4
    assert (tmp_path / "bp4_profiles_Hd0.28_2d.png").exists()
