"""The Millard curves equal OpenSim 4.6's on dense grids (values and slopes)."""

from __future__ import annotations

import numpy as np
import pytest

GRIDS = {
    "active_force_length": np.linspace(0.3, 2.0, 701),
    "passive_force_length": np.linspace(0.6, 1.8, 601),
    "force_velocity": np.linspace(-1.3, 1.3, 521),
}


def _osim_curve(mus, name):
    return {
        "active_force_length": mus.getActiveForceLengthCurve(),
        "passive_force_length": mus.getFiberForceLengthCurve(),
        "force_velocity": mus.getForceVelocityCurve(),
    }[name]


@pytest.mark.parametrize("name", list(GRIDS))
@pytest.mark.parametrize("muscle", ["LR", "SO"])
def test_curves_equal_opensim(model, osim, released_v2, name, muscle):
    m, _ = released_v2
    names = {"LR": "r_Lateral_Rectus", "SO": "r_Superior_Oblique"}
    mus = osim.Millard2012EquilibriumMuscle.safeDownCast(m.getMuscles().get(names[muscle]))
    ref = _osim_curve(mus, name)
    ours = getattr(model.curves(muscle), name)
    x = GRIDS[name]
    np.testing.assert_allclose(ours(x), [ref.calcValue(float(v)) for v in x], atol=1e-12)
    np.testing.assert_allclose(ours.derivative(x, 1), [ref.calcDerivative(float(v), 1) for v in x],
                               atol=1e-9, rtol=1e-9)


def test_curve_shape_facts(model):
    c = model.curves("LR")
    assert c.active_force_length(1.0) == pytest.approx(1.0, abs=1e-12)
    assert c.active_force_length(0.5) == 0.0  # below min_norm_active_fiber_length
    assert c.force_velocity(0.0) == pytest.approx(1.0, abs=1e-12)
    assert c.force_velocity(1.0) == pytest.approx(1.4, abs=1e-12)
    assert c.passive_force_length(0.82) == pytest.approx(0.0, abs=1e-15)  # strain at zero force -0.18
    assert c.passive_force_length(1.4) == pytest.approx(1.0, abs=1e-12)  # strain at one norm force 0.4


def test_second_derivative_is_consistent(model):
    c = model.curves("MR").passive_force_length
    x = np.linspace(0.85, 1.35, 50)
    h = 1e-6
    fd = (c.derivative(x + h, 1) - c.derivative(x - h, 1)) / (2 * h)
    np.testing.assert_allclose(c.derivative(x, 2), fd, rtol=1e-5, atol=1e-5)
