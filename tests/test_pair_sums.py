"""The symmetric rate loop (each pair once, added to both particles) gives the sums of Eqs. 14 and 15 as a dense
evaluation over all pairs does, for any number of chunks (threads), to round-off."""

import numpy as np
import pytest

from conftest import sorted_pairs

from uprush import pair_sums
from uprush import params as P
from uprush.density_diffusion import tait_root_minus_one
from uprush.forces import VISCOSITY, build_rates
from uprush.kernels import wendland_alpha, wendland_f

DX, H = 0.02, 0.026
M, NU, GZ = 1000.0 * DX**3, 1e-3, -9.81
C0, DELTA = 20.0, 0.1
B = 1000.0 * C0**2 / 7.0


def _cloud(dim):
    """A jittered lattice with a smooth velocity field, densities near rho0, p/rho^2 and a random SPS stress."""
    rng = np.random.default_rng(3)
    n = 12
    axes = [np.arange(n) * DX, [0.0] if dim == 2 else np.arange(6) * DX, np.arange(n) * DX]
    pos = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    pos += 0.2 * DX * rng.uniform(-1, 1, pos.shape) * ([1, 0, 1] if dim == 2 else 1)
    pos, upper = sorted_pairs(pos, dim, H)
    vel = np.sin(7.0 * pos + 1.0) * [0.3, 0.2 if dim == 3 else 0.0, 0.1]
    rho = 1000.0 * (1.0 + 0.01 * rng.standard_normal(len(pos)))
    pr = 1e4 * rng.uniform(0.5, 1.5, len(pos)) / rho**2
    tau = 1e-6 * rng.standard_normal((len(pos), 6))
    prm = P.pack(h=H, alpha=wendland_alpha(dim, H), mass=M, wall_mass=M, nu=NU, gz=GZ, c0=C0, rho0=1000.0,
                 delta=DELTA, tait_b=B)
    return pos, vel, rho, pr, tau, upper, prm


def _pairs(pos, prm):
    """r_ij = r_i - r_j, r_ij^2 and F (grad_i W_ij = F r_ij) of every pair closer than 2h (F = 0 elsewhere)."""
    r = pos[:, None, :] - pos[None, :, :]
    r2 = (r * r).sum(axis=-1)
    q = np.sqrt(r2) / H
    F = np.where((q < 2.0) & (r2 > 0), -5.0 * prm[P.ALPHA] * (1.0 - 0.5 * np.minimum(q, 2.0)) ** 3 / H**2, 0.0)
    return r, r2, F


@pytest.fixture(scope="module")
def rates_of():
    """The SPS rate loop with and without density diffusion, compiled with blocks of 16 particles (``BLOCK`` is
    read when the loop compiles, on its first call: made here on the test cloud)."""
    loops = {}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(pair_sums, "BLOCK", 16)
        for diffusion in (None, "fourtakas"):
            loops[diffusion] = build_rates.__wrapped__("sps", diffusion)
            _rates(loops[diffusion], _cloud(3), 1)
    return loops


def _rates(rates, cloud, chunks):
    """drho, acc and nnb of the cloud, without walls, from ``chunks`` chunks."""
    pos, vel, rho, pr, tau, upper, prm = cloud
    n = len(pos)
    drho, acc, nnb = np.zeros(n), np.zeros((n, 3)), np.zeros(n, dtype=np.int64)
    no_walls = (np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64), np.zeros(1, dtype=np.int32))
    rates(pos, vel, rho, pr, tau, *upper, np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1), np.zeros(1),
          *no_walls, prm, np.empty((chunks, n, 5)), drho, acc, nnb)
    return drho, acc, nnb


