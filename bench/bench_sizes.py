"""Per-frequency speed and tightness of the D,G upper bound against SLICOT AB13MD, by size.

Problems (issue 17, item 5):

* ``modalN``: ``ifl_nb.mu.problems.random_modal_lft(N, nmodes=50)``, a seeded random stable
  modal LFT of 100 states (damping 0.5-3 %), N = 10, 20, 30, 61, 100 real scalars;
* the four reference examples' T11s (every part of ``ifl_nb.robustness.mu_problems`` for
  the files in ``data/``: one real scalar per IFL pair), on each part's own grid.

Ours: ``mussv(..., opts=MussvOptions(lower=False))`` on the sweep, at the default accuracy
(1e-7) and at ``accuracy=1e-3``, the ``grid_accuracy`` at which ``robust_stability`` solves
its grid and peak search (both printed; structures of at least ``STACKED_MIN_N`` 1 x 1
blocks go to the stacked Newton solver of ``ifl_nb.mu.stacked``); time per frequency =
sweep time / frequencies.  Peer, in the same run and process, one BLAS thread for both:
AB13MD at the sweep's peak and at evenly spaced frequencies (all of them up to 30 blocks, a
few above, where one call takes seconds to minutes; calls that fail with an arithmetic
error are skipped and counted).  Printed per problem and accuracy: per-frequency time, the
ratio AB13MD / ours, and the largest relative excess of our bound over AB13MD's on the
common frequencies (targets: ratio >= 20, excess <= +1e-3).

Usage: python bench/bench_sizes.py [--sizes 10 20 30 61 100] [--examples] [--nw 64]
       [--ab-max 4]
"""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from ifl_nb.frequency import freqresp
from ifl_nb.mu import mussv
from ifl_nb.mu.engine import MussvOptions
from ifl_nb.mu.problems import random_modal_lft

ROOT = Path(__file__).resolve().parent.parent
#: the accuracy of robust_stability's grid and peak search (its ``grid_accuracy``)
GRID_ACCURACY = 1e-3
FILES = ("Lifting_Body", "Shuttle_Stg2", "Satellite_RW", "FlexSc_4CMG")


def ab13md(m: np.ndarray) -> tuple[float, float]:
    import slycot

    n = m.shape[0]
    t = time.perf_counter()
    try:
        bound = slycot.ab13md(m, np.ones(n, dtype=int), np.ones(n, dtype=int))[0]
    except slycot.exceptions.SlycotArithmeticError:
        # seen at 100 blocks: "Error in eigenvalue or singular value computation"
        return np.nan, time.perf_counter() - t
    return float(bound), time.perf_counter() - t


def example_problems():
    """(label, T11, grid) of every part of the four reference files."""
    from ifl_nb.robustness import mu_problems

    for f in FILES:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            probs = mu_problems(ROOT / "data" / f"{f}.Inp")
        for name, (t11, _pairs, om) in probs.items():
            yield f"{f}:{name}", t11, np.asarray(om, float)


def run(label: str, sys, omega: np.ndarray, ab_max: int) -> dict:
    m = freqresp((sys.A, sys.B, sys.C, sys.D), omega, method="direct")
    n = m.shape[1]
    blk = [[-1, 0]] * n
    with threadpool_limits(limits=1, user_api="blas"):
        t = time.perf_counter()
        bnd, info = mussv(m, blk, opts=MussvOptions(lower=False))
        t_ours = (time.perf_counter() - t) / omega.size
        t = time.perf_counter()
        bnd3, _ = mussv(m, blk, opts=MussvOptions(lower=False, accuracy=GRID_ACCURACY))
        t_grid = (time.perf_counter() - t) / omega.size
        ipk = int(np.argmax(bnd[:, 0]))
        k = omega.size if n <= 30 else ab_max
        # the peak first, then k - 1 evenly spaced frequencies, then the others in order,
        # until k calls of AB13MD succeed (it can fail with an arithmetic error)
        spaced = np.linspace(0, omega.size - 1, max(k - 1, 1)).astype(int)
        order = np.r_[ipk, spaced, np.arange(omega.size)]
        order = order[np.sort(np.unique(order, return_index=True)[1])]
        pts, ref, tref, failed = [], [], [], 0
        tries = omega.size if n <= 30 else k + 3
        for i in order[:tries]:
            if len(pts) == k:
                break
            b, tt = ab13md(m[i])
            if np.isfinite(b):
                pts.append(int(i))
                ref.append(b)
                tref.append(tt)
            else:
                failed += 1
        pts = np.asarray(pts, int)
    ref = np.asarray(ref)
    # no successful AB13MD call (every call at 100 blocks failed in one run): no ratio
    t_ab = float(np.mean(tref)) if tref else np.nan
    excess = float(np.max((bnd[pts, 0] - ref) / ref)) if tref else np.nan
    excess3 = float(np.max((bnd3[pts, 0] - ref) / ref)) if tref else np.nan
    row = dict(
        label=label,
        n=n,
        states=sys.nstates,
        nw=omega.size,
        t_ours=t_ours,
        t_ab=t_ab,
        n_ab=len(pts),
        ratio=t_ab / t_ours,
        excess=excess,
        t_grid=t_grid,
        ratio_grid=t_ab / t_grid,
        excess_grid=excess3,
        peak=float(bnd[ipk, 0]),
        fallback=int(info.fallback.sum()),
        ab_failed=failed,
    )
    print(
        f"{label:>24} {n:4d} {sys.nstates:6d} {omega.size:4d} {1e3 * t_ab:11.2f} {len(pts):4d} "
        f"{1e3 * t_ours:9.2f} {row['ratio']:7.1f}x {excess:+9.2e} "
        f"{1e3 * t_grid:9.2f} {row['ratio_grid']:7.1f}x {excess3:+9.2e} {row['peak']:9.5f}"
        + (f"  (AB13MD failed at {failed} more)" if failed else ""),
        flush=True,
    )
    return row


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[10, 20, 30, 61, 100])
    ap.add_argument("--examples", action="store_true", help="also the four reference T11s")
    ap.add_argument("--nw", type=int, default=64, help="frequencies of the random sweeps")
    ap.add_argument("--ab-max", type=int, default=3, help="AB13MD calls above 30 blocks")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    print(
        f"{'problem':>24} {'blk':>4} {'states':>6} {'nw':>4} {'AB13MD ms':>11} {'#AB':>4} "
        f"{'1e-7: ms':>9} {'ratio':>8} {'excess':>9} {'1e-3: ms':>9} {'ratio':>8} "
        f"{'excess':>9} {'peak':>9}"
    )
    rows = []
    for n in args.sizes:
        sys = random_modal_lft(n, nmodes=50, seed=args.seed)
        rows.append(run(f"modal{n}", sys, np.logspace(-1.3, 2.3, args.nw), args.ab_max))
    if args.examples:
        for label, t11, om in example_problems():
            rows.append(run(label, t11, om, args.ab_max))
    for key, acc in (("", "1e-7"), ("_grid", "1e-3")):
        ok = [r for r in rows if np.isfinite(r["ratio" + key])]
        if not ok:
            continue
        worst = min(ok, key=lambda r, k=key: r["ratio" + k])
        print(
            f"summary (accuracy {acc}): ratio AB13MD/ours min {worst['ratio' + key]:.1f}x "
            f"({worst['label']}), max {max(r['ratio' + key] for r in ok):.1f}x; excess over "
            f"AB13MD max {max(r['excess' + key] for r in ok):+.2e}"
        )
    print(f"fallbacks {sum(r['fallback'] for r in rows)}")


if __name__ == "__main__":
    main()
