"""Tait equation of state for weakly compressible SPH (Monaghan 1994; Batchelor 1967).

    p = B ((rho / rho0)^gamma - 1),   B = rho0 c0^2 / gamma,   gamma = 7.

c0 is a numerical sound speed, about ten times the largest flow speed, so that
density varies by about 1 % (Monaghan 1994).
"""

import numpy as np

GAMMA = 7.0


def tait_b(rho0: float, c0: float) -> float:
    """Stiffness B = rho0 c0^2 / gamma."""
    return rho0 * c0 * c0 / GAMMA


def pressure(rho, rho0: float, b: float):
    """Tait pressure p(rho)."""
    return b * ((rho / rho0) ** GAMMA - 1.0)


def density(p, rho0: float, b: float):
    """Inverse of the Tait law: rho(p) = rho0 (1 + p/B)^(1/gamma)."""
    return rho0 * (1.0 + np.asarray(p) / b) ** (1.0 / GAMMA)
