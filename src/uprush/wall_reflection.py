"""Impermeable walls: a fluid particle that has got through the wall's force is reflected back.

A wall of particles holds water by a force, and any force summed over discrete wall
particles has a finite barrier: between two MK wall particles the repulsion of a line
(2-D) or sheet (3-D) stays finite (``boundary``), and an Adami wall pushes only as hard
as the water presses.  A particle whose speed into the wall carries it over the barrier
(a backwash jet on a steep beach, a few particles in a run of millions of particle-steps)
reaches the line of wall particles and would go on through it.  After each step every
fluid particle that lies behind a wall plane, the plane of the wall particles
(``tank.wall_offset`` outside the nominal wall), is reflected specularly off that plane,

    x <- x - 2 s n,   v <- v - 2 ((v - v_w) . n) n   if (v - v_w) . n < 0,

s = n . x - c < 0 being its signed distance behind the plane n . x = c (n into the water)
and v_w the wall's velocity (the piston's).  The reflection is elastic, as the
conservative MK force it stands in for.  It touches no particle the wall force holds,
so a run in which no particle gets through computes the same bits with and without it;
``Simulation`` counts the reflections, reports them, and stops a run in which so many
particles get through that the wall no longer holds the water.

The walls reflected: the floor z = -o, the beach cos(beta) z - sin(beta) x = -x_toe sin(beta) - o
(together the ``tank.bed_line``), the piston x = x_p(t) - o and, in 3-D, the side walls y = -o
and y = W + o, each up to the top of the tank and the end of the beach there (a particle above the
top or past the end has overtopped the beach, which ``Simulation`` diagnoses).
"""

import numba as nb
import numpy as np

#: columns of a wall plane: inward normal (3), offset c, the wall's velocity along n
NX, NY, NZ, C, UN = range(5)


def planes(tank, dim: int, x_piston: float, u_piston: float) -> np.ndarray:
    """The tank's wall planes (rows of ``NX, NY, NZ, C, UN``) with the piston at x_piston moving at u_piston."""
    o = tank.wall_offset
    b = np.radians(tank.beta_deg)
    rows = [
        (0.0, 0.0, 1.0, -o, 0.0),  # floor
        (-np.sin(b), 0.0, np.cos(b), -tank.x_toe * np.sin(b) - o, 0.0),  # beach
        (1.0, 0.0, 0.0, x_piston - o, u_piston),  # piston
    ]
    if dim == 3:
        rows += [(0.0, 1.0, 0.0, -o, 0.0), (0.0, -1.0, 0.0, -(tank.width + o), 0.0)]
    return np.array(rows, dtype=np.float64)


@nb.njit(cache=True)
def reflect(pos, vel, walls, z_top, x_end):
    """Reflect every particle below ``z_top`` and before ``x_end`` that lies behind a wall plane (see the module
    docstring), in place.

    Returns (how many reflections, the index of the particle that hit a wall fastest, its speed into the wall).
    """
    count = 0
    worst = -1
    fastest = 0.0
    for i in range(pos.shape[0]):
        if pos[i, 2] >= z_top or pos[i, 0] > x_end:
            continue
        for k in range(walls.shape[0]):
            nx, ny, nz = walls[k, 0], walls[k, 1], walls[k, 2]
            s = nx * pos[i, 0] + ny * pos[i, 1] + nz * pos[i, 2] - walls[k, 3]
            if s >= 0.0:
                continue
            pos[i, 0] -= 2.0 * s * nx
            pos[i, 1] -= 2.0 * s * ny
            pos[i, 2] -= 2.0 * s * nz
            vn = nx * vel[i, 0] + ny * vel[i, 1] + nz * vel[i, 2] - walls[k, 4]
            if vn < 0.0:
                vel[i, 0] -= 2.0 * vn * nx
                vel[i, 1] -= 2.0 * vn * ny
                vel[i, 2] -= 2.0 * vn * nz
            count += 1
            if -vn > fastest or worst < 0:
                fastest = max(-vn, 0.0)
                worst = i
    return count, worst, fastest
