"""Piston paddles: the trajectory satisfies Goring's equation for its wave (the paper's Eq. 17 for the
first-order wave) and pushes out that wave's volume."""

import numpy as np
import pytest
from scipy.integrate import quad

from uprush.wavemaker import THEORIES, Goring, Grimshaw, equivalent_height, paddle


@pytest.mark.parametrize("H_over_D", [0.05, 0.1, 0.3, 0.65])
def test_trajectory_satisfies_eq17(H_over_D):
    D = 0.4
    w = Goring(H_over_D * D, D, t_start=3.0)
    tau = np.linspace(-0.5 * w.duration, 0.5 * w.duration, 2001)
    X = w.centred(tau)
    residual = X - (w.H / (w.k * D)) * np.tanh(w.k * (w.celerity * tau - X))
    assert np.abs(residual).max() < 1e-8


@pytest.mark.parametrize("theory", THEORIES)
@pytest.mark.parametrize("H_over_D", [0.1, 0.3, 0.65])
def test_paddle_moves_at_the_waves_depth_mean_velocity(theory, H_over_D):
    """The paddle at X(tau) moves at U = C eta / (D + eta) of the wave eta(C tau - X) it stands in (1e-9 of C):
    the flux C eta of a permanent wave over its depth D + eta (Goring's condition, any wave)."""
    D = 0.4
    w = paddle(theory, H_over_D * D, D, t_start=1.0)
    tau = np.linspace(-0.5 * w.duration, 0.5 * w.duration, 2001)[1:-1]  # t_mid + tau - t_mid may round past the end
    X = w.centred(tau)
    eta = w.elevation(w.celerity * tau - X)
    u = w.velocity(w.t_mid + tau)
    np.testing.assert_allclose(u, w.celerity * eta / (D + eta), rtol=0, atol=1e-9 * w.celerity)


def test_third_order_shape():
    """Grimshaw's wave: crest H at xi = 0; F' = f and f' by central differences (1e-8); its celerity within 0.2 %
    of sqrt(g (D + H)) at H/D = 0.2 (the third-order terms are -eps^2/20 - 3 eps^3/70 of 1 + eps)."""
    D, H = 0.4, 0.08
    w = Grimshaw(H, D)
    assert w.elevation(0.0) == pytest.approx(H, rel=1e-14)
    th = np.linspace(-4, 4, 801)
    e = 1e-6
    dF = (w._F(np.tanh(th + e)) - w._F(np.tanh(th - e))) / (2 * e)
    np.testing.assert_allclose(dF, w._f(np.tanh(th)), atol=1e-8)
    df = (w._f(np.tanh(th + e)) - w._f(np.tanh(th - e))) / (2 * e)
    np.testing.assert_allclose(df, w._f_prime(th), atol=1e-8)
    assert w.celerity == pytest.approx(np.sqrt(9.81 * (D + H)), rel=2e-3)


@pytest.mark.parametrize("theory", THEORIES)
@pytest.mark.parametrize("H_over_D", [0.1, 0.5])
def test_stroke_and_rest(theory, H_over_D):
    D = 0.4
    w = paddle(theory, H_over_D * D, D, t_start=1.0)
    # the stroke S is the one that pushes out the wave's volume, D S = int eta dx; over Goring's duration theta
    # ends at 3.8 + O(H/D e^-7.6), so the paddle covers 99.9 % of S, which is also the integral of its velocity
    volume, _ = quad(w.elevation, -40 / w.k, 40 / w.k)  # sech^2(40) ~ 1e-34
    assert D * w.stroke == pytest.approx(volume, rel=1e-9)
    if theory == "goring":  # the first-order wave's volume is 2H/k, k = sqrt(3H / (4 D^3))
        assert volume == pytest.approx(2 * w.H / np.sqrt(3 * w.H / (4 * D**3)), rel=1e-9)
    pushed, _ = quad(lambda t: float(w.velocity(t)), w.t_start, w.t_start + w.duration, limit=200)
    assert pushed == pytest.approx(w.travel, rel=1e-8)
    theta_end = w.theta(0.5 * w.duration)
    assert theta_end == pytest.approx(3.8, abs=1e-3)
    assert w.travel / w.stroke == pytest.approx(np.tanh(3.8), abs=2e-4)  # 99.9 % of S
    if theory == "goring":  # S tanh(theta_end)
        assert w.travel == pytest.approx(w.stroke * np.tanh(theta_end), rel=1e-12)
    assert w.displacement(0.0) == 0.0 and w.velocity(0.5) == 0.0
    assert w.displacement(100.0) == pytest.approx(w.travel)
    # starts and stops with 0.2 % of the peak speed
    peak = w.velocity(w.t_mid)
    assert peak == pytest.approx(w.celerity * (H_over_D) / (1 + H_over_D))
    assert w.velocity(w.t_start + 1e-9) < 3e-3 * peak


