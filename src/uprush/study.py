"""Studies: a base case and the cases to vary, and the results store they fill.

A study file (TOML, validated like a case) names a base case, overrides for every
case (``set``), overrides per dimension (``dim2``, ``dim3``: resolution and width
differ between 2-D and 3-D runs), and the cases, as an explicit list and/or a grid
(the Cartesian product of value lists).  Each case can carry the paper's numbers
(``paper``) for the report to compare with::

    name = "parameter"
    kind = "parameter"
    base = "demo"
    [set]
    "wave.settle_time" = 1.0
    [dim3]
    "particles.spacing" = 0.02
    [[case]]
    set = { "wave.height_ratio" = 0.1, "tank.beach_angle_deg" = 10.0 }
    paper = { R_over_D = 0.3077 }

The results store of a study directory::

    DIR/study.toml             the study as run (with its dimension)
    DIR/cases/<key>/           one run directory per case, key = hash of the resolved case
    DIR/cases/<key>/error.json  a case that raised something other than an instability
    DIR/table.csv, table.parquet  one row per case, rebuilt from the run directories

A case is finished when its ``summary.json`` says ``completed``; a re-run of the
study skips finished cases, re-runs failed ones and resumes interrupted ones from
their checkpoint.
"""

from __future__ import annotations

import fnmatch
import functools
import hashlib
import itertools
import json
import math
import re
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Literal, Optional

import numpy as np
import tomli_w
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from . import __version__, breaking, diagnostics, output, rundir
from . import case as case_mod
from .linear_runup import linear_runup
from .runup import rest_referenced

STUDY_FILE = "study.toml"
TABLE_COLUMNS = [
    "label", "group", "realisation", "refined", "key", "status", "dim", "H_over_D", "beta_deg", "depth_m", "spacing_m",
    "viscosity", "n_fluid", "n_wall",
    "R_over_D", "t_runup_s", "R_over_D_rest", "R_over_D_body", "shoreline_rest_offset_m", "runup_law_R_over_D",
    "linear_theory_R_over_D", "u_max", "t_u_max_s", "omega_max", "t_omega_max_s", "breaking",
    "t_break_s", "x_break_m", "break_strips_overturned", "break_strips_total", "wall_reflections", "steps",
    "sim_time_s", "wall_s", "wall_s_per_sim_s", "particle_steps_per_s", "error",
    "uprush_version", "uprush_commit",
]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


class StudyCase(_Strict):
    set: dict[str, Any] = Field(default_factory=dict, description="overrides, 'section.key' = value")
    dim2: dict[str, Any] = Field(default_factory=dict, description="overrides for this case in 2-D")
    dim3: dict[str, Any] = Field(default_factory=dict, description="overrides for this case in 3-D")
    paper: dict[str, Any] = Field(default_factory=dict, description="the paper's numbers for this case")
    label: Optional[str] = Field(None, pattern=r"^[A-Za-z0-9_.=-]+$")


class StudySpec(_Strict):
    name: str = Field(..., pattern=r"^[A-Za-z0-9_.-]+$")
    kind: Literal["convergence", "parameter", "viscosity", "bp4", "custom"] = "custom"
    description: str = ""
    base: str = Field("demo", description="built-in case name or TOML file (relative to the study file)")
    set: dict[str, Any] = Field(default_factory=dict)
    dim2: dict[str, Any] = Field(default_factory=dict)
    dim3: dict[str, Any] = Field(default_factory=dict)
    grid: dict[str, list[Any]] = Field(default_factory=dict, description="'section.key' = [values]")
    case: list[StudyCase] = Field(default_factory=list)
    realisations: int = Field(1, ge=1, le=100, description="runs of every case, realisation 0 (the lattice as "
                              "built) and 1, 2, ... (particles.realisation): the report gives their mean and spread")
    resolve: bool = Field(False, description="run a case the study's spacing cannot resolve (case.check: a wave "
                          "under one spacing, say) at the largest spacing that resolves it (study.resolving), in "
                          "place of skipping it")


