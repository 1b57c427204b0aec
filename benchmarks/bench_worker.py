"""A study's case steps in a dask worker; a plain `uprush run` in a process of its own.  Does the worker cost more?

    python benchmarks/bench_worker.py [--steps 30] [--threads 2] [--case paper-nonbreaking]

Both processes build the same tank and then take turns, one step each (a token file says whose turn it
is, and the waiting one sleeps), so that both see the same machine: on this noisy machine two runs one
after the other can differ by 40 %.  Prints each side's median ms/step and particle-steps/s and the median
of the pairwise ratios, and the worker's allocator and OpenMP environment (dask's nannies set
MALLOC_TRIM_THRESHOLD_ and OMP_NUM_THREADS).
"""

import argparse
import multiprocessing as mp
import os
import tempfile
import time
from pathlib import Path


def take_turns(me, other, token, steps, threads, name):
    """Build the model, then step it ``steps`` times, each when ``token`` reads ``me``; the step times (s)."""
    import numba

    numba.set_num_threads(threads)
    from uprush import case
    from uprush.model import Model

    m = Model(case.load(name))
    for _ in range(2):  # compiled, and the lists built
        m.step(m.stable_dt())
    token = Path(token)
    token.with_suffix("." + me).touch()  # ready
    times = []
    for _ in range(steps):
        while token.read_text() != me:
            time.sleep(0.002)
        t0 = time.perf_counter()
        m.step(m.stable_dt())
        times.append(time.perf_counter() - t0)
        token.write_text(other)
    env = {k: v for k, v in os.environ.items() if k.startswith(("MALLOC", "OMP"))}
    return times, m.n_fluid + m.n_wall, env


def main():
    import numpy as np
    from dask.distributed import Client, LocalCluster

    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--case", default="paper-nonbreaking")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        token = Path(tmp) / "turn"
        token.write_text("nobody")
        with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
                Client(cluster) as client, mp.get_context("spawn").Pool(1) as pool:
            worker = client.submit(take_turns, "worker", "plain", str(token), a.steps, a.threads, a.case, pure=False)
            plain = pool.apply_async(take_turns, ("plain", "worker", str(token), a.steps, a.threads, a.case))
            while not all(token.with_suffix("." + who).exists() for who in ("plain", "worker")):
                if plain.ready() or worker.done():  # one failed before its first turn: raise its error
                    plain.get(0) if plain.ready() else worker.result()
                time.sleep(0.5)  # both build their tank and compile; then the plain process steps first
            token.write_text("plain")
            timeout = 60 + 10 * a.steps  # a side that fails after its first turn leaves the other waiting for ever
            tp, n, _ = plain.get(timeout)
            tw, _, env = worker.result(timeout)
    tp, tw = np.array(tp), np.array(tw)
    for label, t in (("plain process", tp), ("dask worker", tw)):
        print(f"{label:14s} {np.median(t) * 1e3:7.1f} ms/step  {n / np.median(t) / 1e6:5.2f} M particle-steps/s")
    r = tw / tp
    print(f"worker / plain, pairwise: median {np.median(r):.3f} (range {r.min():.3f}-{r.max():.3f}), "
          f"{a.steps} steps each, {n} particles, {a.threads} thread(s); worker environment {env}")


if __name__ == "__main__":
    main()
