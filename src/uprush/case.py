"""Case files: a TOML file validated by pydantic, every field defaulted from the paper.

A case has six sections; every value is SI.  Unknown keys are rejected with the
list of allowed names, and out-of-range values name the field and the range.
``resolve`` turns a case into the derived numbers the solver needs (h, c0, K,
tank sizes, end time), which ``summary.json`` records next to the case.
"""

from __future__ import annotations

import math
import tomllib
import typing
from dataclasses import asdict, dataclass
from importlib import resources
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Literal, Optional

import tomli_w
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from . import profiles
from .boundary import equilibrium_gap, hydrostatic_k
from .kernels import lattice_gradient, lattice_neighbours
from .eos import tait_b
from .tank import auto_height, auto_l1, expected_runup, piston_x, runup_law, smallest_runup, whole_spacings
from .wavemaker import THEORIES, SolitaryPaddle, paddle


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True, allow_inf_nan=False, strict=True)


class TankSpec(_Section):
    depth: float = Field(0.4, gt=0.0, le=100.0, description="still-water depth D (m)")
    beach_angle_deg: float = Field(20.0, ge=1.0, le=60.0, description="beach slope beta (degrees)")
    width: float = Field(0.4, gt=0.0, le=100.0, description="tank width W (m), 3-D only")
    l1: Optional[float] = Field(None, gt=0.0, le=1000.0, description="constant-depth length (m); default S + L/2")
    height: Optional[float] = Field(
        None, gt=0.0, description="tank height (m); default D + 1.5 R + 4 dx, R the expected run-up "
        "(tank.expected_runup)"
    )
    beach_layer: Literal["lattice", "fitted"] = Field(
        "lattice", description="water over the beach: the lattice cut dx/2 from it, or cut dx from it with a row "
        "of particles dx/2 off it (tank.build_tank)",
    )


class WaveSpec(_Section):
    height_ratio: float = Field(0.1, gt=0.0, le=0.78, description="solitary-wave height H/D")
    theory: Literal[THEORIES] = Field(
        "goring", description="the solitary wave the paddle pushes out: goring (first order, the paper's Eq. 17) or "
        "grimshaw (third order, Grimshaw 1971 / Fenton 1972: a stroke 6 % longer at H/D = 0.2, the volume of the "
        "third-order wave of height H; wavemaker)",
    )
    settle_time: float = Field(3.0, ge=0.0, le=60.0, description="wait before the paddle starts (s)")
    settle_damping: Optional[float] = Field(
        None, ge=0.0, le=10.0, description="velocity damping time while settling (s); 0 = off; default: the "
        "critical damping of the tank's gravest seiche, L / (2 pi sqrt(g D)) (case.seiche_damping_time)",
    )
    settle_damping_time: Optional[float] = Field(
        None, ge=0.0, le=60.0, description="how long the settling damping acts from t = 0 (s); after it the water "
        "moves freely until the paddle starts; default: the whole wait",
    )

    @model_validator(mode="before")
    @classmethod
    def _damping_through_the_wait(cls, data):
        """A damping time at or past the paddle start is the damping throughout the wait: stored as None, so
        that the same physics is the same case (and finds its stored results)."""
        if isinstance(data, dict):
            wait = data.get("settle_time", cls.model_fields["settle_time"].default)
            damp = data.get("settle_damping_time", cls.model_fields["settle_damping_time"].default)
            if isinstance(wait, (int, float)) and isinstance(damp, (int, float)) and damp >= wait:
                data = {**data, "settle_damping_time": None}
        return data


class ParticleSpec(_Section):
    spacing: float = Field(0.02, gt=0.0, le=1.0, description="initial particle spacing dx (m)")
    h_factor: float = Field(1.3, ge=1.0, le=2.0, description=(
        "smoothing length h / dx (the paper's 1.3; a wave travelling over the flat bed loses less height with a "
        "larger support: README, What the model gets wrong)"))
    realisation: int = Field(
        0, ge=0, le=1_000_000, description="0: the fluid lattice as built; k > 0: every fluid particle moved by up "
        "to 1e-6 dx (seed k; Model.REALISATION_SHIFT), another realisation of the same physics",
    )


