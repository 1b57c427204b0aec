"""Richardson extrapolation recovers the order and limit of a known power law."""

import pytest

from uprush.richardson import extrapolate


@pytest.mark.parametrize("order", [1.0, 1.5, 2.0])
def test_recovers_a_power_law(order):
    """phi = 0.264 - 3 dx^p on the paper's Table 1 spacings (non-uniform refinement): p and phi_0 exact."""
    dx = [0.03, 0.025, 0.02, 0.015, 0.01]
    phi = [0.264 - 3.0 * d**order for d in dx]
    e = extrapolate(dx, phi)
    assert e.order == pytest.approx(order, rel=1e-8)
    assert e.value == pytest.approx(0.264, rel=1e-8)
    # GCI: 1.25 |phi1 - phi2| / |phi1| / (r^p - 1) with r = 1.5, Celik et al. (2008) Eq. 7
    phi1, phi2 = phi[-1], phi[-2]
    assert e.gci_fine == pytest.approx(1.25 * abs(phi2 - phi1) / phi1 / (1.5**order - 1.0), rel=1e-8)


def test_oscillating_results_have_no_extrapolation():
    assert extrapolate([0.02, 0.015, 0.01], [0.196, 0.204, 0.199]) is None
    assert extrapolate([0.02, 0.01], [0.2, 0.21]) is None
