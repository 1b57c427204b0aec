"""Laboratory data for validation, read where it lies (never copied into the repository).

Synolakis (1987), the 1:19.85 beach (NTHMP benchmark 4): maximum run-up R/d vs H/d
(``synolakis1987_runup_cot19.85.csv``) and free-surface snapshots at t* = t sqrt(g/d)
(``synolakis1987_profiles_Hd0.30.csv``, ``..._Hd0.0185.csv``); each file has a note
(``.md``) on its source.  A secondary source: the profiles of H/d = 0.28 at t* = 10-65 that the Basilisk
test ``beach.c`` compares with (``basilisk_digitized_profiles_Hd0.28.csv``, digitised from a figure of the
same experiments; its note says to use them for the shape and timing over the run-down and reflection,
and not to merge them with the NTHMP files).  The folder is ``path`` if given, else ``$UPRUSH_VALIDATION``,
else the first ``shared/validation`` found beside or above the working directory or
the installed package (a source checkout next to ``shared/``).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

RUNUP = "synolakis1987_runup_cot19.85.csv"
# H/d: (file, its column of x/d from the initial shoreline positive offshore, what the report calls the data,
# and what it says of a secondary source)
PROFILES = {
    0.3: ("synolakis1987_profiles_Hd0.30.csv", "x_over_d", "lab", ""),
    0.0185: ("synolakis1987_profiles_Hd0.0185.csv", "x_over_d", "lab", ""),
    0.28: ("basilisk_digitized_profiles_Hd0.28.csv", "x_over_d_offshore_positive", "lab, digitised (Basilisk)",
           "a secondary source: the points the Basilisk test beach.c compares with, digitised from a published figure "
           "of the same experiments, t* = 10-65 through the run-down and the reflection; for the shape and timing, "
           "not to the last point"),
}


def find(path: str | Path | None = None) -> Path | None:
    """The validation folder, or None if there is none."""
    if path is not None:
        p = Path(path)
        if not (p / RUNUP).exists():
            raise FileNotFoundError(f"--validation {p}: no {RUNUP} there")
        return p
    env = os.environ.get("UPRUSH_VALIDATION")
    if env:
        return find(env)
    here = Path.cwd().resolve()
    package = Path(__file__).resolve().parent
    for d in (here, *here.parents, *package.parents):
        for cand in (d / "shared" / "validation", d / "validation"):
            if (cand / RUNUP).exists():
                return cand
    return None


def _read(path: Path) -> dict[str, np.ndarray]:
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    return {name: np.asarray(data[name]) for name in data.dtype.names}


def runup(folder: Path) -> dict[str, np.ndarray]:
    """Columns slope_cot, H_over_d, R_over_d, d_cm, breaking."""
    return _read(Path(folder) / RUNUP)


def profiles(folder: Path, H_over_d: float) -> dict | None:
    """Columns t_star, x_over_d (offshore positive, from the initial shoreline), eta_over_d, with ``source`` and
    ``note`` (``PROFILES``: what the report calls the data and says of a secondary source); None if there are
    none for this H/d."""
    if H_over_d not in PROFILES:
        return None
    name, x_column, source, note = PROFILES[H_over_d]
    path = Path(folder) / name
    if not path.exists():
        return None
    d = _read(path)
    return {"t_star": d["t_star"], "x_over_d": d[x_column], "eta_over_d": d["eta_over_d"], "source": source,
            "note": note}


def lab_runs(lab: dict[str, np.ndarray], H_over_d: float, tol: float = 0.01, depth_m: float | None = None,
             slope_cot: float | None = None) -> np.ndarray:
    """R/d of the experiments of the run-up table ``lab`` (``runup``) within ``tol`` of H/d and, where given, within
    0.5 cm of the depth and 0.05 of the slope's cot."""
    sel = np.abs(lab["H_over_d"] - H_over_d) <= tol * (1 + 1e-9)  # H/d 0.09 is within 0.01 of 0.1
    if depth_m is not None:
        sel &= np.abs(lab["d_cm"] - 100.0 * depth_m) < 0.5
    if slope_cot is not None:
        sel &= np.abs(lab["slope_cot"] - slope_cot) < 0.05
    return lab["R_over_d"][sel]