class PhysicsSpec(_Section):
    viscosity: Literal["sps", "artificial", "laminar"] = Field("sps", description="viscous model")
    nu: float = Field(1.0e-6, ge=0.0, le=1.0, description="kinematic viscosity (m^2/s)")
    alpha: float = Field(0.01, ge=0.0, le=1.0, description="artificial-viscosity coefficient")
    smagorinsky: float = Field(0.12, ge=0.0, le=1.0, description="Smagorinsky constant Cs")
    blin: float = Field(6.6e-4, ge=0.0, le=1.0, description="isotropic SPS constant C_I")
    density_diffusion: bool = Field(False, description="delta-SPH density diffusion (form: diffusion_form)")
    diffusion_form: Literal["molteni-colagrossi", "fourtakas"] = Field(
        "fourtakas", description="density-diffusion term: Fourtakas et al. (2019), Molteni-Colagrossi's with the "
        "hydrostatic part removed, or the plain Molteni-Colagrossi (2009) term (see README for what each does to "
        "run-up)",
    )
    delta: float = Field(0.1, ge=0.0, le=1.0, description="density-diffusion coefficient")
    density_filter: Literal["none", "shepard", "shepard-dynamic"] = Field(
        "none", description="re-initialise the density every filter_interval steps: none, the Shepard filter "
        "(GPUSPH's solitary-wave problem ran SPS with it), or the Shepard filter of the density less its "
        "hydrostatic part (density_filter)",
    )
    filter_interval: int = Field(20, ge=1, le=10000, description="steps between density-filter passes")
    rho0: float = Field(1000.0, gt=0.0, description="reference density (kg/m^3)")
    g: float = Field(9.81, gt=0.0, description="gravity (m/s^2)")
    c0: Optional[float] = Field(None, gt=0.0, description="sound speed (m/s); default c0_factor x u_ref")
    c0_factor: float = Field(10.0, ge=3.0, le=100.0, description="c0 / largest expected speed")
    walls: Literal["monaghan-kajtar", "adami"] = Field(
        "monaghan-kajtar", description="wall model: the paper's Monaghan-Kajtar repulsive sheet, or Adami et al. "
        "(2012) ghost layers whose pressure continues the fluid's (wall_pressure); the wall_* settings below "
        "are MK only",
    )
    gradient_normalisation: Literal["none", "lattice"] = Field(
        "lattice", description="divide every kernel gradient of the rate and velocity-gradient loops (fluid and wall "
        "pairs) by its lattice sum f (kernels.lattice_gradient, 0.9739 in 2-D at h = 1.3 dx), so that the SPH gradient "
        "of a linear field on the particle lattice is exact; none: the plain gradient (0.5.15 and before)",
    )
    wall_spacing_ratio: float = Field(2.0, ge=1.0, le=4.0, description="dx / wall-particle spacing")
    wall_friction: float = Field(
        0.0, ge=0.0, le=1.0, description="artificial-viscosity coefficient between fluid and wall particles, "
        "Monaghan & Kajtar (2009)'s no-slip term, added to the viscous model's wall term; 0 = that term alone",
    )
    wall_k_factor: Optional[float] = Field(
        None, gt=0.0, le=100.0,
        description="Monaghan-Kajtar K / its hydrostatic value (margin for transients); default 2 in 2-D, 3 in 3-D",
    )
    wall_k_dynamic: bool = Field(
        True, description="K at least (1 + u_ref^2 / (2 g D)) x hydrostatic: walls hold the flow's stagnation pressure"
    )
    wall_offset: bool = Field(
        True, description="lay the walls at the settled gap (less dx/2) outside the nominal tank, so that the "
        "settled water fills it: depth D, shoreline at the nominal beach (boundary.equilibrium_gap)",
    )


class TimeSpec(_Section):
    cfl: float = Field(0.3, gt=0.0, le=1.0, description="Courant number")
    end_time: Optional[float] = Field(None, gt=0.0, description="simulated end time (s); default: after run-up")
    max_steps: Optional[int] = Field(None, gt=0, description="stop after this many steps")
    fixed_dt: Optional[float] = Field(
        None, gt=0.0, le=1.0, description="fixed time step (s) instead of the adaptive one; unchecked, for experts"
    )


