"""A 2-D solitary wave from the Goring paddle on a flat bottom: celerity and amplitude."""

import numpy as np
import pytest

from conftest import level_ahead, solitary_wave_energy
from uprush import case
from uprush.model import Model
from uprush.simulation import Simulation

D = 0.2
H_OVER_D = 0.2


CONFIGS = {
    "monaghan-kajtar": [],
    "adami-h1.5": ["physics.walls=adami", "particles.h_factor=1.5"],
}


@pytest.fixture(scope="module", params=["monaghan-kajtar", pytest.param("adami-h1.5", marks=pytest.mark.slow)])
def wave_run(request):
    """The wave on the default MK walls, and on Adami walls with h = 1.5 dx (lattice SPH gradient within 0.3 %), after
    the default settling wait (3 s, the paper's; after the 0.3 s of 0.5.17 and before, realisation 0's crest at 5 D
    read 0.896 H above D, against 0.920 H after 3 s); the Adami run, not the default configuration, is marked slow
    (6 min of the suite's 36
    on the slow day of 0.5.5) and runs in `make validate`."""
    gauges = [4 * D, 5 * D, 8 * D]
    c = case.from_dict({
        "name": "flat", "dim": 2,
        "tank": {"depth": D, "beach_angle_deg": 20.0, "l1": 14 * D},
        "wave": {"height_ratio": H_OVER_D},
        "particles": {"spacing": D / 20},
        "physics": {"density_diffusion": True},
        "output": {"gauges": gauges, "sample_interval": 0.005, "runup_min_neighbours": 3},
    })
    c = case.apply_overrides(c, CONFIGS[request.param])
    model = Model(c)
    x0 = model.tank.x_piston
    c = case.apply_overrides(c, [f"output.gauges=[{', '.join(str(x0 + g) for g in gauges)}]"])
    model = Model(c)
    # the crest passes 8D at crest_time; eta stays above H/2 for 2 acosh(sqrt 2) / (k C) = 0.59 s about it
    crest_at_8D = model.wave.crest_time(x0 + 8 * D, x0)
    sim = Simulation(model)
    sim.run(end_time=crest_at_8D + 0.55)
    rows = np.array(sim.rows, dtype=float)
    return model, rows, sim.header


def _crest_time(t, eta):
    """Passage time of the crest: the eta-weighted mean time of the samples above half the peak
    (robust to the particle-scale noise of the highest-particle surface on a flat crest)."""
    ok = np.isfinite(eta)
    t, eta = t[ok], eta[ok]
    top = eta > 0.5 * eta.max()
    return float((t[top] * eta[top]).sum() / eta[top].sum())


def test_celerity(wave_run):
    """Crest travels between x = 4D and 8D at sqrt(g (D + H)) within 5 %.  Measured on MK walls after the default
    3 s of settling (0.5.18, ``particles.realisation`` 0-3): -4.7, -2.4, -0.0 and +1.3 %; after 0.5.17's 0.3 s the
    four draws read -5.4 % (this machine; -3.5 % on 0.5.16's), -0.4, +1.1 and -1.1 %: the crest time of a wave
    4 dx high moves by a few per cent between draws, and a draw on another CPU may fall outside."""
    model, rows, _ = wave_run
    t = rows[:, 0]
    c = 4 * D / (_crest_time(t, rows[:, -1]) - _crest_time(t, rows[:, -3]))
    assert c == pytest.approx(np.sqrt(9.81 * D * (1 + H_OVER_D)), rel=0.05)


def test_amplitude(wave_run):
    """Wave height at 5 D from the paddle within 10 % of H: the crest above the undisturbed level ahead of it (the
    level over the 0.2 s before the front, 3 / (k C) ahead of the crest, where eta = H sech^2(3) = 1 % of H).  On MK
    walls that level lies 0.8-1.8 mm (0.08-0.18 dx) under D, the still-water defect of ``test_still_water``.
    Measured (0.5.18, MK walls, ``particles.realisation`` 0-3): 0.960, 0.960, 0.992, 0.929 H (0.920, 0.923, 0.946,
    0.909 H above D); the wave goes on falling, to 0.82-0.96 H at 8 D.  After 0.5.17's 0.3 s of settling,
    realisation 0 read 0.911 H (0.896 H above D).  Adami walls, h = 1.5 dx, realisation 0: 0.924 H (0.911 H above D;
    0.87 H above D after 0.3 s of settling, 0.5.14)."""
    model, rows, _ = wave_run
    wave, x0 = model.wave, model.tank.x_piston
    t, eta = rows[:, 0], rows[:, -2]
    height = np.nanmax(eta) - level_ahead(t, eta, wave.front_time(x0 + 5 * D, x0))
    assert height == pytest.approx(H_OVER_D * D, rel=0.10)


def test_kinetic_energy(wave_run):
    """Once the paddle has stopped (5.69 s; the run ends at 5.87 s), the water's kinetic energy is the wave's: half its
    energy E = 8 / (3 sqrt 3) rho0 g H^(3/2) D^(3/2) (Munk 1949: at KdV order kinetic and potential alike), 5.40 J per
    metre here, within 15 %: the amplitude test's 10 % of H carried through E ~ H^(3/2).  (The potential energy is no
    test: the paddle's volume, lifted from D/2 to D, adds rho0 g V D / 2 = 40 J to the wave's 5.4 J, and the surface
    settling 1 mm changes it by 3 J.)  Measured (0.5.18, after 3 s of settling): MK, realisations 0-3, 4.90, 5.03, 5.02,
    4.98 J; Adami at h = 1.5 dx 5.48 J (0.008 J of it left from the settling).
    After 0.5.17's 0.3 s: MK 5.08 J, 0.38 J of
    it the settling's."""
    model, rows, header = wave_run
    c = model.case
    assert rows[-1, 0] > model.wave.t_start + model.wave.duration
    H = c.wave.height_ratio * D
    half = 0.5 * solitary_wave_energy(c.physics.rho0, c.physics.g, H, D)
    assert rows[-1, header.index("kinetic")] == pytest.approx(half, rel=0.15)
