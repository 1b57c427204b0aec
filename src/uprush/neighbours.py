"""Cell-linked list neighbour search (Monaghan & Lattanzio 1985; Hockney & Eastwood 1988).

Space is cut into cubic cells (of side h x 1.15 in the model).  A counting sort
orders particles by cell index ``c = ix + nx (iy + ny iz)``; the particle arrays are
then permuted into that order so that the cells of a row (fixed iy, iz) that a
search sphere cuts are one contiguous slice of memory.  The same code serves 2-D
(ny = 1, particles at y = 0) and 3-D.

The search fills a Verlet list (Verlet 1967) of radius 2h + skin, which the force
and gradient loops then walk with few rejected candidates; the model rebuilds it
only when some particle has moved by half the skin, every few steps.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numba as nb
import numpy as np


@dataclass
class CellGrid:
    """Geometry of the cell grid: origin, cell side and cell counts."""

    origin: np.ndarray  # (3,)
    cell: float
    shape: tuple  # (nx, ny, nz)

    @classmethod
    def covering(cls, lo, hi, cell, dim):
        """A grid of side ``cell`` covering the box [lo, hi] with one spare cell each side."""
        lo = np.asarray(lo, dtype=np.float64) - cell
        hi = np.asarray(hi, dtype=np.float64) + cell
        n = np.maximum(1, np.ceil((hi - lo) / cell).astype(np.int64))
        if dim == 2:
            n[1] = 1
            lo[1] = -0.5 * cell
        return cls(lo, float(cell), (int(n[0]), int(n[1]), int(n[2])))

    @property
    def ncells(self):
        return self.shape[0] * self.shape[1] * self.shape[2]


@nb.njit(cache=True)
def cell_index(pos, origin, cell, nx, ny, nz, out):
    """Cell index of every particle; -1 for a particle outside the grid."""
    inv = 1.0 / cell
    for i in range(pos.shape[0]):
        ix = int(np.floor((pos[i, 0] - origin[0]) * inv))
        iy = int(np.floor((pos[i, 1] - origin[1]) * inv))
        iz = int(np.floor((pos[i, 2] - origin[2]) * inv))
        if ix < 0 or ix >= nx or iy < 0 or iy >= ny or iz < 0 or iz >= nz:
            out[i] = -1
        else:
            out[i] = ix + nx * (iy + ny * iz)


@nb.njit(cache=True)
def counting_sort(cells, ncells, order, cell_start):
    """Stable counting sort of particles by cell.

    ``order[k]`` is the particle that goes to slot k; particles of cell c occupy
    slots ``cell_start[c] .. cell_start[c+1]-1``.  Cells must be valid (>= 0).
    """
    cell_start[:] = 0
    for i in range(cells.shape[0]):
        cell_start[cells[i] + 1] += 1
    for c in range(ncells):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:-1].copy()
    for i in range(cells.shape[0]):
        c = cells[i]
        order[fill[c]] = i
        fill[c] += 1


def bin_particles(pos, grid: CellGrid):
    """Cell of each particle, the sorting permutation and the cell start table.

    Raises ``ValueError`` naming the first particle outside the grid.
    """
    nx, ny, nz = grid.shape
    cells = np.empty(pos.shape[0], dtype=np.int64)
    cell_index(pos, grid.origin, grid.cell, nx, ny, nz, cells)
    bad = np.flatnonzero(cells < 0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{bad.size} particle(s) left the domain, first #{i} at {pos[i].tolist()}")
    order = np.empty(pos.shape[0], dtype=np.int64)
    cell_start = np.empty(grid.ncells + 1, dtype=np.int64)
    counting_sort(cells, grid.ncells, order, cell_start)
    return cells[order], order, cell_start


@nb.njit(inline="always", cache=True)
def _gap(x, j, origin, cell):
    """Distance from coordinate x to cell j of an axis (0 inside it)."""
    lo = origin + j * cell
    if x < lo:
        return lo - x
    if x > lo + cell:
        return x - lo - cell
    return 0.0


@nb.njit(inline="always", cache=True)
def _clamp(i, n):
    return 0 if i < 0 else (n - 1 if i > n - 1 else i)


@nb.njit(inline="always", cache=True)
def offset(x, y, z, pos, j, plane=False):
    """(x, y, z) - pos[j] and its squared length: the pair geometry every loop over a list starts with
    (with velocities for (x, y, z) and ``pos``, the relative velocity).  ``plane``, a compile-time constant of
    the loop's factory: a 2-D run in the x-z plane, where the y offset is zero and its terms fold away."""
    dx = x - pos[j, 0]
    dy = 0.0 if plane else y - pos[j, 1]
    dz = z - pos[j, 2]
    return dx, dy, dz, dx * dx + dy * dy + dz * dz


ROWS_PER_REGION = 256  # rows of a list that share one region of its index array


class VerletList(NamedTuple):
    """Targets of query i: ``idx[first[i]:end[i]]``, in increasing slot order.

    The rows of each block of ``ROWS_PER_REGION`` queries lie one after another in a region of
    ``idx``, ``idx[region[b]:region[b + 1]]``, sized to the block's pairs plus slack: the list takes
    memory in proportion to its pairs, not to its longest row (a corner particle sees ten times the
    wall particles of the mean).
    """

    first: np.ndarray  # (n,) int64
    end: np.ndarray  # (n,) int64
    idx: np.ndarray  # (region[-1],) int32
    region: np.ndarray  # (blocks + 1,) int64

    @property
    def rows(self):
        """(first, end, idx): what the loops over the list take."""
        return self.first, self.end, self.idx

    @property
    def count(self):
        """Targets of each query."""
        return self.end - self.first


