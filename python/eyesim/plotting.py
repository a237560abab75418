"""Figures (matplotlib, imported lazily so the core needs no plotting stack)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .model import COORDINATE_NAMES, MUSCLE_NAMES
from .results import Result

MUSCLE_COLORS = {"LR": "tab:blue", "MR": "tab:orange", "SR": "tab:green",
                 "IR": "tab:red", "SO": "tab:purple", "IO": "tab:brown"}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_saccade(result: Result, path: str | Path | None = None, title: str | None = None) -> Any:
    """The paper's Fig. 3 layout: coordinates (deg), velocities (deg/s) and
    excitations (solid) / activations (dashed). Saves a PNG when ``path`` is given."""
    plt = _pyplot()
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
    t = result.time
    for k, name in enumerate(COORDINATE_NAMES):
        (line,) = ax[0].plot(t, np.degrees(result.q[:, k]), label=name)
        if result.desired_q is not None:
            ax[0].plot(t, np.degrees(result.desired_q[:, k]), ":", color=line.get_color(), lw=1)
        ax[1].plot(t, np.degrees(result.u[:, k]), label=name)
    for i, m in enumerate(MUSCLE_NAMES):  # a result read from a states file may lack excitations
        if result.excitation is not None:
            ax[2].plot(t, result.excitation[:, i], color=MUSCLE_COLORS[m], label=f"{m} excitation")
        if result.activation is not None:
            ax[2].plot(t, result.activation[:, i], "--", color=MUSCLE_COLORS[m], lw=1,
                       label=None if result.excitation is not None else f"{m} activation")
    ax[0].set(xlabel="time (s)", ylabel="coordinate (deg)", title="generalized coordinates")
    ax[1].set(xlabel="time (s)", ylabel="velocity (deg/s)", title="generalized velocities")
    ax[2].set(xlabel="time (s)", ylabel="excitation / activation", title="muscle excitation (--- activation)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return _finish(plt, fig, path)


def plot_binocular(result: Any, path: str | Path | None = None, title: str | None = None) -> Any:
    """A binocular movement: each eye's horizontal and vertical angle (deg,
    anatomical signs, desired dotted), version and vergence (deg), and the
    two eyes' horizontal velocities (deg/s). Saves a PNG when ``path`` is given."""
    plt = _pyplot()
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
    t = result.time
    for side, style in (("right", "-"), ("left", "--")):
        r = getattr(result, side)
        for k, name in enumerate(COORDINATE_NAMES[:2]):
            (line,) = ax[0].plot(t, np.degrees(r.q[:, k]), style, label=f"{side} {name}")
            if r.desired_q is not None:
                ax[0].plot(t, np.degrees(r.desired_q[:, k]), ":", color=line.get_color(), lw=1)
        ax[2].plot(t, np.degrees(r.u[:, 0]), style, label=f"{side} add_abd")
    vv = np.degrees(result.version_vergence)
    ax[1].plot(t, vv[:, 0], label="horizontal version (+ right)")
    ax[1].plot(t, vv[:, 1], label="vertical version (+ up)")
    ax[1].plot(t, np.degrees(result.vergence), label="vergence (+ converging)")
    ax[0].set(xlabel="time (s)", ylabel="angle (deg)", title="eyes (+ adduction, + elevation)")
    ax[1].set(xlabel="time (s)", ylabel="angle (deg)", title="version and vergence")
    ax[2].set(xlabel="time (s)", ylabel="velocity (deg/s)", title="horizontal velocities")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return _finish(plt, fig, path)


def plot_model(model: Any, q: Any = (0.0, 0.0, 0.0), activation: Any = None, path: str | Path | None = None,
               title: str | None = None) -> Any:
    """A 3-D drawing of the plant like the paper's Fig. 2: the globe, the wrap
    spheres and the six muscle paths (origin -> pulley -> tangent -> arc ->
    insertion), coloured by activation (blue low, red high)."""
    plt = _pyplot()
    import matplotlib

    q = np.asarray(q, dtype=float)
    a = np.zeros(6) if activation is None else np.asarray(activation, dtype=float)
    fig = plt.figure(figsize=(7, 6.5), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    r = model.globe.radius * 1e3
    uu, vv = np.meshgrid(np.linspace(0, 2 * np.pi, 36), np.linspace(0, np.pi, 18))
    ax.plot_wireframe(r * np.cos(uu) * np.sin(vv), r * np.sin(uu) * np.sin(vv), r * np.cos(vv),
                      color="0.75", lw=0.4)
    # line of sight
    R = model.rotation(q)
    sight = R @ np.array([1.0, 0, 0]) * r * 1.8
    ax.plot([0, sight[0]], [0, sight[2]], [0, sight[1]], color="k", lw=2)
    cmap = matplotlib.colormaps["coolwarm"]
    for i, m in enumerate(MUSCLE_NAMES):
        g = model.path(m, q)
        pts = [np.array(g["origin"]), np.array(g["pulley"])]
        if g["wrapping"]:
            t1, t2 = np.array(g["tangent_pulley_side"]), np.array(g["tangent_insertion_side"])
            ang = g["arc_angle"]
            s = np.linspace(0, 1, 24)
            arc = [(np.sin((1 - x) * ang) * t1 + np.sin(x * ang) * t2) / np.sin(ang) for x in s] if ang > 1e-9 else [t1]
            pts += arc
        pts.append(np.array(g["insertion"]))
        p = np.array(pts) * 1e3
        color = cmap(float(np.clip(a[i], 0, 1)))
        ax.plot(p[:, 0], p[:, 2], p[:, 1], color=color, lw=3, label=f"{m} (a = {a[i]:.2f})")
        ax.scatter(*p[[0, 1, -1]][:, [0, 2, 1]].T, color=color, s=12)
    ax.set_xlabel("x anterior (mm)")
    ax.set_ylabel("z lateral (mm)")
    ax.set_zlabel("y superior (mm)")
    ax.set_box_aspect((1, 1, 1))
    lim = 35
    ax.set(xlim=(-lim, lim), ylim=(-lim, lim), zlim=(-lim, lim))
    ax.view_init(elev=20, azim=-60)
    ax.legend(fontsize=8, loc="upper left")
    if title:
        ax.set_title(title)
    return _finish(plt, fig, path)


def _finish(plt: Any, fig: Any, path: str | Path | None) -> Any:
    """Save to ``path`` (PNG) and release the figure, or hand it back."""
    if path is not None:
        fig.savefig(path, dpi=110)
        plt.close(fig)
    return fig
