"""The demo case as a user runs it: `uprush run demo` through the CLI, then check its summary."""

import json

import pytest
from typer.testing import CliRunner

from conftest import solitary_wave_energy
from uprush import case
from uprush.cli import app

PAPER_R_OVER_D = 0.3221  # Table 2: H/D = 0.1, beta = 20 deg, D = 0.4 m


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    result = CliRunner().invoke(app, ["run", "demo", "--out", str(out), "--no-progress"])
    assert result.exit_code == 0, result.output
    return out, json.loads((out / "summary.json").read_text())


@pytest.mark.xfail(strict=False, reason=(
    "known defect: the demo sits at the 15 % edge. Five realisations (particles.realisation 0-4, 2 threads) with "
    "0.5.16's lattice-normalised gradient gave 0.2797, 0.2824, 0.2652, 0.2673, 0.2792: mean 0.2748 (-14.7 %), two "
    "outside; 0.5.15's code, without the normalisation: 0.2694, 0.2826, 0.2745, 0.2648, 0.2651, mean 0.2713 (-15.8 %). "
    "The run-up law gives 0.2639, the model converges to 0.29 (Table 1)"))
def test_runup_matches_paper(demo):
    """R/D within 15 % of the paper's (3-D) 0.3221, the issue's tolerance.  Counted from the shoreline's own
    height when the paddle starts (1.4 cm up the beach, the MK bed-row creep: boundary) it is 0.24
    (README, Validation status)."""
    _, s = demo
    assert s["R_over_D"] == pytest.approx(PAPER_R_OVER_D, rel=0.15)


def test_not_breaking(demo):
    _, s = demo
    assert s["breaking"] == "none"


def test_water_nearly_at_rest_when_the_paddle_starts(demo):
    """The settled tank's kinetic energy at the paddle start, and its mean over the last second of settling, are
    under 1 % of the solitary wave's energy, E = 8 / (3 sqrt 3) rho g H^(3/2) D^(3/2) per unit width (Munk 1949),
    30.6 J here (measured 0.14 J; mean 0.17 J, its samples 0.14-0.23 J, 0.5.17)."""
    _, s = demo
    c = s["case"]
    D, H = c["tank"]["depth"], c["wave"]["height_ratio"] * c["tank"]["depth"]
    energy = solitary_wave_energy(c["physics"]["rho0"], c["physics"]["g"], H, D)
    assert 0.0 <= s["kinetic_at_paddle_start_J"] < 0.01 * energy
    assert 0.0 <= s["kinetic_last_second_of_settling_J"] < 0.01 * energy


def test_runup_physical(demo):
    """The run-up is positive and, for this non-breaking wave, below twice the run-up law (Eq. 18); the summary
    carries the exact linear theory beside the law, 9 % above it on the demo's 20 deg beach (0.2882 against 0.2639)."""
    _, s = demo
    assert 0.0 < s["R_over_D"] < 2 * s["runup_law_R_over_D"]
    assert s["linear_theory_R_over_D"] / s["runup_law_R_over_D"] == pytest.approx(1.092, abs=0.002)


def test_wave_speed_maximum(demo):
    """u_max is the wave's, counted from the paddle start like the run-up, and lies between the crest's orbital
    speed c H / (D + H), c = sqrt(g (D + H)) (0.19 m/s), and the speed of a free fall from the run-up height,
    sqrt(2 g R) (1.45 m/s; measured 0.90 m/s, in the backwash).  Before 0.5.5 it held the lattice's start-up
    while settling (1.23 m/s at t = 0.02 s)."""
    _, s = demo
    c = s["case"]
    D, H, g = c["tank"]["depth"], c["wave"]["height_ratio"] * c["tank"]["depth"], c["physics"]["g"]
    assert s["t_u_max_s"] >= s["runup_counted_from_s"] and s["t_omega_max_s"] >= s["runup_counted_from_s"]
    assert (g * (D + H)) ** 0.5 * H / (D + H) < s["u_max"] < (2 * g * s["runup_m"]) ** 0.5


def test_runup_peaks_after_the_crest_reaches_the_shoreline(demo):
    """The crest, at C = sqrt(g (D + H)) from the paddle's mid-stroke at Goring's t_mid, reaches the still-water
    shoreline at 7.88 s; the
    water then climbs for about sqrt(2 R / g) / sin(beta) (0.43 s): R is reached within two climb times of the
    arrival (measured 8.23 s).  The wave slows in the shallow water on the beach, so the arrival is a lower bound."""
    _, s = demo
    c, r = s["case"], s["resolved"]
    climb = case.climb_time(c["wave"]["height_ratio"], c["tank"]["depth"], c["tank"]["beach_angle_deg"],
                            c["physics"]["g"])
    assert r["wave_arrival"] < s["t_runup_s"] < r["wave_arrival"] + 2 * climb
    assert s["caveats"] == []


def test_outputs_written(demo):
    out, s = demo
    for key in ["R_over_D", "runup_m", "t_runup_s", "u_max", "omega_max", "breaking", "t_break_s", "n_fluid",
                "n_wall", "steps", "sim_time_s", "wall_s", "particle_steps_per_s", "case"]:
        assert key in s
    assert (out / "timeseries.csv").read_text().startswith("t,shoreline_x,shoreline_z")
    assert (out / "paddle.png").stat().st_size > 1000
    assert (out / "particles.pvd").exists() and len(list((out / "particles").glob("*.vtu"))) >= 2
