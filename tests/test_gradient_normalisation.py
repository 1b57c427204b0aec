"""The lattice-normalised kernel gradient (``physics.gradient_normalisation``): on the particle lattice the rate
loop's pressure term gives -grad(p)/rho exactly for a linear pressure, where the plain gradient gives f times it."""

import numpy as np
import pytest

from conftest import lattice, sorted_pairs

from uprush import case
from uprush import params as P
from uprush.forces import build_rates
from uprush.kernels import lattice_gradient, wendland_alpha
from uprush.model import Model

DX, RHO0, G = 0.02, 1000.0, 5.0e3  # G: dp/dz (Pa/m)


def _pressure_acceleration(dim: int, grad_alpha_over_alpha: float) -> float:
    """a_z of the particle at the centre of a lattice (still, density rho0, p = 1e4 Pa + G z), laminar viscosity
    with nu = 0, no gravity and no walls."""
    h = 1.3 * DX
    pos, upper = sorted_pairs(lattice(dim, 11, DX), dim, h)
    m = len(pos)
    alpha = wendland_alpha(dim, h)
    prm = P.pack(h=h, alpha=alpha, grad_alpha=alpha * grad_alpha_over_alpha, mass=RHO0 * DX**dim, rho0=RHO0)
    pr = (1.0e4 + G * pos[:, 2]) / RHO0**2
    drho, acc, nnb = np.zeros(m), np.zeros((m, 3)), np.zeros(m, dtype=np.int64)
    no_walls = (np.zeros(m, dtype=np.int64), np.zeros(m, dtype=np.int64), np.zeros(1, dtype=np.int32))
    build_rates("laminar", None)(
        pos, np.zeros((m, 3)), np.full(m, RHO0), pr, np.zeros((m, 6)), *upper,
        np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1), np.zeros(1), *no_walls,
        prm, np.empty((1, m, 5)), drho, acc, nnb,
    )
    centre = np.argmin(((pos - pos.mean(axis=0)) ** 2).sum(axis=1))
    return float(acc[centre, 2])


@pytest.mark.parametrize("dim", [2, 3])
def test_normalised_gradient_is_exact_on_the_lattice(dim):
    """-G / rho0 to 1e-10 with the gradient divided by f; f (0.9739 in 2-D, 0.9789 in 3-D) times it without."""
    f = lattice_gradient(dim, 1.3)
    exact = -G / RHO0
    assert _pressure_acceleration(dim, 1.0 / f) == pytest.approx(exact, rel=1e-10)
    assert _pressure_acceleration(dim, 1.0) == pytest.approx(f * exact, rel=1e-10)


@pytest.mark.parametrize("dim", [2, 3])
def test_model_divides_the_gradient_by_the_lattice_sum(dim):
    """The default case divides by f of its dimension and h; ``"none"`` leaves the plain gradient."""
    c = case.apply_overrides(case.load("demo"), [f"dim={dim}", "tank.width=0.08"])
    f = lattice_gradient(dim, c.particles.h_factor)
    normalised = Model(c)
    assert normalised.prm[P.GRAD_ALPHA] == pytest.approx(normalised.prm[P.ALPHA] / f, rel=1e-14)
    plain = Model(case.apply_overrides(c, ["physics.gradient_normalisation=none"]))
    assert plain.prm[P.GRAD_ALPHA] == plain.prm[P.ALPHA]
