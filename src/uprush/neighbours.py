"""Cell-linked list neighbour search (Monaghan & Lattanzio 1985; Hockney & Eastwood 1988).

Space is cut into cubic cells of side >= 2h (the kernel support).  A counting sort
orders particles by cell index ``c = ix + nx (iy + ny iz)``; the particle arrays are
then permuted into that order so that the three cells ``ix-1 .. ix+1`` of a row are
one contiguous slice of memory.  A neighbour loop visits 3 slices in 2-D (ny = 1)
and 9 in 3-D.  The same code serves both: 2-D particles carry y = 0.
"""

from dataclasses import dataclass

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
def row_range(cell_start, ix, iy, iz, nx, ny):
    """Slots of the cells ix-1 .. ix+1 (clamped) of row (iy, iz): [first, last)."""
    lo = ix - 1 if ix > 0 else 0
    hi = ix + 1 if ix < nx - 1 else nx - 1
    base = nx * (iy + ny * iz)
    return cell_start[base + lo], cell_start[base + hi + 1]


@nb.njit(cache=True, parallel=True)
def neighbour_count(pos, cells, cell_start, nx, ny, nz, radius, out):
    """Number of other particles within ``radius`` of each particle (sorted arrays)."""
    r2max = radius * radius
    for i in nb.prange(pos.shape[0]):
        c = cells[i]
        ix = c % nx
        iy = (c // nx) % ny
        iz = c // (nx * ny)
        n = 0
        for jz in range(max(iz - 1, 0), min(iz + 2, nz)):
            for jy in range(max(iy - 1, 0), min(iy + 2, ny)):
                first, last = row_range(cell_start, ix, jy, jz, nx, ny)
                for j in range(first, last):
                    dx = pos[i, 0] - pos[j, 0]
                    dy = pos[i, 1] - pos[j, 1]
                    dz = pos[i, 2] - pos[j, 2]
                    if dx * dx + dy * dy + dz * dz < r2max and j != i:
                        n += 1
        out[i] = n
