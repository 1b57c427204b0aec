"""``uprush report DIR``: a study directory (or a folder of them) into a Markdown report with PNG figures.

Per study kind (see ``study``):

* ``convergence`` — Table 1 beside the paper: particles, wall time per simulated
  second, R/D, error against the finest and the next finer level;
* ``parameter`` — Table 2 beside the paper with the relative difference (its 1:19.85 cases also beside the
  laboratory's runs of the same H/d and depth, ``against_lab``); Fig. 3
  (R/D vs H/D per slope with the run-up law, Eq. 18); Fig. 4 (log-log, breaking and
  non-breaking, Eqs. 18, 21, 22 and a fit R/D = a (H/D)^b to the runs that break
  during run-up, or in the washback where fewer than two break during run-up); the regime of every
  case on an H/D vs cot(beta) map with Eqs. 19-20 and Grilli's slope parameter;
  Fig. 5 (particles of a breaking wave at the paper's t* = t sqrt(g/H), counted from the crest's arrival at the toe)
  and a close-up of its first breaking;
* ``viscosity`` — Table 3 beside the paper, and whether u_max came in the backwash;
* ``bp4`` — run-up vs the laboratory data and free-surface profiles vs the lab at
  each t*, with the RMS error.

Every figure title says 2-D or 3-D.  Fig. 2 (paddle) is taken from a finished case.  Where the folder holds
a 2-D and a 3-D study of one kind, the cases both finished are set side by side (``dimensions``); where it
holds two studies of one kind and dimension (the same study at two spacings, say), each is named by its
directory and the cases both finished are set side by side by spacing (``resolution``).
"""

from __future__ import annotations

import datetime
import json
import math
import re
import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import __version__, ensemble, forecast, output, richardson, validation  # noqa: E402
from . import case as case_mod  # noqa: E402
from . import study as study_mod  # noqa: E402
from .breaking import grilli_limit, grilli_type, runup_breaking_limit, slope_parameter, washback_limit  # noqa: E402
from .linear_runup import linear_runup  # noqa: E402
from .tank import bed_line, runup_lab_fit, runup_law, runup_sps_fit  # noqa: E402
from .wavemaker import paddle  # noqa: E402

DPI = 80
REST_NOTE = ("R/D is the shoreline particle's height above the nominal depth D (the paper's definition); "
             "'from rest' measures it from the model's own settled shoreline at the paddle start, a particle "
             "centre up to about 0.55 Δ from D (the last particle of the thin shoreline wedge; on MK walls it also "
             "floats where the wall force carries its weight): the difference is a resolution error. Both count "
             "from the paddle start (runs made before the gauge did so have both recomputed from the 0.01 s samples).")
LINEAR_NOTE = ("'linear theory' is the maximum run-up of Synolakis (1987)'s exact linear solution for a solitary wave "
               "of height H at the toe of a plane beach joined to constant depth (``uprush.linear_runup``; long waves, "
               "no dispersion). It holds for waves that do not break (H/D under Synolakis's run-up breaking limit "
               "0.8183 (cot β)^(-10/9): 0.12 on 10°, 0.27 on 20°, 0.44 on 30°); on a long plane beach Synolakis "
               "showed that the nonlinear shallow-water equations give the same maximum, on the steep beaches with "
               "their toe that is assumed. Eq. 18 is its long-beach limit, which it exceeds by 6 % on 20° and 11 % on "
               "30° at H/D = 0.2. Both count from the still water and hold the wave's height at the toe to H, where "
               "the model's wave arrives somewhat lower (the decay along the tank).")
BODY_NOTE = ("'body' counts only shoreline particles connected to the body of water (a piece of at least one "
             "full kernel support, 21 particles in 2-D and 73 in 3-D): a run-up film thinner than a particle breaks "
             "into beads of a few particles that pass the paper's neighbour test and slide on up the beach; where the "
             "two gauges differ the film is not resolved and the truth lies between them (blank: a run made before "
             "uprush 0.4 had this gauge).")
FIG5_T_STAR = [18.161, 19.047, 19.932, 20.818, 27.905, 28.791, 29.677, 30.653, 31.499, 32.335]


def discover(d: Path) -> list[Path]:
    """Study directories at ``d`` or one level below."""
    d = Path(d)
    if (d / study_mod.STUDY_FILE).exists():
        return [d]
    return sorted(p.parent for p in d.glob(f"*/{study_mod.STUDY_FILE}"))


def _fmt(v) -> str:
    """A table cell: four significant digits, "–" for a missing or non-finite number."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _md_table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_fmt(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def _spread_columns(header, table, rows, at, columns):
    """Where a case has several realisations, insert ``columns`` ((name, value of a table row and its merged row
    (``ensemble``)), evaluated before the insert) at index ``at`` of ``header`` and of each row of ``table``; return
    whether it did."""
    if not any(r["realisations_planned"] > 1 for r in rows):
        return False
    header[at:at] = [name for name, _ in columns]
    for row_, r in zip(table, rows):
        row_[at:at] = [value(row_, r) for _, value in columns]
    return True


def _rel(a, b):
    """100 (a - b) / b, or None."""
    if a is None or b is None or not b:
        return None
    return 100.0 * (a - b) / b


def _save(fig, path: Path):
    fig.tight_layout()
    output.write_png(fig, path, DPI)
    return path.name


class _Study:
    """One study directory: spec, dimension, plan and table rows."""

    def __init__(self, d: Path):
        self.dir = d
        self.spec, self.dim = study_mod.read_study_file(d)
        self.plan = study_mod.plan(self.spec, self.dim, where=d)
        self.runs = [study_mod.row(p, study_mod.case_dir(d, p)) for p in self.plan.cases]  # one per realisation
        self.rows = ensemble.merge(self.runs)  # one per case: the mean of its finished realisations
        self.done = [r for r in self.rows if r["status"] == "done"]
        self.tag = f"{self.dim}-D"  # in headings and figure titles
        self.slug = f"{self.dim}d"  # in figure file names

    def set_apart(self):
        """Name the study by its directory too, where the report holds another study of its kind and dimension
        (the same study at another spacing, say), so that their headings and figures stay apart."""
        self.tag = f"{self.dim}-D, {self.dir.name}"
        self.slug = f"{self.dim}d_" + re.sub(r"[^A-Za-z0-9.-]+", "-", self.dir.name)

    def case_of(self, r) -> study_mod.PlannedCase:
        return next(p for p in self.plan.cases if p.key == r["key"])

    def status_line(self) -> str:
        n = {s: sum(r["status"] == s for r in self.rows) for s in ("done", "failed", "running", "pending")}
        return (f"{len(self.rows)} cases: {n['done']} done, {n['failed']} failed, {n['running']} unfinished, "
                f"{n['pending']} not run; {len(self.plan.skipped)} skipped as unresolved{self.refined()}. "
                f"{self.physics()}"
                + self.made_by() + self.reflected() + self.realisations() + self.failures())

    def refined(self) -> str:
        """', N run at the spacing that resolves them (...)' for the cases the study's ``resolve`` refined."""
        fine = [r for r in self.rows if r.get("refined")]
        if not fine:
            return ""
        return (f", {len(fine)} run at the spacing that resolves them, finer than the study's (--resolve): "
                + ", ".join(f"{r['label']} at Δ = {r['spacing_m']:g} m" for r in fine))

    def failures(self) -> str:
        """Each failed run with its diagnosis, and the run-up it had reached when it stopped (not the case's: a
        failed run counts in no table)."""
        failed = [r for r in self.runs if r["status"] == "failed"]
        if not failed:
            return ""

        def reached(r):
            if not ensemble.finite(r.get("R_over_D")):
                return ""
            return (f" (stopped at t = {r['sim_time_s']:.2f} s; it had run up to R/D = {r['R_over_D']:.4f} at "
                    f"{r['t_runup_s']:.2f} s, breaking: {r['breaking']})")

        return "\n\nFailed:\n\n" + "\n".join(f"* `{r['label']}`: {r['error']}{reached(r)}" for r in failed)

    def realisations(self) -> str:
        """How many runs each case's numbers average (``ensemble``), where the study runs more than one."""
        if self.spec.realisations == 1 and all(r["realisations_planned"] == 1 for r in self.rows):
            return ""
        done = [r["realisations"] for r in self.done]
        failed = sum(r["realisations_failed"] for r in self.rows)
        lo, hi = min(done, default=0), max(done, default=0)
        return (f" Each case's numbers are the mean of its finished realisations (particles.realisation 0 .. "
                f"{self.spec.realisations - 1}; {lo if lo == hi else f'{lo}-{hi}'} per case"
                + (f"; {failed} realisation(s) failed" if failed else "") + ").")

    def reflected(self) -> str:
        """The finished cases in which a particle got through the wall force and was reflected (``wall_reflection``)."""
        hit = [f"{r['label']} ({r['wall_reflections']})" for r in self.runs
               if r["status"] == "done" and r.get("wall_reflections")]
        return (" Particles reflected at a wall plane, having got through the wall force (times): "
                + ", ".join(hit) + "."
                if hit else "")

    def made_by(self) -> str:
        """The uprush versions (commits) that ran the finished cases: a study reuses the results of earlier
        versions for an unchanged case, and a change of physics between them shows here."""
        made: dict[str, int] = {}
        for r in self.runs:
            if r["status"] == "done":
                v = f"{r.get('uprush_version') or 'unrecorded'} ({r.get('uprush_commit') or '?'})"
                made[v] = made.get(v, 0) + 1
        if not made:
            return ""
        return (" Run by uprush "
                + ", ".join(f"{v}: {k} run{'s' if k > 1 else ''}" for v, k in sorted(made.items())) + ".")

    def physics(self) -> str:
        """The wall model, density diffusion (and filter) and settling wait of the study's cases
        (they change every number);
        the settling damping time is given as its range over the study's tanks."""
        kinds: dict[str, list[float]] = {}
        for p in self.plan.cases:
            ph, w = p.case.physics, p.case.wave
            tau = case_mod.resolve(p.case).settle_damping  # the case's own, or the critical damping
            damped = "damped throughout" if w.settle_damping_time is None else f"damped for {w.settle_damping_time:g} s"
            kind = (f"walls: {ph.walls}, density diffusion: "
                    + (f"{ph.diffusion_form} (δ = {ph.delta:g})" if ph.density_diffusion else "off")
                    + (f", density filter: {ph.density_filter} every {ph.filter_interval} steps"
                       if ph.density_filter != "none" else "")
                    + f", settling: {w.settle_time:g} s, {damped}"
                    + (" (τ critical for the tank's seiche" if w.settle_damping is None else " (τ"))
            kinds.setdefault(kind, []).append(tau)
        parts = []
        for kind, taus in sorted(kinds.items()):
            lo, hi = min(taus), max(taus)
            parts.append(kind + (f" = {lo:.2g} s)" if f"{lo:.2g}" == f"{hi:.2g}" else f", {lo:.2g}-{hi:.2g} s)"))
        return "; ".join(parts) + "."


