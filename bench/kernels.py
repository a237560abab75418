"""Cost of the pieces: one right-hand-side evaluation, kinematics throughput,
integrator steps per simulated second.

    python bench/kernels.py
"""

from __future__ import annotations


import numpy as np

import eyesim
from _report import machine, median_time, table, update_readme


def main() -> None:
    model = eyesim.Model.upat()
    ctrl = eyesim.FixationController(-15, 0)
    per_eval = eyesim._core.time_derivatives(model._parameters, ctrl._core_controller, 200000)
    rows = [("one right-hand side, closed-form plant (C++ timing)", f"{per_eval * 1e9:.0f} ns")]

    r = eyesim.simulate(model, ctrl, integrator="rk-merson")
    w = median_time(lambda: eyesim.simulate(model, ctrl, integrator="rk-merson"), 3)
    rows.append(("one right-hand side, EyePlant through Simbody (wall / realizations)",
                 f"{w / r.stats['rhs_evaluations'] * 1e9:.0f} ns"))

    q = np.random.default_rng(0).uniform(-0.6, 0.6, (500000, 3))
    model.kinematics(q[:10])
    w = median_time(lambda: model.kinematics(q), 3)
    rows.append(("kinematics: muscle-poses (length + 3 moment arms) per second", f"{6 * len(q) / w:.3g}"))

    for integ, acc in (("dopri5", 1e-6), ("dopri5", 1e-3), ("rk-merson", 1e-6)):
        r = eyesim.simulate(model, ctrl, integrator=integ, accuracy=acc)
        rows.append((f"steps per simulated second, Fig. 3a saccade, {integ} at {acc:g}",
                     f"{r.stats['steps']} ({r.stats['rhs_evaluations']} evaluations)"))
    text = table(("kernel", "measured"), rows)
    print(text)
    update_readme("kernels", f"## Kernels (`bench/kernels.py`)\n\nMachine: {machine()}.\n\n{text}")


if __name__ == "__main__":
    main()
