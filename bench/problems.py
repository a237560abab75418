"""The benchmark problems, shared by the bench scripts: the released model's
right eye as OpenSim runs it (the released kc 34.5297e-4, OpenSim's chord
rule), and the paper's Fig. 3a saccade closed loop and replayed open loop."""

from __future__ import annotations

from typing import Any

import eyesim

KC = 34.5297e-4


def model() -> eyesim.Model:
    return eyesim.Model.upat().with_tissue(cubic_stiffness=KC).with_wrap_arc("opensim_chords")


def closed_loop() -> tuple[eyesim.Model, Any]:
    return model(), eyesim.FixationController(-15, 0)


def open_loop() -> tuple[eyesim.Model, eyesim.PrescribedExcitation]:
    """The closed loop's excitations every 5 ms, replayed as a table (what
    OpenSim's PrescribedController with PiecewiseLinearFunctions runs)."""
    m, ctrl = closed_loop()
    cl = eyesim.simulate(m, ctrl, integrator="dopri5", accuracy=1e-10)
    return m, eyesim.PrescribedExcitation(cl.time[::5], cl.excitation[::5])