def _regime_ok(r):
    return r["breaking"] in ("none", "washback")


def _h_over_dx(r):
    """Particle spacings the wave height H spans."""
    return r["H_over_D"] * r["depth_m"] / r["spacing_m"]


def _in_acceptance_set(r):
    """A case the parameter study's criterion counts: H >= 4 dx, and no breaking during run-up."""
    return _h_over_dx(r) >= 4 - 1e-9 and _regime_ok(r)


# -- convergence -------------------------------------------------------------

def _richardson(rows):
    """Richardson extrapolation of R/D over the spacings of finished convergence rows (``richardson``)."""
    return richardson.extrapolate([r["spacing_m"] for r in rows], [r["R_over_D"] for r in rows])


def convergence(s: _Study, out: Path, vfolder) -> str:
    rows = sorted(s.done, key=lambda r: -r["spacing_m"])
    md = [f"## Convergence (Table 1), {s.tag}", "", s.status_line(), ""]
    if not rows:
        return "\n".join(md + ["No finished cases."])
    def errors(key):
        vals = [r.get(key) for r in rows]
        out = []
        for i, v in enumerate(vals):
            last = i == len(vals) - 1
            out.append((None if last or v is None or vals[-1] is None else abs(_rel(v, vals[-1])),
                        None if last or v is None or vals[i + 1] is None else abs(_rel(v, vals[i + 1]))))
        return out

    ours, papers = errors("R_over_D"), errors("paper_R_over_D")
    table = [[r["spacing_m"], r["n_fluid"] + r["n_wall"], r.get("paper_n_particles"), r["wall_s_per_sim_s"],
              r.get("paper_wall_s_per_sim_s"), r["R_over_D"], r["R_over_D_rest"], r["R_over_D_body"],
              r.get("paper_R_over_D"), e[0], pe[0], e[1], pe[1]] for r, e, pe in zip(rows, ours, papers)]
    header = ["Δ (m)", "particles", "paper", "wall s / sim s", "paper (GPU)", "R/D", "R/D from rest",
              "R/D body", "paper R/D", "error vs finest %", "paper", "error vs next finer %", "paper"]
    ensembles = _spread_columns(header, table, rows, 6, [
        ("runs", lambda _, r: r["realisations"]), ("R/D sd", lambda _, r: r["R_over_D_sd"]),
        ("R/D of each run", lambda _, r: ", ".join(f"{v:.4f}" for v in r["R_over_D_values"]))])
    md.append(_md_table(header, table))
    if len(rows) >= 2:
        a, b = rows[-2], rows[-1]
        change = abs(_rel(a["R_over_D"], b["R_over_D"]))
        change_rest = abs(_rel(a["R_over_D_rest"], b["R_over_D_rest"]) or float("nan"))
        which = ("the two finest levels" if len(rows) == len(s.rows) else
                 f"the two finest levels run ({len(rows)} of the study's {len(s.rows)})")
        se = ensemble.difference_error(a, b)
        noise = ("" if se is None else
                 f", the means of {a['realisations']} and {b['realisations']} realisations: the standard error of the "
                 f"difference is {100 * se / b['R_over_D']:.2f} %")
        md += ["", f"R/D changes by **{change:.2f} %** ({change_rest:.2f} % from rest) between {which} "
               f"(Δ = {a['spacing_m']:g} and {b['spacing_m']:g} m; acceptance < 3 %{noise}). Wall time is this "
               "run's machine, the paper's a Tesla M2075 GPU; particle counts include wall particles.", "",
               REST_NOTE, "",
               BODY_NOTE]
    ext = _richardson(rows)
    if len(rows) >= 3:
        md += ["", (f"Richardson extrapolation of the three finest levels (Celik et al. 2008): apparent order "
                    f"**p = {ext.order:.2f}**, R/D(Δ → 0) = **{ext.value:.4f}**, grid convergence index of the finest "
                    f"level {100 * ext.gci_fine:.1f} %.") if ext else
               "Richardson extrapolation of the three finest levels: none, the results oscillate or fit no "
               "order in [0.1, 10] (not in the asymptotic range)."]
    fig, ax = plt.subplots(figsize=(5, 3.5))
    if ensembles:
        ax.errorbar([r["spacing_m"] for r in rows], [r["R_over_D"] for r in rows], capsize=3, fmt="o-",
                    yerr=[r["R_over_D_sd"] or 0.0 for r in rows], label=f"uprush {s.tag}, mean ± sd of the runs")
    else:
        ax.plot([r["spacing_m"] for r in rows], [r["R_over_D"] for r in rows], "o-", label=f"uprush {s.tag}")
    pr = [(r["spacing_m"], r.get("paper_R_over_D")) for r in rows if r.get("paper_R_over_D")]
    if pr:
        ax.plot(*zip(*pr), "s--", mfc="none", label="Shadloo et al. (3-D)")
    if ext:
        ax.plot([0.0], [ext.value], "k*", label=f"Richardson, p = {ext.order:.2f}")
    ax.set_xlabel("particle spacing Δ (m)")
    ax.set_ylabel("R/D")
    ax.invert_xaxis()
    ax.legend()
    ax.set_title(f"Convergence, β = {rows[0]['beta_deg']:g}°, H/D = {rows[0]['H_over_D']:g} ({s.tag})", fontsize=10)
    md += ["", f"![convergence]({_save(fig, out / f'table1_convergence_{s.slug}.png')})"]
    return "\n".join(md)


# -- parameter ---------------------------------------------------------------

