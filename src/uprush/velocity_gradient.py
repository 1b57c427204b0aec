"""SPH velocity gradient and vorticity (Monaghan 1992; Eq. 10 of Shadloo et al.).

    (grad u)_i[a, b] = sum_j V_j (u_j - u_i)_a (grad_i W_ij)_b,   V_j = m_j / rho_j,

over fluid neighbours.  Its antisymmetric part gives the vorticity
omega = curl u; its symmetric part feeds the SPS closure.
"""

import functools

import numba as nb
import numpy as np

from . import params as P
from .kernels import wendland_f
from .neighbours import offset


@functools.cache
def build_velocity_gradient(dim: int):
    """Compile the velocity-gradient loop for ``dim``: in 2-D (the x-z plane, y = 0 and v_y = 0) the y terms
    are zero and fold away at compile time, with the same sums to the bit (measured: 37 % less time in
    the demo tank, one thread; the i particle's loads hoisted out of the pair loop gave 19 % in 3-D).

    The loop fills ``grad[i, a, b] = d u_a / d x_b`` for every fluid particle (volumes ``vol``) from its
    Verlet list.  It is not cached: numba's cached build of this loop gives results that differ in the last
    bits from a fresh compile (measured; the other cached loops agree bit for bit), so a first run on a new
    machine and its repeat diverged (demo R/D 0.2694 against 0.2788).  Compiling it costs ~1 s a process.
    """
    plane = dim == 2

    @nb.njit(parallel=True, fastmath=P.FASTMATH)
    def velocity_gradient(pos, vel, vol, first, end, idx, prm, grad):
        h = prm[P.H]
        grad_alpha = prm[P.GRAD_ALPHA]  # alpha / f with physics.gradient_normalisation (forces)
        r2max = 4.0 * h * h
        for i in nb.prange(pos.shape[0]):
            xi = pos[i, 0]
            yi = pos[i, 1]
            zi = pos[i, 2]
            ui = vel[i, 0]
            vi = vel[i, 1]
            wi = vel[i, 2]
            gxx = gxy = gxz = gyx = gyy = gyz = gzx = gzy = gzz = 0.0
            for q in range(first[i], end[i]):
                j = idx[q]
                dx, dy, dz, r2 = offset(xi, yi, zi, pos, j, plane)
                if r2 >= r2max:
                    continue
                s = vol[j] * wendland_f(r2**0.5, h, grad_alpha)
                dux = s * (vel[j, 0] - ui)
                duy = 0.0 if plane else s * (vel[j, 1] - vi)
                duz = s * (vel[j, 2] - wi)
                gxx += dux * dx
                gxy += dux * dy
                gxz += dux * dz
                gyx += duy * dx
                gyy += duy * dy
                gyz += duy * dz
                gzx += duz * dx
                gzy += duz * dy
                gzz += duz * dz
            grad[i, 0, 0] = gxx
            grad[i, 0, 1] = gxy
            grad[i, 0, 2] = gxz
            grad[i, 1, 0] = gyx
            grad[i, 1, 1] = gyy
            grad[i, 1, 2] = gyz
            grad[i, 2, 0] = gzx
            grad[i, 2, 1] = gzy
            grad[i, 2, 2] = gzz

    return velocity_gradient


def vorticity_magnitude(grad):
    """|curl u| from the velocity gradient; in 2-D (x-z plane) this is |du/dz - dw/dx|."""
    wx = grad[:, 2, 1] - grad[:, 1, 2]
    wy = grad[:, 0, 2] - grad[:, 2, 0]
    wz = grad[:, 1, 0] - grad[:, 0, 1]
    return np.sqrt(wx * wx + wy * wy + wz * wz)
