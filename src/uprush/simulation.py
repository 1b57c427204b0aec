"""The simulation: workflow around a ``Model`` (stop conditions, sampling, output, callbacks).

    model = Model(case)
    sim = Simulation(model, out_dir="runs/demo", callbacks=[my_callback])
    summary = sim.run()

Each step advances the model; the run-up gauge reads every step; diagnostics,
breaking detection and callbacks run every ``output.sample_interval``; particle
snapshots every ``output.snapshot_interval``; checkpoints every ``checkpoint_every``
(simulated seconds or wall minutes, see ``checkpoint.Every``) and at the end.

A run that goes unstable (non-finite values, density out of band, a collapsing
time step, a particle leaving the domain, a wall that no longer holds the water) stops with ``InstabilityError`` saying
when, where and what; ``summary.json`` then has ``status = "failed"`` and the
reason, and ``last_good.vtu`` the particles at the last sample that passed every
check.  SIGINT (Ctrl-C) or SIGTERM, or ``request_stop`` (from a callback or another thread),
stops at the end of the current step with a checkpoint and raises ``Interrupted``;
``Simulation.resume`` continues from the checkpoint.
"""

from __future__ import annotations

import signal
import threading
import time
from pathlib import Path
from typing import Callable

import numba
import numpy as np

from . import __version__, checkpoint, diagnostics, droplets, output, profiles
from .droplets import DENSITY_BAND
from . import case as case_mod
from . import params as P
from .breaking import BreakingDetector
from .figures import paddle_figure
from .linear_runup import linear_runup
from .runup import RunupGauge, rest_referenced
from .velocity_gradient import vorticity_magnitude

#: the commit of the code this process runs, read when it was imported: a study's worker may run for
#: hours while the checkout moves on, and a summary must name what computed it
CODE_COMMIT = output.git_commit()

DT_COLLAPSE = 1e-3  # dt below this fraction of the first step means the run is blowing up
#: more reflections (``wall_reflection``) within one sample interval than this fraction of the fluid particles
#: (and at least REFLECTIONS_MIN) mean the wall no longer holds the water: the run stops
REFLECTION_FRACTION, REFLECTIONS_MIN = 1e-3, 10
DEFAULT_CHECKPOINT = checkpoint.Every(10.0, "min")


class InstabilityError(RuntimeError):
    """The run became unstable; ``diagnosis`` says when, where and which quantity."""

    def __init__(self, diagnosis: dict):
        self.diagnosis = diagnosis
        super().__init__(
            f"unstable at t = {diagnosis['t']:.6g} s (step {diagnosis['step']}): {diagnosis['quantity']} — "
            f"{diagnosis['detail']}"
        )


class Interrupted(Exception):
    """The run was stopped (SIGINT, SIGTERM or ``Simulation.request_stop``) after a checkpoint at time ``t``."""

    def __init__(self, t: float, path):
        self.t, self.path = t, path
        super().__init__(f"interrupted at t = {t:.6g} s; checkpoint in {path}")