class OutputSpec(_Section):
    snapshot_interval: float = Field(0.5, gt=0.0, description="simulated time between particle snapshots (s)")
    sample_interval: float = Field(
        0.01, gt=0.0, le=10.0, description="simulated time between diagnostics samples (s); at most a fifth of the "
        "expected climb time, so the run-up gauge samples the climb five times or more (case.check)",
    )
    gauges: list[float] = Field(default_factory=list, description="x of free-surface gauges (m)")
    profile_t_star: list[float] = Field(
        default_factory=list, description="record eta(x) at these lab times t* = t sqrt(g/D) (BP4 origin, see profiles)"
    )
    runup_min_neighbours: Optional[int] = Field(
        None, ge=0, le=200, description="neighbours a run-up particle needs; default 10 in 3-D, 3 in 2-D at "
        "h = 1.3 dx, scaled with the kernel support at another h (Case.min_neighbours)"
    )


class Case(_Section):
    name: str = Field("case", min_length=1, max_length=80, pattern=r"^[A-Za-z0-9_.-]+$")
    dim: Literal[2, 3] = 3
    tank: TankSpec = Field(default_factory=TankSpec)
    wave: WaveSpec = Field(default_factory=WaveSpec)
    particles: ParticleSpec = Field(default_factory=ParticleSpec)
    physics: PhysicsSpec = Field(default_factory=PhysicsSpec)
    time: TimeSpec = Field(default_factory=TimeSpec)
    output: OutputSpec = Field(default_factory=OutputSpec)

    @property
    def min_neighbours(self) -> int:
        """Run-up gauge threshold: the paper's 10 of the 80 lattice neighbours in 3-D at h = 1.3 dx; in 2-D 3 of 20
        (12.5 % of 20 rounded up).  Another h scales each by the lattice count (``kernels.lattice_neighbours``): 7 in
        2-D and 31 in 3-D at h = 2 dx, so that a larger kernel does not let the gauge count a sparser film."""
        n = self.output.runup_min_neighbours
        if n is not None:
            return n
        base = 10 if self.dim == 3 else 3
        ratio = lattice_neighbours(self.dim, self.particles.h_factor) / lattice_neighbours(self.dim, 1.3)
        return max(1, round(base * ratio))

    def to_toml(self) -> str:
        return tomli_w.dumps(self.model_dump(mode="json", exclude_none=True))


class CaseError(ValueError):
    """A case that cannot be run; ``problems`` has one message per field."""

    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__("invalid case:\n" + "\n".join(f"  - {p}" for p in problems))


def _field(loc: tuple):
    """(section model, FieldInfo) at a location like ("wave", "height_ratio"), or (model, None)."""
    model, field = Case, None
    for part in loc:
        if field is not None:
            ann = field.annotation
            if not (isinstance(ann, type) and issubclass(ann, BaseModel)):
                return model, None
            model = ann
        field = model.model_fields.get(part)
        if field is None:
            return model, None
    return model, field


def _allowed_range(field) -> str:
    """The allowed values of a field, from its constraints: '0 < x <= 0.78', 'one of ...'."""
    args = typing.get_args(field.annotation)
    literal = [a for a in args if typing.get_origin(a) is Literal] or (
        [field.annotation] if typing.get_origin(field.annotation) is Literal else [])
    if literal:
        return "one of " + ", ".join(repr(v) for v in typing.get_args(literal[0]))
    lo = hi = ""
    for m in field.metadata:
        for attr, fmt in (("gt", "{} < "), ("ge", "{} <= ")):
            if getattr(m, attr, None) is not None:
                lo = fmt.format(getattr(m, attr))
        for attr, fmt in (("lt", " < {}"), ("le", " <= {}")):
            if getattr(m, attr, None) is not None:
                hi = fmt.format(getattr(m, attr))
    kind = {float: "a number", int: "an integer", bool: "true or false", str: "a string"}
    base = next((kind[a] for a in (field.annotation, *args) if a in kind), "")
    if lo or hi:
        return f"{lo}x{hi}" + (f" ({base})" if base else "")
    return base


def _explain(err: ValidationError) -> list[str]:
    problems = []
    for e in err.errors():
        loc = tuple(str(p) for p in e["loc"])
        where = ".".join(loc) or "case"
        if e["type"] == "extra_forbidden":
            model, section = _field(loc[:-1])
            model = section.annotation if section is not None else model
            problems.append(f"{where}: unknown key; allowed here: {', '.join(sorted(model.model_fields))}")
            continue
        value = e.get("input")
        shown = "" if isinstance(value, dict) and e["type"] != "missing" else f" = {value!r}"
        _, field = _field(tuple(p for p in loc if not p.isdigit()))
        allowed = _allowed_range(field) if field is not None else ""
        if field is not None and isinstance(field.annotation, type) and issubclass(field.annotation, BaseModel):
            allowed = f"a [{where}] table with keys {', '.join(sorted(field.annotation.model_fields))}"
        problems.append(f"{where}{shown}: {e['msg'][:1].lower() + e['msg'][1:]}"
                        + (f"; allowed: {allowed}" if allowed else ""))
    return problems


