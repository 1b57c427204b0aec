"""The model: particle state and physics, advanced by the Monaghan (1989) predictor-corrector.

    predictor:  v* = v^n + dt/2 a(x^n, v^n, rho^n),  x* = x^n + dt/2 v^n,  rho* = rho^n + dt/2 D^n
    corrector:  v^{n+1} = v^n + dt a(x*, v*, rho*),  x^{n+1} = x^n + dt (v^n + dt/2 a*),
                rho^{n+1} = rho^n + dt D*

(the corrector's half step followed by the extrapolation f^{n+1} = 2 f^{n+1/2} - f^n).
Two force evaluations per step.  The SPS stress needs a velocity-gradient pass of its
own; it is computed once per step, at the midpoint, and the predictor uses the one of
the step before (t^n - dt/2): an O(dt) error in the predictor's rates only, which
changes the midpoint state by O(dt^2), so the scheme stays second order.
Time step (Monaghan 1992; Morris et al. 1997):

    dt = min(CFL h / (c0 + |v|_max), CFL sqrt(h / |a|_max), 0.125 h^2 / (nu + nu_t,max)).

While the water settles before the paddle starts, velocities are damped,
v <- v exp(-dt / tau) after each step (dynamic relaxation, ``wave.settle_damping``; by
default tau damps the tank's gravest seiche critically, ``case.seiche_damping_time``,
0.37 s in the demo tank): the fluid relaxes to the gaps the wall forces impose without
sloshing.  The damping acts until ``wave.settle_damping_time`` (default: the whole wait).
On MK walls the tank has no state of rest: the bed row on the beach is pushed up the
slope (``boundary``), so released water starts to circulate again (measured: 1-2 J in
the demo tank), whenever the damping stops.

After each step a particle of a detached droplet (``droplets``) whose density has left the
weakly compressible band is given rho0, the air's pressure (``droplets.release_spray``).

The model knows no workflow: ``Simulation`` decides when to sample and write.
"""

from __future__ import annotations

import numpy as np

from . import droplets, eos, pair_sums, wall_pressure, wall_reflection
from . import params as P
from .case import Case, gradient_norm, resolve
from .density_filter import shepard_density
from .forces import build_rates
from .kernels import wendland_alpha
from .neighbours import CellGrid, bin_particles, half_start, max_norm, neighbour_list
from .tank import build_tank
from .velocity_gradient import build_velocity_gradient
from .viscosity import sps_stress
from .wavemaker import paddle

LIST_MARGIN = 1.15  # Verlet-list radius / 2h: the skin 0.15 x 2h lets a list serve several steps
CELLS_PER_RADIUS = 2  # list radius / cell side: finer cells test fewer candidates per list
ZERO = np.zeros((1, 3))
FLUID_ARRAYS = ("pos", "vel", "rho", "ids", "acc", "drho", "nnb", "pos_built")
WALL_ARRAYS = ("wpos", "wvel", "wacc", "wpr", "wrho", "w_piston", "w_x0", "wpos_built")


