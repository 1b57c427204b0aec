"""A 2-D solitary wave keeps its height over a long flat bed: the propagation, apart from the paddle's generation.

Physics: on a flat bed an inviscid solitary wave travels unchanged; the laminar boundary layer of the lab takes off
(H/D)^(-1/4) - (H0/D)^(-1/4) = K x / (12 D), K = nu^(1/2) g^(-1/4) D^(-3/4) (Keulegan 1948; infinitely wide
channel), about 1 % of H over the 16 depths measured here (D = 0.2 m, H/D = 0.2, nu = 1e-6 m^2/s).  The test
allows 10 % of the height the wave has 2 D from the paddle, the tolerance of ``test_solitary_wave``'s amplitude.

What the SPH wave does depends on the neighbourhood, as Colagrossi et al. (2013, Phys. Rev. E 87, 023302) found for
gravity waves: with few neighbours, spurious vorticity in the bulk over-damps the wave.  This test measured (0.5.25,
AMD EPYC, one thread each): at the default h = 1.3 dx (20 lattice neighbours) 1.031 H at 2 D and
0.676 H at 18 D, a third lost; at h = 2 dx (44) 0.946 H and 0.888 H, 6 % lost.  An exploratory run of the same
tank with gauges every 4 D (docs/history.md, 0.5.25) saw the h = 1.3 dx crest widen from 0.585 s to 0.85 s above
H/2 with its volume kept (0.0415 -> 0.0403 m^2; 2 H / k = 0.0413 m^2), and free-slip walls (no viscous wall term)
or c0 = 20 u_ref leave the decay as it is.  In 3-D (74 lattice neighbours at h = 1.3 dx) a 16 D tank 5 dx wide
kept the wave (0.5.29, one draw: 0.954, 1.005, 0.964 H at 2, 6, 10 D; three draws of the 2-D twin 0.81-0.90 H at
10 D).  Both configurations run in `make validate` (slow: 7.5 and 11 min on one thread here); the default's is a
known defect, recorded as a non-strict xfail.
"""

import numpy as np
import pytest

from conftest import level_ahead
from uprush import case
from uprush.model import Model
from uprush.simulation import Simulation

D = 0.2
H_OVER_D = 0.2
NEAR, FAR = 2, 18  # gauges, depths from the paddle at rest

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module", params=[
    pytest.param(1.3, marks=pytest.mark.xfail(strict=False, reason=(
        "known defect: at h = 1.3 dx the wave loses a third of its height over 16 D (0.5.25: 1.031 -> 0.676 H)"))),
    2.0,
])
def crests(request):
    """Crest heights (m) at NEAR and FAR depths from the paddle, in a flat tank 30 D long, at h = param x dx."""
    spec = {
        "name": "long-flat", "dim": 2,
        "tank": {"depth": D, "beach_angle_deg": 20.0, "l1": 30 * D},
        "wave": {"height_ratio": H_OVER_D},
        "particles": {"spacing": D / 20, "h_factor": request.param},
        "physics": {"density_diffusion": True},
        "output": {"sample_interval": 0.005, "runup_min_neighbours": 3},
    }
    x0 = Model(case.from_dict(spec)).tank.x_piston
    spec["output"]["gauges"] = [x0 + NEAR * D, x0 + FAR * D]
    model = Model(case.from_dict(spec))
    wave = model.wave
    sim = Simulation(model)
    sim.run(end_time=wave.crest_time(x0 + FAR * D, x0) + 0.4)
    rows = np.array(sim.rows, dtype=float)
    t = rows[:, 0]
    heights = []
    for col, g in ((-2, NEAR), (-1, FAR)):
        eta = rows[:, col]
        ok = np.isfinite(eta)
        crest = wave.crest_time(x0 + g * D, x0)
        smooth = np.convolve(np.where(ok, eta, 0.0), np.ones(10), mode="same") / np.maximum(
            np.convolve(ok.astype(float), np.ones(10), mode="same"), 1.0)  # 0.05 s mean: the surface's particle noise
        near = np.abs(t - crest) < 0.5
        heights.append(float(smooth[near].max() - level_ahead(t, eta, wave.front_time(x0 + g * D, x0))))
    return heights


def test_wave_keeps_its_height_over_16_depths(crests):
    """From 2 D to 18 D the crest loses under 10 % of its height (Keulegan 1948: 1 %)."""
    near, far = crests
    assert far == pytest.approx(near, rel=0.10)
