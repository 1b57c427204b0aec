"""Wendland C2 smoothing kernel (Wendland 1995) in 2-D and 3-D.

    W(q, h) = alpha_d (1 - q/2)^4 (2q + 1),   q = r/h < 2,

with the normalisation that makes the kernel integrate to one:

    alpha_2 = 7 / (4 pi h^2),     alpha_3 = 21 / (16 pi h^3).

Shadloo et al. (Eq. 13) print alpha_3 = 15/(16 pi h^3), which does not integrate
to one; we use the correct 21/(16 pi h^3) (Dehnen & Aly 2012, Table 1).

Gradient: dW/dq = -5 alpha q (1 - q/2)^3, so

    grad_i W_ij = F(r) r_ij,   F(r) = -5 alpha (1 - q/2)^3 / h^2,

which is smooth at r = 0; the force loops use F directly.
"""

import math

import numba as nb


def wendland_alpha(dim: int, h: float) -> float:
    """Normalisation constant alpha_d of the Wendland C2 kernel."""
    if dim == 2:
        return 7.0 / (4.0 * math.pi * h * h)
    if dim == 3:
        return 21.0 / (16.0 * math.pi * h**3)
    raise ValueError(f"dim must be 2 or 3, got {dim}")


@nb.njit(inline="always", cache=True)
def wendland_w(r, h, alpha):
    """W(r, h) of the Wendland C2 kernel; zero for r >= 2h."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return alpha * t * t * t * t * (2.0 * q + 1.0)


@nb.njit(inline="always", cache=True)
def wendland_f(r, h, alpha):
    """F(r) with grad_i W_ij = F(r) (r_i - r_j); zero for r >= 2h."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return -5.0 * alpha * t * t * t / (h * h)


@nb.njit(inline="always", cache=True)
def boundary_kernel(r, h):
    """Monaghan & Kajtar (2009, Sec. 4) boundary function, 1.77 at r = 0.

        W_b(q) = (1.77/32) (1 + 5q/2 + 2q^2) (2 - q)^5,  q = r/h < 2.
    """
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 2.0 - q
    return (1.77 / 32.0) * (1.0 + 2.5 * q + 2.0 * q * q) * t * t * t * t * t