def from_dict(data: dict) -> Case:
    """Validate a case dictionary; raise ``CaseError`` listing every problem."""
    try:
        return Case.model_validate(data)
    except ValidationError as err:
        raise CaseError(_explain(err)) from None


def builtin_names() -> list[str]:
    return sorted(p.name[:-5] for p in resources.files("uprush.cases").iterdir() if p.name.endswith(".toml"))


def load(name_or_path: str | Path) -> Case:
    """Load a built-in case by name or a TOML file by path."""
    path = Path(name_or_path)
    if path.suffix != ".toml" and str(name_or_path) in builtin_names():
        text = resources.files("uprush.cases").joinpath(f"{name_or_path}.toml").read_text()
    elif path.is_file():
        text = path.read_text()
    else:
        raise CaseError([f"case: {name_or_path!r} is neither a file nor a built-in case "
                         f"({', '.join(builtin_names())})"])
    return from_toml(text, source=str(name_or_path))


# Fields added since uprush 0.4.0, when results began to be stored with their case files, and the value
# that gives what a file without them meant.  Stored cases are read with these (``load_stored``), so a
# later change of a default cannot make an old result pass for the new physics.
ADDED_SINCE_0_4 = {
    ("wave", "settle_damping_time"): None, ("tank", "beach_layer"): "lattice", ("physics", "wall_friction"): 0.0,
    ("physics", "gradient_normalisation"): "none", ("wave", "theory"): "goring",
}


def load_stored(path: str | Path) -> Case:
    """A case file written with results by this or an older uprush, read as it was meant then."""
    return stored_from_toml(Path(path).read_text())


def stored_from_toml(text: str) -> Case:
    """``load_stored`` for TOML text (a checkpoint's case)."""
    return stored_from_dict(tomllib.loads(text))


def stored_from_dict(data: dict) -> Case:
    """``load_stored`` for a case already parsed (a ``summary.json``'s ``case``); ``data`` is not changed."""
    data = {k: dict(v) if isinstance(v, dict) else v for k, v in data.items()}
    for (section, key), value in ADDED_SINCE_0_4.items():
        data.setdefault(section, {}).setdefault(key, value)
    return from_dict(data)


def from_toml(text: str, source: str = "case") -> Case:
    """Validate a case given as TOML text; malformed TOML reports line and column."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise CaseError([f"{source}: malformed TOML: {toml_error(err, text)}"]) from None
    return from_dict(data)


def toml_error(err: tomllib.TOMLDecodeError, text: str) -> str:
    """tomllib's message, always with a line and column (it says 'end of document' for the last line)."""
    msg = str(err)
    if msg.endswith("(at end of document)"):
        lines = text.split("\n")
        msg = msg.replace("end of document", f"line {len(lines)}, column {len(lines[-1]) + 1}")
    return msg


