"""Controllers: where the six excitations come from. All run in C++ inside
every integrator stage (continuous, not sampled)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from . import _core
from ._validation import finite_number


class Controller:
    """Base class; subclasses build the C++ controller once."""

    _core_controller: Any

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
        g = _core.PDGains()
        for name in ("kp_horizontal", "kd_horizontal", "kp_vertical", "kd_vertical", "kp_torsion", "kd_torsion"):
            setattr(g, name, finite_number(getattr(self, name), name, low=0))
        c = _core.FixationController(
            math.radians(self.horizontal_deg),
            math.radians(self.vertical_deg),
            math.radians(self.velocity_deg_s),
            float(self.onset_s),
            g,
        )
        object.__setattr__(self, "_core_controller", c)


def as_controller(c: Any) -> Controller:
    if isinstance(c, Controller):
        return c
    if isinstance(c, Sequence) and len(c) == 6:
        return ConstantExcitation(tuple(c))
    raise TypeError(f"controller must be an eyesim controller, not {type(c).__name__}")
