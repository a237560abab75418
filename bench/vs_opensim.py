"""eyesim against OpenSim 4.6 on the same work, in one run, interleaved.

Open loop: the released model's right eye (cubic tissue, left eye removed, as
the authors' Simulation.cpp does), the same excitation table through OpenSim's
PrescribedController and through eyesim.PrescribedExcitation, 1 s, RK-Merson
in OpenSim, one integrate call. Closed loop: the paper's Fig. 3a saccade,
eyesim's continuous controller against OpenSim driven from Python through a
zero-order hold (the fastest Python equivalent; 1e-4 s, converged for 3a).

    python bench/vs_opensim.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import eyesim  # noqa: E402
from _report import machine, table, update_readme  # noqa: E402
from conftest import _opensim  # noqa: E402
from opensim_reference import (prepare_open_loop, python_pd, right_eye_model, run_open_loop,  # noqa: E402
                               run_zero_order_hold)

KC = 34.5297e-4


def opensim_open_loop(osim, t_tab, e_tab, accuracy):
    """One timed integrate call over 1 s: (wall seconds, steps)."""
    # keep the model referenced while its Manager runs (OpenSim's Python objects
    # do not keep each other alive)
    model, mgr, _ = prepare_open_loop(osim, right_eye_model(osim), t_tab, e_tab, accuracy)
    t0 = time.perf_counter()
    mgr.integrate(1.0)
    wall = time.perf_counter() - t0
    steps = mgr.getStatesTable().getNumRows() - 1
    del mgr, model
    return wall, steps


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    osim = _opensim()
    model = eyesim.Model.upat().with_tissue(cubic_stiffness=KC).with_wrap_arc("opensim_chords")
    cl = eyesim.simulate(model, eyesim.FixationController(-15, 0), duration_s=1.0, integrator="dopri5")
    t_tab, e_tab = cl.time[::5], cl.excitation[::5]
    pe = eyesim.PrescribedExcitation(t_tab, e_tab)
    report = np.arange(0.1, 1.0001, 0.1)
    idx = np.round(report / 1e-3).astype(int)

    rows = []
    for acc in (1e-6, 1e-3):
        ref_q = run_open_loop(osim, right_eye_model(osim), t_tab, e_tab, report, accuracy=acc)
        walls = {"opensim": [], "dopri5": [], "rk-merson": []}
        steps = {}
        dq = {}
        for _ in range(args.repeats):  # A B A B ...
            w, n = opensim_open_loop(osim, t_tab, e_tab, acc)
            walls["opensim"].append(w)
            steps["opensim"] = n
            for integ in ("dopri5", "rk-merson"):
                t0 = time.perf_counter()
                r = eyesim.simulate(model, pe, duration_s=1.0, accuracy=acc, integrator=integ)
                walls[integ].append(time.perf_counter() - t0)
                steps[integ] = r.stats["steps"]
                dq[integ] = float(np.abs(r.q[idx] - ref_q).max())
        o = statistics.median(walls["opensim"])
        rows.append((f"{acc:g}", "OpenSim 4.6 (RK-Merson)", o * 1e3, steps["opensim"], 1.0, "reference"))
        for integ, label in (("dopri5", "eyesim dopri5 (closed-form plant)"), ("rk-merson", "eyesim rk-merson (Simbody)")):
            w = statistics.median(walls[integ])
            rows.append((f"{acc:g}", label, w * 1e3, steps[integ], o / w, f"{dq[integ]:.2e}"))
    open_loop = table(("accuracy", "open loop, 1 s", "median wall (ms)", "steps", "speed-up", "max abs dq vs OpenSim (rad)"), rows)
    print(open_loop)

    # closed loop (paper Fig. 3a)
    ctrl = eyesim.FixationController(-15, 0)
    cl_rows = []
    for integ in ("dopri5", "rk-merson"):
        w = statistics.median([_timed(lambda: eyesim.simulate(model, ctrl, integrator=integ)) for _ in range(args.repeats)])
        cl_rows.append((f"eyesim {integ}, continuous controller", w * 1e3))
    ours = eyesim.simulate(model, ctrl, integrator="dopri5")

    t0 = time.perf_counter()
    _, qs = run_zero_order_hold(osim, right_eye_model(osim), python_pd(ctrl), 1.0, 1e-4, accuracy=1e-6, report_every=1e-3)
    zoh = time.perf_counter() - t0
    cl_rows.insert(0, ("OpenSim 4.6, Python zero-order hold 1e-4 s (10000 integrate calls)", zoh * 1e3))
    cl_rows = [(n, w, zoh * 1e3 / w) for n, w in cl_rows]
    closed = table(("closed loop, Fig. 3a, 1 s, accuracy 1e-6", "wall (ms)", "speed-up"), cl_rows)
    closed += f"\n\nmax abs dq, eyesim dopri5 vs the OpenSim hold: {np.abs(ours.q - qs).max():.2e} rad"
    print(closed)
    update_readme("vs_opensim", f"## eyesim vs OpenSim 4.6 (`bench/vs_opensim.py`)\n\nMachine: {machine()}.\n"
                  f"Median of {args.repeats} interleaved runs.\n\n{open_loop}\n\n{closed}")


def _timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


if __name__ == "__main__":
    main()
