"""Symmetric pair sums: each fluid-fluid pair is evaluated once and adds to both of its particles.

A gathered sum A_i = sum_j a(i, j) over every particle's neighbours meets each pair twice.
The rate loop of ``forces`` walks only the pairs j > i of each row (``neighbours.half_start``)
and adds a(i, j) to i and a(j, i) to j, which shares the distance, the kernel gradient and
the loads between the two.  (The velocity gradient gathers: adding its nine components to j
cost what the shared pair saved, measured.)

To add from several threads without races, each thread's chunk adds into its own buffer
``buf[c]`` and ``total`` sums a row over the chunks in order.  A chunk takes every
nchunks-th block of ``BLOCK`` consecutive particles: the particles are sorted by cell, z
slowest, and the bed rows cost more than the surface (`paper-nonbreaking`: the lower half
of the particles has 1.75 M fluid pairs and 1.27 M wall candidates, the upper half 1.54 M and
0.74 M), so dealing the blocks out in turn gives each thread its share of both.  The sums are the same for
the same thread count, run after run; they differ from a gathered sum, and between thread
counts, in the last bits only.
"""

import numba as nb
import numpy as np

WIDTH = 5  # buffer columns: d rho / dt, the acceleration and the neighbour count
BLOCK = 512  # consecutive particles per block


def workspace(buf, n: int) -> np.ndarray:
    """A buffer of one chunk per numba thread for n particles: ``buf`` if it has that shape, else a new one."""
    shape = (nb.get_num_threads(), n, WIDTH)
    return buf if buf is not None and buf.shape == shape else np.empty(shape)


@nb.njit(inline="always", cache=True)
def clear(buf, c):
    """Zero chunk c's buffer."""
    b = buf[c]
    for i in range(buf.shape[1]):
        for k in range(buf.shape[2]):
            b[i, k] = 0.0


@nb.njit(inline="always", cache=True)
def total(buf, i, col):
    """Row i of column ``col`` summed over the chunks in order."""
    s = 0.0
    for c in range(buf.shape[0]):
        s += buf[c, i, col]
    return s
