"""u_max is taken every step: a sample holds the largest attached |v| since the previous sample."""

import numpy as np
import pytest

from uprush import case
from uprush.model import Model
from uprush.simulation import Simulation


def _u_max_samples(tiny_case, interval):
    c = case.from_dict({**tiny_case, "output": {"sample_interval": interval, "snapshot_interval": 10.0}})
    sim = Simulation(Model(c))
    sim.run(end_time=0.6)
    k = sim.header.index("u_max")
    return np.array([(r[0], r[k]) for r in sim.rows]), sim.model.steps


def test_a_coarse_sample_holds_the_largest_speed_of_the_steps_since_the_last(tiny_case):
    """Sampled every 0.08 s (about 160 steps), each u_max equals the largest of a run sampled every 0.002 s
    (about 4 steps) over the same interval, to the bit: the steps are the same (sampling does not touch the
    state) and both take the maximum over every step. Sampled instantaneously, the coarse run would hold one
    step's speed in 160."""
    fine, steps_fine = _u_max_samples(tiny_case, 0.002)
    coarse, steps_coarse = _u_max_samples(tiny_case, 0.08)
    assert steps_fine == steps_coarse
    assert len(coarse) >= 6
    for (t0, _), (t1, u) in zip(coarse[:-1], coarse[1:]):
        inside = (fine[:, 0] > t0 + 1e-12) & (fine[:, 0] <= t1 + 1e-12)
        assert u == pytest.approx(fine[inside, 1].max(), rel=1e-14)