class StudyError(ValueError):
    """A study file that cannot run; ``problems`` has one message each."""

    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__("invalid study:\n" + "\n".join(f"  - {p}" for p in problems))


@dataclass
class PlannedCase:
    label: str
    case: case_mod.Case
    paper: dict = field(default_factory=dict)
    group: str = ""  #: the label of the case whose realisation this is (its own label for realisation 0)
    refined: bool = False  #: run at the spacing that resolves it (``resolving``), not at the study's

    def __post_init__(self):
        self.group = self.group or self.label

    @property
    def realisation(self) -> int:
        return self.case.particles.realisation

    @property
    def key(self) -> str:
        """Hash of the full case: the same physics always lands in the same directory."""
        return hashlib.sha256(_content(self.case).encode()).hexdigest()[:16]


def builtin_names() -> list[str]:
    return sorted(p.name[:-5] for p in resources.files("uprush.studies").iterdir() if p.name.endswith(".toml"))


def load(name_or_path: str | Path) -> tuple[StudySpec, Path | None]:
    """A built-in study by name or a study file; returns the spec and the folder relative paths start from."""
    path = Path(name_or_path)
    if path.suffix != ".toml" and str(name_or_path) in builtin_names():
        text, where = resources.files("uprush.studies").joinpath(f"{name_or_path}.toml").read_text(), None
    elif path.is_file():
        text, where = path.read_text(), path.parent
    else:
        raise StudyError([f"study: {name_or_path!r} is neither a file nor a built-in study "
                          f"({', '.join(builtin_names())})"])
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise StudyError([f"{name_or_path}: malformed TOML: {case_mod.toml_error(err, text)}"]) from None
    try:
        return StudySpec.model_validate(data), where
    except ValidationError as err:
        raise StudyError([f"{'.'.join(str(p) for p in e['loc']) or 'study'}: {e['msg']}"
                          for e in err.errors()]) from None


# The fields that define the laboratory experiment a paper's number was measured for (Tables 1-3): overriding
# one of them runs another experiment, so the cases' paper numbers no longer apply.
EXPERIMENT_KEYS = ("tank.depth", "tank.beach_angle_deg", "wave.height_ratio")


def parse_settings(settings: list[str]) -> dict[str, Any]:
    """``section.key=value`` items (TOML values, bare strings allowed) as a dict."""
    extra = {}
    for item in settings:
        if "=" not in item:
            raise StudyError([f"--set {item!r}: expected section.key=value, e.g. physics.walls=adami"])
        key, text = item.split("=", 1)
        extra[key.strip()] = case_mod.parse_value(text.strip())
    return extra


def _base(spec: StudySpec, where: Path | None) -> case_mod.Case:
    """The study's base case (a relative file path taken from ``where``)."""
    ref = spec.base
    if where is not None and ref.endswith(".toml") and not Path(ref).is_absolute():
        ref = str(where / ref)
    try:
        return case_mod.load(ref)
    except case_mod.CaseError as err:
        raise StudyError([f"base: {p}" for p in err.problems]) from None


def _experiment(spec: StudySpec, where: Path | None) -> dict[str, Any]:
    """The study's values of ``EXPERIMENT_KEYS``: its [set]'s, else its base case's."""
    base = _base(spec, where).model_dump(mode="json")
    return {key: spec.set.get(key, base[key.split(".")[0]][key.split(".")[1]]) for key in EXPERIMENT_KEYS}


def experiment_overrides(spec: StudySpec, extra: dict[str, Any], where: Path | None = None) -> dict[str, Any]:
    """The overrides of ``extra`` that run another experiment than the study's: a key of ``EXPERIMENT_KEYS`` set
    to another value than the study's own (``_experiment``)."""
    if not any(key in extra for key in EXPERIMENT_KEYS):
        return {}
    own = _experiment(spec, where)
    changed = {}
    for key in EXPERIMENT_KEYS:
        if key in extra:
            try:
                same = math.isclose(float(extra[key]), float(own[key]), rel_tol=1e-12)
            except (TypeError, ValueError):
                same = False  # not a number: the case's validation names the field and its range
            if not same:
                changed[key] = extra[key]
    return changed


