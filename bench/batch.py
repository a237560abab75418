"""Throughput of simulate_many: 1 and 2 worker threads, and a Dask LocalCluster.

    python bench/batch.py [--runs 24]
"""

from __future__ import annotations

import argparse
import time

import eyesim
from _report import machine, table, update_readme


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=24)
    args = ap.parse_args()
    model = eyesim.Model.upat()
    ctrls = [eyesim.FixationController(-20 + 40 * k / max(1, args.runs - 1), 5) for k in range(args.runs)]
    rows = []
    base = None
    for integ in ("dopri5", "rk-merson"):
        for workers in (1, 2):
            t = time.perf_counter()
            eyesim.simulate_many(model, ctrls, workers=workers, integrator=integ)
            rate = args.runs / (time.perf_counter() - t)
            if workers == 1:
                base = rate
            rows.append((f"{integ}, {workers} thread(s)", rate, rate / base))
    try:
        import distributed

        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
                distributed.Client(cluster) as client:
            ex = client.get_executor()
            eyesim.simulate_many(model, ctrls[:2], executor=ex, integrator="dopri5")  # warm the workers
            t = time.perf_counter()
            eyesim.simulate_many(model, ctrls, executor=ex, integrator="dopri5")
            rate = args.runs / (time.perf_counter() - t)
            rows.append(("dopri5, Dask LocalCluster (2 worker processes)", rate, "-"))
    except ImportError:
        rows.append(("Dask LocalCluster", "not installed", ""))
    text = table(("simulate_many, 1-s saccades", "runs per second", "vs 1 thread"), rows)
    print(text)
    update_readme("batch", f"## Batches (`bench/batch.py`)\n\nMachine: {machine()}.\n\n{text}")


if __name__ == "__main__":
    main()