def table2(t2) -> tuple[list, list, list]:
    """Table 2's rows (the cases with the paper's R/D): header, table and, for the cases of the acceptance set
    (``_in_acceptance_set``), (|diff| in %, breaks in the washback)."""
    table, diffs = [], []
    for r in t2:
        h_dx = _h_over_dx(r)
        d = _rel(r["R_over_D"], r["paper_R_over_D"]) if r["status"] == "done" else None
        if d is not None and _in_acceptance_set(r):
            diffs.append((abs(d), r["breaking"] == "washback"))
        table.append([r["H_over_D"], r["beta_deg"], r["depth_m"], r["spacing_m"], h_dx, r["R_over_D"],
                      r["R_over_D_rest"], r["paper_R_over_D"], d, runup_law(r["H_over_D"], r["beta_deg"]),
                      linear_runup(r["H_over_D"], r["beta_deg"]), r["breaking"], r["status"]])
    header = ["H/D", "β (°)", "D (m)", "Δ (m)", "H/Δ", "R/D", "R/D from rest", "paper R/D", "diff %", "law (Eq. 18)",
              "linear theory", "breaking", "status"]
    _spread_columns(header, table, t2, 6, [("runs", lambda _, r: r["realisations"]),
                                           ("R/D sd", lambda _, r: r.get("R_over_D_sd"))])
    return header, table, diffs


def parameter(s: _Study, out: Path, vfolder) -> str:
    md = [f"## Parameter study (Table 2, Figs 3-5), {s.tag}", "", s.status_line(), ""]
    t2 = [r for r in s.rows if r.get("paper_R_over_D") is not None]
    header, table, diffs = table2(t2)
    md.append(_md_table(header, table))
    md += ["", REST_NOTE, "", LINEAR_NOTE]
    if diffs:
        d = np.array([a for a, _ in diffs])
        calm = np.array([a for a, w in diffs if not w])
        md += ["", f"Cases with H ≥ 4Δ that do not break during run-up: **{len(d)}**, "
               f"mean |diff| **{d.mean():.1f} %**, "
               f"max {d.max():.1f} %, {int((d <= 20).sum())} within 20 % of Table 2; "
               f"{len(d) - len(calm)} of them break in the backwash"
               + (f", and the {len(calm)} that never break give a mean |diff| of {calm.mean():.1f} %."
                  if calm.size else ".")]
    done = [r for r in t2 if r["status"] == "done"]
    lab = validation.runup(vfolder) if vfolder is not None else None
    md += against_law(done) + growth(done, lab) + against_lab(done, lab) + similarity(done)
    extra = [r for r in s.done if r.get("paper_R_over_D") is None]
    if extra:
        md += ["", "Cases beyond Table 2 (breaking waves, other beaches):", ""]
        md.append(_md_table(["case", "H/D", "β (°)", "H/Δ", "R/D", "R/D body", "law (Eq. 18)", "linear theory",
                             "breaking"],
                            [[r["label"], r["H_over_D"], r["beta_deg"], _h_over_dx(r),
                              r["R_over_D"], r["R_over_D_body"], runup_law(r["H_over_D"], r["beta_deg"]),
                              linear_runup(r["H_over_D"], r["beta_deg"]), r["breaking"]]
                             for r in sorted(extra, key=lambda r: (r["beta_deg"], r["H_over_D"]))]))
    if s.plan.skipped:
        timed = forecast.rate([(r, s.case_of(r).case) for r in s.runs if r["status"] == "done"])
        md += ["", "Skipped (not resolvable at this spacing; the cost of resolving each is estimated as `uprush study "
               "--forecast` does, timed by this study's finished runs):", ""]
        md += [f"* `{label}`: {why}; {forecast.cost_of_resolving(s.plan.unresolved[label], timed)}"
               for label, why in s.plan.skipped]
    md += ["", _breaking_section(s)]
    if s.done:
        md += ["", f"![fig3]({_fig3(s, out)})", "", f"![fig4]({_fig4(s, out, md)})", "",
               f"![regimes]({_regime_map(s, out)})"]
    fig5 = _fig5(s, out)
    if fig5:
        md += ["", fig5]
    return "\n".join(md)


def _unbroken_by_beach(rows) -> list[tuple[tuple, list]]:
    """The rows that do not break during run-up, where the run-up law holds, grouped by (beta, D) in that order,
    each group in increasing H/D."""
    groups: dict[tuple, list] = {}
    for r in rows:
        if r["breaking"] != "runup":
            groups.setdefault((r["beta_deg"], r["depth_m"]), []).append(r)
    return [(key, sorted(rs, key=lambda r: r["H_over_D"])) for key, rs in sorted(groups.items())]


def against_law(rows) -> list[str]:
    """The model and the paper against theory: for each beach and depth, the mean ratio of R/D to the run-up law
    (Eq. 18, Synolakis 1987, for non-breaking waves) and to the exact linear theory it approximates
    (``linear_runup``) over the Table 2 cases that do not break during run-up, the latter only where the theory
    holds, under Synolakis's run-up breaking limit (Eq. 20); Markdown lines (none without such cases)."""
    table = []
    for (beta, depth), rs in _unbroken_by_beach(rows):
        law = np.array([runup_law(r["H_over_D"], beta) for r in rs])
        model = np.array([r["R_over_D"] for r in rs])
        paper = np.array([r["paper_R_over_D"] for r in rs])
        exact = np.array([linear_runup(r["H_over_D"], beta) for r in rs])
        held = np.array([r["H_over_D"] < runup_breaking_limit(beta) for r in rs])
        theory = [" ".join(f"{r['H_over_D']:g}" for r, h in zip(rs, held) if h) or "–",
                  (model / exact)[held].mean() if held.any() else "–",
                  (paper / exact)[held].mean() if held.any() else "–"]
        table.append([beta, depth, " ".join(f"{r['H_over_D']:g}" for r in rs), (model / law).mean(),
                      (model / law).min(), (model / law).max(), (paper / law).mean(), (paper / law).min(),
                      (paper / law).max(), *theory])
    if not table:
        return []
    return ["", "Against the run-up law (Eq. 18), which holds for waves that do not break during run-up, and the exact "
            "linear theory it approximates for long beaches (Synolakis 1987; above the law on steep beaches): R/D "
            "divided by each, per beach and depth; by the theory only the cases under its run-up breaking limit "
            "(Eq. 20), where it holds.", "",
            _md_table(["β (°)", "D (m)", "H/D", "model / law, mean", "min", "max", "paper / law, mean", "min", "max",
                       "H/D under Eq. 20", "model / linear theory, mean", "paper / linear theory, mean"], table)]


def growth(rows, lab) -> list[str]:
    """How run-up grows with wave height: for each beach and depth with three or more wave heights among the Table 2
    cases that do not break during run-up, the exponent b of R/D = a (H/D)^b (``power_fit``) of the model and of the
    paper, against the law's 5/4 (Eq. 18) and, given the lab's run-up table ``lab`` (``validation.runup``; None:
    none), the exponent of the 1:19.85 beach's non-breaking runs (Synolakis 1987); Markdown lines (none without such
    a beach)."""
    table = []
    for (beta, depth), rs in _unbroken_by_beach(rows):
        if len({r["H_over_D"] for r in rs}) < 3:
            continue
        (am, bm), (ap, bp) = power_fit(rs, "R_over_D"), power_fit(rs, "paper_R_over_D")
        table.append([beta, depth, " ".join(f"{r['H_over_D']:g}" for r in rs), am, bm, ap, bp])
    if not table:
        return []
    md = ["", "How run-up grows with wave height: R/D = a (H/D)^b fitted per beach and depth to the same cases "
          "(Eq. 18 has b = 5/4 and a = 2.831 √cot β).", "",
          _md_table(["β (°)", "D (m)", "H/D", "model a", "model b", "paper a", "paper b"], table)]
    if lab is not None:
        calm = lab["breaking"] == 0
        a, b = power_fit([{"H_over_D": h, "R_over_D": v} for h, v in zip(lab["H_over_d"][calm], lab["R_over_d"][calm])],
                         "R_over_D")
        md += ["", f"The laboratory's {int(calm.sum())} non-breaking runs on the 1:19.85 beach (Synolakis 1987, "
               f"H/d {lab['H_over_d'][calm].min():g}-{lab['H_over_d'][calm].max():g}) grow with b = **{b:.2f}** "
               f"(a = {a:.2f}), not 5/4: there the law over-predicts the run-up more, the higher the wave."]
    return md


