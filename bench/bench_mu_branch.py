"""Branch and bound on the real blocks: the peak lower/upper gap of real μ with and without.

Seeded random modal problems (``ifl_nb.mu.problems.random_modal_lft``: 50 lightly damped
modes, ``n`` real scalar blocks).  For each, ``robust_stability`` on a 300-point grid, once
with the D,G bound alone and once with ``bnb_gap`` (default 2 %), in the same run.

Printed per problem: the gap of each, the wall times and their ratio, the boxes examined.

Usage: python bench/bench_mu_branch.py [--sizes 8,16,32] [--seeds 1,2] [--gap 0.02]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ifl_nb.mu import MussvOptions, robust_stability
from ifl_nb.mu.problems import random_modal_lft


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="8,16,32")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--gap", type=float, default=0.02)
    ap.add_argument("--nodes", type=int, default=2000, help="box budget per proof")
    args = ap.parse_args(argv)
    omega = np.logspace(-1.3, 2.3, 300)
    opts = MussvOptions(workers=0)
    print(f"target gap {100 * args.gap:.1f} %, {args.nodes} boxes per proof, 300 frequencies")
    print(" n seed   D,G gap   time |  B&B gap    time  ratio  boxes  target reached")
    for n in (int(x) for x in args.sizes.split(",")):
        for seed in (int(x) for x in args.seeds.split(",")):
            sys = random_modal_lft(n, seed=seed)
            blk = [[-1, 0]] * n
            t = time.perf_counter()
            a = robust_stability(sys, blk, omega=omega, opts=opts)
            ta = time.perf_counter() - t
            t = time.perf_counter()
            b = robust_stability(
                sys, blk, omega=omega, opts=opts, bnb_gap=args.gap, bnb_nodes=args.nodes
            )
            tb = time.perf_counter() - t
            ga = (a.mu_upper - a.mu_lower) / a.mu_upper
            gb = (b.mu_upper - b.mu_lower) / b.mu_upper
            boxes = b.branch.nodes if b.branch is not None else 0
            reached = b.branch.reached if b.branch is not None else True
            print(
                f"{n:2d} {seed:4d} {100 * ga:8.2f} % {ta:6.1f} | {100 * gb:6.2f} % {tb:7.1f} "
                f"{tb / ta:5.1f}x {boxes:6d}  {reached}",
                flush=True,
            )


if __name__ == "__main__":
    main()