def with_settings(spec: StudySpec, settings: list[str], where: Path | None = None) -> StudySpec:
    """The study with ``section.key=value`` overrides that win over the study's own: added to its [set] and to
    every per-dimension table (the study's and each case's), which ``plan`` applies last.  A key the study varies
    (its grid, a case's [set]) is refused.  An override that runs another experiment (``experiment_overrides``:
    say, the convergence study for another wave height) drops the cases' paper numbers, which were measured for
    the experiment as the study defines it (numerical and model overrides, such as the spacing, the viscosity or
    the walls, keep them); the ``bp4`` study, whose report compares with the laboratory's experiment, refuses it."""
    extra = parse_settings(settings)
    if not extra:
        return spec
    varied = set(spec.grid) | {key for entry in spec.case for key in entry.set}
    clash = [key for key in extra if key in varied]
    if clash:
        raise StudyError([f"--set {key}: the study varies this key from case to case (its cases' labels name the "
                          f"values), so one value for all would run every case alike; pick cases with --only, or "
                          f"write a study file" for key in clash])
    other = experiment_overrides(spec, extra, where)
    if other and spec.kind == "bp4":
        raise StudyError([f"--set {key}: the bp4 study is the laboratory's experiment (Synolakis 1987, the 1:19.85 "
                          f"beach), which its report compares with; for another beach or depth write a study file "
                          f"of kind 'parameter'" for key in other])
    cases = [entry.model_copy(update={"dim2": {**entry.dim2, **extra}, "dim3": {**entry.dim3, **extra},
                                      "paper": {} if other else entry.paper}) for entry in spec.case]
    return spec.model_copy(update={"set": {**spec.set, **extra}, "dim2": {**spec.dim2, **extra},
                                   "dim3": {**spec.dim3, **extra}, "case": cases})


def with_realisations(spec: StudySpec, n: int | None, out: Path, dim: int) -> tuple[StudySpec, int]:
    """(the study with as many realisations as it, ``n`` or the store at ``out`` has asked for, the number to run).

    The plan (the table, the report) holds every realisation the store was ever asked for, so that a later run
    without ``--realisations`` keeps them in its table; it runs ``n`` of each case (default: the study's own).
    """
    run = n or spec.realisations
    old = _stored(out, spec, dim)
    return spec.model_copy(update={"realisations": max(run, old.realisations if old else 1)}), run


def with_resolve(spec: StudySpec, resolve: bool, out: Path, dim: int) -> StudySpec:
    """The study that resolves its unresolved cases (``StudySpec.resolve``) if it, ``resolve`` (``--resolve``) or
    the store at ``out`` asks for it: a store that ran them keeps them in its plan, its table and its report."""
    old = _stored(out, spec, dim)
    return spec.model_copy(update={"resolve": spec.resolve or resolve or bool(old and old.resolve)})


def _stored(out: Path, spec: StudySpec, dim: int) -> StudySpec | None:
    """The study as the store at ``out`` holds it, if that is ``spec``'s study in ``dim`` dimensions."""
    if not (Path(out) / STUDY_FILE).exists():
        return None
    try:
        old, old_dim = read_study_file(out)
    except (ValueError, KeyError, OSError):
        return None  # not a study of this uprush: ``check_store`` says so
    return old if old.name == spec.name and old_dim == dim else None


def label(settings: dict) -> str:
    """A short name for ``settings`` (``HD0.2_beta20_D0.4``), as the cases of a grid are labelled."""
    short = {"wave.height_ratio": "HD", "tank.beach_angle_deg": "beta", "tank.depth": "D",
             "particles.spacing": "dx", "physics.viscosity": ""}
    parts = []
    for k, v in settings.items():
        name = short.get(k, k.split(".")[-1])
        parts.append(f"{name}{v:g}" if isinstance(v, float) else f"{name}{v}")
    return re.sub(r"[^A-Za-z0-9_.=-]", "", "_".join(parts)) or "base"


