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


# A result sample holds time, 5 three-vectors and 6 six-vectors of doubles.
BYTES_PER_SAMPLE = 8 * (1 + 5 * 3 + 6 * 6)
MAX_RESULT_BYTES = 2 * 1024**3


class SimulationError(RuntimeError):
    """The integration failed. ``partial`` holds the result up to the last good
    output sample; ``time`` (s) and ``q``, ``u`` (rad, rad/s) are that sample's."""

    def __init__(self, message: str, partial: Result) -> None:
        self.partial = partial
        self.time = float(partial.time[-1]) if len(partial.time) else float("nan")
        self.q = partial.q[-1].copy() if len(partial.q) else None
        self.u = partial.u[-1].copy() if len(partial.u) else None
        state = "" if self.q is None else (f"; last good state at t = {self.time:g} s: q = {np.round(self.q, 6).tolist()} rad, "
                                           f"u = {np.round(self.u, 4).tolist()} rad/s")
        super().__init__(message + state)


def _check_ranges(model: Model, c: Any, duration: float) -> None:
    """Warn when the desired gaze leaves the model's coordinate ranges."""
    import warnings

    core = c._core_controller
    if core.desired(0.0) is None:
        return
    for t in np.linspace(0.0, duration, 201):
        dq = np.asarray(core.desired(float(t))[0])
        for k, (lo, hi) in enumerate(model.coordinate_ranges):
            if not lo <= dq[k] <= hi:
                warnings.warn(f"the desired gaze reaches {np.degrees(dq[k]):.1f} deg on {model.coordinate_names[k]} at "
                              f"t = {t:.3g} s, beyond the model's range [{np.degrees(lo):.1f}, {np.degrees(hi):.1f}] deg; "
                              "the muscles and tissue were not fitted there", UserWarning, stacklevel=3)
                return


def check_options(
    model: Model,
    duration_s: float = 1.0,
    output_step_s: float = 1e-3,
    accuracy: float = 1e-6,
    integrator: str = "rk-merson",
    initial_q: Sequence[float] | None = None,
    initial_u: Sequence[float] = (0.0, 0.0, 0.0),
    initial_activation: Sequence[float] | None = None,
) -> tuple[Any, ...]:
    """The options of :func:`simulate`, checked (a clear ValueError or
    TypeError naming the option), as the C++ core takes them."""
    if not isinstance(model, Model):
        raise TypeError(f"model must be an eyesim.Model, not {type(model).__name__}")
    duration = finite_number(duration_s, "duration_s", low=0, low_open=True)
    step = finite_number(output_step_s, "output_step_s", low=0, low_open=True, high=duration)
    acc = finite_number(accuracy, "accuracy", low=0, high=1, low_open=True, high_open=True)
    samples = int(np.floor(duration / step + 1e-9)) + 1
    if samples * BYTES_PER_SAMPLE > MAX_RESULT_BYTES:
        raise ValueError(f"duration_s / output_step_s = {samples} samples would need "
                         f"{samples * BYTES_PER_SAMPLE / 1024**3:.1f} GiB of results (limit "
                         f"{MAX_RESULT_BYTES / 1024**3:.0f} GiB); use a longer output_step_s")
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
    return (duration, step, acc, integrator, tuple(q0[0]), tuple(u0[0]), a0)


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
    ``initial_q`` (rad; default ``model.default_q``, the primary position).
    Outputs at exact multiples of ``output_step_s``. Activations start at
    equilibrium with the starting excitations unless ``initial_activation``
    (6 values in [0, 1]) is given. The GIL is released while C++ integrates.

    Integrators: ``rk-merson`` (default), ``rk3``, ``rk-feldberg``, ``cpodes``
    run the EyePlant through Simbody; ``dopri5`` runs the closed-form plant
    (about 10x faster). A desired gaze beyond ``model.coordinate_ranges``
    warns. A failed integration raises :class:`SimulationError` carrying the
    result up to the failure."""
    args = check_options(model, duration_s, output_step_s, accuracy, integrator, initial_q, initial_u,
                         initial_activation)
    c = as_controller(controller)
    _check_ranges(model, c, args[0])
    d = _core.simulate(model._parameters, c._core_controller, *args)
    result = from_core(d)
    if d["failure"]:
        raise SimulationError(d["failure"], result)
    return result