def against_lab(rows, lab) -> list[str]:
    """Table 2's cases on the laboratory's 1:19.85 beach against the laboratory's own runs (the run-up table
    ``lab``, ``validation.runup``, Synolakis 1987) of the same H/d (to the data's three decimals) and depth (within
    0.5 cm): the model's and the paper's R/D in % of the lab's mean R/d; Markdown lines (none without such cases or
    the lab data, ``lab`` None)."""
    if lab is None:
        return []
    table = []
    for r in sorted(rows, key=lambda r: r["H_over_D"]):
        runs = validation.lab_runs(lab, r["H_over_D"], tol=5e-4, depth_m=r["depth_m"],
                                   slope_cot=1.0 / np.tan(np.radians(r["beta_deg"])))
        if runs.size:
            R_lab = float(runs.mean())
            table.append([r["H_over_D"], r["depth_m"], r["spacing_m"], r["R_over_D"], r["paper_R_over_D"], R_lab,
                          runs.size, _rel(r["R_over_D"], R_lab), _rel(r["paper_R_over_D"], R_lab)])
    if not table:
        return []
    return ["", "Table 2's cases on the 1:19.85 beach are runs of Synolakis (1987): against the laboratory's R/d for "
            "the same H/d and depth.", "",
            _md_table(["H/D", "D (m)", "Δ (m)", "R/D", "paper R/D", "lab R/d", "lab runs", "model vs lab %",
                       "paper vs lab %"], table)]


def similarity(rows) -> list[str]:
    """Froude similarity: the inviscid long-wave problem has R/D = f(H/D, beta) alone, so cases that differ
    only in D must give the same R/D.  For each (H/D, beta) run at more than one depth, the spread
    (max - min) / mean of the model's R/D and of the paper's; Markdown lines (none without such pairs)."""
    groups: dict[tuple, list] = {}
    for r in rows:
        groups.setdefault((r["H_over_D"], r["beta_deg"]), []).append(r)
    table = []
    for (hd, beta), rs in sorted(groups.items()):
        if len({r["depth_m"] for r in rs}) < 2:
            continue
        rs = sorted(rs, key=lambda r: r["depth_m"])
        model = np.array([r["R_over_D"] for r in rs])
        paper = np.array([r["paper_R_over_D"] for r in rs])
        table.append([hd, beta, " / ".join(f"{r['depth_m']:g}" for r in rs),
                      " / ".join(f"{v:.4g}" for v in model), 100 * np.ptp(model) / model.mean(),
                      " / ".join(f"{v:.4g}" for v in paper), 100 * np.ptp(paper) / paper.mean()])
    if not table:
        return []
    return ["", "Froude similarity (R/D depends on H/D and β alone, up to viscous scale effects): cases that differ "
            "only in D.", "",
            _md_table(["H/D", "β (°)", "D (m)", "R/D", "spread %", "paper R/D", "paper spread %"], table), "",
            "Where the paper's two values differ by more than 40 %, no model that obeys the similarity can be within "
            "20 % of both. The paper says it ran its simulations at Δ = 0.02 m (after its Table 1), so its shallower "
            "tanks had fewer particles per depth, and its own Table 1 loses 15 % of R/D at D/Δ = 13; where this study "
            "scales Δ with D, a pair is the same dimensionless computation but for the laminar ν, and its spread is "
            "the run-to-run noise."]


def theory_curve(beta_deg, n=10):
    """Fig. 3's dashed curve: (H/D, the exact linear run-up) from H/D = 0.01 up to the run-up breaking limit
    (Eq. 20), above which the theory does not hold."""
    hd = np.linspace(0.01, min(runup_breaking_limit(beta_deg), 0.75), n)
    return hd, np.array([linear_runup(h, beta_deg) for h in hd])


def runup_axis_top(done, rows):
    """Fig. 3's R/D axis: 1.25 times the largest finite run-up of the model or the paper (1 without any), so the law's
    curves, far above the runs on mild beaches, do not squash them."""
    measured = [r.get("R_over_D") for r in done] + [r.get("paper_R_over_D") for r in rows]
    finite = [v for v in measured if v is not None and math.isfinite(v)]
    return 1.25 * max(finite, default=0.8)


def _fig3(s, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    betas = sorted({r["beta_deg"] for r in s.done})
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(betas)))
    hd = np.linspace(0.01, 0.75, 100)
    for b, c in zip(betas, colors):
        rr = [r for r in s.done if r["beta_deg"] == b]
        ax.plot([r["H_over_D"] for r in rr], [r["R_over_D"] for r in rr], "o", color=c, label=f"β = {b:g}°")
        pp = [(r["H_over_D"], r["paper_R_over_D"]) for r in s.rows if r["beta_deg"] == b and r.get("paper_R_over_D")]
        if pp:
            ax.plot(*zip(*pp), "s", mfc="none", color=c)
        ax.plot(hd, runup_law(hd, b), "-", color=c, lw=0.8)
        ax.plot(*theory_curve(b), "--", color=c, lw=0.8)
    ax.set_xlabel("H/D")
    ax.set_ylabel("R/D")
    ax.set_ylim(0, runup_axis_top(s.done, s.rows))
    ax.legend(fontsize=7, title="filled: uprush, open: paper;\nlines: Eq. 18, dashed: linear theory\n"
              "(to the run-up breaking limit)", title_fontsize=7)
    ax.set_title(f"Fig. 3: run-up vs wave height ({s.tag})", fontsize=10)
    return _save(fig, out / f"fig3_runup_{s.slug}.png")


def power_fit(rows, key):
    """(a, b) of the least-squares fit log R/D = log a + b log H/D, R/D from ``key``: Eq. 22's form."""
    b, loga = np.polyfit(np.log([r["H_over_D"] for r in rows]), np.log([r[key] for r in rows]), 1)
    return math.exp(loga), b


def _fig4(s, out, md):
    fig, ax = plt.subplots(figsize=(6, 4))
    nb = [r for r in s.done if r["breaking"] == "none"]
    br = [r for r in s.done if r["breaking"] == "runup"]
    ax.loglog([r["H_over_D"] for r in nb], [r["R_over_D"] for r in nb], "o", label="non-breaking")
    ax.loglog([r["H_over_D"] for r in br], [r["R_over_D"] for r in br], "^", label="breaking in run-up")
    hd = np.logspace(-2, 0, 50)
    ax.loglog(hd, runup_law(hd, 20.0), "k-", lw=0.8, label="Eq. 18 (β = 20°)")
    ax.loglog(hd, runup_lab_fit(hd), "k--", lw=0.8, label="Eq. 21 (lab)")
    ax.loglog(hd, runup_sps_fit(hd), "k:", lw=0.8, label="Eq. 22 (paper SPS)")
    wb = [r for r in s.done if r["breaking"] == "washback"]
    ax.loglog([r["H_over_D"] for r in wb], [r["R_over_D"] for r in wb], "s", mfc="none", label="breaking in washback")
    # Eq. 22's form, fitted to the runs that break during run-up; where fewer than two do, to those that
    # break in the washback (which Synolakis 1987 finds to follow the run-up law, Eq. 18's exponent 1.25).
    fit, which = (br, "breaking during run-up") if len(br) >= 2 else (wb, "breaking in the washback")
    if len(fit) >= 2:
        a, b = power_fit(fit, "R_over_D")
        ax.loglog(hd, a * hd**b, "r-", lw=1, label=f"fit: {a:.3f} (H/D)^{b:.3f}")
        md.append(f"\nFit of Eq. 22's form to the {len(fit)} runs {which}: **R/D = {a:.3f} "
                  f"(H/D)^{b:.3f}** (paper, Eq. 22, run-up breaking: 3.149 (H/D)^0.51; Eq. 18: exponent 1.25)."
                  + ("" if fit is br else f" {len(br)} run(s) broke during run-up, too few for a fit of their own."))
        # the pooled fit mixes beaches (Eq. 18 scales with sqrt(cot beta)) and runs whose film ran on as beads
        if all(r.get("R_over_D_body") is not None for r in fit):
            a, b = power_fit(fit, "R_over_D_body")
            md.append(f"The same runs with the body of water's run-up (beads left out): {a:.3f} (H/D)^{b:.3f}.")
        beaches = [[r for r in fit if r["beta_deg"] == beta] for beta in sorted({r["beta_deg"] for r in fit})]
        per_beach = [f"β = {rr[0]['beta_deg']:g}°, {len(rr)} runs: {'%.3f (H/D)^%.3f' % power_fit(rr, 'R_over_D')}"
                     for rr in beaches if len({r["H_over_D"] for r in rr}) >= 3]
        if per_beach:
            md.append("Per beach (three or more wave heights): " + "; ".join(per_beach) + ".")
    else:
        md.append(f"\n{len(br)} run(s) broke during run-up and {len(wb)} in the washback: too few for the Eq. 22 fit.")
    ax.set_xlabel("H/D")
    ax.set_ylabel("R/D")
    ax.legend(fontsize=7)
    ax.set_title(f"Fig. 4: breaking and non-breaking run-up ({s.tag})", fontsize=10)
    return _save(fig, out / f"fig4_loglog_{s.slug}.png")


