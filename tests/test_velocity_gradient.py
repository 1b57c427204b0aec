"""The SPH velocity gradient (``velocity_gradient``): exact for a linear field on the particle lattice with the
lattice-normalised kernel gradient, the curl of a rigid rotation is twice its angular speed, and the 2-D build (the y
terms folded away) gives what the general build gives."""

import numpy as np
import pytest

from conftest import lattice, sorted_list

from uprush import params as P
from uprush.kernels import lattice_gradient, wendland_alpha
from uprush.velocity_gradient import build_velocity_gradient, vorticity_magnitude

DX, RHO0, H_FACTOR = 0.02, 1000.0, 1.3


def _gradient(pos, vel, dim: int, build_dim: int):
    """grad[i, a, b] = d u_a / d x_b of every particle, the kernel gradient normalised on the lattice."""
    h = H_FACTOR * DX
    order, lst = sorted_list(pos, dim, h)
    pos, vel = pos[order], vel[order]
    alpha = wendland_alpha(dim, h)
    prm = P.pack(h=h, alpha=alpha, grad_alpha=alpha / lattice_gradient(dim, H_FACTOR), mass=RHO0 * DX**dim, rho0=RHO0)
    grad = np.zeros((len(pos), 3, 3))
    build_velocity_gradient(build_dim)(pos, vel, np.full(len(pos), DX**dim), *lst.rows, prm, grad)
    return pos, grad


@pytest.mark.parametrize("dim", [2, 3])
def test_linear_field_is_exact_on_the_lattice(dim):
    """u = A x: the particle at the centre of the lattice reads grad u = A to round-off (1e-9 of |A|)."""
    rng = np.random.default_rng(3)
    A = rng.normal(0.0, 2.0, (3, 3))
    if dim == 2:
        A[1, :] = A[:, 1] = 0.0
    pos = lattice(dim, 11, DX)
    pos, grad = _gradient(pos, pos @ A.T, dim, dim)
    centre = np.argmin(((pos - pos.mean(axis=0)) ** 2).sum(axis=1))
    np.testing.assert_allclose(grad[centre], A, rtol=0.0, atol=1e-9 * np.abs(A).max())


@pytest.mark.parametrize("dim", [2, 3])
def test_vorticity_of_a_rigid_rotation_is_twice_its_angular_speed(dim):
    """u = Omega e_y x r (about the y axis, in the x-z plane): |curl u| = 2 Omega (1e-9 relative)."""
    omega = 1.7
    pos = lattice(dim, 11, DX)
    vel = np.zeros_like(pos)
    vel[:, 0] = omega * pos[:, 2]
    vel[:, 2] = -omega * pos[:, 0]
    pos, grad = _gradient(pos, vel, dim, dim)
    centre = np.argmin(((pos - pos.mean(axis=0)) ** 2).sum(axis=1))
    assert vorticity_magnitude(grad[centre:centre + 1])[0] == pytest.approx(2.0 * omega, rel=1e-9)


def test_plane_build_equals_the_general_build():
    """On jittered 2-D particles with random velocities the 2-D build's gradient is the general build's (1e-12)."""
    rng = np.random.default_rng(5)
    pos = lattice(2, 15, DX) + rng.uniform(-0.2, 0.2, (225, 3)) * DX * np.array([1.0, 0.0, 1.0])
    vel = rng.normal(0.0, 0.5, pos.shape) * np.array([1.0, 0.0, 1.0])
    _, plane = _gradient(pos, vel, 2, 2)
    _, general = _gradient(pos, vel, 2, 3)
    np.testing.assert_allclose(plane, general, rtol=0.0, atol=1e-12 * np.abs(general).max())
    assert np.abs(general).max() > 1.0  # a real gradient, not zeros
