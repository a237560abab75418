"""Input checks shared by the public entry points: bad input never reaches C++."""

from __future__ import annotations

from typing import Any

import numpy as np


def as_gazes(q: Any, name: str) -> tuple[np.ndarray, tuple[int, ...]]:
    """``q`` as a C-contiguous float64 (N, 3) array and its leading shape."""
    try:
        arr = np.asarray(q)
    except Exception as exc:  # ragged lists and the like
        raise TypeError(f"{name} must be an array of angles in rad, last axis 3") from exc
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool):
        raise TypeError(f"{name} must be numeric (rad), got dtype {arr.dtype}")
    if np.iscomplexobj(arr):
        raise TypeError(f"{name} must be real (rad), got complex values")
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3) (add_abd, sup_inf, inc_exc), got {arr.shape}")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (rad)")
    lead = arr.shape[:-1]
    return arr.reshape(-1, 3), lead


def finite_number(v: Any, name: str, *, low: float | None = None, high: float | None = None,
                  low_open: bool = False, high_open: bool = False) -> float:
    """A finite float within the given bounds, or a ValueError/TypeError naming it."""
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, not {type(v).__name__}")
    x = float(v)
    if not np.isfinite(x):
        raise ValueError(f"{name} must be finite, got {v}")
    if low is not None and (x < low or (low_open and x == low)):
        raise ValueError(f"{name} = {x} must be {'>' if low_open else '>='} {low}")
    if high is not None and (x > high or (high_open and x == high)):
        raise ValueError(f"{name} = {x} must be {'<' if high_open else '<='} {high}")
    return x
