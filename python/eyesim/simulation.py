"""Forward dynamics."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from . import _core
from ._validation import as_gazes, finite_number
from .controllers import as_controller
from .model import Model
from .results import Result, from_core

INTEGRATORS = ("rk-merson", "rk3", "rk-feldberg", "cpodes", "dopri5")


class SimulationError(RuntimeError):
    """The integrator failed; ``partial`` holds the result up to that point."""

    def __init__(self, message: str, partial: Result) -> None:
        super().__init__(message)
        self.partial = partial


def simulate(
    model: Model,
    controller: Any,
    duration_s: float = 1.0,
    output_step_s: float = 1e-3,
    accuracy: float = 1e-6,
    integrator: str = "rk-merson",
    initial_q: Sequence[float] | None = None,
    initial_u: Sequence[float] = (0.0, 0.0, 0.0),
    initial_activation: Sequence[float] | None = None,
) -> Result:
    """Integrate the eye plant driven by ``controller`` from rest at
    ``initial_q`` (rad; default ``model.default_q``, the primary position). Outputs at exact multiples of ``output_step_s``.
    Activations start at equilibrium with the starting excitations unless
    ``initial_activation`` (6 values in [0, 1]) is given. The GIL is released
    while C++ integrates."""
    if not isinstance(model, Model):
        raise TypeError(f"model must be an eyesim.Model, not {type(model).__name__}")
    c = as_controller(controller)
    duration = finite_number(duration_s, "duration_s", low=0, low_open=True)
    step = finite_number(output_step_s, "output_step_s", low=0, low_open=True, high=duration)
    acc = finite_number(accuracy, "accuracy", low=0, high=1, low_open=True, high_open=True)
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {', '.join(INTEGRATORS)}, not {integrator!r}")
    q0, lead = as_gazes(model.default_q if initial_q is None else initial_q, "initial_q")
    u0, lead_u = as_gazes(initial_u, "initial_u")
    if lead != () or lead_u != ():
        raise ValueError("initial_q and initial_u must each be 3 numbers")
    if initial_activation is None:
        a0 = [float("nan")] * 6
    else:
        a = np.asarray(initial_activation, dtype=float)
        if a.shape != (6,) or not np.all((a >= 0) & (a <= 1)):
            raise ValueError("initial_activation must be 6 numbers in [0, 1]")
        a0 = [float(x) for x in a]
    d = _core.simulate(model._parameters, c._core_controller, duration, step, acc, integrator,
                       tuple(q0[0]), tuple(u0[0]), a0)
    result = from_core(d)
    if d["failure"]:
        raise SimulationError(d["failure"], result)
    return result
