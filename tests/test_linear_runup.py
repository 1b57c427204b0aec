"""Synolakis (1987)'s exact linear run-up of a solitary wave on a plane beach joined to constant depth, against its
two limits: the run-up law (Eq. 18) on a long beach and the standing wave of a vertical wall."""

import numpy as np
import pytest

from uprush.linear_runup import _shoreline, linear_runup
from uprush.tank import runup_law


@pytest.mark.parametrize("H_over_d", [0.05, 0.3])
def test_a_vertical_wall_doubles_the_wave(H_over_d):
    """X0 = cot 90 deg = 0: the transfer function is 1 and the shoreline rises to 2H, the crest of the incident
    wave plus its reflection (linear theory), to 1e-6."""
    assert linear_runup(H_over_d, 90.0) == pytest.approx(2.0 * H_over_d, rel=1e-6)


def test_a_long_beach_gives_the_runup_law():
    """Eq. 18, 2.831 sqrt(cot beta) (H/d)^(5/4), is the exact integral's limit for gamma X0 >> 1, with an error that
    falls as 1 / X0 (measured: +1.08 % at cot beta = 20, +0.54 % at 40, +0.28 % at 80 for H/d = 0.1): the error
    halves (within 10 %) as the beach doubles, and is under 0.6 % from cot beta = 40."""
    excess = []
    for cot in (20.0, 40.0, 80.0):
        beta = np.degrees(np.arctan(1.0 / cot))
        excess.append(linear_runup(0.1, beta) / runup_law(0.1, beta) - 1.0)
    assert excess[0] > excess[1] > excess[2] > 0.0
    assert excess[0] / excess[1] == pytest.approx(2.0, rel=0.1)
    assert excess[1] / excess[2] == pytest.approx(2.0, rel=0.1)
    assert excess[1] < 0.006


def test_steep_beaches_run_up_above_the_law():
    """On the paper's steepest beach the long-beach law under-estimates: at H/d = 0.2 the exact linear run-up on
    30 deg is 0.5513 (measured), 1.106 times Eq. 18's 0.4983; the excess grows with the slope (20 deg: 1.061)."""
    ratio = [linear_runup(0.2, beta) / runup_law(0.2, beta) for beta in (20.0, 30.0)]
    assert ratio[1] == pytest.approx(1.106, abs=0.002)  # a regression value, checked by the finite-difference test
    assert 1.0 < ratio[0] < ratio[1]


def _finite_difference_runup(H, beta_deg, dx):
    """Maximum shoreline elevation of the same problem by a staggered-grid, leapfrog solution of the linear long-wave
    equations eta_t + (h u)_x = 0, u_t + eta_x = 0 (units of d and sqrt(d/g); x seaward from the still shoreline, where
    h = 0 stops the flux): an independent check of the integral, second order in dx."""
    X0 = 1.0 / np.tan(np.radians(beta_deg))
    gamma = np.sqrt(0.75 * H)
    t0, duration = -X0 - 15.0 / gamma, 4.0 * X0 + 27.0 / gamma
    n = int((X0 + 30.0 / gamma + duration + 10.0) / dx)
    x_eta, x_u = (np.arange(n) + 0.5) * dx, np.arange(n + 1) * dx
    h_u = np.minimum(x_u / X0, 1.0)
    dt = 0.5 * dx
    eta = H / np.cosh(gamma * (x_eta + t0)) ** 2  # the incident wave, travelling shoreward: u = -eta
    u = -H / np.cosh(gamma * (x_u + t0 + 0.5 * dt)) ** 2
    u[0] = u[-1] = 0.0
    best = -np.inf
    for _ in range(int(duration / dt)):
        q = h_u * u
        eta -= dt * (q[1:] - q[:-1]) / dx
        u[1:-1] -= dt * (eta[1:] - eta[:-1]) / dx
        best = max(best, 1.5 * eta[0] - 0.5 * eta[1])  # eta extrapolated to the shoreline
    return best


@pytest.mark.parametrize("H_over_d, beta", [(0.2, 30.0), (0.1, 20.0)])
def test_the_integral_matches_a_finite_difference_solution(H_over_d, beta):
    """The integral against the linear long-wave equations solved on a grid at dx = 0.05 and 0.025 d, Richardson
    extrapolated (second order): within 1e-4 (measured 6e-6: 0.551311 against 0.551315 on 30 deg, 0.288158 against
    0.288159 on 20 deg; the finer grid alone is 3e-4 and 4e-4 low)."""
    coarse, fine = (_finite_difference_runup(H_over_d, beta, dx) for dx in (0.05, 0.025))
    assert (4.0 * fine - coarse) / 3.0 == pytest.approx(linear_runup(H_over_d, beta), rel=1e-4)


def test_the_quadrature_is_converged():
    """Doubling the wavenumber points per the integrand's finest scale changes R/d by under 1e-9 (the 1:19.85 beach,
    whose Bessel functions oscillate fastest in k, and 20 deg)."""
    for H_over_d, beta in ((0.3, np.degrees(np.arctan(1 / 19.85))), (0.1, 20.0)):
        assert linear_runup(H_over_d, beta, per_scale=50) == pytest.approx(linear_runup(H_over_d, beta), rel=1e-9)


@pytest.mark.parametrize("H_over_d, beta", [(0.2, 30.0), (0.1, 20.0), (0.3, float(np.degrees(np.arctan(1 / 19.85))))])
def test_the_time_scan_finds_the_maximum(H_over_d, beta):
    """A scan of R(t) 12.5 times denser (steps of 0.02 / gamma) and over twice the window finds no maximum above
    the coarse scan and its refinement (1e-9), nor one more than 1e-4 below: the later peaks are the toe's weaker
    reflections."""
    cot = 1.0 / np.tan(np.radians(beta))
    runup, gamma, _ = _shoreline(H_over_d, cot, 25)
    t = np.arange(-2.0 * cot - 24.0 / gamma, 6.0 * cot + 24.0 / gamma, 0.02 / gamma)
    dense = max(runup(chunk).max() for chunk in np.array_split(t, t.size // 200 + 1))
    assert dense <= linear_runup(H_over_d, beta) * (1.0 + 1e-9)
    assert dense == pytest.approx(linear_runup(H_over_d, beta), rel=1e-4)


@pytest.mark.parametrize("args, field", [((0.0, 20.0), "H_over_d"), ((0.2, 95.0), "beta_deg")])
def test_bad_input_names_the_field(args, field):
    with pytest.raises(ValueError, match=field):
        linear_runup(*args)


def test_show_resolved_prints_the_theory_beside_the_law():
    """`uprush show CASE --resolved` prints the derived numbers of a case, the run-up law's R/D and the exact linear
    theory's among them (the demo's wave on a 30 deg beach)."""
    import json

    from typer.testing import CliRunner

    from uprush.cli import app

    result = CliRunner().invoke(app, ["show", "demo", "--resolved", "--set", "tank.beach_angle_deg=30"])
    assert result.exit_code == 0, result.output
    derived = json.loads(result.output[result.output.rindex("\n{"):])
    assert derived["linear_theory_R_over_D"] == pytest.approx(linear_runup(0.1, 30.0), rel=1e-12)
    assert derived["runup_law_R_over_D"] == pytest.approx(runup_law(0.1, 30.0), rel=1e-12)
