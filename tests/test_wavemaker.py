"""Goring paddle: the trajectory satisfies Eq. 17 and has Goring's stroke."""

import numpy as np
import pytest
from scipy.integrate import quad

from uprush.wavemaker import Goring


@pytest.mark.parametrize("H_over_D", [0.05, 0.1, 0.3, 0.65])
def test_trajectory_satisfies_eq17(H_over_D):
    D = 0.4
    w = Goring(H_over_D * D, D, t_start=3.0)
    tau = np.linspace(-0.5 * w.duration, 0.5 * w.duration, 2001)
    X = w.centred(tau)
    residual = X - (w.H / (w.k * D)) * np.tanh(w.k * (w.celerity * tau - X))
    assert np.abs(residual).max() < 1e-8


@pytest.mark.parametrize("H_over_D", [0.1, 0.5])
def test_stroke_and_rest(H_over_D):
    D = 0.4
    w = Goring(H_over_D * D, D, t_start=1.0)
    # Goring's stroke S is the one that pushes out the wave's volume: D S = int H sech^2(k x) dx (= 2H/k),
    # with k = sqrt(3H / (4 D^3)) of the Boussinesq solitary wave; over Goring's duration theta ends at
    # 3.8 + O(H/D e^-7.6), so the paddle covers S tanh(theta_end) = 99.9 % of S, which is also the
    # integral of its velocity
    k = np.sqrt(3 * w.H / (4 * D**3))
    volume, _ = quad(lambda x: w.H / np.cosh(k * x) ** 2, -40 / k, 40 / k)  # sech^2(40) ~ 1e-34
    assert D * w.stroke == pytest.approx(volume, rel=1e-9)
    pushed, _ = quad(lambda t: float(w.velocity(t)), w.t_start, w.t_start + w.duration, limit=200)
    assert pushed == pytest.approx(w.travel, rel=1e-8)
    theta_end = w.theta(0.5 * w.duration)
    assert theta_end == pytest.approx(3.8, abs=1e-3)
    assert w.travel == pytest.approx(w.stroke * np.tanh(theta_end), rel=1e-12)
    assert 1 - w.travel / w.stroke == pytest.approx(1 - np.tanh(3.8), rel=0.01)  # 99.9 % of S
    assert w.displacement(0.0) == 0.0 and w.velocity(0.5) == 0.0
    assert w.displacement(100.0) == pytest.approx(w.travel)
    # starts and stops with 0.2 % of the peak speed
    peak = w.velocity(w.t_mid)
    assert peak == pytest.approx(w.celerity * (H_over_D) / (1 + H_over_D))
    assert w.velocity(w.t_start + 1e-9) < 3e-3 * peak


def test_velocity_is_derivative_of_displacement():
    w = Goring(0.04, 0.4, t_start=0.5)
    t = np.linspace(w.t_start + 0.01, w.t_start + w.duration - 0.01, 500)
    eps = 1e-6
    fd = (w.displacement(t + eps) - w.displacement(t - eps)) / (2 * eps)
    np.testing.assert_allclose(w.velocity(t), fd, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("H_over_D", [0.1, 0.65])
def test_acceleration_is_derivative_of_velocity(H_over_D):
    """The analytic du/dt matches a central difference of u (rel. 1e-5) and is zero outside the motion."""
    w = Goring(H_over_D * 0.4, 0.4, t_start=0.5)
    t = np.linspace(w.t_start + 0.01, w.t_start + w.duration - 0.01, 500)
    eps = 1e-6
    fd = (w.velocity(t + eps) - w.velocity(t - eps)) / (2 * eps)
    peak = np.abs(fd).max()
    np.testing.assert_allclose(w.acceleration(t), fd, rtol=1e-5, atol=1e-6 * peak)
    assert w.acceleration(0.2) == 0.0 and w.acceleration(w.t_start + w.duration + 0.1) == 0.0


def test_motion_is_displacement_and_velocity():
    """The model's one-solve ``motion(t)`` gives ``displacement`` and ``velocity`` (to 1e-13), before, during and
    after the stroke."""
    w = Goring(0.04, 0.4, 9.81, t_start=3.0)
    for t in np.linspace(0.0, w.t_start + w.duration + 1.0, 401):
        x, u = w.motion(float(t))
        assert x == pytest.approx(float(w.displacement(t)), abs=1e-13)
        assert u == pytest.approx(float(w.velocity(t)), abs=1e-13)
