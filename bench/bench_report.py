"""Benchmark: what the plain-words report and its sensitivities cost (issue 17, item 3).

For a reference file (default the lifting body) it runs ``analyse`` (real μ only, the
example's grid and options), then per part

* ``part``         -- the part's own real μ analysis (the peer, measured in the same run),
* ``report``       -- ``PartResult.report()`` without sensitivities (parameter table,
  verified pole, certificate: eigenvalue problems only),
* ``sensitivity``  -- ``PartResult.sensitivity(top=N)``: one real μ analysis of the part per
  parameter (its T11 with that parameter's channels x 0.75), per parameter and as a ratio
  to ``part``.

Run:  python bench/bench_report.py [--file Lifting_Body] [--top 3]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--file", default="Lifting_Body")
    ap.add_argument("--top", type=int, default=3)
    args = ap.parse_args()

    from ifl_nb.inp import read_inp
    from ifl_nb.robustness import analyse

    inp = read_inp(ROOT / "data" / f"{args.file}.Inp")
    title = next(t for t in inp.titles("vehicle") if inp.vehicle(t).uncertainty_title)
    t0 = time.perf_counter()
    a = analyse(inp, title, complex_mu=False)
    print(f"{args.file}: analyse (real mu) {time.perf_counter() - t0:.2f} s, {a.n_pairs} pairs")
    for name, part in a.parts.items():
        if part.real is None:
            print(f"  {name}: not analysed (nominally unstable)")
            continue
        t0 = time.perf_counter()
        part.report()
        t_rep = time.perf_counter() - t0
        t0 = time.perf_counter()
        sens = part.sensitivity(top=args.top)
        t_sens = time.perf_counter() - t0
        per = t_sens / max(len(sens), 1)
        print(
            f"  {name:8s} ({part.n_pairs} pairs): part {part.seconds:.2f} s, report "
            f"{t_rep:.3f} s, sensitivity {t_sens:.2f} s for {len(sens)} parameters "
            f"({per:.2f} s each, {per / part.seconds:.2f} x the part)"
        )


if __name__ == "__main__":
    main()
