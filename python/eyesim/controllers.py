"""Controllers: where the six excitations come from. All run in C++ inside
every integrator stage (continuous, not sampled)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from . import _core
from ._validation import finite_number


class Controller:
    """Base class; subclasses build the C++ controller once."""

    _core_controller: Any

    def __reduce__(self) -> tuple[Any, ...]:
        # dataclass controllers are rebuilt from their fields (the C++ object does not pickle)
        return (type(self), tuple(getattr(self, f.name) for f in dataclasses.fields(self)))

    def desired(self, t: float) -> tuple[np.ndarray, np.ndarray] | None:
        """Desired (q, qdot) in rad and rad/s at time t, if the controller tracks one."""
        d = self._core_controller.desired(finite_number(t, "t"))
        return None if d is None else (np.array(d[0]), np.array(d[1]))


@dataclass(frozen=True)
class ConstantExcitation(Controller):
    """The same six excitations (LR, MR, SR, IR, SO, IO) at all times."""

    excitation: tuple[float, ...] = (0.0,) * 6

    def __post_init__(self) -> None:
        e = np.asarray(self.excitation, dtype=float)
        if e.shape != (6,) or not np.all(np.isfinite(e)):
            raise ValueError(f"excitation must be 6 finite numbers (LR, MR, SR, IR, SO, IO), got {self.excitation!r}")
        object.__setattr__(self, "excitation", tuple(float(x) for x in e))
        object.__setattr__(self, "_core_controller", _core.ConstantExcitation(list(self.excitation)))


@dataclass(frozen=True)
class FixationController(Controller):
    """The released model's fixation controller: a sigmoid saccade
    theta_d(t) = a/2 (tanh(b (t - onset)) + 1), b = 2 velocity / |a|, to the
    target (horizontal = add_abd, vertical = sup_inf; torsion held at 0),
    tracked per axis by e = kp (theta_d - q) + kd (thetadot_d - qdot), whose
    sign picks one muscle of each pair (horizontal e < 0 -> LR, e > 0 -> MR;
    vertical e > 0 -> SR, e < 0 -> IR; torsion e < 0 -> SO, e > 0 -> IO)."""

    horizontal_deg: float
    vertical_deg: float
    velocity_deg_s: float = 600.0
    onset_s: float = 0.5
    kp_horizontal: float = 50.0
    kd_horizontal: float = 1.5
    kp_vertical: float = 50.0
    kd_vertical: float = 1.5
    kp_torsion: float = 100.0
    kd_torsion: float = 0.5

    def __post_init__(self) -> None:
        finite_number(self.horizontal_deg, "horizontal_deg", low=-90, high=90, low_open=True, high_open=True)
        finite_number(self.vertical_deg, "vertical_deg", low=-90, high=90, low_open=True, high_open=True)
        finite_number(self.velocity_deg_s, "velocity_deg_s", low=0, low_open=True)
        finite_number(self.onset_s, "onset_s")
        g = _gains(self)
        c = _core.FixationController(
            math.radians(self.horizontal_deg),
            math.radians(self.vertical_deg),
            math.radians(self.velocity_deg_s),
            float(self.onset_s),
            g,
        )
        object.__setattr__(self, "_core_controller", c)


@dataclass(frozen=True)
class GazePlan(Controller):
    """A sequence of fixations ``(onset_s, horizontal_deg, vertical_deg)``: the
    desired gaze is the sum of sigmoid steps between successive targets (from
    primary position), all at ``velocity_deg_s``, tracked by the same PD law as
    :class:`FixationController`. The paper's Fig. 5 is
    ``GazePlan([(0.5, -15, 0), (1.5, 15, 0), (2.5, 0, 15), (3.5, 0, -15)])``."""

    fixations: tuple[tuple[float, float, float], ...]
    velocity_deg_s: float = 600.0
    kp_horizontal: float = 50.0
    kd_horizontal: float = 1.5
    kp_vertical: float = 50.0
    kd_vertical: float = 1.5
    kp_torsion: float = 100.0
    kd_torsion: float = 0.5

    def __post_init__(self) -> None:
        rows = []
        try:
            items = list(self.fixations)
        except TypeError as exc:
            raise TypeError("fixations must be a sequence of (onset_s, horizontal_deg, vertical_deg)") from exc
        if not items:
            raise ValueError("fixations must hold at least one (onset_s, horizontal_deg, vertical_deg)")
        last = -math.inf
        for j, row in enumerate(items):
            if len(row) != 3:
                raise ValueError(f"fixations[{j}] must be (onset_s, horizontal_deg, vertical_deg), got {row!r}")
            t = finite_number(row[0], f"fixations[{j}].onset_s")
            h = finite_number(row[1], f"fixations[{j}].horizontal_deg", low=-90, high=90, low_open=True, high_open=True)
            v = finite_number(row[2], f"fixations[{j}].vertical_deg", low=-90, high=90, low_open=True, high_open=True)
            if t <= last:
                raise ValueError(f"fixations onsets must increase strictly; fixations[{j}].onset_s = {t} <= {last}")
            last = t
            rows.append((t, h, v))
        object.__setattr__(self, "fixations", tuple(rows))
        finite_number(self.velocity_deg_s, "velocity_deg_s", low=0, low_open=True)
        c = _core.GazePlan([(t, math.radians(h), math.radians(v)) for t, h, v in rows],
                           math.radians(self.velocity_deg_s), _gains(self))
        object.__setattr__(self, "_core_controller", c)


class PrescribedExcitation(Controller):
    """Excitations from a table: ``time_s`` (N,) strictly increasing, and
    ``excitation`` (N, 6) in muscle order, linearly interpolated (as OpenSim's
    PiecewiseLinearFunction) and held constant outside the table."""

    def __init__(self, time_s: Any, excitation: Any) -> None:
        t = np.asarray(time_s, dtype=float)
        e = np.asarray(excitation, dtype=float)
        if t.ndim != 1 or t.size == 0:
            raise ValueError(f"time_s must be a non-empty 1-D array, got shape {t.shape}")
        if e.shape != (t.size, 6):
            raise ValueError(f"excitation must have shape ({t.size}, 6), got {e.shape}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(e))):
            raise ValueError("time_s and excitation must be finite")
        if np.any(np.diff(t) <= 0):
            raise ValueError("time_s must be strictly increasing")
        self.time_s = t
        self.excitation = e
        self._core_controller = _core.PrescribedExcitation(t, e)

    def __call__(self, t: float) -> np.ndarray:
        """The interpolated excitations at time t."""
        return np.array(self._core_controller.at(finite_number(t, "t")))

    def __reduce__(self) -> tuple[Any, ...]:
        return (PrescribedExcitation, (self.time_s, self.excitation))


class CallbackController(Controller):
    """Excitations from a Python function ``fn(t, q, u) -> 6 values`` called
    from the integrator at every stage. The slow path: it holds the GIL for
    every call (about a microsecond of C++ becomes tens of microseconds). An
    exception in ``fn`` stops the run and is re-raised by ``simulate``."""

    def __reduce__(self) -> tuple[Any, ...]:
        return (CallbackController, (self.fn,))

    def __init__(self, fn: Any) -> None:
        if not callable(fn):
            raise TypeError(f"fn must be callable as fn(t, q, u), not {type(fn).__name__}")
        self.fn = fn
        self._core_controller = _core.CallbackController(fn)


def _gains(c: Any) -> Any:
    g = _core.PDGains()
    for name in ("kp_horizontal", "kd_horizontal", "kp_vertical", "kd_vertical", "kp_torsion", "kd_torsion"):
        setattr(g, name, finite_number(getattr(c, name), name, low=0))
    return g


def as_controller(c: Any) -> Controller:
    if isinstance(c, Controller):
        return c
    if isinstance(c, Sequence) and len(c) == 6:
        return ConstantExcitation(tuple(c))
    raise TypeError(f"controller must be an eyesim controller, not {type(c).__name__}")