class Simulation:
    """Runs a model to its end time, sampling diagnostics and writing output into ``out_dir``."""

    def __init__(self, model, out_dir: str | Path | None = None, callbacks: list[Callable] = (), progress=False,
                 checkpoint_every: checkpoint.Every | None = DEFAULT_CHECKPOINT):
        self.model = model
        self.case = model.case
        self.out_dir = Path(out_dir) if out_dir is not None else None
        self.callbacks = list(callbacks)
        self.progress = progress
        nmin = self.case.min_neighbours
        self.runup = RunupGauge(self.case.tank.depth, nmin, model.wave.t_start)
        self.runup_body = RunupGauge(self.case.tank.depth, nmin, model.wave.t_start, min_piece=model.droplet_size)
        tank = model.tank
        self.breaking = BreakingDetector(
            # a depth ahead of the paddle's furthest position: its own splash is not the wave's breaking
            self.case.particles.spacing, tank.x_piston + model.wave.stroke + self.case.tank.depth,
            tank.x_end, tank.width if model.dim == 3 else 0.0, 2.0 * tank.height,
        )
        self.rows: list[list] = []
        self.dt0 = None
        self.wall_s = 0.0
        self.threads = [numba.get_num_threads()]  # numba threads of each leg of the run (resumes append)
        self.dt = 0.0  # the last step taken
        self.next_sample = self.next_snap = model.t
        self.checkpoint_every = checkpoint_every
        self.next_checkpoint = self._first_checkpoint() if checkpoint_every else None
        self._good = None  # (t, pos, vel, rho, ids) at the last sample that passed every check
        self._reflections_checked = model.reflections  # the model's reflection count at the last sample
        self._spray_checked = model.spray_resets  # the model's count of spray given rho0, at the last sample
        self.profile_times = [profiles.model_time(ts, model.wave, tank, self.case.physics.g)
                              for ts in self.case.output.profile_t_star]
        self.next_profile = 0
        self.profile_rows: list[list] = []
        self._stop = False
        self._u_since = 0.0  # the largest attached |v| over the steps since the last sample
        gauges = self.case.output.gauges
        self.header = [
            "t", "shoreline_x", "shoreline_z", "runup", "paddle_x", "paddle_u", "kinetic", "potential",
            "mass", "volume", "dt", "u_max", "omega_max", "droplets_out_of_band", "body_shoreline_x",
            "body_shoreline_z",
        ] + [f"eta_at_{x:g}" for x in gauges]
        self._ep0 = None
        self.snapshots = output.SnapshotSeries(self.out_dir) if self.out_dir else None

    # -- sampling ---------------------------------------------------------
    def sample(self, dt):
        m = self.model
        nmin = self.case.min_neighbours
        ek, ep = diagnostics.energies(m)
        if self._ep0 is None:
            self._ep0 = ep
        u, w = diagnostics.extremes(m, nmin)
        u, self._u_since = max(u, self._u_since), 0.0
        xs, zs = self.runup.last
        xp, up = m.paddle(m.t)
        eta = diagnostics.surface_elevation(m, self.case.output.gauges, nmin)
        volume = float((m.mass / m.rho).sum())
        spray = self._check_density()
        self.rows.append(
            [m.t, xs, zs, zs - self.case.tank.depth, xp, up, ek, ep - self._ep0, m.mass * m.n_fluid, volume,
             dt, u, w, spray, *self.runup_body.last] + eta
        )
        if m.t >= m.wave.t_start:
            self.breaking.update(m.t, m.pos, m.nnb)
        self._check_walls()
        self._check_reflections()
        self._good = (m.t, m.pos, m.vel, m.rho, m.ids)
        for cb in self.callbacks:
            cb(self)

    def _check_density(self) -> int:
        """Stop if a particle of the body of water has rho/rho0 outside ``DENSITY_BAND``; return how many
        particles of detached droplets (``droplets``), which do not stop the run, left it since the previous
        sample (the model gave them rho0 after the step, ``droplets.release_spray``) or are outside it now."""
        m = self.model
        released, self._spray_checked = m.spray_resets - self._spray_checked, m.spray_resets
        bad = droplets.out_of_band(m.rho, self.case.physics.rho0)
        if not bad.size:
            return released
        ratio = m.rho / self.case.physics.rho0
        size = droplets.piece_sizes(m.pos, *m.nlist.rows, 2.0 * m.prm[P.H])[bad]
        body = size >= m.droplet_size
        if body.any():
            k = np.flatnonzero(body)[np.argmax(np.abs(ratio[bad[body]] - 1.0))]
            i = bad[k]
            self._fail("density", f"{body.sum()} particle(s) with rho/rho0 outside {DENSITY_BAND}; worst id "
                       f"{m.ids[i]} rho/rho0 = {ratio[i]:.4g} at {m.pos[i].round(4).tolist()}, in a body of "
                       f"{size[k]} particles")
        return released + int(bad.size)

    def _check_walls(self):
        """Stop if a fluid particle has crossed a wall: below the floor or beach, behind the
        paddle, past the back wall or (3-D) outside the side walls (the lines of wall
        particles, ``tank.wall_offset`` outside the nominal walls).  It crossed since the
        previous sample; its position and velocity say where and how fast."""
        m = self.model
        t = m.tank
        o = t.wall_offset
        x, y, z = m.pos[:, 0], m.pos[:, 1], m.pos[:, 2]
        out = (z < t.wall_bed(x)) | (x < m.paddle(m.t)[0] - o) | (x > t.x_end + o)
        if self.case.dim == 3:
            out |= (y < -o) | (y > t.width + o)
        bad = np.flatnonzero(out)
        if bad.size:
            hint = self._wall_remedy()
            i = bad[np.argmax(np.linalg.norm(m.vel[bad], axis=1))]
            if x[i] > t.x_end + o or z[i] > t.height - 2.0 * t.dx:  # over the top of the beach, not through it
                hint = f"the run-up reached the top of the beach: raise tank.height (now {t.height:.4g} m)"
            since = self._good[0] if self._good else 0.0
            self._fail("wall crossing", f"{bad.size} fluid particle(s) crossed a wall since t = {since:.4g} s; fastest "
                       f"id {m.ids[i]} at {m.pos[i].round(4).tolist()} with velocity {m.vel[i].round(3).tolist()} m/s "
                       f"(wall particles there at z = {float(t.wall_bed(x[i])):.4g} m); {hint}")

    def _check_reflections(self):
        """Stop if more particles got through the walls since the previous sample than ``REFLECTION_FRACTION`` of the
        fluid (at least ``REFLECTIONS_MIN``): a wall that reflects that many no longer holds the water."""
        m = self.model
        new, self._reflections_checked = m.reflections - self._reflections_checked, m.reflections
        if new > max(REFLECTIONS_MIN, REFLECTION_FRACTION * m.n_fluid):
            t, i, pos, speed = m.last_reflection
            since = self._good[0] if self._good else 0.0
            self._fail("wall crossing",
                       f"{new} fluid particle reflections at the walls since t = {since:.4g} s (more than "
                       f"{REFLECTION_FRACTION:g} of the {m.n_fluid} fluid particles): the wall force does not hold the "
                       f"water; the last, at t = {t:.4g} s, id {i} at {pos}, hit the wall at {speed:.3g} m/s; "
                       f"{self._wall_remedy()}")

    def _wall_remedy(self) -> str:
        """What holds particles off a wall that let them through (the wall-crossing diagnoses and caveat)."""
        return ("lower time.cfl or raise physics.c0" if self.model.adami
                else "raise physics.wall_k_factor or lower time.cfl")

    def _fail(self, quantity, detail):
        m = self.model
        raise InstabilityError({"t": m.t, "step": m.steps, "quantity": quantity, "detail": detail})

    def _checked_dt(self):
        m = self.model
        fixed = self.case.time.fixed_dt
        dt = m.stable_dt()
        if not np.isfinite(dt):
            bad = np.flatnonzero(~np.isfinite(m.acc).all(axis=1) | ~np.isfinite(m.vel).all(axis=1))
            i = bad[0] if bad.size else 0
            self._fail("non-finite velocity or acceleration",
                       f"{bad.size} particle(s), first id {m.ids[i]} at {m.pos[i].tolist()}")
        if fixed:
            return fixed
        if self.dt0 is None:
            self.dt0 = dt
        elif dt < DT_COLLAPSE * self.dt0:
            i = int(np.argmax((m.acc**2).sum(axis=1)))
            self._fail("time step", f"dt = {dt:.3g} s fell below {DT_COLLAPSE:g} x the first step; largest "
                       f"acceleration {np.linalg.norm(m.acc[i]):.3g} m/s^2 on id {m.ids[i]} at "
                       f"{m.pos[i].round(4).tolist()}")
        return dt

    def snapshot(self):
        m = self.model
        grad = m.compute_gradient()
        self.snapshots.write(m.t, m.pos, {
            **self._particle_fields(m.vel, m.rho, m.ids),
            "vorticity": vorticity_magnitude(grad), "neighbours": m.nnb.astype(np.int32),
        })

    def _particle_fields(self, vel, rho, ids) -> dict:
        """Point data every particle file carries: velocity, speed, density, pressure, id."""
        return {"velocity": vel, "speed": np.sqrt((vel**2).sum(axis=1)), "density": rho,
                "pressure": self.model.pressure(rho), "id": ids.astype(np.int64)}

    PROFILE_HEADER = ["t_star", "t", "x", "x_over_d", "eta_over_d"]

    def record_profile(self):
        """Free-surface profile at the next requested t* (see ``profiles``)."""
        m = self.model
        ts = self.case.output.profile_t_star[self.next_profile]
        x, eta = profiles.surface_profile(m.pos, m.nnb, self.case.min_neighbours, self.case.particles.spacing,
                                          self.case.tank.depth, m.tank.x_end)
        xd, ed = profiles.to_lab(x, eta, m.tank)
        self.profile_rows += [[ts, m.t, a, b, c] for a, b, c in zip(x, xd, ed)]
        self.next_profile += 1

    # -- checkpoints ------------------------------------------------------
    def state(self) -> dict:
        """The workflow state a checkpoint needs (the model's is in ``Model.state``)."""
        return {
            "R": self.runup.R, "t_R": self.runup.t_R, "x_R": self.runup.x_R, "last": list(self.runup.last),
            "body": [self.runup_body.R, self.runup_body.t_R, self.runup_body.x_R, *self.runup_body.last],
            "dt0": self.dt0, "dt": self.dt,
            "ep0": self._ep0, "reflections_checked": self._reflections_checked, "spray_checked": self._spray_checked,
            "t_break": self.breaking.t_break, "where": self.breaking.where, "strip_y": self.breaking.strip_y,
            "strips": self.breaking.strips, "u_since": self._u_since,
            "next_sample": self.next_sample, "next_snap": self.next_snap, "wall_s": self.wall_s,
            "threads": self.threads,
            "snapshots": self.snapshots.entries if self.snapshots else [],
            "rows": np.array(self.rows, dtype=np.float64).reshape(len(self.rows), len(self.header)),
            "next_profile": self.next_profile,
            "profile_rows": np.array(self.profile_rows, dtype=np.float64).reshape(len(self.profile_rows), 5),
        }

    def set_state(self, d: dict):
        self.runup.R, self.runup.t_R, self.runup.x_R = d["R"], d["t_R"], d["x_R"]
        self.runup.last = tuple(d["last"])
        b = self.runup_body
        b.R, b.t_R, b.x_R, *last = (float(v) for v in d["body"])
        b.last = tuple(last)
        self.dt0, self.dt, self._ep0 = d["dt0"], d["dt"], d["ep0"]
        self._reflections_checked = d.get("reflections_checked", self.model.reflections)  # none before 0.5.15
        self._spray_checked = d.get("spray_checked", self.model.spray_resets)  # none before 0.5.17
        self.breaking.t_break = d["t_break"]
        self.breaking.where = tuple(d["where"]) if d["where"] is not None else None
        self.breaking.strip_y = tuple(d["strip_y"]) if d.get("strip_y") is not None else None  # none before 0.5.23
        self.breaking.strips = list(d["strips"]) if d.get("strips") is not None else None
        self._u_since = d.get("u_since", 0.0)  # checkpoints before 0.5.6: the sampled u_max alone
        self.next_sample, self.next_snap, self.wall_s = d["next_sample"], d["next_snap"], d["wall_s"]
        before = [int(k) for k in d.get("threads", [])]  # checkpoints before 0.5.11 did not say
        self.threads = before + [k for k in self.threads if not before or k != before[-1]]
        if self.snapshots:
            self.snapshots.entries = [tuple(e) for e in d["snapshots"]]
        count = self.header.index("droplets_out_of_band")  # the one integer column: write it as it was written
        self.rows = [r[:count] + [int(r[count])] + r[count + 1:] for r in np.asarray(d["rows"]).tolist()]
        self.next_profile = d["next_profile"]
        self.profile_rows = [list(r) for r in np.asarray(d["profile_rows"]).tolist()]
        if self.checkpoint_every:
            self.next_checkpoint = self._first_checkpoint()

    @classmethod
    def resume(cls, out_dir, model_factory, **kwargs) -> "Simulation":
        """The simulation of ``out_dir/checkpoint.h5``, ready to ``run`` on.

        ``model_factory(case)`` builds the model (``Model``); its state is then replaced by the checkpoint's.
        """
        path = Path(out_dir) / checkpoint.FILENAME
        c = case_mod.stored_from_toml(checkpoint.read_case_toml(path))  # an older uprush's checkpoint as it was meant
        model = model_factory(c)
        model_state, sim_state = checkpoint.load(path)
        try:
            model.set_state(model_state)
        except (KeyError, ValueError) as err:
            raise checkpoint.CheckpointError(f"{path}: does not fit its case ({err})") from None
        sim = cls(model, out_dir=out_dir, **kwargs)
        sim.set_state(sim_state)
        return sim

    def request_stop(self):
        """Stop at the end of the current step with a checkpoint and raise ``Interrupted``, as SIGINT does (a study's
        worker, which gets no signal, calls it from a watcher thread: ``sweep``)."""
        self._stop = True

    def thread_caveat(self) -> str | None:
        """What a resume with another thread count changes, or None: the rate loop's sums depend on the thread
        count in the last bits (``pair_sums``), so the run is the same physics as an uninterrupted one but not
        the same bits, and a chaotic quantity such as R/D can land on another realisation (a few per cent)."""
        if len(set(self.threads)) < 2:
            return None
        legs = ", then ".join(str(k) for k in self.threads)
        return (f"resumed on another numba thread count ({legs} threads): the same physics as an uninterrupted run, "
                "but its sums differ in the last bits, so R/D and the maxima can land on another realisation of the "
                "run (a few per cent); resume with the first leg's --threads to continue it bit for bit")

    def reflection_caveat(self) -> str | None:
        """What the wall reflections (``wall_reflection``) of this run mean, or None if there were none."""
        m = self.model
        if not m.reflections:
            return None
        last = ""
        if m.last_reflection:  # not kept in a checkpoint: a resumed run knows it from its own reflections only
            t, i, pos, speed = m.last_reflection
            last = f"; the last at t = {t:.4g} s, id {i} at {pos}, {speed:.3g} m/s into the wall"
        return (f"{m.reflections} time(s) a fluid particle got through the wall force and was reflected at the wall "
                f"plane (the first at t = {m.first_reflection_t:.4g} s{last}): the run is complete, but there the wall "
                "held the water kinematically, "
                f"not by its force; {self._wall_remedy()} for a run without")

    def write_checkpoint(self):
        checkpoint.save(self.out_dir / checkpoint.FILENAME, self.model, self.state(), self.case.to_toml())
        self.write_tables()

    def write_tables(self):
        output.write_csv(self.out_dir / "timeseries.csv", self.header, self.rows)
        if self.profile_times:
            output.write_csv(self.out_dir / "profiles.csv", self.PROFILE_HEADER, self.profile_rows)

    def _first_checkpoint(self) -> float:
        """When the first checkpoint of this run is due: simulated seconds from now, or wall minutes from the
        start of ``run`` (a resumed run's clock starts again)."""
        every = self.checkpoint_every
        return (self.model.t if every.unit == "s" else 0.0) + every.value

    def _checkpoint_due(self, wall_start) -> bool:
        every = self.checkpoint_every
        if not (every and self.out_dir):
            return False
        now = self.model.t if every.unit == "s" else (time.perf_counter() - wall_start) / 60.0
        if now >= self.next_checkpoint - 1e-12:
            self.next_checkpoint = now + every.value
            return True
        return False

    # -- the loop ---------------------------------------------------------
    def run(self, end_time: float | None = None) -> dict:
        """Step to ``end_time`` (default: the case's end) and return the summary; see the module docstring."""
        m = self.model
        end = end_time if end_time is not None else m.resolved.end_time
        max_steps = self.case.time.max_steps
        out = self.case.output
        if self.out_dir:
            self.out_dir.mkdir(parents=True, exist_ok=True)
            output.write_points_vtu(self.out_dir / "walls.vtu", m.wpos, {"velocity": m.wvel})
        start = time.perf_counter()
        wall0 = self.wall_s
        bar = _Progress(end, m.t) if self.progress else None
        steps0 = m.steps
        restore = self._catch_sigint()
        try:
            while m.t < end - 1e-12 and (max_steps is None or m.steps < max_steps):
                if m.t >= self.next_sample - 1e-12:
                    self.sample(self.dt)
                    self.next_sample += out.sample_interval
                if self.snapshots and m.t >= self.next_snap - 1e-12:
                    self.snapshot()
                    self.next_snap += out.snapshot_interval
                if self._stop or self._checkpoint_due(start):
                    self.wall_s = wall0 + time.perf_counter() - start
                    self.write_checkpoint()
                    if self._stop:
                        raise Interrupted(m.t, self.out_dir / checkpoint.FILENAME)
                self.dt = self._checked_dt()
                try:
                    m.step(self.dt)
                except ValueError as err:  # a particle left the cell grid
                    self._fail("position", str(err))
                except FloatingPointError as err:  # the step outran the Verlet-list skin
                    self._fail("time step", str(err))
                self.update_runup()
                self._u_since = max(self._u_since, diagnostics.max_speed(m.vel, m.nnb, self.case.min_neighbours))
                if self.next_profile < len(self.profile_times) and m.t >= self.profile_times[self.next_profile]:
                    self.record_profile()
                if bar:
                    bar.update(m.t, m.steps - steps0, time.perf_counter() - start)
            if not self.rows or self.rows[-1][0] < m.t:  # a resumed finished run has its last sample already
                self.sample(self.dt)
            if self.snapshots and (not self.snapshots.entries or self.snapshots.entries[-1][0] < m.t):
                self.snapshot()
        except InstabilityError as err:
            self.wall_s = wall0 + time.perf_counter() - start
            if self.out_dir:
                self._write_failure(err)
            raise
        except Interrupted:
            self.wall_s = wall0 + time.perf_counter() - start
            self.write_outputs(self.summary(status="interrupted"))
            raise
        finally:
            restore()
            if bar:
                bar.close()
        self.wall_s = wall0 + time.perf_counter() - start
        summary = self.summary()
        if self.out_dir:
            self.write_checkpoint()
            self.write_outputs(summary)
        return summary

    def _catch_sigint(self):
        """Turn SIGINT and SIGTERM (a batch system's wall-time warning) into a clean stop at the next
        step boundary; return the function that undoes it."""
        if threading.current_thread() is not threading.main_thread() or not self.out_dir:
            return lambda: None

        def handler(signum, frame):
            if self._stop:  # a second signal: stop now
                raise KeyboardInterrupt
            self._stop = True

        old = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
        return lambda: [signal.signal(sig, h) for sig, h in old.items()]

    def _write_failure(self, err: InstabilityError):
        """summary.json with status failed, the time series so far, and the last good particles."""
        if self._good is not None:
            t, pos, vel, rho, ids = self._good
            output.write_points_vtu(self.out_dir / "last_good.vtu", pos, self._particle_fields(vel, rho, ids))
        self.write_outputs(self.summary(status="failed", reason=err.diagnosis))

    def update_runup(self):
        """Measure the shoreline with both run-up gauges (the paper's and the body of water's); every step."""
        m = self.model
        self.runup.update(m.t, m.pos, m.nnb)
        self.runup_body.update(m.t, m.pos, m.nnb, m.nlist.rows, 2.0 * m.prm[P.H])

    def _kinetic_at(self, t: float) -> float:
        """Kinetic energy (J, per metre of width in 2-D) at the last sample at or before ``t`` (nan if none):
        at the paddle start it says how still the settled water is (on MK walls it is not: README)."""
        k = self.header.index("kinetic")
        before = [r[k] for r in self.rows if r[0] <= t + 1e-12]
        return float(before[-1]) if before else float("nan")

    def _kinetic_mean_before(self, t: float, span: float = 1.0) -> float:
        """Mean kinetic energy (J, per metre in 2-D) of the samples in (t - span, t] (nan if none): how still the
        water is when the paddle starts, robust to the sample-to-sample swing a density filter can cause (the
        Shepard filter every 20 steps: 0.15-2.2 J between 0.01 s samples in the demo tank, 0.5-0.6 J mean)."""
        k = self.header.index("kinetic")
        window = [r[k] for r in self.rows if t - span < r[0] <= t + 1e-12]
        return float(np.mean(window)) if window else float("nan")

    def _maxima(self, column: str) -> dict:
        """The wave's maximum of a sampled ``column`` (from the paddle start on, as the run-up: not the lattice's
        start-up while settling), its time, and the settling's maximum apart."""
        k = self.header.index(column)
        rows = np.array([(r[0], r[k]) for r in self.rows], dtype=float).reshape(-1, 2)
        v, t, settling = diagnostics.maxima_about(rows[:, 0], rows[:, 1], self.model.wave.t_start)
        return {column: 0.0 if v is None else v, f"t_{column}_s": float("nan") if t is None else t,
                f"{column}_settling": float("nan") if settling is None else settling}

    def summary(self, status: str = "completed", reason: dict | None = None) -> dict:
        m = self.model
        D = self.case.tank.depth
        R = self.runup.R
        rows = np.array([r[:3] for r in self.rows], dtype=float).reshape(-1, 3)
        R_rest, t_rest, z_rest = rest_referenced(rows[:, 0], rows[:, 2], m.wave.t_start)
        # what the run itself found (the case's own caveats are known, and printed, before it starts)
        run_caveats = [c for c in (self.thread_caveat(), self.reflection_caveat()) if c]
        return {
            "status": status,
            "reason": reason,
            "uprush": {"version": __version__, "commit": CODE_COMMIT},
            "R_over_D": R / D,
            "runup_m": R,
            "t_runup_s": self.runup.t_R,
            "x_runup_m": self.runup.x_R,
            "runup_counted_from_s": self.runup.t_start,
            "R_over_D_rest": R_rest / D,
            "R_over_D_body": self.runup_body.R / D,
            "t_runup_body_s": self.runup_body.t_R,
            "x_runup_body_m": self.runup_body.x_R,
            "t_runup_rest_s": t_rest,
            "shoreline_rest_offset_m": z_rest - D,
            "kinetic_at_paddle_start_J": self._kinetic_at(m.wave.t_start),
            "kinetic_last_second_of_settling_J": self._kinetic_mean_before(m.wave.t_start),
            **self._maxima("u_max"),
            **self._maxima("omega_max"),
            "last_good_t_s": self._good[0] if self._good else None,
            "droplets_out_of_band_max": int(max((r[13] for r in self.rows), default=0)),
            "spray_density_resets": m.spray_resets,
            "wall_reflections": m.reflections,
            "t_first_reflection_s": None if m.reflections == 0 else m.first_reflection_t,
            "breaking": self.breaking.regime(self.runup_body.t_R),  # the body of water's run-up time
            "t_break_s": self.breaking.t_break,
            "break_xz_m": self.breaking.where,
            "break_strip_y_m": self.breaking.strip_y,  # 3-D: the span across the tank of the first overturned column
            "break_strips": self.breaking.strips,  # [strips with an overturned column in that sample, strips in all]
            "n_fluid": m.n_fluid,
            "n_wall": m.n_wall,
            "steps": m.steps,
            "sim_time_s": m.t,
            "wall_s": self.wall_s,
            "particle_steps_per_s": (m.n_fluid + m.n_wall) * m.steps / self.wall_s if self.wall_s else 0.0,
            "wall_s_per_sim_s": self.wall_s / max(m.t, 1e-300),
            "runup_law_R_over_D": m.resolved.runup_law_R_over_D,
            "linear_theory_R_over_D": linear_runup(self.case.wave.height_ratio, self.case.tank.beach_angle_deg),
            "numba_threads": self.threads,
            "caveats": (case_mod.caveats(self.case, m.resolved, end_time=m.t) if status == "completed" else [])
            + run_caveats,
            "run_caveats": run_caveats,
            "resolved": m.resolved.as_dict(),
            "tank": {"l1": m.tank.l1, "l2": m.tank.l2, "width": m.tank.width if m.dim == 3 else None,
                     "height": m.tank.height, "x_toe": m.tank.x_toe, "x_shore": m.tank.x_shore,
                     "x_piston": m.tank.x_piston},
            "case": self.case.model_dump(mode="json"),
        }

    def write_outputs(self, summary):
        """The tables, the paddle figure, then ``summary.json``: last, since its status marks the run done."""
        d = self.out_dir
        self.write_tables()
        ts = np.array([[r[0], r[4], r[5]] for r in self.rows]) if self.rows else np.zeros((0, 3))
        paddle_figure(d / "paddle.png", self.model.wave, ts[:, 0], ts[:, 1] - self.model.tank.x_piston, ts[:, 2],
                      title=f"{self.case.name} ({self.case.dim}-D): paddle motion")
        output.write_json(d / "summary.json", summary)


class _Progress:
    """rich progress bar: simulated time, steps/s and ETA."""

    def __init__(self, end, t0):
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        self.p = Progress(
            TextColumn("[bold]t = {task.fields[t]:.3f} / {task.total:.3f} s"), BarColumn(),
            TextColumn("{task.fields[rate]:.0f} steps/s"), TimeRemainingColumn(),
        )
        self.p.start()
        self.task = self.p.add_task("run", total=end, completed=t0, t=t0, rate=0.0)
        self.last = 0.0

    def update(self, t, steps, elapsed):
        if elapsed - self.last > 0.25:
            self.last = elapsed
            self.p.update(self.task, completed=t, t=t, rate=steps / max(elapsed, 1e-9))

    def close(self):
        self.p.stop()
