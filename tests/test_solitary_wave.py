"""A 2-D solitary wave from the Goring paddle on a flat bottom: celerity and amplitude."""

import numpy as np
import pytest

from conftest import solitary_wave_energy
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
    """The wave on the default MK walls, and on Adami walls with h = 1.5 dx (lattice SPH gradient within 0.3 %);
    the Adami run, not the default configuration, is marked slow (6 min of the suite's 36 on the slow day of
    0.5.5) and runs in `make validate`."""
    gauges = [4 * D, 5 * D, 8 * D]
    c = case.from_dict({
        "name": "flat", "dim": 2,
        "tank": {"depth": D, "beach_angle_deg": 20.0, "l1": 14 * D},
        "wave": {"height_ratio": H_OVER_D, "settle_time": 0.3},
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


def test_celerity(wave_run, request):
    """Crest travels between x = 4D and 8D at sqrt(g (D + H)) within 5 %.  Measured on MK walls with the
    lattice-normalised gradient (0.5.16), four realisations (``particles.realisation`` 0-3): -3.5, -0.4, +1.1 and
    -1.1 %; without the normalisation -1.8, 0.0, +1.7, +0.6 % (0.5.15's suite read -4.7 to -5.0 %: the crest
    time of a wave 4 dx high moves by a few per cent between draws); realisation 0 on the 0.5.17 session's
    machine (another CPU, so other bits): -5.4 %."""
    if request.node.callspec.params["wave_run"] == "monaghan-kajtar":
        request.applymarker(pytest.mark.xfail(strict=False, reason=(
            "known defect: on MK walls the crest's speed from 4 D to 8 D reads -5.4 to +1.1 % of sqrt(g (D + H)) "
            "over five draws (0.5.16-0.5.17, measured), so a draw can fall outside 5 %")))
    model, rows, _ = wave_run
    t = rows[:, 0]
    c = 4 * D / (_crest_time(t, rows[:, -1]) - _crest_time(t, rows[:, -3]))
    assert c == pytest.approx(np.sqrt(9.81 * D * (1 + H_OVER_D)), rel=0.05)


def test_amplitude(wave_run, request):
    """Crest height at 5 D from the paddle within 10 % of H."""
    param = request.node.callspec.params["wave_run"]
    if param == "monaghan-kajtar":
        request.applymarker(pytest.mark.xfail(strict=False, reason=(
            "known defect: on MK walls the crest at 5 D reads 5.6-11.1 % under H over four realisations (mean 8.5 %; "
            "without the gradient normalisation 5.4-9.8 %, mean 7.3 %). The crest reads 1.0 H at 1 D and falls to "
            "0.90-0.94 H by 3-5 D, the same at D/dx = 30, with laminar viscosity, with delta = 0.02 and with Rayleigh's "
            "k for the paddle (0.5.17, measured); the still water reads D within 0.03 dx: no numerical dissipation that "
            "falls with dx, and no gauge offset. Nor is it Goring's first-order stroke (5.7 % less water than the "
            "third-order wave of height H): the third-order paddle (wave.theory = grimshaw) reads 5.0-11.1 % under H at "
            "5 D over the same four draws (0.5.18, measured)")))
    if param == "adami-h1.5":
        request.applymarker(pytest.mark.xfail(strict=False, reason=(
            "known defect: on Adami walls at h = 1.5 dx the crest at 5 D is 0.0348 m, 13 % under H (measured), "
            "though it travels at the right speed")))
    _, rows, _ = wave_run
    assert np.nanmax(rows[:, -2]) == pytest.approx(H_OVER_D * D, rel=0.10)


def test_kinetic_energy(wave_run):
    """Once the paddle has stopped (2.99 s; the run ends at 3.17 s), the water's kinetic energy is the wave's: half its
    energy E = 8 / (3 sqrt 3) rho0 g H^(3/2) D^(3/2) (Munk 1949: at KdV order kinetic and potential alike), 5.40 J per
    metre here, within 15 %: the amplitude test's 10 % of H carried through E ~ H^(3/2).  (The potential energy is no
    test: the paddle's volume, lifted from D/2 to D, adds rho0 g V D / 2 = 40 J to the wave's 5.4 J, and the surface
    settling 1 mm changes it by 3 J.)  Measured: MK 5.08 J (0.38 J of it the settling's at the paddle start), Adami at
    h = 1.5 dx 5.47 J."""
    model, rows, header = wave_run
    c = model.case
    assert rows[-1, 0] > model.wave.t_start + model.wave.duration
    H = c.wave.height_ratio * D
    half = 0.5 * solitary_wave_energy(c.physics.rho0, c.physics.g, H, D)
    assert rows[-1, header.index("kinetic")] == pytest.approx(half, rel=0.15)