def parse_value(text: str):
    """A value in TOML syntax (1.5, true, [1, 2], \"text\"), or the text itself."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(case: Case, settings: list[str]) -> Case:
    """Apply ``section.key=value`` overrides (values in TOML syntax, bare strings allowed)."""
    values, problems = {}, []
    for item in settings:
        if "=" not in item:
            problems.append(f"--set {item!r}: expected key=value, e.g. wave.height_ratio=0.2")
            continue
        key, text = item.split("=", 1)
        values[key.strip()] = parse_value(text.strip())
    if problems:
        raise CaseError(problems)
    return with_values(case, values)


def with_values(case: Case, values: dict[str, Any], name: str | None = None) -> Case:
    """The case with ``values`` ({'section.key': value}) written over its fields (and ``name``, if given),
    validated again: ``CaseError`` names each field that is not one."""
    data = case.model_dump(mode="json", exclude_none=True)
    if name is not None:
        data["name"] = name
    problems = []
    for key, value in values.items():
        *sections, last = key.split(".")
        node = data
        for s in sections:
            node = node.setdefault(s, {})
            if not isinstance(node, dict):
                problems.append(f"--set {key}: {s} is not a section")
                break
        else:
            node[last] = value
    if problems:
        raise CaseError(problems)
    return from_dict(data)


@dataclass(frozen=True)
class Resolved:
    """Numbers derived from a case: what the solver actually uses."""

    H: float
    h: float
    c0: float
    u_ref: float
    mk_k: float
    wall_offset: float
    l1: float
    height: float
    runup_law_R_over_D: float
    paddle_start: float
    paddle_duration: float
    wave_arrival: float
    end_time: float
    settle_damping: float

    def as_dict(self):
        return asdict(self)


def speeds(case: Case) -> tuple[float, float]:
    """(u_ref, c0): the largest expected speed, the wave celerity sqrt(g (D + H)) or the ballistic speed
    sqrt(2 g R) to climb the expected run-up, and the sound speed, physics.c0 or c0_factor u_ref."""
    D, g = case.tank.depth, case.physics.g
    H = case.wave.height_ratio * D
    R_exp = expected_runup(case.wave.height_ratio, case.tank.beach_angle_deg)
    u_ref = max(math.sqrt(g * (D + H)), math.sqrt(2.0 * g * R_exp * D))
    return u_ref, case.physics.c0 or case.physics.c0_factor * u_ref


def check(case: Case) -> list[str]:
    """Problems that involve several fields (the wave, the tank and the resolution), one message each."""
    D = case.tank.depth
    dx = case.particles.spacing
    H = case.wave.height_ratio * D
    beta = case.tank.beach_angle_deg
    g = case.physics.g
    problems = []
    if D < 4 * dx:
        problems.append(f"tank.depth = {D:g}: must span at least 4 particle spacings; allowed: >= {4 * dx:g} m "
                        f"at particles.spacing = {dx:g}")
    if case.dim == 3 and case.tank.width < 4 * dx:
        problems.append(f"tank.width = {case.tank.width:g}: must span at least 4 particle spacings; allowed: "
                        f">= {4 * dx:g} m at particles.spacing = {dx:g}")
    if H < dx:  # the paper's coarsest level (Table 1) has H = 1.33 dx
        problems.append(f"wave.height_ratio = {case.wave.height_ratio:g}: the wave height H = {H:.3g} m is under one "
                        f"particle spacing (particles.spacing = {dx:g}); allowed: H/D >= {dx / D:.3g}, or "
                        f"particles.spacing <= {H:.3g}")
    l1, height = tank_sizes(case)
    R_min = smallest_runup(case.wave.height_ratio, beta) * D
    if case.tank.height is not None and height < D + max(R_min, 2 * dx):
        problems.append(f"tank.height = {height:g}: the beach (it reaches the tank top) is too short for the expected "
                        f"run-up, still water + R = {D + R_min:.3g} m; allowed: >= {D + max(R_min, 2 * dx):.3g} m")
    wave = paddle(case.wave.theory, H, D, g, t_start=case.wave.settle_time)
    if case.tank.l1 is not None and case.tank.l1 < wave.travel + 4 * dx:
        problems.append(f"tank.l1 = {case.tank.l1:g}: the wave cannot fit the tank, the paddle travels "
                        f"{wave.travel:.3g} m; allowed: >= {wave.travel + 4 * dx:.3g} m (paddle travel + 4 dx)")
    u_ref, c0 = speeds(case)
    if case.physics.c0 is not None and case.physics.c0 < 3.0 * u_ref:
        problems.append(f"physics.c0 = {case.physics.c0:g}: under 3 x the largest expected speed {u_ref:.3g} m/s, "
                        f"the fluid would compress by more than 10 %; allowed: >= {3 * u_ref:.3g} m/s")
    support = 2.0 * case.particles.h_factor * dx
    ph = case.physics
    hydrostatic_part = [name for name, on in (
        ("the Fourtakas diffusion", ph.density_diffusion and ph.diffusion_form == "fourtakas"),
        ("the shepard-dynamic filter", ph.density_filter == "shepard-dynamic")) if on]
    if hydrostatic_part and 7 * g * support > 0.05 * c0**2:
        problems.append(f"physics.c0 = {c0:.3g} m/s: {' and '.join(hydrostatic_part)} need the hydrostatic density "
                        f"difference across a kernel support, 7 g 2h / c0^2 = {7 * g * support / c0**2:.3g}, "
                        "under 0.05 (density_diffusion.tait_root_minus_one); "
                        f"allowed: c0 >= {math.sqrt(140 * g * support):.3g} m/s "
                        "(physics.c0 or physics.c0_factor), or physics.diffusion_form = \"molteni-colagrossi\", "
                        "physics.density_filter = \"shepard\"")
    at = _toe_and_piston(case, l1)
    x_end = at.x_toe + height / math.tan(math.radians(beta))
    for i, xg in enumerate(case.output.gauges):
        if not 0.0 < xg < x_end:
            problems.append(f"output.gauges[{i}] = {xg:g}: outside the tank; allowed: 0 < x < {x_end:.4g} m")
    climb = climb_time(case.wave.height_ratio, D, beta, g)
    if case.output.sample_interval > climb / 5.0:
        problems.append(f"output.sample_interval = {case.output.sample_interval:g}: the run-up gauge would sample the "
                        f"water's climb up the beach ({climb:.3g} s) fewer than five times and miss its maximum; "
                        f"allowed: <= {climb / 5.0:.3g} s")
    t0 = profiles.time_origin(wave, at)  # the lab's t* = 0
    first = (wave.t_start - t0) / math.sqrt(D / g)  # t* of the paddle start
    last = (case.time.end_time - t0) / math.sqrt(D / g) if case.time.end_time is not None else math.inf
    for i, ts in enumerate(case.output.profile_t_star):
        if not first <= ts <= last:
            problems.append(f"output.profile_t_star[{i}] = {ts:g}: outside the run, which starts its paddle at "
                            f"t* = {first:.3g}"
                            f"{f' and ends (time.end_time) at t* = {last:.3g}' if last < math.inf else ''}; "
                            f"allowed: {first:.3g} <= t* <= {last:.3g}")
    return problems


def tank_sizes(case: Case) -> tuple[float, float]:
    """The constant-depth length l1 (whole spacings) and the height of the tank to be built: the case's, or
    ``tank.auto_l1`` and ``tank.auto_height``."""
    D, dx = case.tank.depth, case.particles.spacing
    H = case.wave.height_ratio * D
    l1 = case.tank.l1 if case.tank.l1 is not None else auto_l1(H, D, case.physics.g, case.wave.theory)
    height = (case.tank.height if case.tank.height is not None
              else auto_height(H, D, case.tank.beach_angle_deg, dx))
    return whole_spacings(l1, dx), height


def _toe_and_piston(case: Case, l1: float) -> SimpleNamespace:
    """The x_toe and x_piston of the tank to be built, which ``profiles`` needs for the lab's time origin;
    ``l1`` already rounded to whole spacings."""
    xp = piston_x(case.particles.spacing, case.particles.h_factor * case.particles.spacing)
    return SimpleNamespace(x_toe=xp + l1, x_piston=xp)


def climb_time(height_ratio: float, D: float, beta_deg: float, g: float) -> float:
    """Time for the water to climb to the expected run-up R (``tank.expected_runup``) up a slope of beta,
    decelerated by gravity's along-slope part from the speed sqrt(2 g R): sqrt(2 R / g) / sin(beta)."""
    R = expected_runup(height_ratio, beta_deg) * D
    return math.sqrt(2.0 * R / g) / math.sin(math.radians(beta_deg))


