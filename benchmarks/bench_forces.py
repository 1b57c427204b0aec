"""Throughput of the 3-D `paper-nonbreaking` tank: particle-steps/s and pair interactions/s.

    python benchmarks/bench_forces.py [--steps 20] [--models artificial sps laminar] [--threads 1 2]
                                      [--walls monaghan-kajtar adami]

For each wall model, viscosity model and thread count: build the tank, take a few warm-up
steps (compilation), then time a fixed number of predictor-corrector steps (two
force evaluations each).  Particle-steps count fluid + wall particles, as the
PySPH peer figures do.  Pair interactions count fluid-fluid and fluid-wall pairs
within 2h per force evaluation (Adami walls: also the wall-fluid pairs of the wall
pressure pass); a fluid-fluid pair counts for each of its two particles, though the rate
loop evaluates it once and adds to both (``pair_sums``).  Also prints wall-clock seconds per simulated
second and peak memory (RSS) per particle, and the time per step of the two run-up gauges a
run updates after every step (``runup``: the paper's and the body-of-water gauge; timed
separately, on the settled tank, where the body gauge's first candidate is in the body).

The tank starts at rest, where a Verlet list would last for ever; the benchmark
rebuilds it as often as a run does at the wave's peak speed u_ref (the largest
expected speed, ``resolve``): every k = skin / (2 dt u_ref) - 1 steps, with the
time step dt = CFL h / (c0 + u_ref) of that moment, which also gives the wall
seconds per simulated second.
"""

import argparse
import resource
import time

import numba
import numpy as np

from uprush import case
from uprush.model import Model
from uprush.simulation import Simulation


def wall_pairs(m):
    """Fluid-wall pairs within 2h (counted once, outside the timing)."""
    wl = m.wlist
    query = np.repeat(np.arange(m.n_fluid), wl.count)
    targets = np.concatenate([wl.idx[a:b] for a, b in zip(wl.first, wl.end)])
    r2 = ((m.pos[query] - m.wpos[targets]) ** 2).sum(axis=1)
    return int((r2 < 4.0 * m.resolved.h**2).sum())


def gauges_ms_per_step(m, steps):
    """Wall milliseconds per step of a run's two run-up gauge updates (after a compiling call)."""
    sim = Simulation(m)
    for _ in range(2):
        sim.update_runup()
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.update_runup()
    return (time.perf_counter() - t0) / steps * 1e3


def bench(model_name, threads, steps, name, walls):
    numba.set_num_threads(threads)
    c = case.apply_overrides(case.load(name), [f'physics.viscosity="{model_name}"', f'physics.walls="{walls}"'])
    m = Model(c)
    for _ in range(2):
        m.step(m.stable_dt())
    u = m.resolved.u_ref
    dt_wave = c.time.cfl * m.resolved.h / (m.resolved.c0 + u)
    every = max(1, int(m.skin / (2.0 * dt_wave * u)) - 1)
    t0 = time.perf_counter()
    builds = m.rebuilds
    for k in range(steps):
        if k % every == 0:
            m._rebuild()
        m.step(m.stable_dt())
    el = time.perf_counter() - t0
    gauge_ms = gauges_ms_per_step(m, steps)
    n = m.n_fluid + m.n_wall
    pairs = int(m.nnb.sum()) + wall_pairs(m) * (2 if m.adami else 1)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(
        f"{walls:15s} {model_name:10s} threads={threads}  particles={n} ({m.n_fluid} fluid + {m.n_wall} wall)  "
        f"{el / steps * 1e3:7.1f} ms/step  {n * steps / el / 1e6:6.3f} M particle-steps/s  "
        f"{2 * pairs * steps / el / 1e6:6.1f} M pair-interactions/s  "
        f"{el / steps / dt_wave:7.0f} s wall per simulated s  "
        f"{steps / max(m.rebuilds - builds, 1):4.1f} steps per list  "
        f"peak RSS {rss / n:6.0f} B/particle  gauges {gauge_ms:5.2f} ms/step",
        flush=True,
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default="paper-nonbreaking")
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--models", nargs="+", default=["artificial", "laminar", "sps"])
    ap.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--walls", nargs="+", default=["monaghan-kajtar"], choices=["monaghan-kajtar", "adami"])
    a = ap.parse_args()
    for walls in a.walls:
        for mod in a.models:
            for th in a.threads:
                bench(mod, th, a.steps, a.case, walls)


if __name__ == "__main__":
    main()
