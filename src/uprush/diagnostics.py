"""Integral and extreme diagnostics of the fluid.

* kinetic energy  E_k = 1/2 m sum |v|^2,  potential energy E_p = m g sum z
  (the initial E_p is subtracted so E_p starts at zero);
* mass m N and volume sum m / rho (continuity conserves mass exactly; the volume
  shows the compression);
* u_max = max |v| and omega_max = max |curl v| over particles attached to the
  body (at least N neighbours, as for the run-up gauge); u_max is taken every step
  (each sample holds the largest since the previous one), omega_max, which needs a
  velocity-gradient pass, at the samples; the summary keeps their
  maxima from the paddle start on, as for the run-up (the lattice's start-up while
  settling moves particles faster than an H/D = 0.1 wave does: 1.23 against
  0.90 m/s in the demo), and the settling maxima apart;
* free-surface elevation at gauge x_g: top of the highest attached particle
  within dx of x_g, plus dx/2, minus D.
"""

import numba as nb
import numpy as np

from .velocity_gradient import vorticity_magnitude


def energies(model):
    m = model.mass
    g = model.case.physics.g
    ek = 0.5 * m * float((model.vel**2).sum())
    ep = m * g * float(model.pos[:, 2].sum())
    return ek, ep


@nb.njit(cache=True)
def max_speed(vel, nnb, nmin):
    """max |v| over the particles with at least ``nmin`` neighbours (0 if none)."""
    top = 0.0
    for i in range(vel.shape[0]):
        if nnb[i] >= nmin:
            top = max(top, vel[i, 0] ** 2 + vel[i, 1] ** 2 + vel[i, 2] ** 2)
    return np.sqrt(top)


def extremes(model, nmin):
    """(u_max, omega_max) over attached particles; vorticity from a fresh gradient pass."""
    attached = model.nnb >= nmin
    if not attached.any():
        return 0.0, 0.0
    grad = model.compute_gradient()
    omega = vorticity_magnitude(grad[attached]).max()
    return float(max_speed(model.vel, model.nnb, nmin)), float(omega)


def maxima_about(t, v, t_start):
    """(largest v at t >= t_start, its first time, largest v before t_start) of sampled v(t); None where no
    sample: the wave's extreme and the settling's apart."""
    t, v = np.asarray(t, dtype=float), np.asarray(v, dtype=float)
    after = np.flatnonzero(t >= t_start)
    before = v[t < t_start]
    k = after[np.argmax(v[after])] if after.size else None
    return (float(v[k]) if k is not None else None, float(t[k]) if k is not None else None,
            float(before.max()) if before.size else None)


def surface_elevation(model, x_gauges, nmin):
    """eta at each gauge x (nan where no attached fluid is under it)."""
    dx = model.case.particles.spacing
    out = []
    attached = model.nnb >= nmin
    x = model.pos[attached, 0]
    z = model.pos[attached, 2]
    for xg in x_gauges:
        sel = np.abs(x - xg) < dx
        out.append(float(z[sel].max() + 0.5 * dx - model.case.tank.depth) if sel.any() else float("nan"))
    return out