@pytest.mark.parametrize("diffusion", [None, "fourtakas"])
@pytest.mark.parametrize("chunks", [1, 2, 3])
@pytest.mark.parametrize("dim", [2, 3])
def test_rates_equal_the_dense_sums(dim, chunks, diffusion, rates_of):
    """Continuity (Eq. 14, with or without the Fourtakas density diffusion) and momentum (Eq. 15: pressure, laminar
    viscosity and the SPS stress divergence).  Blocks of 16 particles, so that every chunk holds several."""
    cloud = _cloud(dim)
    drho, acc, nnb = _rates(rates_of[diffusion], cloud, chunks)
    pos, vel, rho, pr, tau, _, prm = cloud
    n = len(pos)

    r, r2, F = _pairs(pos, prm)
    v = vel[:, None, :] - vel[None, :, :]
    T = tau[:, [0, 3, 4, 3, 1, 5, 4, 5, 2]].reshape(n, 3, 3)
    lam = M * 4.0 * NU / (rho[:, None] + rho[None, :]) * F * r2 / (r2 + 0.01 * H * H)
    want_acc = (-M * ((pr[:, None] + pr[None, :]) * F)[..., None] * r).sum(axis=1) + (lam[..., None] * v).sum(axis=1)
    want_acc += M * np.einsum("ij,ijab,ijb->ia", F, T[:, None] + T[None, :], r)
    want_acc[:, 2] += GZ
    want_drho = M * (F * (v * r).sum(axis=-1)).sum(axis=1)
    if diffusion:  # delta h c0 sum_j V_j 2 [rho_ij - rho^H_ij] F r_ij^2 / (r_ij^2 + eta^2), rho^H from the Tait series
        dyn = rho[:, None] - rho[None, :] + 1000.0 * tait_root_minus_one(-1000.0 * GZ * r[..., 2] / B)
        want_drho += DELTA * H * C0 * ((M / rho)[None, :] * 2.0 * dyn * F * r2 / (r2 + 0.01 * H * H)).sum(axis=1)

    assert np.array_equal(nnb, (F != 0).sum(axis=1))
    np.testing.assert_allclose(drho, want_drho, rtol=0, atol=1e-12 * np.abs(want_drho).max())
    np.testing.assert_allclose(acc, want_acc, rtol=0, atol=1e-12 * np.abs(want_acc).max())


@pytest.mark.parametrize("diffusion", [None, "fourtakas"])
@pytest.mark.parametrize("dim", [2, 3])
def test_internal_forces_cancel(dim, diffusion, rates_of):
    """Newton's third law: the pressure, viscous and SPS-stress forces of a pair are equal and opposite, so
    without walls the momentum changes by gravity alone, sum_i m (a_i - g) = 0 (to round-off: 1e-12 of
    sum_i m |a_i - g|; a term added to one particle of a pair only would leave O(1) of it)."""
    _, acc, _ = _rates(rates_of[diffusion], _cloud(dim), 2)
    internal = acc - [0.0, 0.0, GZ]
    assert np.abs(internal.sum(axis=0)).max() < 1e-12 * np.abs(internal).sum()


@pytest.mark.parametrize("model", ["artificial", "laminar", "sps"])
def test_viscous_terms_are_odd_in_the_pair(model):
    """term(j, i) = -term(i, j) for two particles of one mass (the rate loop gives j minus i's term), to 1e-15 of
    the term, for approaching pairs (where the artificial viscosity acts), receding ones and random stresses."""
    term = VISCOSITY[model]
    rng = np.random.default_rng(7)
    prm = P.pack(h=H, alpha=wendland_alpha(3, H), mass=M, wall_mass=M, nu=NU, gz=GZ, c0=C0, rho0=1000.0,
                 alpha_av=0.05, delta=DELTA, tait_b=B)
    tau = 1e-6 * rng.standard_normal((2, 6))
    for _ in range(50):
        r = rng.standard_normal(3)
        r *= rng.uniform(0.1, 1.9) * H / np.sqrt(r @ r)  # inside the support 2h
        v = rng.uniform(-0.5, 0.5, 3)
        r2 = float(r @ r)
        F = wendland_f(np.sqrt(r2), H, prm[P.ALPHA])
        rho_i, rho_j = 1000.0 * (1.0 + 0.01 * rng.standard_normal(2))
        a_ij = np.array(term(0, 1, *r, r2, F, *v, rho_i, rho_j, M, tau, prm))
        a_ji = np.array(term(1, 0, *-r, r2, F, *-v, rho_j, rho_i, M, tau, prm))
        assert np.abs(a_ij).max() > 0 or (model == "artificial" and r @ v >= 0)
        np.testing.assert_allclose(a_ji, -a_ij, rtol=0, atol=1e-15 * np.abs(a_ij).max())
