"""Simulation results: numpy arrays with named access."""

from __future__ import annotations

import csv
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .model import COORDINATE_NAMES, MUSCLE_NAMES

_MUSCLE_FIELDS = ("activation", "excitation", "force", "fiber_length", "fiber_velocity", "path_length")
_COORD_FIELDS = ("q", "u", "tissue_torque", "desired_q", "desired_u")


@dataclass(frozen=True, eq=False)
class Result:
    """One simulation. Arrays: ``time`` (N,) s; ``q`` (N, 3) rad, ``u`` (N, 3)
    rad/s, ``tissue_torque`` (N, 3) N m; ``activation``, ``excitation``,
    ``force`` (N), ``fiber_length``, ``fiber_velocity``, ``path_length`` (m,
    m/s) each (N, 6); ``desired_q``/``desired_u`` (N, 3) or None."""

    time: np.ndarray
    q: np.ndarray
    u: np.ndarray
    tissue_torque: np.ndarray
    activation: np.ndarray
    excitation: np.ndarray
    force: np.ndarray
    fiber_length: np.ndarray
    fiber_velocity: np.ndarray
    path_length: np.ndarray
    desired_q: np.ndarray | None = None
    desired_u: np.ndarray | None = None
    stats: dict[str, Any] = field(default_factory=dict)

    def coordinate(self, name: str) -> np.ndarray:
        """q of one coordinate (rad)."""
        return self.q[:, _index(name, COORDINATE_NAMES, "coordinate")]

    def speed(self, name: str) -> np.ndarray:
        return self.u[:, _index(name, COORDINATE_NAMES, "coordinate")]

    def muscle(self, name: str) -> dict[str, np.ndarray]:
        """All per-muscle series of one muscle."""
        i = _index(name, MUSCLE_NAMES, "muscle")
        return {f: getattr(self, f)[:, i] for f in _MUSCLE_FIELDS}

    def columns(self) -> dict[str, np.ndarray]:
        """Flat named columns (SI units in the names)."""
        cols: dict[str, np.ndarray] = {"time_s": self.time}
        units = {"q": "rad", "u": "rad_s", "tissue_torque": "Nm", "desired_q": "rad", "desired_u": "rad_s"}
        for f in _COORD_FIELDS:
            a = getattr(self, f)
            if a is not None:
                for k, c in enumerate(COORDINATE_NAMES):
                    cols[f"{f}_{c}_{units[f]}"] = a[:, k]
        munits = {"activation": "", "excitation": "", "force": "_N", "fiber_length": "_m",
                  "fiber_velocity": "_m_s", "path_length": "_m"}
        for f in _MUSCLE_FIELDS:
            for i, m in enumerate(MUSCLE_NAMES):
                cols[f"{f}_{m}{munits[f]}"] = getattr(self, f)[:, i]
        return cols

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write .csv or .npz atomically (temporary file + rename)."""
        p = Path(path)
        suffix = p.suffix.lower()
        if suffix not in (".csv", ".npz"):
            raise ValueError(f"save: unsupported file type {p.suffix!r}; use .csv or .npz")
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=p.name, suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as fh:
                cols = self.columns()
                if suffix == ".npz":
                    np.savez(fh, **cols)
                else:
                    fh.write((",".join(cols) + "\n").encode())
                    np.savetxt(fh, np.column_stack(list(cols.values())), delimiter=",", fmt="%.10g")
            os.replace(tmp, p)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        return p


def _index(name: str, names: tuple[str, ...], what: str) -> int:
    if name not in names:
        raise ValueError(f"unknown {what} {name!r}; {what}s are {', '.join(names)}")
    return names.index(name)


def from_core(d: dict[str, Any]) -> Result:
    return Result(
        time=d["time"], q=d["q"], u=d["u"], tissue_torque=d["tissue_torque"],
        activation=d["activation"], excitation=d["excitation"], force=d["force"],
        fiber_length=d["fiber_length"], fiber_velocity=d["fiber_velocity"], path_length=d["path_length"],
        desired_q=d.get("desired_q"), desired_u=d.get("desired_u"),
        stats={k: d[k] for k in ("steps", "step_attempts", "rhs_evaluations")},
    )
