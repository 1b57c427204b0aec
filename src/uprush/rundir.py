"""The run directory: what a run writes there, and when a new run may use it.

A run writes ``case.toml`` (the resolved case) first, then its results.  Before
any work starts, ``claim`` refuses a directory that would lose someone's results:

* one that holds a *different* case (the differing fields are named),
* one that holds an unfinished run of the same case with a checkpoint (it can be
  resumed; one stopped before its first checkpoint starts again, which loses
  nothing: the run is deterministic),
* one that holds a finished run of the same case (``AlreadyComplete``: the caller
  reports it) or a failed one,
* one that is not empty and holds no uprush run at all,

unless ``overwrite`` is given, in which case only the files uprush writes are
removed (anything else the user keeps there stays).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from . import case as case_mod
from . import checkpoint

CASE_FILE = "case.toml"
OUTPUTS = (CASE_FILE, "summary.json", "timeseries.csv", "particles.pvd", "walls.vtu", "paddle.png",
           "last_good.vtu", "profiles.csv", checkpoint.FILENAME)
OUTPUT_DIRS = ("particles",)


class RunDirError(ValueError):
    """The output directory cannot take this run."""


class AlreadyComplete(RunDirError):
    """The output directory holds this case's finished run."""


def _flat(d: dict, prefix="") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        out.update(_flat(v, key + ".") if isinstance(v, dict) else {key: v})
    return out


def differences(a: case_mod.Case, b: case_mod.Case) -> list[str]:
    """'field: old -> new' for every field where two cases differ."""
    fa, fb = _flat(a.model_dump(mode="json")), _flat(b.model_dump(mode="json"))
    return [f"{k}: {fa.get(k)!r} -> {fb.get(k)!r}" for k in sorted(set(fa) | set(fb)) if fa.get(k) != fb.get(k)]


def status(out: Path) -> str | None:
    """'completed', 'failed', 'interrupted' (from summary.json), 'running' (a checkpoint, no summary: it can be
    resumed), 'started' (only case.toml: stopped, or still running, before its first checkpoint) or None."""
    out = Path(out)
    summary = out / "summary.json"
    if summary.exists():
        try:
            return json.loads(summary.read_text()).get("status", "completed")
        except (OSError, ValueError):
            pass  # being replaced, or torn: go by the checkpoint
    if (out / checkpoint.FILENAME).exists():
        return "running"
    if (out / CASE_FILE).exists():
        return "started"
    return None


def resumable(out: Path, st: str | None = None) -> bool:
    """An unfinished run with a checkpoint to continue from (``st``: its ``status``, if already read)."""
    st = status(out) if st is None else st
    return st in ("running", "interrupted") and (Path(out) / checkpoint.FILENAME).exists()


def claim(out: Path, case: case_mod.Case, overwrite: bool = False):
    """Check that ``case`` may run in ``out`` (see the module docstring); clear old outputs if allowed."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise RunDirError(f"--out {out}: is a file, not a directory")
    if not out.exists() or not any(out.iterdir()):
        return
    if not overwrite:
        old_file = out / CASE_FILE
        if not old_file.exists():
            raise RunDirError(f"--out {out}: is not empty and holds no uprush run; choose another directory or "
                              "pass --overwrite")
        try:
            old = case_mod.from_toml(old_file.read_text(), source=str(old_file))
        except case_mod.CaseError:
            raise RunDirError(f"--out {out}: holds an unreadable {CASE_FILE}; pass --overwrite to replace it") from None
        diff = differences(old, case)
        if diff:
            raise RunDirError(f"--out {out}: already holds a different case ({'; '.join(diff[:6])}"
                              f"{'; ...' if len(diff) > 6 else ''}); choose another directory or pass --overwrite")
        st = status(out)
        if resumable(out, st):
            raise RunDirError(f"--out {out}: holds an unfinished run of this case; continue it with "
                              f"`uprush run --resume {out}` or start again with --overwrite")
        if st == "completed":
            raise AlreadyComplete(f"--out {out}: already holds this case's finished run; pass --overwrite to run "
                                  "it again")
        if st == "failed":
            raise RunDirError(f"--out {out}: holds a failed run of this case (summary.json says where and why); "
                              "pass --overwrite to run it again")
    clear(out)


def clear(out: Path):
    """Remove the files a run writes (and nothing else)."""
    for name in OUTPUTS:
        (Path(out) / name).unlink(missing_ok=True)
    for name in OUTPUT_DIRS:
        shutil.rmtree(Path(out) / name, ignore_errors=True)