@dataclass
class Plan:
    """The cases of a study for one dimension, and those it cannot resolve there (label, why)."""

    cases: list[PlannedCase]
    skipped: list[tuple[str, str]]
    unresolved: dict[str, case_mod.Case] = field(default_factory=dict)  # the skipped cases, by label


def plan(spec: StudySpec, dim: int = 2, where: Path | None = None) -> Plan:
    """The study's cases for ``dim``, each validated and resolved.

    Invalid fields raise ``StudyError`` (listing every problem); a case whose physics the
    resolution cannot carry (``case.check``: e.g. a wave height under one spacing) is
    skipped with the reason, so a study can list the paper's cases and say which it ran;
    with ``spec.resolve`` it is run at the spacing that resolves it (``resolving``), if any.
    """
    base = _base(spec, where)
    common = {**spec.set, "dim": dim, **(spec.dim2 if dim == 2 else spec.dim3)}
    grid_keys = list(spec.grid)
    grid = [dict(zip(grid_keys, values)) for values in itertools.product(*spec.grid.values())] or [{}]
    entries = spec.case or [StudyCase()]
    planned, skipped, problems, refused = [], [], [], {}
    for g in grid:
        for entry in entries:
            varied = {**g, **entry.set}
            case_label = entry.label or label(varied)
            settings = {**common, **varied, **(entry.dim2 if dim == 2 else entry.dim3)}
            try:
                c = _override(base, settings, f"{spec.name}-{case_label}"[:80])
            except case_mod.CaseError as err:
                problems += [f"case {case_label}: {p}" for p in err.problems]
                continue
            unresolved = case_mod.check(c)
            fine = resolving(c) if unresolved and spec.resolve else None
            if fine is not None:
                planned.append(PlannedCase(case_label, fine, dict(entry.paper), refined=True))
            elif unresolved:
                skipped.append((case_label, "; ".join(unresolved)))
                refused[case_label] = c
            else:
                planned.append(PlannedCase(case_label, c, dict(entry.paper)))
    planned = [q for p in planned for q in realisations(p, spec.realisations)]
    labels = [p.label for p in planned] + [lab for lab, _ in skipped]
    dupes = sorted({lab for lab in labels if labels.count(lab) > 1})
    if dupes:
        problems.append(f"cases with the same label: {', '.join(dupes)} (give them distinct labels)")
    if problems:
        raise StudyError(problems)
    return Plan(planned, skipped, refused)


def realisations(p: PlannedCase, n: int) -> list[PlannedCase]:
    """The case and its realisations 1 .. n - 1 (``particles.realisation``, labelled ``<label>_r<k>``); a case that
    sets its own realisation is run as it is."""
    if n == 1 or p.realisation:
        return [p]
    return [p] + [PlannedCase(f"{p.label}_r{k}", p.case.model_copy(update={
        "particles": p.case.particles.model_copy(update={"realisation": k})}), dict(p.paper), group=p.label,
        refined=p.refined)
        for k in range(1, n)]


def _override(base: case_mod.Case, settings: dict, name: str) -> case_mod.Case:
    return case_mod.with_values(base, settings, re.sub(r"[^A-Za-z0-9_.-]", "", name))


# -- the results store ---------------------------------------------------------

def select(plan_: Plan, patterns: list[str], realisations: int | None = None) -> list[PlannedCase]:
    """The planned cases whose label, or the label of the case they are a realisation of, matches any of the
    shell patterns (all cases without patterns), and (given ``realisations``) whose realisation is below it; a
    pattern that matches no case raises ``StudyError`` listing the labels."""
    if realisations is not None:
        return [p for p in select(plan_, patterns) if p.realisation < realisations]
    if not patterns:
        return list(plan_.cases)
    labels = [p.label for p in plan_.cases]
    unmatched = [pat for pat in patterns if not fnmatch.filter(labels, pat)]
    if unmatched:
        groups = sorted({p.group for p in plan_.cases})
        raise StudyError([f"--only {pat!r} matches no case; allowed labels: {', '.join(groups)}" for pat in unmatched])
    return [p for p in plan_.cases if any(fnmatch.fnmatchcase(p.label, pat) or fnmatch.fnmatchcase(p.group, pat)
                                          for pat in patterns)]


