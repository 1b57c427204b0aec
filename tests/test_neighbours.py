"""Cell-linked list and Verlet lists: the neighbour sets equal brute force."""

import numpy as np
import pytest
from scipy.spatial.distance import cdist

from uprush.neighbours import ROWS_PER_REGION, CellGrid, bin_particles, neighbour_list


@pytest.mark.parametrize("per_radius", [1, 2, 3])
@pytest.mark.parametrize("dim", [2, 3])
def test_lists_equal_brute_force(dim, per_radius):
    rng = np.random.default_rng(7)
    n = 3000 if dim == 2 else 4000
    pos = rng.uniform(0.0, 1.0, (n, 3))
    if dim == 2:
        pos[:, 1] = 0.0
    radius = 0.06
    grid = CellGrid.covering(pos.min(axis=0), pos.max(axis=0), radius / per_radius, dim)
    cells, order, start = bin_particles(pos, grid)
    sorted_pos = pos[order]
    # particles are grouped by cell, in increasing cell order
    assert np.all(np.diff(cells) >= 0)
    assert start[-1] == n
    d = cdist(sorted_pos, sorted_pos)
    np.fill_diagonal(d, np.inf)
    lst = neighbour_list(sorted_pos, sorted_pos, start, grid, radius, True)
    for i in range(n):
        # the same set, in increasing slot order
        np.testing.assert_array_equal(lst.idx[lst.first[i]:lst.end[i]], np.flatnonzero(d[i] < radius))
    _rows_lie_in_their_regions(lst)
    # queries against a second set (fluid against walls): no self-exclusion
    other = rng.uniform(0.0, 1.0, (500, 3))
    if dim == 2:
        other[:, 1] = 0.0
    ocells, oorder, ostart = bin_particles(other, grid)
    other = other[oorder]
    wl = neighbour_list(sorted_pos, other, ostart, grid, radius, False)
    dw = cdist(sorted_pos, other)
    for i in range(n):
        np.testing.assert_array_equal(wl.idx[wl.first[i]:wl.end[i]], np.flatnonzero(dw[i] < radius))


def _rows_lie_in_their_regions(lst):
    """Each block of ROWS_PER_REGION rows fills its own region of idx, rows one after another."""
    b = np.arange(len(lst.first)) // ROWS_PER_REGION
    assert np.all(lst.first >= lst.region[b]) and np.all(lst.end <= lst.region[b + 1])
    assert np.all(lst.first[1:][b[1:] == b[:-1]] == lst.end[:-1][b[1:] == b[:-1]])
    assert np.all(lst.first[np.flatnonzero(np.diff(b)) + 1] == lst.region[b[np.flatnonzero(np.diff(b)) + 1]])


def test_a_reused_list_grows_where_a_block_outgrows_its_region():
    """A list built on sparse particles and reused for the same particles packed 64x denser in one corner
    lays its regions anew where a block overflows, equals brute force, and is reused as it is where it fits."""
    rng = np.random.default_rng(11)
    n, radius = 2000, 0.05
    sparse = rng.uniform(0.0, 1.0, (n, 3))
    dense = sparse.copy()
    dense[: n // 2] *= 0.25  # the first half now 64x denser
    grid = CellGrid.covering(np.zeros(3), np.ones(3), radius / 2, 3)
    _, order, start = bin_particles(sparse, grid)
    old = neighbour_list(sparse[order], sparse[order], start, grid, radius, True)
    _, order, start = bin_particles(dense, grid)
    q = dense[order]
    new = neighbour_list(q, q, start, grid, radius, True, previous=old)
    assert new.idx is not old.idx and new.region[-1] > old.region[-1]
    d = cdist(q, q)
    np.fill_diagonal(d, np.inf)
    for i in range(n):
        np.testing.assert_array_equal(new.idx[new.first[i]:new.end[i]], np.flatnonzero(d[i] < radius))
    _rows_lie_in_their_regions(new)
    again = neighbour_list(q, q, start, grid, radius, True, previous=new)
    assert again.idx is new.idx  # it fits now: the memory is reused
    np.testing.assert_array_equal(again.count, new.count)


def test_list_memory_follows_the_pairs_not_the_longest_row():
    """One query among many targets (a corner particle against a wall) does not widen every row: the index
    array holds the pairs plus an eighth and two longest rows of slack per block."""
    rng = np.random.default_rng(5)
    q = rng.uniform(0.0, 1.0, (5000, 3))
    t = np.concatenate([rng.uniform(0.0, 1.0, (2000, 3)), rng.uniform(0.0, 0.05, (300, 3))])
    grid = CellGrid.covering(np.zeros(3), np.ones(3), 0.05, 3)
    _, order, start = bin_particles(t, grid)
    lst = neighbour_list(q, t[order], start, grid, 0.1, False)
    pairs, longest = int(lst.count.sum()), int(lst.count.max())
    blocks = len(lst.region) - 1
    assert longest > 10 * lst.count.mean()
    assert lst.idx.size <= pairs * 9 // 8 + blocks * (2 * longest + 9)
    assert lst.idx.size < 0.25 * len(q) * longest


def test_particle_outside_grid_is_reported():
    pos = np.zeros((3, 3))
    grid = CellGrid.covering(pos.min(axis=0), pos.max(axis=0), 0.1, 3)
    pos[2] = [5.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="left the domain"):
        bin_particles(pos, grid)
