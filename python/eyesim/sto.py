"""OpenSim storage (.sto) files: the tab-separated format OpenSim 4.6 reads
with ``TimeSeriesTable`` and ``Storage``."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence

import numpy as np

from ._atomic import atomic_write

MAX_BYTES = 512 * 1024 * 1024


def write_sto(path: str | os.PathLike[str], name: str, labels: Sequence[str], time: np.ndarray,
              data: np.ndarray, in_degrees: bool = False) -> Path:
    """Write atomically: a temporary file in the same folder, then a rename."""
    p = Path(path)
    data = np.asarray(data, dtype=float)
    if data.shape != (len(time), len(labels)):
        raise ValueError(f"data must have shape ({len(time)}, {len(labels)}), got {data.shape}")
    header = (f"{name}\nversion=1\nnRows={len(time)}\nnColumns={len(labels) + 1}\n"
              f"inDegrees={'yes' if in_degrees else 'no'}\nendheader\n" + "\t".join(["time", *labels]) + "\n")
    with atomic_write(p) as fh:
        fh.write(header)
        np.savetxt(fh, np.column_stack([time, data]), delimiter="\t", fmt="%.12g")
    return p


def read_sto(path: str | os.PathLike[str]) -> tuple[dict[str, str], list[str], np.ndarray]:
    """Header fields, column labels (including 'time') and data (rows, columns)."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"no such .sto file: {p}")
    if p.stat().st_size > MAX_BYTES:
        raise ValueError(f"{p} is larger than {MAX_BYTES} bytes")
    lines = p.read_text().splitlines()
    header: dict[str, str] = {}
    for n, line in enumerate(lines):
        if line.strip().lower() == "endheader":
            break
        if "=" in line:
            k, v = line.split("=", 1)
            header[k.strip()] = v.strip()
        elif n == 0:
            header["name"] = line.strip()
    else:
        raise ValueError(f"{p}: not an OpenSim .sto file (no 'endheader' line)")
    labels = lines[n + 1].split("\t")
    labels = [x.strip() for x in labels] if len(labels) > 1 else lines[n + 1].split()
    body = [ln for ln in lines[n + 2:] if ln.strip()]
    try:
        data = np.array([[float(x) for x in ln.split()] for ln in body], dtype=float).reshape(len(body), -1)
    except ValueError as exc:
        raise ValueError(f"{p}: malformed numbers in the data section") from exc
    if data.size and data.shape[1] != len(labels):
        raise ValueError(f"{p}: {len(labels)} column labels but {data.shape[1]} data columns")
    if not np.all(np.isfinite(data)):
        raise ValueError(f"{p}: data holds non-finite values")
    return header, labels, data
