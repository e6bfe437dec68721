"""Sweep benchmark (issue #20): the same sweep serial and on a 2-worker LocalCluster.

    python bench/bench_sweep.py                 # 40 cases, 3 mu frequencies (the issue's run)
    python bench/bench_sweep.py --cases 6       # a quick look

Cases: the satellite with reaction wheels (``data/Satellite_RW.Inp``) with every uncertainty
range scaled by 0.5 ... 1.5 (one real :func:`ifl_nb.robustness.analyse` per case).  Prints the
serial and parallel wall times (s), the speed-up, the per-case analysis time (s), the
scheduling overhead per case (s: parallel wall time x workers / cases - mean case time) and,
from those, a *projection* of the wall time of a 10,000-case sweep on N workers.  The load
of the machine (``os.getloadavg``) is printed beside: on a shared machine the speed-up says
as much about the other users as about Dask.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from ifl_nb import sweep as sw

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--points", type=int, default=3, help="mu frequencies per case")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()

    from dask.distributed import Client, LocalCluster

    scales = np.linspace(0.5, 1.5, args.cases)
    cases = sw.list_cases(ROOT / "data" / "Satellite_RW.Inp", [{sw.SCALE: s} for s in scales])
    opts = sw.SweepOptions(omega=tuple(np.logspace(-1, 1, args.points)))
    print(f"{args.cases} cases, {args.points} mu frequencies; load {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        serial = sw.run_sweep(cases, Path(tmp) / "serial.parquet", options=opts)
        t_serial = time.perf_counter() - t0
        print(f"serial: {t_serial:.1f} s; load {os.getloadavg()}", flush=True)
        with (
            LocalCluster(
                n_workers=args.workers,
                threads_per_worker=1,
                host="127.0.0.1",
                dashboard_address=None,
            ) as cluster,
            Client(cluster) as client,
        ):
            client.run(lambda: __import__("ifl_nb.robustness"))  # warm imports
            t0 = time.perf_counter()
            dist = sw.run_sweep(cases, Path(tmp) / "dask.parquet", options=opts, client=client)
            t_dask = time.perf_counter() - t0
    errors = int((serial["error"] != "").sum() + (dist["error"] != "").sum())
    per_case = float(serial["seconds"].mean())
    per_case_dask = float(dist["seconds"].mean())
    overhead = t_dask * args.workers / args.cases - per_case_dask
    print(f"{args.workers} workers: {t_dask:.1f} s; load {os.getloadavg()}")
    print(f"speed-up {t_serial / t_dask:.2f}x; errors {errors}")
    print(f"per case: {per_case:.2f} s serial, {per_case_dask:.2f} s on a worker")
    print(f"scheduling overhead per case: {overhead:.3f} s (incl. the results-part writes)")
    for n in (2, 8, 32, 128):
        hours = 10_000 * (per_case + max(overhead, 0.0)) / n / 3600
        print(f"projection: 10,000 cases on {n:3d} workers ~ {hours:.1f} h")


if __name__ == "__main__":
    main()