def gradient_norm(case: Case) -> float:
    """f by which the kernel gradient is divided: the lattice sum (``kernels.lattice_gradient``) if
    ``physics.gradient_normalisation = "lattice"``, else 1."""
    if case.physics.gradient_normalisation == "lattice":
        return lattice_gradient(case.dim, case.particles.h_factor)
    return 1.0


def wall_k_factor(case: Case) -> float:
    """K / hydrostatic K: the case's value, else 2 in 2-D and 3 in 3-D (see ``boundary``)."""
    return case.physics.wall_k_factor or (2.0 if case.dim == 2 else 3.0)


def wall_k(case: Case, u_ref: float, c0: float) -> tuple[float, float]:
    """(K, wall offset): K = hydrostatic K x max(wall_k_factor, 1 + u_ref^2 / (2 g D) if dynamic); the
    offset is how far outside the nominal walls the wall particles go (0 without ``physics.wall_offset``).
    Adami walls: (0, dx/2), their first layer sits half a spacing outside the nominal walls."""
    ph, dx = case.physics, case.particles.spacing
    if ph.walls == "adami":
        return 0.0, 0.5 * dx
    h, D = case.particles.h_factor * dx, case.tank.depth
    factor = max(wall_k_factor(case), 1.0 + u_ref**2 / (2.0 * ph.g * D) if ph.wall_k_dynamic else 0.0)
    k = hydrostatic_k(
        case.dim, dx, h, ph.wall_spacing_ratio, D, ph.g, ph.rho0, tait_b(ph.rho0, c0), gradient_norm(case)
    ) * factor
    offset = equilibrium_gap(case.dim, dx, h, ph.wall_spacing_ratio, factor) - 0.5 * dx if ph.wall_offset else 0.0
    return k, offset


