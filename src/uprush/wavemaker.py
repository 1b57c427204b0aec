"""Piston wavemaker on Goring's (1978) solitary-wave trajectory (Shadloo et al. Eqs. 16-17).

The target wave is eta = H sech^2[k (C t - x)], k = sqrt(3H / (4 D^3)), C = sqrt(g (D + H)).
Eq. 17 gives the paddle displacement X(tau) implicitly,

    X = (H / (k D)) tanh(theta),   theta = k (C tau - X),

i.e. theta + (H/D) tanh(theta) = k C tau, solved here by Newton's method (the
left side is monotone, so it converges from theta = k C tau).  The full stroke
is S = 2H/(kD).  Following Goring, the motion lasts T = 2 (3.8 + H/D) / (k C),
so theta runs from -3.8 to 3.8: the paddle starts and stops with a speed of
sech^2(3.8) ~ 0.2 % of its peak, covers tanh(3.8) = 99.9 % of S, and is held at
rest outside [t_start, t_start + T].  Its velocity is dX/dtau = C (H/D) sech^2 /
(1 + (H/D) sech^2), Goring's u = C eta / (D + eta).
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

THETA_END = 3.8


@dataclass(frozen=True)
class Goring:
    """Piston trajectory for a solitary wave of height ``H`` in depth ``D``, starting at ``t_start``."""

    H: float
    D: float
    g: float = 9.81
    t_start: float = 0.0

    @property
    def k(self) -> float:
        return np.sqrt(3.0 * self.H / (4.0 * self.D**3))

    @property
    def celerity(self) -> float:
        return np.sqrt(self.g * (self.D + self.H))

    @property
    def stroke(self) -> float:
        """Full stroke S = 2H/(kD) of the infinite trajectory."""
        return 2.0 * self.H / (self.k * self.D)

    @property
    def duration(self) -> float:
        """Goring's duration T = 2 (3.8 + H/D) / (k C)."""
        return 2.0 * (THETA_END + self.H / self.D) / (self.k * self.celerity)

    @property
    def t_mid(self) -> float:
        """Time of peak paddle speed, when the crest leaves the paddle."""
        return self.t_start + 0.5 * self.duration

    def theta(self, tau):
        """Solve theta + (H/D) tanh(theta) = k C tau (Newton, to machine precision)."""
        eps = self.H / self.D
        rhs = self.k * self.celerity * np.asarray(tau, dtype=float)
        th = rhs.copy()
        for _ in range(60):
            t = np.tanh(th)
            step = (th + eps * t - rhs) / (1.0 + eps * (1.0 - t * t))
            th = th - step
            if np.all(np.abs(step) < 1e-15 * (1.0 + np.abs(th))):
                break
        return th

    def _x(self, theta):
        """X = (S/2) tanh(theta), Eq. 17's displacement for a solved theta."""
        return 0.5 * self.stroke * np.tanh(theta)

    def centred(self, tau):
        """X(tau) of Eq. 17 (zero at tau = 0)."""
        return self._x(self.theta(tau))

    @cached_property
    def _x_start(self) -> float:
        """X at the start of the motion, tau = -T/2."""
        return float(self.centred(-0.5 * self.duration))

    def displacement(self, t):
        """Paddle displacement from its rest position at time t (0 before the start)."""
        tau = np.clip(np.asarray(t, dtype=float) - self.t_mid, -0.5 * self.duration, 0.5 * self.duration)
        return self.centred(tau) - self._x_start

    def _speed(self, theta):
        """dX/dtau = C (H/D) sech^2(theta) / (1 + (H/D) sech^2(theta))."""
        s = 1.0 / np.cosh(theta) ** 2
        eps = self.H / self.D
        return self.celerity * eps * s / (1.0 + eps * s)

    def velocity(self, t):
        """Paddle velocity at time t (0 outside the motion)."""
        tau = np.asarray(t, dtype=float) - self.t_mid
        return np.where(np.abs(tau) <= 0.5 * self.duration, self._speed(self.theta(tau)), 0.0)

    def motion(self, t: float) -> tuple[float, float]:
        """(displacement, velocity) at one time t, from one solve of Eq. 17 (none while the paddle rests):
        the model asks this at every half step."""
        tau = t - self.t_mid
        if abs(tau) > 0.5 * self.duration:
            return (0.0 if tau < 0 else self.travel), 0.0
        th = float(self.theta(tau))
        return float(self._x(th)) - self._x_start, float(self._speed(th))

    def acceleration(self, t):
        """Paddle acceleration at time t (0 outside the motion): with s = sech^2(theta), eps = H/D and
        d theta/d tau = k C / (1 + eps s) from Eq. 17,  du/dt = -2 k C^2 eps s tanh(theta) / (1 + eps s)^3."""
        t = np.asarray(t, dtype=float)
        tau = t - self.t_mid
        th = self.theta(tau)
        s = 1.0 / np.cosh(th) ** 2
        eps = self.H / self.D
        a = -2.0 * self.k * self.celerity**2 * eps * s * np.tanh(th) / (1.0 + eps * s) ** 3
        return np.where(np.abs(tau) <= 0.5 * self.duration, a, 0.0)

    def crest_time(self, x, x_rest) -> float:
        """Time the crest passes x, for a paddle at rest at ``x_rest``: it leaves the paddle's mid-stroke
        position x_rest + S/2 at t_mid and moves at C, t = t_mid + (x - x_rest - S/2) / C."""
        return self.t_mid + (x - x_rest - 0.5 * self.stroke) / self.celerity

    @cached_property
    def travel(self) -> float:
        """Distance the paddle actually covers, S tanh(3.8)."""
        return float(self.displacement(self.t_start + self.duration))
