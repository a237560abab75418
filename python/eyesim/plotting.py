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
    for i, m in enumerate(MUSCLE_NAMES):
        ax[2].plot(t, result.excitation[:, i], color=MUSCLE_COLORS[m], label=f"{m} excitation")
        ax[2].plot(t, result.activation[:, i], "--", color=MUSCLE_COLORS[m], lw=1)
    ax[0].set(xlabel="time (s)", ylabel="coordinate (deg)", title="generalized coordinates")
    ax[1].set(xlabel="time (s)", ylabel="velocity (deg/s)", title="generalized velocities")
    ax[2].set(xlabel="time (s)", ylabel="excitation / activation", title="muscle excitation (--- activation)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    if path is not None:
        fig.savefig(path, dpi=110)
        plt.close(fig)
    return fig
