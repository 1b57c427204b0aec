"""Richardson extrapolation and the grid convergence index of three resolutions.

The procedure of Celik et al. (2008, J. Fluids Eng. 130, 078001; after Roache 1998)
for spacings dx1 < dx2 < dx3 (finest first) with results phi1, phi2, phi3:

    r21 = dx2/dx1,  r32 = dx3/dx2,  e21 = phi2 - phi1,  e32 = phi3 - phi2,  s = sign(e32/e21),
    p = | ln|e32/e21| + ln((r21^p - s) / (r32^p - s)) | / ln r21      (apparent order),
    phi_ext = (r21^p phi1 - phi2) / (r21^p - 1),
    GCI_fine = 1.25 |(phi1 - phi2)/phi1| / (r21^p - 1).

The extrapolation assumes monotone convergence in the asymptotic range, phi ~ phi_0 + a dx^p;
for oscillating results (s < 0) or equal ones the order is undefined and none is given.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq


@dataclass(frozen=True)
class Extrapolation:
    order: float  # apparent order p
    value: float  # phi extrapolated to dx -> 0
    gci_fine: float  # relative uncertainty band of the finest result (fraction, safety factor 1.25)


def extrapolate(dx, phi) -> Extrapolation | None:
    """Richardson extrapolation of the three finest of ``dx``/``phi`` (any order).

    Fits phi = phi_0 + a dx^p through the three points exactly (p from e32/e21 =
    (dx3^p - dx2^p)/(dx2^p - dx1^p), the fixed point above written as a root); None where the
    results oscillate, are equal, or no order in [0.1, 10] fits (not in the asymptotic range).
    """
    dx, phi = np.asarray(dx, float), np.asarray(phi, float)
    if len(dx) < 3:
        return None
    k = np.argsort(dx)[:3]
    (d1, d2, d3), (f1, f2, f3) = dx[k], phi[k]
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0.0 or e32 / e21 <= 0.0:
        return None

    def misfit(p):
        return (d3**p - d2**p) / (d2**p - d1**p) - e32 / e21

    lo, hi = 0.1, 10.0
    if misfit(lo) * misfit(hi) > 0.0:
        return None
    p = brentq(misfit, lo, hi, xtol=1e-12)
    a = e21 / (d2**p - d1**p)
    r21p = (d2 / d1) ** p
    return Extrapolation(float(p), float(f1 - a * d1**p), float(1.25 * abs(e21 / f1) / (r21p - 1.0)))
