"""Checkpoints: the whole state of a run in one HDF5 file, written atomically.

``checkpoint.h5`` holds the model state (``Model.state``: particles, the rates of
the last evaluation and the positions at the last list build, from which the cell tables and
Verlet lists are rebuilt), the simulation's workflow state
(``Simulation.state``: run-up gauge, maxima, breaking, sample times, time series,
snapshot index) and the case as TOML.  Every array is stored bit for bit, so a run
resumed from a checkpoint takes exactly the steps the uninterrupted run takes
with the same numba thread count (the rate loop adds each fluid pair to both particles
from one buffer per thread, ``pair_sums``, so another thread count changes the sums in
the last bits).

The file is written under a temporary name and renamed: a crash while writing
leaves the previous checkpoint intact.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from . import __version__

FILENAME = "checkpoint.h5"
FORMAT = 2  # 2: uprush 0.4 (time-series columns for droplets and the body-of-water gauge)


class CheckpointError(ValueError):
    """A checkpoint that cannot be read or does not belong to the case."""


@dataclass(frozen=True)
class Every:
    """A checkpoint interval: ``value`` simulated seconds (``unit = "s"``) or wall-clock minutes (``"min"``)."""

    value: float
    unit: str

    @classmethod
    def parse(cls, text: str) -> "Every | None":
        """'0.5', '0.5s' (simulated seconds), '10min' (wall minutes); '0' or 'off' disables."""
        m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*(s|min)?\s*", text)
        if text.strip().lower() == "off":
            return None
        if not m:
            raise ValueError(f"--checkpoint-every = {text!r}: expected simulated seconds ('0.5s') or wall minutes "
                             "('10min'), or 'off'")
        value = float(m.group(1))
        return cls(value, m.group(2) or "s") if value > 0 else None


def save(path: Path, model, sim_state: dict, case_toml: str):
    """Write model and simulation state to ``path`` atomically."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        with h5py.File(tmp, "w") as f:
            f.attrs["format"] = FORMAT
            f.attrs["uprush"] = __version__
            f.attrs["case_toml"] = case_toml
            g = f.create_group("model")
            for name, value in model.state().items():
                if np.ndim(value):
                    g.create_dataset(name, data=value)
                else:
                    g.attrs[name] = value
            s = f.create_group("simulation")
            arrays = {k: v for k, v in sim_state.items() if isinstance(v, np.ndarray)}
            for name, value in arrays.items():
                s.create_dataset(name, data=value)
            s.attrs["json"] = json.dumps({k: v for k, v in sim_state.items() if k not in arrays})
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if tmp.exists():
            tmp.unlink()
        raise


def _attribute(path: Path, name: str) -> str:
    try:
        with h5py.File(path, "r") as f:
            return str(f.attrs[name])
    except (OSError, KeyError) as err:
        raise CheckpointError(f"{path}: not a readable uprush checkpoint ({err})") from None


def time_of(path: Path) -> float | None:
    """The simulated time a checkpoint was taken at; None if there is no readable checkpoint."""
    try:
        with h5py.File(path, "r") as f:
            return float(f["model"].attrs["t"])
    except (OSError, KeyError):
        return None


def written_by(path: Path) -> str:
    """The uprush version that wrote a checkpoint."""
    return _attribute(path, "uprush")


def read_case_toml(path: Path) -> str:
    """The case a checkpoint belongs to, as TOML."""
    return _attribute(path, "case_toml")


def load(path: Path) -> tuple[dict, dict]:
    """(model state, simulation state) from a checkpoint file."""
    try:
        with h5py.File(path, "r") as f:
            if int(f.attrs["format"]) != FORMAT:
                raise CheckpointError(f"{path}: checkpoint format {f.attrs['format']}, this uprush reads {FORMAT}")
            g = f["model"]
            model_state = {name: g[name][()] for name in g}
            model_state.update({k: v.item() if hasattr(v, "item") else v for k, v in g.attrs.items()})
            s = f["simulation"]
            sim_state = json.loads(s.attrs["json"])
            sim_state.update({name: s[name][()] for name in s})
    except (OSError, KeyError, ValueError) as err:
        if isinstance(err, CheckpointError):
            raise
        raise CheckpointError(f"{path}: not a readable uprush checkpoint ({err})") from None
    return model_state, sim_state