@nb.njit(cache=True, parallel=True)
def _scan(qpos, tpos, tstart, origin, cell, nx, ny, nz, radius, same, region, first, end, idx, need):
    """Targets within ``radius`` of each query into its block's region of ``idx`` (as many as fit),
    ``need[b]``: the entries block b needs; ``same``: queries are the targets, skip j == i.

    Only the cells that the sphere of the query touches are visited: per row (iy, iz)
    the x-range of cells is cut to the chord the sphere leaves in that row.
    """
    r2max = radius * radius
    inv = 1.0 / cell
    n = qpos.shape[0]
    for b in nb.prange(region.shape[0] - 1):
        k = region[b]
        cap = region[b + 1]
        for i in range(b * ROWS_PER_REGION, min((b + 1) * ROWS_PER_REGION, n)):
            first[i] = k
            xi = qpos[i, 0]
            yi = qpos[i, 1]
            zi = qpos[i, 2]
            z0 = _clamp(int(np.floor((zi - radius - origin[2]) * inv)), nz)
            z1 = _clamp(int(np.floor((zi + radius - origin[2]) * inv)), nz)
            y0 = _clamp(int(np.floor((yi - radius - origin[1]) * inv)), ny)
            y1 = _clamp(int(np.floor((yi + radius - origin[1]) * inv)), ny)
            for jz in range(z0, z1 + 1):
                gz = _gap(zi, jz, origin[2], cell)
                for jy in range(y0, y1 + 1):
                    gy = _gap(yi, jy, origin[1], cell)
                    rest = r2max - gz * gz - gy * gy
                    if rest <= 0.0:
                        continue
                    ext = np.sqrt(rest)
                    x0 = _clamp(int(np.floor((xi - ext - origin[0]) * inv)), nx)
                    x1 = _clamp(int(np.floor((xi + ext - origin[0]) * inv)), nx)
                    base = nx * (jy + ny * jz)
                    for j in range(tstart[base + x0], tstart[base + x1 + 1]):
                        r2 = offset(xi, yi, zi, tpos, j)[3]
                        if r2 < r2max and not (same and j == i):
                            if k < cap:
                                idx[k] = j
                            k += 1
            end[i] = k
        need[b] = k - region[b]


def _regions(need, longest):
    """Region bounds for blocks that need ``need`` entries: an eighth more, and room for two of the
    longest rows, so that the next builds, whose blocks hold slightly other particles, fit."""
    region = np.zeros(len(need) + 1, dtype=np.int64)
    np.cumsum(need + need // 8 + 2 * longest + 8, out=region[1:])
    return region


def neighbour_list(qpos, tpos, tstart, grid: CellGrid, radius, same, previous: VerletList | None = None):
    """Verlet list (Verlet 1967) of queries ``qpos`` against targets ``tpos`` (sorted by cell,
    cell table ``tstart`` on ``grid``); any radius works, the grid's cell side sets how many
    candidates are tested.  Targets of a query come in increasing slot order, so sums over
    the list add in a fixed order.  Pass the ``previous`` list of the same queries to reuse
    its memory: a block that outgrows its region makes the list re-laid and scanned again.
    """
    nx, ny, nz = grid.shape
    n = qpos.shape[0]
    blocks = -(-n // ROWS_PER_REGION)
    first = np.empty(n, dtype=np.int64)
    end = np.empty(n, dtype=np.int64)
    need = np.zeros(blocks, dtype=np.int64)
    if previous is not None and len(previous.first) == n:
        region, idx = previous.region, previous.idx
    else:
        region = _regions(np.full(blocks, 8 * ROWS_PER_REGION, dtype=np.int64), 0)
        idx = np.empty(region[-1], dtype=np.int32)
    while True:
        _scan(qpos, tpos, tstart, grid.origin, grid.cell, nx, ny, nz, radius, same, region, first, end, idx, need)
        if (need <= np.diff(region)).all():
            return VerletList(first, end, idx, region)
        longest = int((end - first).max())
        region = _regions(need, longest)
        idx = np.empty(region[-1], dtype=np.int32)


@nb.njit(cache=True, parallel=True)
def half_start(first, end, idx, out):
    """Entry of each row of a particle's own Verlet list (``same``) where the targets j > i begin.

    Rows hold their targets in increasing slot order, so ``idx[out[i]:end[i]]`` are the
    pairs (i, j > i): each pair once, which the symmetric loops (``pair_sums``) walk.
    """
    for i in nb.prange(first.shape[0]):
        q = first[i]
        while q < end[i] and idx[q] < i:
            q += 1
        out[i] = q


@nb.njit(cache=True, parallel=True)
def max_norm(v, ref):
    """max_i |v_i - ref_i| over (n, 3) arrays; ``ref`` of one row is subtracted from every row.

    With the positions at the last list build: how far any particle has moved since;
    with a zero row: the fastest particle, or the largest acceleration.
    """
    d2 = np.zeros(v.shape[0])
    stride = 0 if ref.shape[0] == 1 else 1
    for i in nb.prange(v.shape[0]):
        k = i * stride
        dx = v[i, 0] - ref[k, 0]
        dy = v[i, 1] - ref[k, 1]
        dz = v[i, 2] - ref[k, 2]
        d2[i] = dx * dx + dy * dy + dz * dz
    return np.sqrt(d2.max()) if v.shape[0] else 0.0
