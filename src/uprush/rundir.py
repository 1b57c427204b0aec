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

While a run (or a study, in its store) uses a directory it holds it (``exclusive``),
so that a second process started there is refused instead of clearing or
overwriting the first one's files.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
import socket
from pathlib import Path

from . import case as case_mod
from . import checkpoint

CASE_FILE = "case.toml"
#: held (``exclusive``) by the process running in the directory
LOCK_FILE = ".lock"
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


@contextlib.contextmanager
def exclusive(out: Path, what: str = "run", log=print):
    """Hold the directory ``out`` while this process runs (a ``what``: run, study or study case) in it, so that a
    second one there (another terminal, a job submitted twice) is refused rather than running beside it: a lock on
    ``out/LOCK_FILE`` (``fcntl.flock``), which the system releases when the process ends, however it ends.
    ``RunDirError`` names the holder; on a file system without locks the process goes on unlocked, and says so (one
    whose locks are local to a node, such as NFS mounted with local_lock, cannot refuse a process on another node)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / LOCK_FILE, "a+") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.seek(0)
            holder = f.read().strip() or "holder unknown"
            raise RunDirError(f"--out {out}: another uprush process is running in it ({holder}); wait for it to "
                              "end or stop it, then run this command again") from None
        except OSError as err:  # a file system without locks (some network file systems)
            log(f"  {out}: this file system takes no lock ({err}); a second {what} started here would not be refused")
        else:
            f.truncate(0)
            f.write(f"uprush {what}, pid {os.getpid()} on {socket.gethostname()}\n")
            f.flush()
        yield


def empty(out: Path) -> bool:
    """``out`` does not exist or holds nothing but its ``LOCK_FILE``."""
    out = Path(out)
    return not out.exists() or not any(p.name != LOCK_FILE for p in out.iterdir())


def check(out: Path, case: case_mod.Case, overwrite: bool = False):
    """Raise ``RunDirError`` (``AlreadyComplete``) if ``case`` may not run in ``out`` (see the module docstring);
    read only, so that a directory it refuses is left as it was."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise RunDirError(f"--out {out}: is a file, not a directory")
    if empty(out):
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


def claim(out: Path, case: case_mod.Case, overwrite: bool = False):
    """``check``, then clear the old outputs; run it while holding ``out`` (``exclusive``)."""
    check(out, case, overwrite)
    clear(out)


def clear(out: Path):
    """Remove the files a run writes (and nothing else)."""
    for name in OUTPUTS:
        (Path(out) / name).unlink(missing_ok=True)
    for name in OUTPUT_DIRS:
        shutil.rmtree(Path(out) / name, ignore_errors=True)
