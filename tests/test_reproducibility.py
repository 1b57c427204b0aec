"""The same case gives the same particles bit for bit whether numba compiles the loops afresh or loads them
from its cache: a first run on a new machine and its repeat must agree (the cached build of the velocity
gradient did not, and the demo's R/D went from 0.2694 to 0.2788 between the two), and whatever the process ran
before (a study worker runs case after case).  Another thread count orders the pair sums otherwise and gives other
bits (``pair_sums``), and so does a last-bit change of an input (README: Realisations)."""

import os
import subprocess
import sys

SCRIPT = """
import copy, hashlib, sys
from uprush import case
from uprush.model import Model
from conftest import TINY
def run(values=None):
    tiny = copy.deepcopy(TINY)
    tiny["wave"]["settle_time"] = 0.0  # the paddle moves at once: velocity gradients from the first step
    c = case.from_dict(tiny)
    m = Model(case.with_values(c, values) if values else c)
    for _ in range(30):
        m.step(m.stable_dt())
    return hashlib.md5(m.pos.tobytes() + m.vel.tobytes() + m.rho.tobytes()).hexdigest()
if "--after-another" in sys.argv:  # another tank, wave and viscosity first, in the same process
    run({"tank.beach_angle_deg": 10.0, "wave.height_ratio": 0.3, "particles.spacing": 0.015,
         "physics.viscosity": "laminar"})
print(run())
"""


def test_cold_and_warm_numba_cache_give_the_same_run(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba-cache")}  # empty: the first run compiles
    runs = [subprocess.run([sys.executable, "-c", SCRIPT], cwd=os.path.dirname(__file__), env=env,
                           capture_output=True, text=True, timeout=600) for _ in range(2)]
    for r in runs:
        assert r.returncode == 0, r.stderr[-2000:]
    assert any((tmp_path / "numba-cache").rglob("*.nbi")), "the first run wrote no cache: nothing was compared"
    cold, warm = (r.stdout.strip().splitlines()[-1] for r in runs)
    assert cold == warm


def test_a_case_runs_the_same_after_another_case_in_one_process():
    """A study worker runs case after case in one process: what it ran before (another tank size, wave and
    viscosity model: other compiled loops, buffers of another size) must not change the next case's bits."""
    runs = [subprocess.run([sys.executable, "-c", SCRIPT, *flag], cwd=os.path.dirname(__file__),
                           capture_output=True, text=True, timeout=600) for flag in ([], ["--after-another"])]
    for r in runs:
        assert r.returncode == 0, r.stderr[-2000:]
    alone, after = (r.stdout.strip().splitlines()[-1] for r in runs)
    assert alone == after