def test_goring_stroke_makes_a_lower_wave():
    """Goring's first-order stroke holds less water than the third-order wave of the same H: the wave of its
    volume is 0.8968 H at H/D = 0.2 and 0.9382 H at H/D = 0.1 (to 1e-4, the third-order volume integrated by quad in
    ``test_stroke_and_rest``); the inverse returns a Grimshaw stroke's own H (1e-10)."""
    D = 0.4
    for eps, ratio in [(0.2, 0.8968), (0.1, 0.9382)]:
        H = eps * D
        assert equivalent_height(D * Goring(H, D).stroke, D) / H == pytest.approx(ratio, abs=1e-4)
        assert equivalent_height(D * Grimshaw(H, D).stroke, D) == pytest.approx(H, rel=1e-10)


@pytest.mark.parametrize("theory", THEORIES)
def test_velocity_is_derivative_of_displacement(theory):
    w = paddle(theory, 0.04, 0.4, t_start=0.5)
    t = np.linspace(w.t_start + 0.01, w.t_start + w.duration - 0.01, 500)
    eps = 1e-6
    fd = (w.displacement(t + eps) - w.displacement(t - eps)) / (2 * eps)
    np.testing.assert_allclose(w.velocity(t), fd, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("theory", THEORIES)
@pytest.mark.parametrize("H_over_D", [0.1, 0.65])
def test_acceleration_is_derivative_of_velocity(theory, H_over_D):
    """The analytic du/dt matches a central difference of u (rel. 1e-5) and is zero outside the motion."""
    w = paddle(theory, H_over_D * 0.4, 0.4, t_start=0.5)
    t = np.linspace(w.t_start + 0.01, w.t_start + w.duration - 0.01, 500)
    eps = 1e-6
    fd = (w.velocity(t + eps) - w.velocity(t - eps)) / (2 * eps)
    peak = np.abs(fd).max()
    np.testing.assert_allclose(w.acceleration(t), fd, rtol=1e-5, atol=1e-6 * peak)
    assert w.acceleration(0.2) == 0.0 and w.acceleration(w.t_start + w.duration + 0.1) == 0.0


@pytest.mark.parametrize("theory", THEORIES)
def test_motion_is_displacement_and_velocity(theory):
    """The model's one-solve ``motion(t)`` gives ``displacement`` and ``velocity`` (to 1e-13), before, during and
    after the stroke."""
    w = paddle(theory, 0.04, 0.4, 9.81, t_start=3.0)
    for t in np.linspace(0.0, w.t_start + w.duration + 1.0, 401):
        x, u = w.motion(float(t))
        assert x == pytest.approx(float(w.displacement(t)), abs=1e-13)
        assert u == pytest.approx(float(w.velocity(t)), abs=1e-13)


def test_front_is_where_the_wave_is_one_percent_of_its_height():
    """The front reaches x when the first-order wave there is H sech^2(3) = 0.99 % of H (Goring's shape), 3 / (k C)
    before the crest, and it moves at C."""
    w = Goring(0.04, 0.2, t_start=3.0)
    x_rest, x = 1.0, 2.2
    ahead = w.celerity * (w.crest_time(x, x_rest) - w.front_time(x, x_rest))  # crest-to-front distance (m)
    assert w.elevation(ahead) / w.H == pytest.approx(np.cosh(3.0) ** -2, rel=1e-12)
    assert w.front_time(x + w.celerity, x_rest) - w.front_time(x, x_rest) == pytest.approx(1.0, rel=1e-12)