def _regime_map(s, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    marks = {"none": ("o", "non-breaking"), "washback": ("s", "breaks in washback"), "runup": ("^", "breaks in run-up")}
    for regime, (m, label) in marks.items():
        rr = [r for r in s.done if r["breaking"] == regime]
        ax.plot([1 / math.tan(math.radians(r["beta_deg"])) for r in rr], [r["H_over_D"] for r in rr], m, label=label)
    cot = np.linspace(1.2, 20, 200)
    beta = np.degrees(np.arctan(1 / cot))
    ax.plot(cot, washback_limit(beta), "k--", lw=0.8, label="0.479 cot^(-10/9)")
    ax.plot(cot, runup_breaking_limit(beta), "k-", lw=0.8, label="0.8183 cot^(-10/9)")
    ax.plot(cot, grilli_limit(beta, 0.37), "b:", lw=0.8, label="Grilli et al. 1997: S0 = 0.37 (breaks above)")
    ax.plot(cot, grilli_limit(beta, 0.30), "b-.", lw=0.8, label="S0 = 0.30 (plunges above)")
    ax.set_ylim(top=1.0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("cot β")
    ax.set_ylabel("H/D")
    ax.legend(fontsize=7)
    ax.set_title(f"Breaking regime of every case ({s.tag})", fontsize=10)
    return _save(fig, out / f"regimes_{s.slug}.png")


def _strips(r) -> str | None:
    """'k of n': of the n strips across a 3-D tank, how many overturned in the sample that first broke (a lone
    strip at a side wall is suspect; a breaker overturns across the width); None in 2-D or before 0.5.23."""
    k, n = r.get("break_strips_overturned"), r.get("break_strips_total")
    return f"{int(k)} of {int(n)}" if k is not None and n is not None and k == k and n == n and n > 1 else None


def _breaking_section(s) -> str:
    lines = ["Breaking thresholds found (smallest H/D that broke, per slope; criterion: overturning surface, "
             "see `uprush.breaking`):", ""]
    rows = []
    for b in sorted({r["beta_deg"] for r in s.done}):
        rr = sorted((r for r in s.done if r["beta_deg"] == b), key=lambda r: r["H_over_D"])
        wash = [r["H_over_D"] for r in rr if r["breaking"] in ("washback", "runup")]
        run = [r["H_over_D"] for r in rr if r["breaking"] == "runup"]
        rows.append([b, max([r["H_over_D"] for r in rr if r["breaking"] == "none"], default=None),
                     min(wash, default=None), min(run, default=None), washback_limit(b), runup_breaking_limit(b),
                     grilli_limit(b, 0.37), grilli_limit(b, 0.30)])
    lines.append(_md_table(["β (°)", "largest non-breaking H/D", "first breaking H/D", "first run-up breaking H/D",
                            "Eq. 19: 0.479 cot^-10/9", "Eq. 20: 0.8183 cot^-10/9", "Grilli S0 = 0.37",
                            "Grilli S0 = 0.30"], rows))
    lines += ["", "The paper found breaking in washback from H/D > 0.2 and during run-up from H/D > 0.6. "
              "Grilli, Svendsen & Subramanya (1997; fully nonlinear potential flow) classify the incoming wave by "
              "S0 = 1.521 tan β / √(H/D): no breaking above 0.37, surging 0.30-0.37, plunging below 0.30; on a 20° "
              "beach S0 stays above 0.63 for every solitary wave (H/D ≤ 0.78), so none should break during "
              "run-up. Each case against it:", ""]
    lines.append(_md_table(["case", "S0", "Grilli type", "model regime", "t_break (s)", "x_break (m)",
                            "strips overturned", "t_runup (s)"],
                           [[r["label"], slope_parameter(r["beta_deg"], r["H_over_D"]),
                             grilli_type(r["beta_deg"], r["H_over_D"]), r["breaking"], r.get("t_break_s"),
                             r.get("x_break_m"), _strips(r), r.get("t_runup_s")]
                            for r in sorted(s.done, key=lambda r: (r["beta_deg"], r["H_over_D"]))
                            if r["breaking"] != "none" or grilli_type(r["beta_deg"], r["H_over_D"]) != "none"]))
    return "\n".join(lines)


def _fig5(s, out) -> str | None:
    """Particles of the case closest to the paper's Fig. 5 wave (H/D = 0.65, D = 0.4 m, beta = 20 deg), whatever
    regime the model finds for it (the caption says which), among the cases with H/D >= 0.5; where it breaks, a
    second figure zooms on its first breaking (``_breaking_zoom``)."""
    cands = [r for r in s.done if r["H_over_D"] >= 0.5]
    if not cands:
        return None
    r = min(cands, key=lambda r: abs(r["H_over_D"] - 0.65) + abs(r["beta_deg"] - 20) / 100
            + abs(r["depth_m"] - 0.4))
    d = study_mod.case_dir(s.dir, s.case_of(r))
    pvd = d / "particles.pvd"
    if not pvd.exists():
        return None

    entries = [(float(t), f) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd.read_text())]
    summ = json.loads((d / "summary.json").read_text())
    c = case_mod.stored_from_dict(summ["case"])
    H, g = summ["resolved"]["H"], c.physics.g
    tank = summ["tank"]
    wave = paddle(c.wave.theory, H, c.tank.depth, g, t_start=summ["resolved"]["paddle_start"])
    # The paper does not give its tank's length, so its clock cannot be matched; its first frame is "as the
    # wave is reaching the inclined beach", so t* is counted to put the crest at the toe at that frame.
    t_toe = wave.crest_time(tank["x_toe"], tank["x_piston"])
    scale = math.sqrt(g / H)

    def t_star(t):
        return FIG5_T_STAR[0] + (t - t_toe) * scale

    x_lo, x_hi = tank["x_toe"] - 1.0, (summ.get("x_runup_m") or tank["x_shore"]) + 0.3
    z_hi = c.tank.depth + 1.2 * max(summ.get("runup_m") or 0.0, 2 * H)  # the water's highest reach, and some air
    stretch = vertical_stretch(x_hi - x_lo, z_hi)
    fig, axes = plt.subplots(5, 2, figsize=(8, 9), sharex=True, sharey=True)
    gap = c.output.snapshot_interval * scale  # a snapshot further than one interval from a t* is not of it
    sc, missing = None, []
    for ax, ts in zip(axes.T.ravel(), FIG5_T_STAR):
        t, f = min(entries, key=lambda e: abs(t_star(e[0]) - ts))
        ax.set_aspect(stretch)
        if abs(t_star(t) - ts) > gap:
            missing.append(ts)
            ax.set_title(f"paper {ts}: no snapshot", fontsize=8)
            continue
        sc = _speed_scatter(ax, d / f, 1)
        ax.set_title(f"t* = {t_star(t):.2f} (paper {ts})", fontsize=8)
    axes[0, 0].set_xlim(x_lo, x_hi)
    axes[0, 0].set_ylim(0.0, z_hi)
    if sc is not None:
        fig.colorbar(sc, ax=axes, shrink=0.5, label="speed (m/s)")
    fig.suptitle(f"Fig. 5: {r['label']} ({s.tag}), run-up (left) and washback (right); t* = t sqrt(g/H), "
                 f"crest at the toe at t* = {FIG5_T_STAR[0]}"
                 + (f"\nheights drawn {stretch:.3g}x" if stretch > 1 else ""), fontsize=9)
    name = f"fig5_breaking_{s.slug}.png"
    output.write_png(fig, out / name, DPI)
    one = summ if r.get("realisations", 1) > 1 else r  # the snapshots' run, not the mean of the case's runs
    of_run = f" (realisation {r.get('realisation') or 0}, one of {r['realisations']} runs)" if one is summ else ""
    regime = ("does not break" if one["breaking"] == "none" else
              f"breaks {'in the washback' if one['breaking'] == 'washback' else 'during run-up'} "
              f"(t = {one['t_break_s']:.2f} s)")
    md = (f"Fig. 5 from case `{r['label']}`{of_run}, which in the model {regime}, maximum run-up at "
          f"t* = {t_star(one['t_runup_s']):.1f}; the paper's wave breaks during run-up. The paper does not give its "
          f"tank's length, so t* = t √(g/H) is counted from the crest's arrival at the beach toe, placed at the "
          f"paper's first frame ({FIG5_T_STAR[0]}, 'as the wave is reaching the inclined beach'). Snapshots every "
          f"{c.output.snapshot_interval:g} s, the nearest to each of the paper's t*"
          + (f"; none near t* = {', '.join(f'{ts:g}' for ts in missing)} (the run's snapshots end at "
             f"t* = {t_star(entries[-1][0]):.2f}), whose panels are left empty" if missing else "")
          + (f"; heights are drawn {stretch:.3g} times their length scale, or the {x_hi - x_lo:.1f} m of tank "
             f"would be a line" if stretch > 1 else "")
          + f":\n\n![fig5]({name})")
    zoom = _breaking_zoom(s, out, r, d, summ, c, H, entries, t_star)
    return md + ("\n\n" + zoom if zoom else "")


#: Fig. 5's panels are at most this many times longer than high; a longer tank has its heights stretched
FIG5_MAX_ELONGATION = 4.0


def vertical_stretch(length: float, height: float) -> float:
    """How many times the heights of a ``length`` by ``height`` panel are drawn their length scale: 1 (equal
    aspect) unless the panel would be more than ``FIG5_MAX_ELONGATION`` times longer than high."""
    return max(1.0, length / height / FIG5_MAX_ELONGATION)


#: the close-up of the first breaking shows the snapshots from this many intervals before t_break to this many after
ZOOM_FRAMES = (2, 3)


def frames_around(entries: list[tuple[float, str]], t0: float, interval: float, before: int = ZOOM_FRAMES[0],
                  after: int = ZOOM_FRAMES[1]) -> list[tuple[float, str]]:
    """The snapshot (time, file) nearest t0, if one lies within ``interval`` of it, with the ``before`` snapshots
    ahead of it and the ``after`` ones behind it (as many as the run has), in time order."""
    if not entries:
        return []
    i = min(range(len(entries)), key=lambda k: abs(entries[k][0] - t0))
    if abs(entries[i][0] - t0) > interval:
        return []
    return entries[max(0, i - before):i + after + 1]


def _speed_scatter(ax, path: Path, size: float, window=None):
    """Particles of one snapshot (x, z), coloured by speed (0-3 m/s); only those inside ``window``
    ((x_lo, x_hi, z_lo, z_hi)) where one is given."""
    import meshio

    mesh = meshio.read(path)
    p, v = mesh.points, mesh.point_data["speed"]
    if window is not None:
        inside = ((p[:, 0] >= window[0]) & (p[:, 0] <= window[1]) & (p[:, 2] >= window[2]) & (p[:, 2] <= window[3]))
        p, v = p[inside], v[inside]
    return ax.scatter(p[:, 0], p[:, 2], c=v, s=size, cmap="jet", vmin=0, vmax=3)


def _breaking_zoom(s, out, r, d, summ, c, H, entries, t_star) -> str | None:
    """The particles around the run's first breaking (``breaking``: the overturned column at t_break, x_break) at
    equal aspect: the snapshot nearest t_break with ``ZOOM_FRAMES`` snapshots before and after it, in a window 4 H
    either side of x_break, from H below the bed there to 2 H above the still water or the bed."""
    if summ.get("breaking", "none") == "none" or not summ.get("break_xz_m") or summ.get("t_break_s") is None:
        return None
    t_b, (x_b, _) = summ["t_break_s"], summ["break_xz_m"]
    interval = c.output.snapshot_interval
    frames = frames_around(entries, t_b, interval)
    if not frames:
        return None
    D = c.tank.depth
    bed = float(bed_line(x_b, summ["tank"]["x_toe"], c.tank.beach_angle_deg))  # the bed's height under x_break
    window = (x_b - 4 * H, x_b + 4 * H, max(0.0, bed - H), max(D, bed) + 2 * H)
    width = 4.2  # inches of each panel, the figure's 6 less the colour bar; its height keeps the window's aspect
    height = width * (window[3] - window[2]) / (window[1] - window[0])
    fig, axes = plt.subplots(len(frames), 1, figsize=(6, 0.8 + (height + 0.4) * len(frames)), sharex=True,
                             sharey=True, squeeze=False)
    size = (width * 72 * c.particles.spacing / (window[1] - window[0])) ** 2  # one spacing across
    for ax, (t, f) in zip(axes[:, 0], frames):
        sc = _speed_scatter(ax, d / f, size, window)
        ax.axvline(x_b, color="k", lw=0.6, ls="--")
        ax.set_aspect("equal")
        ax.set_title(f"t = {t:.2f} s (t* = {t_star(t):.2f}), t - t_break = {t - t_b:+.2f} s", fontsize=8)
    axes[0, 0].set_xlim(window[0], window[1])
    axes[0, 0].set_ylim(window[2], window[3])
    axes[-1, 0].set_xlabel("x (m)")
    fig.colorbar(sc, ax=axes, shrink=0.6, label="speed (m/s)")
    fig.suptitle(f"First breaking of {r['label']} ({s.tag}): {summ['breaking']}, t_break = {t_b:.2f} s at "
                 f"x = {x_b:.2f} m (dashed)", fontsize=9)
    name = f"fig5_first_breaking_{s.slug}.png"
    output.write_png(fig, out / name, DPI)
    return (f"The first breaking of `{r['label']}` close up, at equal aspect: the breaking detector's overturned "
            f"column at t = {t_b:.2f} s, x = {x_b:.2f} m (dashed line), in the snapshot nearest it and those around it "
            f"(every {interval:g} s; {len(frames)} of {sum(ZOOM_FRAMES) + 1}):\n\n"
            f"![first breaking]({name})")


# -- viscosity ---------------------------------------------------------------

def viscosity(s: _Study, out: Path, vfolder) -> str:
    md = [f"## Viscosity models (Table 3), {s.tag}", "", s.status_line(), ""]
    table = []
    for r in sorted(s.rows, key=lambda r: (r["H_over_D"], r["viscosity"])):
        done = r["status"] == "done"  # a failed or unfinished run's maxima are not the case's
        back = (r["t_u_max_s"] > r["t_runup_s"]) if done else None
        v = {k: r[k] if done else None for k in ("R_over_D", "u_max", "omega_max")}
        table.append([r["H_over_D"], r["viscosity"], v["R_over_D"], r.get("paper_R_over_D"),
                      _rel(v["R_over_D"], r.get("paper_R_over_D")), v["u_max"], r.get("paper_u_max"), v["omega_max"],
                      r.get("paper_omega_max"), "yes" if back else ("no" if back is not None else None),
                      None if r.get("paper_u_max") is None else "no" if r.get("paper_u_max_in_runup") else "yes",
                      r["status"]])
    md.append(_md_table(["H/D", "viscosity", "R/D", "paper", "diff %", "u_max (m/s)", "paper", "ω_max (1/s)", "paper",
                         "u_max in backwash", "paper", "status"], table))
    md += ["", "ω_max and u_max are taken over particles with at least N neighbours (the run-up gauge's N), "
           "so spray is excluded, from the paddle start on, at the 0.01 s samples (`output.sample_interval`); "
           "the paper took ω_max over the whole domain."]
    return "\n".join(md)


# -- BP4 ---------------------------------------------------------------------

def bp4(s: _Study, out: Path, vfolder) -> str:
    md = [f"## Canonical beach 1:19.85 (Synolakis 1987, BP4), {s.tag}", "", s.status_line(), ""]
    if vfolder is None:
        return "\n".join(md + ["No validation data found (give `--validation PATH`)."])
    lab = validation.runup(vfolder)
    order = np.argsort(lab["H_over_d"])
    lh, lr = lab["H_over_d"][order], lab["R_over_d"][order]
    table = []
    for r in sorted(s.done, key=lambda r: r["H_over_D"]):
        runs = validation.lab_runs(lab, r["H_over_D"])
        near = float(runs.mean()) if runs.size else None
        interp = float(np.exp(np.interp(np.log(r["H_over_D"]), np.log(lh), np.log(lr))))
        table.append([r["H_over_D"], _h_over_dx(r), r["R_over_D"], r["R_over_D_rest"],
                      r["R_over_D_body"], near, interp, _rel(r["R_over_D"], near), _rel(r["R_over_D_rest"], near),
                      _rel(r["R_over_D_body"], near), r["breaking"]])
    header = ["H/d", "H/Δ", "R/d", "R/d from rest", "R/d body", "lab (±0.01)", "lab (interpolated)", "diff %",
              "diff % from rest", "diff % body", "breaking"]
    def se_percent(row_, r):  # of the lab's R/d (within 0.01 of H/d, else interpolated)
        se = ensemble.standard_error(r)
        return None if se is None else 100 * se / (row_[5] or row_[6])

    _spread_columns(header, table, sorted(s.done, key=lambda r: r["H_over_D"]), 3, [
        ("runs", lambda _, r: r["realisations"]), ("R/d sd", lambda _, r: r["R_over_D_sd"]),
        ("diff % standard error", se_percent)])
    md.append(_md_table(header, table))
    md += ["", REST_NOTE, "", BODY_NOTE]
    fig, ax = plt.subplots(figsize=(6, 4))
    for flag, m, label in ((0, "o", "lab, non-breaking"), (1, "x", "lab, breaking")):
        sel = lab["breaking"] == flag
        ax.loglog(lab["H_over_d"][sel], lab["R_over_d"][sel], m, color="grey", label=label)
    ax.loglog([r["H_over_D"] for r in s.done], [r["R_over_D"] for r in s.done], "rs", label=f"uprush {s.tag}")
    body = [r for r in s.done if r.get("R_over_D_body") is not None]
    if body:
        ax.loglog([r["H_over_D"] for r in body], [r["R_over_D_body"] for r in body], "r^", mfc="none",
                  label=f"uprush {s.tag}, body gauge")
    hd = np.logspace(-2.5, 0, 50)
    ax.loglog(hd, runup_law(hd, math.degrees(math.atan(1 / 19.85))), "k-", lw=0.8, label="Eq. 18")
    ax.set_xlabel("H/d")
    ax.set_ylabel("R/d")
    ax.legend(fontsize=7)
    ax.set_title(f"Run-up on the 1:19.85 beach ({s.tag})", fontsize=10)
    md += ["", f"![bp4 runup]({_save(fig, out / f'bp4_runup_{s.slug}.png')})"]
    for r in s.done:
        prof = study_mod.case_dir(s.dir, s.case_of(r)) / "profiles.csv"
        labp = validation.profiles(vfolder, round(r["H_over_D"], 4))
        if prof.exists() and labp is not None:
            md += ["", _profiles(s, r, prof, labp, out)]
    return "\n".join(md)


def _profiles(s, r, prof: Path, labp, out) -> str:
    """The model's free-surface profiles against the lab's (``validation.profiles``) at each t*: RMS error and a
    figure, one panel per t* (two columns beyond four)."""
    from .profiles import rms_error

    m = np.genfromtxt(prof, delimiter=",", names=True)
    stars = sorted(set(m["t_star"]))
    ncols = 1 if len(stars) <= 4 else 2
    nrows = math.ceil(len(stars) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(7 if ncols == 1 else 11, 2 * nrows), sharex=True, squeeze=False)
    axes = axes.flatten()
    rows = []
    for ax, ts in zip(axes, stars):
        mm = m[m["t_star"] == ts]
        ll = labp["t_star"] == ts
        err, used = rms_error(mm["x_over_d"], mm["eta_over_d"], labp["x_over_d"][ll], labp["eta_over_d"][ll],
                              1.0 / math.tan(math.radians(r["beta_deg"])))
        rows.append([ts, int(ll.sum()), used, err])
        ax.plot(mm["x_over_d"], mm["eta_over_d"], "r-", lw=1, label=f"uprush {s.tag}")
        ax.plot(labp["x_over_d"][ll], labp["eta_over_d"][ll], "k.", ms=3, label=labp["source"])
        xb = np.linspace(-10, 25, 50)
        ax.plot(xb, np.where(xb < 19.85, -xb / 19.85, -1.0), "-", color="0.6", lw=0.8)
        ax.set_ylim(-0.15, 0.6)
        ax.set_ylabel("η/d")
        ax.set_title(f"t* = {ts:g}: RMS error {err:.4f} d", fontsize=8)
    for ax in axes[len(stars):]:
        ax.set_visible(False)
    axes[0].legend(fontsize=7)
    axes[0].set_xlim(25, -10)
    for ax in axes[max(0, len(stars) - ncols):len(stars)]:
        ax.set_xlabel("x/d (from the initial shoreline, offshore positive)")
    fig.suptitle(f"BP4 free surface, H/d = {r['H_over_D']:g} ({s.tag})", fontsize=10)
    name = _save(fig, out / f"bp4_profiles_Hd{r['H_over_D']:g}_{s.slug}.png")
    one = (f", of realisation {r.get('realisation') or 0}, one run of {r['realisations']}"
           if r.get("realisations", 1) > 1 else "")
    source = f", against the {labp['source']} profiles ({labp['note']})" if labp["note"] else ""
    return "\n".join([f"Free-surface profiles, H/d = {r['H_over_D']:g}{one}{source} (RMS of η/d at the lab points "
                      "the model's profile spans; where it has no water on the beach, its surface is the dry bed):", "",
                      _md_table(["t*", "lab points", "used", "RMS error (η/d)"], rows), "", f"![profiles]({name})"])


SECTIONS = {"convergence": convergence, "parameter": parameter, "viscosity": viscosity, "bp4": bp4}


def dimensions(pairs, limit=None) -> list[str]:
    """2-D against 3-D: ``pairs`` of finished (2-D row, 3-D row) of one case (``_dimension_pairs``); ``limit``:
    the 2-D convergence study's Richardson R/D(Δ → 0) and the finest 3-D level's row, if there are both.

    The tank's side walls act on the flow only through the laminar ν (MK walls are frictionless), so a
    plane wave in the 3-D tank is the 2-D one: their difference is a discretisation error (Δ, and the
    third dimension's kernel sums and wall particles), not physics.  Markdown lines (none without pairs).
    """
    if not pairs:
        return []
    table = [[r3["label"], r2["spacing_m"], r2["R_over_D"], r3["spacing_m"], r3["R_over_D"],
              _rel(r3["R_over_D"], r2["R_over_D"]), r2.get("R_over_D_rest"), r3.get("R_over_D_rest"),
              _rel(r3.get("R_over_D_rest"), r2.get("R_over_D_rest")), r3.get("paper_R_over_D"),
              _rel(r2["R_over_D"], r3.get("paper_R_over_D")), _rel(r3["R_over_D"], r3.get("paper_R_over_D")),
              f"{r2['breaking']} / {r3['breaking']}"] for r2, r3 in pairs]
    md = ["## 2-D against 3-D", "",
          "The cases that a 2-D and a 3-D study of the same kind both finished, with the same physics but for the "
          "dimension, the particle spacing and the tank width. The side walls act on the flow only through the "
          "laminar viscosity (Monaghan-Kajtar walls are frictionless), so a plane wave in the 3-D tank is the 2-D "
          "wave: the difference of the two is a discretisation error (of Δ where the two differ, and of the third "
          "dimension), not physics; the paper's values are 3-D. 'From rest' counts each run-up from the run's own "
          "settled shoreline: where the 3-D run gains on the 2-D one above D but not from rest, its gain is a higher "
          "settled shoreline, not a wave that climbs further.", "",
          _md_table(["case", "Δ 2-D (m)", "R/D 2-D", "Δ 3-D (m)", "R/D 3-D", "3-D vs 2-D %", "from rest 2-D",
                     "from rest 3-D", "3-D vs 2-D from rest %", "paper R/D", "2-D vs paper %", "3-D vs paper %",
                     "breaking 2-D / 3-D"], table)]
    if limit:
        value, finest = limit
        md += ["", f"The 2-D convergence study extrapolates to R/D(Δ → 0) = {value:.4f} (Richardson); the finest 3-D "
               f"level (Δ = {finest['spacing_m']:g} m, R/D {finest['R_over_D']:.4f}) is "
               f"{_rel(finest['R_over_D'], value):+.2f} % from it."]
    return md


# Fields two runs of one case may differ in and still be the same physics: the name, and how often
# particle snapshots are written (no result changes); across dimensions also the spacing and the tank width.
SAME_PHYSICS_BUT = ("name", "output.snapshot_interval", "particles.realisation")
ACROSS_DIMENSIONS = SAME_PHYSICS_BUT + ("dim", "particles.spacing", "tank.width")
ACROSS_SPACINGS = SAME_PHYSICS_BUT + ("particles.spacing",)


def _but(c: case_mod.Case, fields) -> dict:
    """A case's fields less ``fields`` (dotted names)."""
    d = c.model_dump(mode="json")
    for f in fields:
        *path, key = f.split(".")
        sub = d
        for k in path:
            sub = sub[k]
        sub.pop(key)
    return d


def _matches(a, b, fields):
    """(row of study a, row of study b) for the finished cases of one label whose cases agree but for ``fields``."""
    rows = {r["label"]: r for r in a.done}
    return [(rows[r["label"]], r) for r in b.done if r["label"] in rows
            and _but(a.case_of(rows[r["label"]]).case, fields) == _but(b.case_of(r).case, fields)]


def _dimension_pairs(studies):
    """(2-D row, 3-D row) pairs of the finished cases of the same label and physics (``ACROSS_DIMENSIONS``) in a
    2-D and a 3-D study of one kind, in the 3-D studies' order; and (the 2-D convergence study's Richardson
    value, its finest 3-D level) or None."""
    by_kind: dict[str, dict[int, list[_Study]]] = {}
    for s in studies:
        by_kind.setdefault(s.spec.kind, {}).setdefault(s.dim, []).append(s)
    pairs, limit = [], None
    for kind, dims in by_kind.items():
        for s3 in dims.get(3, []):
            for s2 in dims.get(2, []):
                matched = _matches(s2, s3, ACROSS_DIMENSIONS)  # the same physics: the 2-D limit is the 3-D one's
                pairs += matched
                ext = _richardson(s2.done) if kind == "convergence" and matched else None
                if ext and limit is None:
                    limit = ext.value, min(s3.done, key=lambda r: r["spacing_m"])
    return pairs, limit


def _spacing_pairs(studies):
    """(coarser row, finer row) pairs of the finished cases of the same label and physics but for the particle
    spacing (``ACROSS_SPACINGS``) in two studies of one kind and dimension: one case at two resolutions."""
    pairs = []
    for a in studies:
        for b in studies:
            if a is not b and a.spec.kind == b.spec.kind and a.dim == b.dim:
                pairs += [(ra, rb) for ra, rb in _matches(a, b, ACROSS_SPACINGS) if ra["spacing_m"] > rb["spacing_m"]]
    return sorted(pairs, key=lambda p: (p[1]["dim"], p[1]["label"], p[0]["spacing_m"]))


def resolution(pairs) -> list[str]:
    """One case at two spacings: ``pairs`` of finished (coarser row, finer row) (``_spacing_pairs``), the change of
    R/D and each against the paper; for the Table 2 cases that span H >= 4 dx at the coarser spacing and do not
    break during run-up (the acceptance set of the parameter study), how many are within 20 % at each spacing.
    Markdown lines (none without pairs)."""
    if not pairs:
        return []
    table = [[f"{b['dim']}-D", b["label"], a["spacing_m"], a["R_over_D"], b["spacing_m"], b["R_over_D"],
              _rel(b["R_over_D"], a["R_over_D"]), b.get("paper_R_over_D"), _rel(a["R_over_D"], b.get("paper_R_over_D")),
              _rel(b["R_over_D"], b.get("paper_R_over_D")), f"{a['breaking']} / {b['breaking']}"] for a, b in pairs]
    md = ["## Resolution: one case at two spacings", "",
          "The cases that two studies of one kind and dimension both finished with the same physics but for the "
          "particle spacing Δ.", "",
          _md_table(["dim", "case", "Δ coarse (m)", "R/D", "Δ fine (m)", "R/D", "fine vs coarse %", "paper R/D",
                     "coarse vs paper %", "fine vs paper %", "breaking coarse / fine"], table)]
    held = [(abs(_rel(a["R_over_D"], a["paper_R_over_D"])), abs(_rel(b["R_over_D"], b["paper_R_over_D"])))
            for a, b in pairs if a.get("paper_R_over_D") and _in_acceptance_set(a) and _regime_ok(b)]
    if held:
        coarse, fine = np.array(held).T
        md += ["", f"Of these pairs, those of Table 2 cases with H ≥ 4Δ at the coarser spacing that break during "
               f"run-up at neither: **{len(held)}**; within 20 % of Table 2 **{int((coarse <= 20).sum())}** "
               "at the coarser "
               f"spacing and **{int((fine <= 20).sum())}** at the finer; mean |diff| {coarse.mean():.1f} % and "
               f"**{fine.mean():.1f} %**, max {coarse.max():.1f} % and {fine.max():.1f} %."]
    return md


def ladders(pairs) -> list[str]:
    """One case at three or more spacings: the rows that ``pairs`` (``_spacing_pairs``) link, grouped so that a
    group holds one physics (a pair agrees in everything but the spacing), R/D of the paper's gauge and of the body
    of water at each spacing, coarsest first, and the Richardson extrapolation of the three finest (``richardson``:
    apparent order, R/D(dx -> 0), the finest level's grid convergence index).  Markdown lines (none without such a
    case)."""
    groups: list[list] = []
    for a, b in pairs:  # the groups that hold a or b become one, with both
        hit = [g for g in groups if any(r is a or r is b for r in g)]
        merged = [r for g in hit for r in g]
        merged += [r for r in (a, b) if not any(r is q for q in merged)]
        groups = [g for g in groups if not any(g is h for h in hit)] + [merged]
    table = []
    for rows in groups:
        by_dx = {}
        for r in rows:  # two stores that ran the case at one spacing: the first
            by_dx.setdefault(r["spacing_m"], r)
        if len(by_dx) < 3:
            continue
        dx = sorted(by_dx, reverse=True)
        finest = by_dx[dx[-1]]
        for key, gauge in (("R_over_D", "paper's"), ("R_over_D_body", "body of water")):
            rd = [by_dx[x].get(key) for x in dx]
            if None in rd:
                continue
            ext = richardson.extrapolate(dx, rd)
            change = [_rel(finer, coarser) for coarser, finer in zip(rd, rd[1:])]
            table.append([f"{finest['dim']}-D", finest["label"], gauge,
                          " / ".join(f"{finest['depth_m'] / x:.3g}" for x in dx), " / ".join(_fmt(v) for v in rd),
                          " / ".join("–" if c is None else f"{c:+.1f}" for c in change),
                          ext.order if ext else None, ext.value if ext else None,
                          100 * ext.gci_fine if ext else None, finest.get("paper_R_over_D"),
                          " / ".join(by_dx[x]["breaking"] for x in dx)])
    if not table:
        return []
    return ["", "## Resolution: one case at three or more spacings", "",
            "Each case finished at three or more spacings Δ with the same physics otherwise, coarsest first, by the "
            "paper's run-up gauge and by the body of water's (README, Physics: Run-up), and the Richardson "
            "extrapolation of the three finest (Celik et al. 2008; none where the results oscillate or fit no order "
            "in [0.1, 10]).", "",
            _md_table(["dim", "case", "gauge", "D/Δ", "R/D", "change per refinement %", "order p", "R/D (Δ → 0)",
                       "GCI finest %", "paper R/D", "breaking"], sorted(table, key=lambda t: (t[0], t[1])))]


def build(d: Path, validation_path: str | Path | None = None) -> Path:
    """Write ``d/report/report.md`` (and its figures); return its path."""
    d = Path(d)
    dirs = discover(d)
    if not dirs:
        raise FileNotFoundError(f"{d}: no study directory (with {study_mod.STUDY_FILE}) here or one level below")
    vfolder = validation.find(validation_path)
    out = d / "report"
    out.mkdir(parents=True, exist_ok=True)
    md = ["# uprush validation report", "",
          f"uprush {__version__}, commit `{output.git_commit()}`, {datetime.date.today().isoformat()}. "
          f"Validation data: `{vfolder if vfolder else 'not found'}`.", ""]
    paddle = None
    studies = [_Study(sd) for sd in dirs]
    for s in studies:
        if sum(o.spec.kind == s.spec.kind and o.dim == s.dim for o in studies) > 1:
            s.set_apart()
    for s in studies:
        section = SECTIONS.get(s.spec.kind)
        md += [section(s, out, vfolder) if section else f"## {s.spec.name} ({s.tag})\n\n{s.status_line()}", ""]
        if paddle is None and s.done:  # the paper's Fig. 2 case: H/D = 0.1, D = 0.4 m, or the nearest
            r = min(s.done, key=lambda r: abs(r["H_over_D"] - 0.1) + abs(r["depth_m"] - 0.4))
            src = study_mod.case_dir(s.dir, s.case_of(r)) / "paddle.png"
            if src.exists():
                paddle = f"fig2_paddle_{s.spec.name}_{s.slug}.png"
                shutil.copyfile(src, out / paddle)
                md += ["## Paddle motion (Fig. 2)", "", f"Case `{r['label']}` of `{s.spec.name}` ({s.tag}):",
                       "", f"![paddle]({paddle})", ""]
    md += dimensions(*_dimension_pairs(studies))
    pairs = _spacing_pairs(studies)
    md += resolution(pairs) + ladders(pairs)
    path = out / "report.md"
    output.atomic_write_text(path, "\n".join(md) + "\n")
    return path