def case_dir(out: Path, p: PlannedCase) -> Path:
    """Where a planned case's results live: ``cases/<key>``, or the directory an older uprush made for
    the same physics (its key hashed the case without the fields added since; its case file is read
    with the values those fields had then, ``case.load_stored``), so that an upgrade re-runs nothing."""
    d = Path(out) / "cases" / p.key
    if d.exists():
        return d
    cases = Path(out) / "cases"
    if not cases.is_dir():
        return d
    return _stored_by_content(str(cases.resolve()), cases.stat().st_mtime_ns).get(_content(p.case), d)


def _content(c: case_mod.Case) -> str:
    return json.dumps(c.model_dump(mode="json"), sort_keys=True)


@functools.lru_cache(maxsize=8)
def _stored_by_content(cases: str, mtime_ns: int) -> dict[str, Path]:
    """{resolved case as read by this version: directory} for the case directories under ``cases``."""
    found = {}
    for f in sorted(Path(cases).glob("*/case.toml")):
        try:
            found.setdefault(_content(case_mod.load_stored(f)), f.parent)
        except (case_mod.CaseError, ValueError, OSError):
            continue
    return found


def estimated_size(c: case_mod.Case) -> tuple[float, float]:
    """(fluid particles, steps) of a case, roughly: the still water over the flat section and the beach,
    and the end time over the acoustic time step CFL h / (c0 + u_ref)."""
    r = case_mod.resolve(c)
    D, dx = c.tank.depth, c.particles.spacing
    area = D * r.l1 + 0.5 * D * D / math.tan(math.radians(c.tank.beach_angle_deg))
    particles = area / dx**2 if c.dim == 2 else area * c.tank.width / dx**3
    return particles, r.end_time * (r.c0 + r.u_ref) / (c.time.cfl * r.h)


def resolving(c: case_mod.Case) -> case_mod.Case | None:
    """The case at the largest particle spacing whose physics ``case.check`` accepts: one spacing per wave
    height, four per depth (and in 3-D per width); None if that is not enough.  What a skipped case would take
    (``forecast.cost_of_resolving``), to three significant digits, rounded down: the value it prints, typed back as
    ``--set particles.spacing=...``, is accepted."""
    D = c.tank.depth
    dx = min([c.particles.spacing, c.wave.height_ratio * D, D / 4] + ([c.tank.width / 4] if c.dim == 3 else []))
    typed = float(f"{dx:.3g}")
    if typed > dx:
        typed = float(f"{typed - 10.0 ** (math.floor(math.log10(dx)) - 2):.3g}")
    fine = _override(c, {"particles.spacing": typed}, c.name)
    return None if case_mod.check(fine) else fine


def estimated_cost(c: case_mod.Case) -> float:
    """Particle-steps a case will take, roughly (``estimated_size``).  A study starts its costliest cases
    first, so the last case to finish is not the largest one started last; ``forecast`` turns it into wall time."""
    particles, steps = estimated_size(c)
    return particles * steps


def longest_first(cases: list[PlannedCase]) -> list[PlannedCase]:
    """The cases in the order a study hands them to its workers: decreasing ``estimated_cost``."""
    return sorted(cases, key=lambda p: estimated_cost(p.case), reverse=True)


def case_status(d: Path) -> str:
    """'done', 'failed', 'running' (started, unfinished: resumed if it has a checkpoint) or 'pending'."""
    if (d / "error.json").exists():
        return "failed"
    st = rundir.status(d)
    return {"completed": "done", "failed": "failed", None: "pending"}.get(st, "running")


