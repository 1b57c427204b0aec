"""Viscous pair terms of the momentum equation, one function per model.

Every function has the same signature so that the force loop can be compiled with
any of them (see ``forces.build_rates``):

    term(i, j, dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_j, m_j, tau, prm) -> (ax, ay, az)

with r_ij = (dx, dy, dz) = r_i - r_j, v_ij = (dvx, dvy, dvz) = v_i - v_j and
grad_i W_ij = F r_ij.  ``tau`` holds tau/rho^2 per particle (SPS only).

Each term is a coefficient even in the pair (built from F, r_ij^2, v_ij . r_ij, rho_i + rho_j,
tau_i + tau_j) times r_ij or v_ij, so between two particles of one mass it is odd in the pair:
term(j, i) = -term(i, j), Newton's third law.  The fluid rate loop evaluates a pair once and gives j
minus i's term (``forces``; test ``test_viscous_terms_are_odd_in_the_pair``): a new term must keep that.
"""

import numba as nb
import numpy as np

from . import params as P


@nb.njit(inline="always", cache=True)
def monaghan_pi(dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_j, m_j, alpha, prm):
    """Monaghan (1992) artificial viscosity of coefficient alpha, active for approaching pairs.

        Pi_ij = -alpha c0 mu_ij / rho_bar,  mu_ij = h v_ij.r_ij / (r_ij^2 + 0.01 h^2),
        dv_i/dt -= m_j Pi_ij grad_i W_ij.
    """
    vr = dvx * dx + dvy * dy + dvz * dz
    if vr >= 0.0:
        return 0.0, 0.0, 0.0
    h = prm[P.H]
    mu = h * vr / (r2 + 0.01 * h * h)
    pi_ij = -alpha * prm[P.C0] * mu / (0.5 * (rho_i + rho_j))
    s = -m_j * pi_ij * F
    return s * dx, s * dy, s * dz


@nb.njit(inline="always", cache=True)
def artificial(i, j, dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_j, m_j, tau, prm):
    """Monaghan (1992) artificial viscosity with the case's coefficient (``physics.alpha``)."""
    return monaghan_pi(dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_j, m_j, prm[P.ALPHA_AV], prm)


@nb.njit(inline="always", cache=True)
def laminar(i, j, dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_j, m_j, tau, prm):
    """Laminar viscosity, Lo & Shao (2002) form (Shadloo et al. Eq. 12).

        nu lap(v)_i = sum_j m_j 4 nu / (rho_i + rho_j) (r_ij . grad_i W_ij) / (r_ij^2 + eta^2) v_ij,
        eta^2 = 0.01 h^2.
    """
    h = prm[P.H]
    s = m_j * 4.0 * prm[P.NU] / (rho_i + rho_j) * F * r2 / (r2 + 0.01 * h * h)
    return s * dvx, s * dvy, s * dvz


@nb.njit(inline="always", cache=True)
def sps(i, j, dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_j, m_j, tau, prm):
    """Laminar term plus the divergence of the SPS stress (Dalrymple & Rogers 2006, Eq. 15 of Shadloo et al.).

        dv_i/dt += sum_j m_j (tau_i / rho_i^2 + tau_j / rho_j^2) . grad_i W_ij,

    with ``tau`` holding tau/rho^2 in the order xx, yy, zz, xy, xz, yz.
    """
    ax, ay, az = laminar(i, j, dx, dy, dz, r2, F, dvx, dvy, dvz, rho_i, rho_j, m_j, tau, prm)
    sxx = tau[i, 0] + tau[j, 0]
    syy = tau[i, 1] + tau[j, 1]
    szz = tau[i, 2] + tau[j, 2]
    sxy = tau[i, 3] + tau[j, 3]
    sxz = tau[i, 4] + tau[j, 4]
    syz = tau[i, 5] + tau[j, 5]
    s = m_j * F
    return (
        ax + s * (sxx * dx + sxy * dy + sxz * dz),
        ay + s * (sxy * dx + syy * dy + syz * dz),
        az + s * (sxz * dx + syz * dy + szz * dz),
    )


@nb.njit(cache=True, parallel=True)
def sps_stress(grad, rho, prm, tau):
    """Smagorinsky SPS stress from the velocity gradient, stored as tau/rho^2 (what the pair term needs).

        S = (G + G^T)/2,  |S| = sqrt(2 S:S),  nu_t = (Cs dx)^2 |S|,
        tau/rho = 2 nu_t (S - tr(S) I / 3) - (2/3) C_I dx^2 |S|^2 I.

    Shadloo et al. Eq. 5 prints the isotropic part as (2/3) C_I dx^2 I, without
    |S|^2; we use the Yoshizawa form of Dalrymple & Rogers (2006), which has the
    dimensions of a stress (per unit density).  ``grad[i, a, b] = d u_a / d x_b``.
    Returns max nu_t.
    """
    cs2 = prm[P.CS_DX2]
    ci2 = prm[P.CI_DX2]
    numax = np.zeros(grad.shape[0])
    for i in nb.prange(grad.shape[0]):
        sxx = grad[i, 0, 0]
        syy = grad[i, 1, 1]
        szz = grad[i, 2, 2]
        sxy = 0.5 * (grad[i, 0, 1] + grad[i, 1, 0])
        sxz = 0.5 * (grad[i, 0, 2] + grad[i, 2, 0])
        syz = 0.5 * (grad[i, 1, 2] + grad[i, 2, 1])
        ss = sxx * sxx + syy * syy + szz * szz + 2.0 * (sxy * sxy + sxz * sxz + syz * syz)
        smag2 = 2.0 * ss
        nut = cs2 * np.sqrt(smag2)
        tr3 = (sxx + syy + szz) / 3.0
        iso = (2.0 / 3.0) * ci2 * smag2
        ri = 1.0 / rho[i]
        tau[i, 0] = (2.0 * nut * (sxx - tr3) - iso) * ri
        tau[i, 1] = (2.0 * nut * (syy - tr3) - iso) * ri
        tau[i, 2] = (2.0 * nut * (szz - tr3) - iso) * ri
        tau[i, 3] = 2.0 * nut * sxy * ri
        tau[i, 4] = 2.0 * nut * sxz * ri
        tau[i, 5] = 2.0 * nut * syz * ri
        numax[i] = nut
    return numax.max() if grad.shape[0] else 0.0
