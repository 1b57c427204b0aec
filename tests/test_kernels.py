"""Wendland C2 kernel: normalisation and gradient, against first principles."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from uprush.kernels import boundary_kernel, lattice_gradient, wendland_alpha, wendland_f, wendland_w


@pytest.mark.parametrize("dim", [2, 3])
def test_kernel_integrates_to_one(dim):
    h = 0.013
    alpha = wendland_alpha(dim, h)
    shell = (lambda r: 2 * math.pi * r) if dim == 2 else (lambda r: 4 * math.pi * r * r)
    total, _ = quad(lambda r: wendland_w(r, h, alpha) * shell(r), 0.0, 2 * h)
    assert total == pytest.approx(1.0, rel=1e-9)  # a polynomial on [0, 2h]: quad is exact to round-off


@pytest.mark.parametrize("dim", [2, 3])
def test_kernel_lattice_sum_converges_to_one(dim):
    """The SPH sum of W dx^d over a lattice tends to the integral: within 1e-3 at h = 2.5 dx.

    (At the production h = 1.3 dx it is 1.0105 in 2-D and 1.0095 in 3-D: the known
    discretisation error of the summation, not of the kernel.)"""
    dx = 0.02
    h = 2.5 * dx
    alpha = wendland_alpha(dim, h)
    k = np.arange(-6, 7) * dx
    grids = np.meshgrid(*([k] * dim), indexing="ij")
    r = np.sqrt(sum(g**2 for g in grids)).ravel()
    total = sum(wendland_w(ri, h, alpha) for ri in r) * dx**dim
    assert total == pytest.approx(1.0, rel=1e-3)


def test_paper_constant_is_wrong():
    """Eq. 13's 15/(16 pi h^3) does not normalise the 3-D kernel: it integrates to 15/21."""
    h = 1.0
    total, _ = quad(lambda r: wendland_w(r, h, 15 / (16 * math.pi)) * 4 * math.pi * r * r, 0, 2)
    assert total == pytest.approx(15 / 21, rel=1e-9)


@pytest.mark.parametrize("dim", [2, 3])
def test_gradient_matches_finite_differences(dim):
    h = 0.026
    alpha = wendland_alpha(dim, h)
    rng = np.random.default_rng(1)
    for _ in range(50):
        v = rng.uniform(-2 * h, 2 * h, 3)
        if dim == 2:
            v[1] = 0.0
        r = np.linalg.norm(v)
        if r < 1e-3 * h or r > 1.95 * h:
            continue
        grad = wendland_f(r, h, alpha) * v
        eps = 1e-7 * h
        for a in range(3):
            e = np.zeros(3)
            e[a] = eps
            fd = (wendland_w(np.linalg.norm(v + e), h, alpha) - wendland_w(np.linalg.norm(v - e), h, alpha)) / (2 * eps)
            assert grad[a] == pytest.approx(fd, rel=1e-5, abs=1e-6 * alpha / h)


def test_kernel_vanishes_at_support():
    assert wendland_w(2.0, 1.0, 1.0) == 0.0
    assert wendland_f(2.0, 1.0, 1.0) == 0.0
    assert boundary_kernel(0.0, 1.0) == pytest.approx(1.77)
    assert boundary_kernel(2.0, 1.0) == 0.0


LATTICE_GRADIENT = {(2, 1.3): 0.9739, (3, 1.3): 0.9789, (2, 1.5): 0.9974, (3, 1.5): 1.0006}  # the docstring's


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("h_factor", [1.3, 1.5])
def test_lattice_gradient_of_a_linear_field(dim, h_factor):
    """sum_j dx^d (x_j - x_i) dW_ij/dx_i over a square lattice, the SPH derivative of f = x, is 1 in the
    continuum.  At the production h = 1.3 dx it is 2.6 % (2-D) and 2.1 % (3-D) short, so a settled column
    needs a pressure gradient that much steeper than rho0 g (README, still water); at h = 1.5 dx within 0.3 %
    (0.9739, 0.9789; 0.9974, 1.0006)."""
    total = lattice_gradient(dim, h_factor)
    assert total == pytest.approx(LATTICE_GRADIENT[dim, h_factor], abs=5e-5)
