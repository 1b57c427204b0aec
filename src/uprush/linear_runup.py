"""Maximum run-up of a solitary wave on the canonical beach from linear long-wave theory (Synolakis 1987).

The canonical beach is a plane slope of angle beta joined at its toe to water of constant depth d.  In
units of d and sqrt(d/g) the still water is h = x / X0 on 0 <= x <= X0 = cot(beta) (x from the still
shoreline, seaward) and h = 1 beyond.  The linear shallow-water equation eta_tt = (h eta_x)_x has, for
the time-harmonic wave e^(-i k t), the bounded solution J0(2k sqrt(X0 x)) on the slope and an incident
e^(-i k x) plus a reflected e^(i k x) wave over the constant depth.  Matching eta and its flux at the toe
gives the shoreline elevation, i.e. the run-up, of the incident wave eta_I(x, t) = int Phi(k) e^(-ik(x+t)) dk
(Synolakis 1987, J. Fluid Mech. 185, 523-545, section 2):

    R(t) = 2 int Phi(k) e^(-ik(X0 + t)) / (J0(2k X0) - i J1(2k X0)) dk,

and for the solitary wave eta_I(x, 0) = H sech^2(gamma x), gamma = sqrt(3H/4), its Fourier
transform Phi(k) = H k / (2 gamma^2 sinh(pi k / (2 gamma))).  The maximum over t is the maximum run-up
(long waves without dispersion; H is the incident wave's height at the toe, without its reflection).  On a plane
beach without a toe (the long-beach regime) Synolakis showed with the Carrier-Greenspan transformation that the
nonlinear shallow-water equations give the same maximum for a wave that does not break; with the toe of a steep
beach (gamma X0 of order 1) that equality is an assumption, not a theorem.
For a long beach (gamma X0 >> 1) the Bessel functions' asymptotic forms reduce it to the run-up law
R/d = 2.831 sqrt(cot beta) (H/d)^(5/4) (Eq. 18 of Shadloo et al.); on steep beaches the exact integral lies
above the law (11 % above it on 30 deg at H/d = 0.2) and tends to the standing wave's 2H of a vertical wall
(X0 -> 0).
"""

from functools import lru_cache
from math import ceil

import numpy as np
from scipy.optimize import minimize_scalar
from scipy.special import j0, j1

_K_MAX = 40.0       # k up to 40 gamma: Phi(k) / Phi(0) < 1e-25 there
_PER_SCALE = 25     # wavenumber points per 1 / max(1 / gamma, X0), the integrand's finest scale
_MAX_CELLS = 2_000_000  # (t, k) products evaluated at once: three real arrays of 16 MB
_T_STEP = 0.25      # coarse scan of t in steps of 0.25 / gamma (the crest passes in ~4 / gamma), then maximised


def _shoreline(H_over_d: float, cot_beta: float, per_scale: int):
    """R(t) as a function of t (Simpson's rule over the integrand's wavenumbers), gamma and the number of
    wavenumbers."""
    gamma = np.sqrt(0.75 * H_over_d)
    dk = min(gamma, 1.0 / max(cot_beta, 1e-12)) / per_scale
    n = int(np.ceil(_K_MAX * gamma / dk)) // 2 * 2 + 1
    k = np.linspace(0.0, _K_MAX * gamma, n)
    w = np.full(n, 2.0)
    w[1::2] = 4.0
    w[0] = w[-1] = 1.0
    w *= (k[1] - k[0]) / 3.0
    x = np.pi * k / (2.0 * gamma)
    phi = np.empty(n)
    phi[0] = H_over_d / (np.pi * gamma)  # the limit k -> 0 of H k / (2 gamma^2 sinh(pi k / 2 gamma))
    phi[1:] = H_over_d * k[1:] / (2.0 * gamma**2 * np.sinh(x[1:]))
    f = w * phi * np.exp(-1j * k * cot_beta) / (j0(2.0 * k * cot_beta) - 1j * j1(2.0 * k * cot_beta))

    def runup(t):
        """R(t): the real integrand over k >= 0 twice (Phi(-k) and the transfer function are conjugates);
        Re(e^(-ikt) f) = cos(kt) Re f + sin(kt) Im f."""
        kt = np.outer(np.atleast_1d(t), k)
        return 4.0 * (np.cos(kt) @ f.real + np.sin(kt) @ f.imag)

    return runup, gamma, n


@lru_cache(maxsize=4096)
def linear_runup(H_over_d: float, beta_deg: float, per_scale: int = _PER_SCALE) -> float:
    """Maximum run-up R/d of a solitary wave of height H/d on a plane beach of angle beta_deg (0 < beta <= 90)
    joined to constant depth d: the maximum over time of Synolakis's exact linear shoreline elevation."""
    if not 0.0 < H_over_d < 1.0:
        raise ValueError(f"H_over_d = {H_over_d}: allowed 0 < H/d < 1")
    if not 0.0 < beta_deg <= 90.0:
        raise ValueError(f"beta_deg = {beta_deg}: allowed 0 < beta <= 90")
    cot_beta = 1.0 / np.tan(np.radians(beta_deg)) if beta_deg < 90.0 else 0.0
    runup, gamma, n = _shoreline(H_over_d, cot_beta, per_scale)
    # the crest reaches the toe at t = -X0 and the shoreline a travel time 2 X0 later: scan generously around it
    t = np.arange(-cot_beta - 12.0 / gamma, 3.0 * cot_beta + 12.0 / gamma, _T_STEP / gamma)
    per_chunk = max(1, _MAX_CELLS // n)
    r = np.concatenate([runup(chunk) for chunk in np.array_split(t, ceil(t.size / per_chunk))])
    i = int(np.argmax(r))
    best = minimize_scalar(lambda s: -runup(s)[0], bounds=(t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]),
                           method="bounded", options={"xatol": 1e-6 / gamma})
    return float(max(-best.fun, r[i]))
