"""Throughput of the 3-D `paper-nonbreaking` tank: particle-steps/s and pair interactions/s.

    python benchmarks/bench_forces.py [--steps 20] [--models artificial sps laminar] [--threads 1 2]

For each viscosity model and thread count: build the tank, take a few warm-up
steps (compilation), then time a fixed number of predictor-corrector steps (two
force evaluations each).  Particle-steps count fluid + wall particles, as the
PySPH peer figures do.  Pair interactions count fluid-fluid and fluid-wall pairs
within 2h per force evaluation.  Also prints wall-clock seconds per simulated
second and peak memory (RSS) per particle.
"""

import argparse
import resource
import time

import numba
import numpy as np

from uprush import case
from uprush.model import Model
from uprush.neighbours import neighbour_count


def wall_pairs(m):
    """Fluid-wall pairs within 2h (counted once, outside the timing)."""
    both = np.vstack([m.pos, m.wpos])
    from uprush.neighbours import bin_particles

    cells, order, start = bin_particles(both, m.grid)
    out = np.zeros(len(both), dtype=np.int64)
    neighbour_count(both[order], cells, start, *m.grid.shape, 2 * m.resolved.h, out)
    is_fluid = order < m.n_fluid
    return int(out[is_fluid].sum() - m.nnb.sum())


def bench(model_name, threads, steps, name):
    numba.set_num_threads(threads)
    c = case.apply_overrides(case.load(name), [f'physics.viscosity="{model_name}"'])
    m = Model(c)
    for _ in range(2):
        m.step(m.stable_dt())
    t0 = time.perf_counter()
    dt_sum = 0.0
    for _ in range(steps):
        dt = m.stable_dt()
        m.step(dt)
        dt_sum += dt
    el = time.perf_counter() - t0
    n = m.n_fluid + m.n_wall
    pairs = int(m.nnb.sum()) + wall_pairs(m)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(
        f"{model_name:10s} threads={threads}  particles={n} ({m.n_fluid} fluid + {m.n_wall} wall)  "
        f"{el / steps * 1e3:7.1f} ms/step  {n * steps / el / 1e6:6.3f} M particle-steps/s  "
        f"{2 * pairs * steps / el / 1e6:6.1f} M pair-interactions/s  "
        f"{el / dt_sum:7.0f} s wall per simulated s  peak RSS {rss / n:6.0f} B/particle",
        flush=True,
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default="paper-nonbreaking")
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--models", nargs="+", default=["artificial", "laminar", "sps"])
    ap.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    a = ap.parse_args()
    for mod in a.models:
        for th in a.threads:
            bench(mod, th, a.steps, a.case)


if __name__ == "__main__":
    main()