def check_store(out: Path, spec: StudySpec, dim: int, where: Path | None = None):
    """Raise ``StudyError`` if ``out`` holds another study (name or dimension), the same study for another
    experiment (``--set`` of ``EXPERIMENT_KEYS``), the same study with other overrides for every case (``--set``
    of the spacing, say) that would take finished cases out of its plan (``_dropped``), or files that are no study."""
    out = Path(out)
    if (out / STUDY_FILE).exists():
        old, old_dim = read_study_file(out)
        if old.name != spec.name or old_dim != dim:
            raise StudyError([f"--out {out}: holds the {old_dim}-D study {old.name!r}, not the {dim}-D study "
                              f"{spec.name!r}; choose another directory"])
        was, now = _experiment(old, None), _experiment(spec, where)
        if was != now:
            raise StudyError([f"--out {out}: holds the study {spec.name!r} for {label(was)}, not for {label(now)} "
                              f"(--set); choose another directory"])
        before, after = _common(old, dim), _common(spec, dim)
        changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
        dropped = _dropped(out, old, spec, dim, where) if changed else []
        if dropped:
            def values(overrides):
                return ", ".join(f"{k} = {overrides.get(k, 'the case default')}" for k in changed)
            raise StudyError([f"--out {out}: holds {len(dropped)} finished case(s) of this study run with "
                              f"{values(before)} ({', '.join(dropped[:3])}{', ...' if len(dropped) > 3 else ''}); "
                              f"with {values(after)} it plans other cases, and those would leave its table and "
                              f"report: choose another directory, or --set the store's values (--resolve runs a "
                              f"case the spacing cannot resolve at a finer one in the same store)"])
    elif not rundir.empty(out):
        raise StudyError([f"--out {out}: is not empty and holds no uprush study; choose another directory"])


def _common(spec: StudySpec, dim: int) -> dict[str, Any]:
    """The overrides ``spec`` gives every case in ``dim`` dimensions (its [set] and [dim2] or [dim3])."""
    return {**spec.set, **(spec.dim2 if dim == 2 else spec.dim3)}


def _dropped(out: Path, old: StudySpec, new: StudySpec, dim: int, where: Path | None) -> list[str]:
    """The labels of the store's finished cases (planned by ``old``) that ``new`` does not plan."""
    keys = {p.key for p in plan(new, dim, where).cases}
    return [p.label for p in plan(old, dim, out).cases
            if p.key not in keys and case_status(case_dir(out, p)) == "done"]


def claim(out: Path, spec: StudySpec, dim: int, where: Path | None = None):
    """Record the study in ``out``, refusing a directory that holds another study (name or dimension).

    The same study with edited cases may reuse its directory: cases are stored by the hash of the
    resolved case, so unchanged cases are kept and only new ones run.
    """
    if where is not None and spec.base.endswith(".toml") and not Path(spec.base).is_absolute():
        spec = spec.model_copy(update={"base": str((where / spec.base).resolve())})
    out = Path(out)
    check_store(out, spec, dim)
    out.mkdir(parents=True, exist_ok=True)
    data = spec.model_dump(mode="json", exclude_none=True)
    data["dim"] = dim
    data["uprush"] = __version__
    output.atomic_write_text(out / STUDY_FILE, tomli_w.dumps(data))


# Defaults changed in 0.5.1, with the values a study file written before (it records no version) meant.
DEFAULTS_BEFORE_0_5_1 = {"wave.settle_damping": 0.1}


def read_study_file(out: Path) -> tuple[StudySpec, int]:
    """The study as run in ``out`` and its dimension; a file from before 0.5.1 is read with the defaults
    of then (``DEFAULTS_BEFORE_0_5_1``), so its report finds the results it made."""
    data = tomllib.loads((Path(out) / STUDY_FILE).read_text())
    dim = data.pop("dim")
    if data.pop("uprush", None) is None:
        data["set"] = {**DEFAULTS_BEFORE_0_5_1, **data.get("set", {})}
    return StudySpec.model_validate(data), dim


