"""Command line: ``eyesim saccade``, ``eyesim kinematics``, ``eyesim table``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from .controllers import FixationController
from .model import Model
from .simulation import SimulationError, simulate


def _model(args: argparse.Namespace) -> Model:
    m = Model.upat()
    if args.cubic_stiffness is not None or args.damping is not None:
        changes = {}
        if args.cubic_stiffness is not None:
            changes["cubic_stiffness"] = args.cubic_stiffness
        if args.damping is not None:
            changes["damping"] = args.damping
        m = m.with_tissue(**changes)
    return m


def cmd_saccade(args: argparse.Namespace) -> int:
    from .plotting import plot_saccade

    model = _model(args)
    c = FixationController(args.horizontal_deg, args.vertical_deg, velocity_deg_s=args.velocity_deg_s,
                           onset_s=args.onset_s)
    r = simulate(model, c, duration_s=args.duration_s, output_step_s=args.output_step_s, accuracy=args.accuracy)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    r.save(out / "saccade.csv")
    png = out / "saccade.png"
    plot_saccade(r, png, title=f"saccade to ({args.horizontal_deg}, {args.vertical_deg}) deg at "
                               f"{args.velocity_deg_s} deg/s, tissue damping {model.tissue.damping} N m s/rad")
    peak = np.degrees(np.abs(r.u[:, 0]).max())
    print(f"final gaze (deg): " + ", ".join(f"{v:.3f}" for v in np.degrees(r.q[-1])))
    print(f"peak horizontal velocity: {peak:.1f} deg/s; integrator steps: {r.stats['steps']}")
    print(f"wrote {out / 'saccade.csv'} and {png}")
    return 0


def cmd_kinematics(args: argparse.Namespace) -> int:
    model = Model.upat().with_wrap_arc(args.wrap_arc)
    h = np.radians(np.arange(-args.range_deg, args.range_deg + 1e-9, args.step_deg))
    grid = np.array([(a, b, 0.0) for a in h for b in h])
    k = model.kinematics(grid)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    cols = ["add_abd_rad", "sup_inf_rad", "inc_exc_rad"]
    cols += [f"length_{m}_m" for m in model.muscle_names]
    cols += [f"moment_arm_{m}_{c}_m" for m in model.muscle_names for c in model.coordinate_names]
    data = np.column_stack([grid, k["path_length"], k["moment_arm"].reshape(len(grid), 18)])
    np.savetxt(out, data, delimiter=",", header=",".join(cols), comments="", fmt="%.9g")
    print(f"wrote {len(grid)} gazes to {out}")
    return 0


def primary_position_table(model: Model) -> str:
    """Markdown table of the primary-position values, computed by the code."""
    k = model.kinematics(np.zeros(3))
    ev = model.muscle_forces(np.zeros(3))
    lines = ["| muscle | path length (mm) | fiber length / optimal | moment arm add_abd (mm) | "
             "sup_inf (mm) | inc_exc (mm) | wraps | passive force (mN) |",
             "|---|---|---|---|---|---|---|---|"]
    for i, m in enumerate(model.muscle_names):
        mp = model.muscle(m)
        norm = (k["path_length"][i] - mp.tendon_slack_length) / mp.optimal_fiber_length
        r = k["moment_arm"][i] * 1e3
        lines.append(f"| {m} | {k['path_length'][i] * 1e3:.4f} | {norm:.4f} | {r[0]:+.4f} | {r[1]:+.4f} | "
                     f"{r[2]:+.4f} | {'yes' if k['wrapping'][i] else 'no'} | {ev['tension'][i] * 1e3:.3f} |")
    return "\n".join(lines)


def cmd_table(args: argparse.Namespace) -> int:
    print(primary_position_table(Model.upat()))
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="eyesim", description="Simulate the human eye plant.")
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("saccade", help="closed-loop saccade; writes CSV and a Fig.-3-style PNG")
    s.add_argument("--horizontal-deg", type=float, default=-15.0, help="add_abd target (+ adduction)")
    s.add_argument("--vertical-deg", type=float, default=0.0, help="sup_inf target (+ elevation)")
    s.add_argument("--velocity-deg-s", type=float, default=600.0)
    s.add_argument("--onset-s", type=float, default=0.5)
    s.add_argument("--duration-s", type=float, default=1.0)
    s.add_argument("--output-step-s", type=float, default=1e-3)
    s.add_argument("--accuracy", type=float, default=1e-6)
    s.add_argument("--cubic-stiffness", type=float, default=None, help="tissue kc (N m/rad^3)")
    s.add_argument("--damping", type=float, default=None, help="tissue kd (N m s/rad)")
    s.add_argument("--out", default="out/saccade")
    s.set_defaults(func=cmd_saccade)

    k = sub.add_parser("kinematics", help="path lengths and moment arms over a gaze grid (CSV)")
    k.add_argument("--range-deg", type=float, default=30.0)
    k.add_argument("--step-deg", type=float, default=5.0)
    k.add_argument("--wrap-arc", choices=["geodesic", "opensim_chords"], default="geodesic")
    k.add_argument("--out", default="out/kinematics.csv")
    k.set_defaults(func=cmd_kinematics)

    t = sub.add_parser("table", help="primary-position lengths, moment arms and passive forces (Markdown)")
    t.set_defaults(func=cmd_table)

    args = p.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, TypeError, FileNotFoundError, SimulationError) as exc:
        print(f"eyesim: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
