"""Cell-linked list: the neighbour sets equal brute force."""

import numpy as np
import pytest
from scipy.spatial.distance import cdist

from uprush.neighbours import CellGrid, bin_particles, neighbour_count


@pytest.mark.parametrize("dim", [2, 3])
def test_counts_equal_brute_force(dim):
    rng = np.random.default_rng(7)
    n = 3000 if dim == 2 else 4000
    pos = rng.uniform(0.0, 1.0, (n, 3))
    if dim == 2:
        pos[:, 1] = 0.0
    radius = 0.06
    grid = CellGrid.covering(pos.min(axis=0), pos.max(axis=0), radius, dim)
    cells, order, start = bin_particles(pos, grid)
    sorted_pos = pos[order]
    # particles are grouped by cell, in increasing cell order
    assert np.all(np.diff(cells) >= 0)
    assert start[-1] == n
    out = np.zeros(n, dtype=np.int64)
    neighbour_count(sorted_pos, cells, start, *grid.shape, radius, out)
    d = cdist(sorted_pos, sorted_pos)
    brute = (d < radius).sum(axis=1) - 1
    np.testing.assert_array_equal(out, brute)


def test_particle_outside_grid_is_reported():
    pos = np.zeros((3, 3))
    grid = CellGrid.covering(pos.min(axis=0), pos.max(axis=0), 0.1, 3)
    pos[2] = [5.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="left the domain"):
        bin_particles(pos, grid)