def resolve(case: Case) -> Resolved:
    """Derive h, c0, K, tank sizes and the end time; raise ``CaseError`` listing every problem of ``check``."""
    problems = check(case)
    if problems:
        raise CaseError(problems)
    D = case.tank.depth
    H = case.wave.height_ratio * D
    dx = case.particles.spacing
    g = case.physics.g
    beta = case.tank.beach_angle_deg
    R_law = runup_law(case.wave.height_ratio, beta)
    u_ref, c0 = speeds(case)
    mk_k, offset = wall_k(case, u_ref, c0)
    l1, height = tank_sizes(case)
    wave = paddle(case.wave.theory, H, D, g, t_start=case.wave.settle_time)
    arrival = wave_arrival(wave, l1, beta)
    if case.time.end_time is not None:
        end = case.time.end_time
    else:  # the crest arrives, climbs and falls back
        end = arrival + 2.0 * climb_time(case.wave.height_ratio, D, beta, g) + 0.5
        if case.output.profile_t_star:  # run past the last requested profile
            at = _toe_and_piston(case, l1)
            end = max(end, profiles.model_time(max(case.output.profile_t_star), wave, at, g) + 0.05)
    return Resolved(
        H=H, h=case.particles.h_factor * dx, c0=c0, u_ref=u_ref,
        mk_k=mk_k, wall_offset=offset, l1=l1, height=height,
        runup_law_R_over_D=R_law, paddle_start=wave.t_start, paddle_duration=wave.duration, wave_arrival=arrival,
        end_time=end,
        settle_damping=case.wave.settle_damping if case.wave.settle_damping is not None
        else seiche_damping_time(still_water_length(l1, D, beta), D, g),
    )


def still_water_length(l1: float, D: float, beta_deg: float) -> float:
    """Length of the still water from the paddle to the shoreline: the constant depth l1 and the wet beach
    D / tan(beta)."""
    return l1 + D / math.tan(math.radians(beta_deg))


def wave_arrival(wave: SolitaryPaddle, l1: float, beta_deg: float) -> float:
    """When the crest reaches the still-water shoreline, ``still_water_length`` from the paddle at rest
    (``SolitaryPaddle.crest_time``: it leaves the paddle's mid-stroke position at ``t_mid`` at the wave's celerity)."""
    return wave.crest_time(still_water_length(l1, wave.D, beta_deg), 0.0)


def caveats(case: Case, resolved: Resolved, end_time: float | None = None) -> list[str]:
    """What a valid case will not measure: a run that ends (at ``end_time``, default the case's) before the
    wave reaches the beach has no run-up (``still-water`` does this on purpose)."""
    end, arrival = resolved.end_time if end_time is None else end_time, resolved.wave_arrival
    if end >= arrival:
        return []
    why = (f"before the paddle starts (wave.settle_time = {case.wave.settle_time:g} s): no wave is made"
           if end <= resolved.paddle_start
           else f"before the wave reaches the still-water shoreline (at {arrival:.3g} s)")
    return [f"time.end_time = {end:g} s ends the run {why}; R/D measures the settling water, not a run-up"]


def seiche_damping_time(length: float, D: float, g: float) -> float:
    """Velocity damping time that damps the tank's gravest seiche critically: tau = L / (2 pi sqrt(g D)).

    The still water from the piston to the shoreline (length L) sloshes at omega = pi sqrt(g D) / L
    (a closed basin's first mode, long-wave limit).  Damping v <- v exp(-dt/tau) adds -v/tau to the
    momentum equation, so the mode obeys a'' + a'/tau + omega^2 a = 0, critical at tau = 1/(2 omega):
    a shorter tau over-damps it and freezes whatever tilt the start-up left (decay rate omega^2 tau,
    0.18/s for tau = 0.1 s in the demo tank), a longer one lets it ring.  Faster modes (sound, the
    particle scale) decay at 1/(2 tau) or faster.
    """
    return length / (2.0 * math.pi * math.sqrt(g * D))
