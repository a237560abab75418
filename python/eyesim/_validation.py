"""Input checks shared by the public entry points: bad input never reaches C++."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def as_gaze_array(q: Any, name: str) -> np.ndarray:
    """``q`` as a C-contiguous float64 array of shape (..., 3) (rad)."""
    if type(q) is np.ndarray:
        arr = q
    else:
        try:
            arr = np.asarray(q)
        except Exception as exc:  # ragged lists and the like
            raise TypeError(f"{name} must be an array of angles in rad, last axis 3") from exc
    kind = arr.dtype.kind
    if kind != "f" or arr.dtype.itemsize != 8:
        if kind == "c":
            raise TypeError(f"{name} must be real (rad), got complex values")
        if kind not in "biuf":
            raise TypeError(f"{name} must be numeric (rad), got dtype {arr.dtype}")
        arr = arr.astype(np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3) (add_abd, sup_inf, inc_exc), got {arr.shape}")
    # (a Python loop is faster than numpy's reduction for a few gazes)
    if not (all(map(math.isfinite, arr.ravel().tolist())) if arr.size <= 48 else np.isfinite(arr).all()):
        raise ValueError(f"{name} must be finite (rad)")
    if not arr.flags.c_contiguous:
        arr = np.ascontiguousarray(arr)
    return arr


def as_gazes(q: Any, name: str) -> tuple[np.ndarray, tuple[int, ...]]:
    """``q`` as a C-contiguous float64 (N, 3) array and its leading shape."""
    arr = as_gaze_array(q, name)
    return arr.reshape(-1, 3), arr.shape[:-1]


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
