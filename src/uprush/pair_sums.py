"""Symmetric pair sums: each fluid-fluid pair is evaluated once and adds to both of its particles.

A gathered sum A_i = sum_j a(i, j) over every particle's neighbours meets each pair twice.
The rate loop of ``forces`` walks only the pairs j > i of each row (``neighbours.half_start``)
and adds a(i, j) to i and a(j, i) to j, which shares the distance, the kernel gradient and
the loads between the two.  Measured on `paper-nonbreaking` (SPS, one thread, nothing else
running): a rate evaluation 126 -> 110 ms.  The velocity gradient gathers: its nine
components to add to j cost what the shared pair saves (48 -> 43 ms on one thread, no gain on two).

To add from several threads without races, the particles are cut into one chunk of
consecutive rows per thread.  Chunk c adds into its own buffer ``buf[c]``, which holds
rows from the chunk's first particle on (a pair j > i never reaches below it), and
``total`` sums a row over the chunks in chunk order.  The sums are the same for the
same thread count, run after run; they differ from a gathered sum, and between thread
counts, in the last bits only.
"""

import numba as nb
import numpy as np

WIDTH = 5  # buffer columns: d rho / dt, the acceleration and the neighbour count


def workspace(buf, n: int) -> np.ndarray:
    """A buffer of one chunk per numba thread for n particles: ``buf`` if it has that shape, else a new one."""
    shape = (nb.get_num_threads(), n, WIDTH)
    return buf if buf is not None and buf.shape == shape else np.empty(shape)


@nb.njit(inline="always", cache=True)
def first_row(c, nchunks, n):
    """First particle of chunk c of n particles cut into ``nchunks`` chunks."""
    return c * n // nchunks


@nb.njit(inline="always", cache=True)
def clear(buf, c, ncols):
    """Zero the rows chunk c can add to (its first particle on) in the first ``ncols`` columns."""
    b = buf[c]
    for i in range(first_row(c, buf.shape[0], buf.shape[1]), buf.shape[1]):
        for k in range(ncols):
            b[i, k] = 0.0


@nb.njit(inline="always", cache=True)
def total(buf, i, col):
    """Row i of column ``col`` summed over the chunks in order (a chunk that starts after i never reaches it)."""
    s = 0.0
    for c in range(buf.shape[0]):
        if first_row(c, buf.shape[0], buf.shape[1]) > i:
            break
        s += buf[c, i, col]
    return s