class Model:
    """Fluid and wall particles of one case and the physics that moves them."""

    def __init__(self, case: Case):
        self.case = case
        self.resolved = r = resolve(case)
        ph = case.physics
        self.dim = case.dim
        dx = case.particles.spacing
        self.adami = ph.walls == "adami"
        self.wall_ratio = 1.0 if self.adami else ph.wall_spacing_ratio
        self.tank = build_tank(
            dim=case.dim, dx=dx, D=case.tank.depth, H=r.H, h=r.h, beta_deg=case.tank.beach_angle_deg,
            width=case.tank.width, l1=r.l1, height=r.height, wall_ratio=self.wall_ratio, wall_offset=r.wall_offset,
            wall_layers=wall_pressure.n_layers(dx, r.h) if self.adami else 1, rho0=ph.rho0, c0=r.c0, g=ph.g,
            beach_layer=case.tank.beach_layer,
        )
        self.wave = paddle(case.wave.theory, r.H, case.tank.depth, ph.g, t_start=case.wave.settle_time)
        damp = case.wave.settle_damping_time
        self.damping_until = self.wave.t_start if damp is None else min(damp, self.wave.t_start)
        self._paddle_at = (None, 0.0, 0.0)
        self.mass = self.tank.mass
        beta_w = self.wall_ratio
        self.b = eos.tait_b(ph.rho0, r.c0)
        self.gradient_norm = gradient_norm(case)  # divides every kernel gradient (physics.gradient_normalisation)
        self.prm = P.pack(
            h=r.h, alpha=wendland_alpha(self.dim, r.h), mass=self.mass,
            wall_mass=self.mass / beta_w ** (self.dim - 1), c0=r.c0, rho0=ph.rho0,
            nu=ph.nu, alpha_av=ph.alpha, delta=ph.delta, mk_k=r.mk_k / beta_w ** (self.dim - 1),
            gz=-ph.g, cs_dx2=(ph.smagorinsky * dx) ** 2, ci_dx2=ph.blin * dx * dx, tait_b=self.b,
            alpha_wall=ph.wall_friction,
            grad_alpha=wendland_alpha(self.dim, r.h) / self.gradient_norm,
        )
        self._rates = build_rates(
            ph.viscosity, ph.diffusion_form if ph.density_diffusion else None, ph.walls, ph.wall_friction > 0
        )
        self.sps = ph.viscosity == "sps"
        self._velocity_gradient = build_velocity_gradient(self.dim)
        self.filter_every = 0 if ph.density_filter == "none" else ph.filter_interval
        self.filter_hydrostatic = 1.0 if ph.density_filter == "shepard-dynamic" else 0.0

        lo, hi = self.tank.bounds
        hi = hi.copy()
        hi[2] = 2.0 * self.tank.height  # room for splash above the tank
        self.list_radius = 2.0 * r.h * LIST_MARGIN
        self.grid = CellGrid.covering(lo, hi, self.list_radius / CELLS_PER_RADIUS, self.dim)

        n = len(self.tank.fluid_pos)
        self.pos = self.tank.fluid_pos.copy()
        if case.particles.realisation:
            self.pos += self.realisation_shift(case.particles.realisation, n, self.dim, dx)
        self.vel = np.zeros((n, 3))
        self.rho = self.tank.fluid_rho.copy()
        self.ids = np.arange(n)
        self.wpos = self.tank.wall_pos.copy()
        self.wvel = np.zeros_like(self.wpos)
        self.w_piston = self.tank.wall_is_piston.copy()
        self.w_x0 = self.wpos[:, 0].copy()  # rest x of each wall particle
        self.wacc = np.zeros_like(self.wpos)
        self.wpr = np.zeros(len(self.wpos))  # p / rho^2 and rho of the wall particles (Adami walls)
        self.wrho = np.full(len(self.wpos), ph.rho0)

        self.acc = np.zeros((n, 3))
        self.drho = np.zeros(n)
        self.nnb = np.zeros(n, dtype=np.int64)
        self.tau = np.zeros((n if self.sps else 1, 6))
        self.grad = np.zeros((n, 3, 3))
        self.nu_t_max = 0.0
        self.t = 0.0
        self.steps = 0
        self.walls = wall_reflection.planes(self.tank, self.dim, self.tank.x_piston, 0.0)
        self.reflections = 0  # fluid particles reflected at a wall plane so far (``wall_reflection``)
        self.first_reflection_t = float("nan")
        self.last_reflection = None  # (t, id, position, speed into the wall) of the fastest in the last step with any
        self.droplet_size = droplets.full_support(case.particles.h_factor, self.dim)
        self.spray_resets = 0  # droplet particles given rho0 after leaving the density band so far (``droplets``)
        self.rebuilds = 0  # Verlet-list builds (diagnostic; not part of the state)
        self.nlist = self.wlist = self.flist = None  # Verlet lists (neighbours.VerletList)
        self.nhalf = None  # where each row of nlist reaches the targets j > i
        self.pairbuf = None  # per-thread sums of the symmetric pair loops (pair_sums)
        self._rebuild()
        self.evaluate(self.pos, self.vel, self.rho, self.t)

    #: largest displacement of a fluid particle from the lattice in a realisation k > 0, a fraction of dx
    REALISATION_SHIFT = 1e-6

    @classmethod
    def realisation_shift(cls, k: int, n: int, dim: int, dx: float) -> np.ndarray:
        """Displacements of realisation k (``particles.realisation``): uniform in +-REALISATION_SHIFT dx per
        coordinate (y = 0 in 2-D), seed k.  Far below any physical length, far above round-off: SPH particles
        are chaotic, so a run-up gauge that follows one particle, or a maximum, lands elsewhere (a few per
        cent of R/D), as a change of thread count or CPU does; an ensemble of k says how far."""
        shift = cls.REALISATION_SHIFT * dx * np.random.default_rng(k).uniform(-1.0, 1.0, (n, 3))
        if dim == 2:
            shift[:, 1] = 0.0
        return shift

    # -- state ------------------------------------------------------------
    #: arrays that, with t, steps and nu_t_max, determine every later step bit for bit: the
    #: particle state, the rates of the last evaluation (the next dt and the run-up gauge
    #: read them) and the positions at the last list build (the cell tables and Verlet
    #: lists are rebuilt from them)
    STATE = ("pos", "vel", "rho", "ids", "acc", "nnb", "pos_built",
             "wpos", "wvel", "w_piston", "w_x0", "wpos_built")

    def state(self) -> dict:
        """Everything a checkpoint needs to continue this model exactly."""
        d = {name: getattr(self, name) for name in self.STATE}
        d.update(t=self.t, steps=self.steps, nu_t_max=self.nu_t_max, reflections=self.reflections,
                 first_reflection_t=self.first_reflection_t, spray_resets=self.spray_resets)
        if self.sps:
            d["tau"] = self.tau  # the SPS stress of the last midpoint, which the next predictor uses
        return d

    def set_state(self, d: dict):
        """Restore a ``state()`` (from a model built from the same case)."""
        d = dict(d)
        d.setdefault("pos_built", d["pos"])  # checkpoints of uprush < 0.2 kept no list positions
        d.setdefault("wpos_built", d["wpos"])
        for name in self.STATE:
            old = getattr(self, name)
            new = np.asarray(d[name], dtype=old.dtype)
            if name in ("pos", "wpos") and new.shape != old.shape:
                raise ValueError(f"checkpoint has {new.shape[0]} {name} rows, this case builds {old.shape[0]}")
            setattr(self, name, new)
        self.t, self.steps, self.nu_t_max = float(d["t"]), int(d["steps"]), float(d["nu_t_max"])
        self.reflections = int(d.get("reflections", 0))  # checkpoints before 0.5.15 had none
        self.first_reflection_t = float(d.get("first_reflection_t", float("nan")))
        self.spray_resets = int(d.get("spray_resets", 0))  # checkpoints before 0.5.17 had none
        if self.sps and "tau" in d:
            self.tau = np.asarray(d["tau"], dtype=float)
        self._index()
        if self.sps and "tau" not in d:  # a checkpoint of uprush < 0.5.2: the stress at its state
            self.nu_t_max = sps_stress(self.compute_gradient(self.pos, self.vel, self.rho),
                                       self.rho, self.prm, self.tau)

    # -- geometry ---------------------------------------------------------
    @property
    def n_fluid(self) -> int:
        return len(self.pos)

    @property
    def n_wall(self) -> int:
        return len(self.wpos)

    def paddle(self, t):
        """Paddle x position and velocity at time t (the last answer is kept: a step asks three times)."""
        if t != self._paddle_at[0]:
            x, u = self.wave.motion(t)
            self._paddle_at = (t, self.tank.x_piston + x, u)
        return self._paddle_at[1:]

    def _move_piston(self, t):
        xp, up = self.paddle(t)
        sel = self.w_piston
        self.wpos[sel, 0] = self.w_x0[sel] + (xp - self.tank.x_piston)
        self.wvel[sel, 0] = up
        if self.adami:
            self.wacc[sel, 0] = float(self.wave.acceleration(t))

    @property
    def skin(self) -> float:
        """Verlet-list radius minus the kernel support 2h."""
        return self.list_radius - 2.0 * self.prm[P.H]

    def _rebuild(self):
        """New Verlet lists at the current positions."""
        self.pos_built = self.pos.copy()
        self.wpos_built = self.wpos.copy()
        self._index()

    def _index(self):
        """Sort the particles by the cells of their positions at the last build and list the pairs there.

        Every per-particle array is permuted alike, so this leaves the model's meaning
        unchanged; repeated, it is the identity (the sort is stable).  A list of radius
        R = 2h x LIST_MARGIN holds every pair closer than 2h while no particle has moved
        more than skin/2 = (R - 2h)/2 since the build, and fluid + wall displacement
        stays under the skin: ``step`` rebuilds before either can happen.
        """
        _, order, self.cstart = bin_particles(self.pos_built, self.grid)
        for name in FLUID_ARRAYS + (("tau",) if self.sps else ()):  # np.take: 4x a[order] on (n, 3) rows
            setattr(self, name, np.take(getattr(self, name), order, axis=0))
        _, worder, self.wstart = bin_particles(self.wpos_built, self.grid)
        for name in WALL_ARRAYS:
            setattr(self, name, np.take(getattr(self, name), worder, axis=0))
        args = (self.grid, self.list_radius)
        self.nlist = neighbour_list(self.pos_built, self.pos_built, self.cstart, *args, True, self.nlist)
        if self.nhalf is None or len(self.nhalf) != self.n_fluid:
            self.nhalf = np.empty(self.n_fluid, dtype=np.int64)
        half_start(*self.nlist.rows, self.nhalf)
        self.wlist = neighbour_list(self.pos_built, self.wpos_built, self.wstart, *args, False, self.wlist)
        if self.adami:  # wall-to-fluid pairs, for the wall pressure
            self.flist = neighbour_list(self.wpos_built, self.pos_built, self.cstart, *args, False, self.flist)
        self.rebuilds += 1

    # -- physics ----------------------------------------------------------
    def pressure(self, rho=None):
        return eos.pressure(self.rho if rho is None else rho, self.case.physics.rho0, self.b)

    def compute_gradient(self, pos=None, vel=None, rho=None):
        """Velocity gradient of every fluid particle into ``self.grad``.

        Without arguments, at the current state (diagnostics call it between steps),
        with new lists if the particles have moved too far for the old ones.
        """
        if pos is None and 2.0 * max_norm(self.pos, self.pos_built) > self.skin:
            self._rebuild()
        rho = self.rho if rho is None else rho
        self._velocity_gradient(
            self.pos if pos is None else pos, self.vel if vel is None else vel, self.mass / rho,
            *self.nlist.rows, self.prm, self.grad,
        )
        return self.grad

    def evaluate(self, pos, vel, rho, t, stress=True):
        """Rates (drho, acc, nnb) for the given fluid state at time t; with SPS and ``stress`` also the SPS
        stress of that state first (without: the stress last computed)."""
        self._move_piston(t)
        if self.sps and stress:
            self.compute_gradient(pos, vel, rho)
            self.nu_t_max = sps_stress(self.grad, rho, self.prm, self.tau)
        p = self.pressure(rho)
        if self.adami:
            wall_pressure.extrapolate(self.wpos, self.wacc, pos, rho, p, *self.flist.rows,
                                      self.prm, self.wpr, self.wrho)
        self.pairbuf = pair_sums.workspace(self.pairbuf, self.n_fluid)
        self._rates(
            pos, vel, rho, p / (rho * rho), self.tau, self.nhalf, self.nlist.end, self.nlist.idx,
            self.wpos, self.wvel, self.wpr, self.wrho, *self.wlist.rows,
            self.prm, self.pairbuf, self.drho, self.acc, self.nnb,
        )

    def _reflect(self, t):
        """Reflect the particles that got through a wall during the step ending at t (``wall_reflection``)."""
        xp, up = self.paddle(t)
        self.walls[2, wall_reflection.C] = xp - self.tank.wall_offset
        self.walls[2, wall_reflection.UN] = up
        n, i, speed = wall_reflection.reflect(self.pos, self.vel, self.walls, self.tank.height,
                                              self.tank.x_end + self.tank.wall_offset)
        if n:
            if not self.reflections:
                self.first_reflection_t = t
            self.reflections += n
            self.last_reflection = (t, int(self.ids[i]), self.pos[i].round(4).tolist(), float(speed))

    def stable_dt(self) -> float:
        """CFL, force and viscous limits on the time step (from the last evaluation)."""
        h = self.prm[P.H]
        cfl = self.case.time.cfl
        vmax = max_norm(self.vel, ZERO)
        amax = max_norm(self.acc, ZERO)
        dt = cfl * h / (self.prm[P.C0] + vmax)
        if amax > 0:
            dt = min(dt, cfl * np.sqrt(h / amax))
        nu = self.prm[P.NU] + self.nu_t_max
        if nu > 0:
            dt = min(dt, 0.125 * h * h / nu)
        return dt

    def step(self, dt: float):
        """One predictor-corrector step of size dt: rates at t^n, predictor, rates at t^n + dt/2, corrector.

        The Verlet lists are rebuilt first if this step could carry a particle more
        than skin/2 from its position at the last build (each step moves a particle
        by about dt |v|; the paddle moves the wall by dt |u_p|).
        """
        t = self.t
        vmax = max(max_norm(self.vel, ZERO), abs(self.paddle(t)[1]))
        moved = max_norm(self.pos, self.pos_built)
        moved_wall = max_norm(self.wpos, self.wpos_built)
        if 2.0 * (moved + dt * vmax) > self.skin or moved + moved_wall + 2.0 * dt * vmax > self.skin:
            self._rebuild()
        if dt * vmax > self.skin:
            i = int(np.argmax((self.vel**2).sum(axis=1)))
            raise FloatingPointError(
                f"dt = {dt:.3g} s moves the fastest particle (id {self.ids[i]}, |v| = {vmax:.3g} m/s, "
                f"at {self.pos[i].round(4).tolist()}) {dt * vmax:.3g} m in one step, more than the Verlet-list skin "
                f"{self.skin:.3g} m; lower time.cfl (or time.fixed_dt)"
            )
        self.evaluate(self.pos, self.vel, self.rho, t, stress=False)
        pos_h = self.pos + 0.5 * dt * self.vel
        vel_h = self.vel + 0.5 * dt * self.acc
        rho_h = self.rho + 0.5 * dt * self.drho
        self.evaluate(pos_h, vel_h, rho_h, t + 0.5 * dt)
        self.pos = self.pos + dt * (self.vel + 0.5 * dt * self.acc)
        self.vel = self.vel + dt * self.acc
        self.rho = self.rho + dt * self.drho
        self._reflect(t + dt)
        tau = self.resolved.settle_damping
        if tau > 0 and self.t < self.damping_until:
            self.vel *= np.exp(-dt / tau)
        self.t = t + dt
        self.steps += 1
        if self.filter_every and self.steps % self.filter_every == 0:
            # the lists still hold every pair within 2h: this step's rebuild test kept each particle
            # within skin/2 of its position at the build
            filtered = np.empty_like(self.rho)
            shepard_density(self.pos, self.rho, *self.nlist.rows, self.prm, self.filter_hydrostatic, filtered)
            self.rho = filtered
        # spray whose density left the band gets the air's pressure (``droplets.release_spray``); the lists
        # hold every pair within 2h here, as for the filter
        self.spray_resets += droplets.release_spray(
            self.pos, self.rho, self.nlist.rows, 2.0 * self.prm[P.H], self.case.physics.rho0, self.droplet_size
        )