def row(p: PlannedCase, d: Path) -> dict:
    """One table row: the varied parameters, the paper's numbers and the summary."""
    c = p.case
    r = {"label": p.label, "group": p.group, "realisation": p.realisation, "refined": p.refined, "key": p.key,
         "status": case_status(d),
         "dim": c.dim, "H_over_D": c.wave.height_ratio,
         "beta_deg": c.tank.beach_angle_deg, "depth_m": c.tank.depth, "spacing_m": c.particles.spacing,
         "viscosity": c.physics.viscosity}
    s = {}
    if (d / "summary.json").exists():
        s = json.loads((d / "summary.json").read_text())
        if "runup_counted_from_s" not in s and (d / "timeseries.csv").exists():
            s.update(_from_samples(d / "timeseries.csv", s["resolved"]["paddle_start"], c.tank.depth))
        if "u_max_settling" not in s and (d / "timeseries.csv").exists():
            s.update(_extremes_from_samples(d / "timeseries.csv", s["resolved"]["paddle_start"]))
        if s.get("t_runup_body_s") is not None and "breaking" in s:  # before 0.5.6: the paper gauge's t_R
            s["breaking"] = breaking.regime(s.get("t_break_s"), s["t_runup_body_s"])
    if s.get("break_xz_m"):
        s["x_break_m"] = s["break_xz_m"][0]
    if s.get("break_strips"):  # since 0.5.23
        s["break_strips_overturned"], s["break_strips_total"] = s["break_strips"]
    for k in TABLE_COLUMNS:
        if k not in r:
            r[k] = s.get(k)
    if s and r["linear_theory_R_over_D"] is None:  # a summary from before 0.5.32
        r["linear_theory_R_over_D"] = linear_runup(c.wave.height_ratio, c.tank.beach_angle_deg)
    made = s.get("uprush") or {}
    r["uprush_version"], r["uprush_commit"] = made.get("version"), made.get("commit")
    r["threads"] = (s.get("numba_threads") or [None])[-1]  # of the run's last leg (recorded since 0.5.11)
    if r["status"] == "failed":
        err = d / "error.json"
        r["error"] = json.loads(err.read_text())["error"] if err.exists() else _reason(s)
    for k, v in p.paper.items():
        r[f"paper_{k}"] = v
    return r


def _from_samples(path: Path, t_start: float, D: float) -> dict:
    """Run-up from the 0.01 s samples after the paddle start, for runs made before the gauge ignored the
    settling transient (those summaries' R_over_D can hold a start-up splash instead of the wave)."""
    ts = np.genfromtxt(path, delimiter=",", names=True)
    t, z = ts["t"], ts["shoreline_z"]
    after = (t >= t_start) & np.isfinite(z)
    R_rest, _, z_rest = rest_referenced(t, z, t_start)
    k = np.flatnonzero(after)[np.argmax(z[after])] if after.any() else None
    return {"R_over_D": float(z[k] - D) / D if k is not None else None,
            "t_runup_s": float(t[k]) if k is not None else None,
            "R_over_D_rest": R_rest / D, "shoreline_rest_offset_m": z_rest - D, "R_from_samples": True}


def _extremes_from_samples(path: Path, t_start: float) -> dict:
    """u_max and omega_max from the samples after the paddle start, for runs made before 0.5.5, whose
    summaries took them over the settling too (the lattice's start-up outran an H/D = 0.1 wave)."""
    ts = np.genfromtxt(path, delimiter=",", names=True)
    out = {}
    for name in ("u_max", "omega_max"):
        out[name], out[f"t_{name}_s"], out[f"{name}_settling"] = diagnostics.maxima_about(ts["t"], ts[name], t_start)
    return out


def _reason(summary: dict) -> str:
    reason = summary.get("reason") or {}
    return f"{reason.get('quantity', '?')}: {reason.get('detail', '')}" if reason else ""


def table(out: Path, plan_: Plan) -> list[dict]:
    """Rebuild ``table.csv`` and ``table.parquet`` from the run directories; return the rows."""
    rows = [row(p, case_dir(out, p)) for p in plan_.cases]
    rows += [{"label": label, "status": "skipped", "error": why} for label, why in plan_.skipped]
    import pandas as pd

    df = pd.DataFrame(rows)
    output.atomic_write_text(Path(out) / "table.csv", df.to_csv(index=False))
    tmp = Path(out) / ".table.parquet.tmp"
    df.to_parquet(tmp, index=False)
    tmp.replace(Path(out) / "table.parquet")
    return rows
