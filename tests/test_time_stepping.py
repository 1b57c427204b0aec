"""The SPS stress computed once per step (at the midpoint, the predictor using the previous one)
keeps the predictor-corrector second order: against the stress recomputed at both evaluations,
a run of fixed length differs by O(dt^2)."""

import numpy as np

from uprush import case
from uprush.model import Model


def _copy(state):
    return {k: np.array(v, copy=True) if isinstance(v, np.ndarray) else v for k, v in state.items()}


def test_sps_stress_once_per_step_is_second_order(tiny_case):
    c = case.from_dict(tiny_case)
    m = Model(c)
    while m.t < 0.45:  # the wave is running (the paddle starts at 0.2 s)
        m.step(m.stable_dt())
    start, dt0, vmax = _copy(m.state()), m.stable_dt(), np.abs(m.vel).max()

    def run(every_evaluation, dt, n):
        mm = Model(c)
        mm.set_state(_copy(start))
        if every_evaluation:
            evaluate = mm.evaluate
            mm.evaluate = lambda pos, vel, rho, t, stress=True: evaluate(pos, vel, rho, t, True)
        for _ in range(n):
            mm.step(dt)
        return mm.vel[np.argsort(mm.ids)]

    diff = [np.abs(run(True, dt0 / k, 20 * k) - run(False, dt0 / k, 20 * k)).max() for k in (1, 2)]
    assert diff[0] < 1e-6 * vmax, f"{diff[0]:.3g} m/s after 20 steps, against |v| {vmax:.3g} m/s"
    # second order: halving dt divides the difference by 4 (measured 3.94); first order would give 2
    assert diff[1] < 0.3 * diff[0], f"halving dt took the difference from {diff[0]:.3g} to {diff[1]:.3g} m/s"
