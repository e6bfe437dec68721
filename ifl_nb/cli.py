"""The ``ifl-nb`` command line.

Each sub-command is a small function ``_cmd_<name>(args) -> int``; heavy modules are
imported inside the function so that ``ifl-nb --help`` stays fast.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path


class CliError(Exception):
    """An ordinary mistake in the command's arguments: printed as one line, exit status 2."""


def output_folder(path: str | Path, option: str) -> Path:
    """Check (and create, with its parents) the output folder ``path`` of ``option`` before
    any work starts, by writing and removing a probe file in it.

    Raises
    ------
    CliError
        When the path is a file, lies under a file, or the folder cannot be created or written.
    """
    import os
    import tempfile

    out = Path(path)
    if out.exists() and not out.is_dir():
        raise CliError(f"{option} {out} exists and is not a folder")
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                raise CliError(f"{option} {out} lies under {parent}, which is a file")
            break
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=out, prefix=".ifl-nb-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise CliError(f"{option} {out}: cannot write there ({exc.strerror or exc})") from exc
    return out


def _cmd_inspect(args: argparse.Namespace) -> int:
    from ifl_nb.inp import read_inp
    from ifl_nb.inp.inpfile import summary

    if getattr(args, "check", False):
        return _check_file(args.file)
    inp = read_inp(args.file)
    for e in inp.entries:
        print(f"{e.kind:12s} {e.title}")
        if getattr(args, "verbose", False):
            print(f"{'':12s}   lines {e.first_line}-{e.last_line}: {summary(e.dataset)}")
    return 0


def _check_file(path: str) -> int:
    """``inspect --check``: print the file's authoring findings (one a line, with file,
    line and dataset) and a count; exit status 0 without findings, 1 with findings (2,
    from :func:`main`, when the file does not read)."""
    import warnings

    from ifl_nb.inp import read_inp

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        inp = read_inp(path, warn=False)
    for w in inp.findings:
        print(f"warning: {w}")
    n = len(inp.findings)
    print(f"{path}: {n} finding{'' if n == 1 else 's'}")
    return 1 if n else 0


def _cmd_model(args: argparse.Namespace) -> int:
    import warnings

    import pandas as pd

    from ifl_nb.ifl import uncertainty_model

    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            plant = uncertainty_model(
                args.file, args.vehicle, args.uncertainties, method=args.method
            )
    except ValueError as exc:  # IFLError, VehicleModelError, ParameterError, InpError
        print(f"ifl-nb: error: {exc}", file=sys.stderr)
        return 2
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    nom = plant.nominal
    print(f"{plant.title}")
    print(f"uncertainties: {plant.uncertainty_title or '(none)'}; method: {plant.method}")
    print(
        f"{nom.nstates} states, {nom.ninputs} inputs, {nom.noutputs} outputs; "
        f"{len(plant.table)} parameters, {plant.n_pairs} pairs"
    )
    if len(plant.table):
        cols = ["parameter", "label", "nominal", "variation", "percent", "rank", "pairs"]
        with pd.option_context("display.width", 200, "display.max_rows", None):
            print(plant.table[cols].to_string(index=False))
    if args.check and plant.n_pairs:
        with pd.option_context("display.width", 200, "display.max_rows", None):
            print(plant.check().to_string(index=False))
    return 0


def _cmd_batch(args: argparse.Namespace) -> int:
    from ifl_nb.batch import run_batch

    if args.out is not None:
        output_folder(args.out, "--out")
    try:
        res = run_batch(args.file, args.title, out_dir=args.out)
    except ValueError as exc:
        print(f"ifl-nb: error: {exc}", file=sys.stderr)
        return 2
    print(f"batch: {res.title}")
    for line in res.log:
        print(f"  {line}")
    print(f"systems file: {res.qdr_path}")
    for p in res.mfiles:
        print(f"m-file: {p}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from ifl_nb.examples import data_path
    from ifl_nb.examples.figures import save_figures
    from ifl_nb.robustness import analyse

    if args.points is not None and args.points < 2:
        raise CliError(f"--points must be at least 2, got {args.points}")
    out = output_folder(args.out, "--out")
    t0 = time.perf_counter()
    path = Path(args.file) if args.file else data_path("Lifting_Body.Inp")
    omega = None if args.points is None else np.logspace(-3, 2, args.points)
    try:
        a = analyse(path, args.vehicle, omega=omega)
    except (ValueError, LookupError) as exc:
        print(f"ifl-nb: error: {exc}", file=sys.stderr)
        return 2
    print(a.statement())
    print(a.summary().to_string(float_format=lambda x: f"{x:.4g}"))
    figures = {"mu": _mu_png(a)}
    figures.update(_loop_figures(a))
    for p in save_figures(figures, out):
        print(f"  wrote {p}")
    print(f"  done in {time.perf_counter() - t0:.1f} s")
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    import contextlib

    import numpy as np

    from ifl_nb import sweep as sw

    if args.scheduler and args.workers:
        raise CliError("give --scheduler ADDRESS or --workers N, not both")
    if args.workers is not None and args.workers < 1:
        raise CliError(f"--workers must be at least 1, got {args.workers}")
    if args.points is not None and args.points < 2:
        raise CliError(f"--points must be at least 2, got {args.points}")
    policy = "keep" if args.keep_controller else "redesign"
    try:
        if args.set:
            if len(args.file) != 1:
                raise CliError("--set sweeps one file's vehicle; give one .Inp file")
            grid = {}
            for item in args.set:
                name, sep, vals = item.partition("=")
                if not sep or not vals:
                    raise CliError(f"--set {item!r}: write FIELD=V1,V2,... (e.g. mass.ixx=1,2)")
                try:
                    grid[name.strip()] = [float(v) for v in vals.split(",")]
                except ValueError:
                    raise CliError(f"--set {item!r}: the values must be numbers") from None
            cases = sw.grid_cases(args.file[0], grid, vehicle=args.vehicle, controller=policy)
        else:
            cases = sw.dataset_cases(args.file, controller=policy)
        omega = None
        if args.points is not None:
            omega = tuple(np.logspace(np.log10(args.wmin), np.log10(args.wmax), args.points))
        options = sw.SweepOptions(omega=omega)
        output_folder(Path(args.results).resolve().parent, "--results")
        done = sw.check_results(args.results, cases, options)
    except sw.SweepError as exc:
        raise CliError(str(exc)) from exc
    if done:
        print(f"resuming: {done} of {len(cases)} cases already in {args.results}", flush=True)
    with contextlib.ExitStack() as stack:
        client = None
        if args.scheduler or args.workers:
            try:
                from dask.distributed import Client, LocalCluster
            except ImportError:
                raise CliError(
                    '--scheduler/--workers need dask: python -m pip install "dask[distributed]"'
                ) from None
            if args.workers:
                cluster = stack.enter_context(
                    LocalCluster(
                        n_workers=args.workers,
                        threads_per_worker=1,
                        host="127.0.0.1",
                        dashboard_address=None,
                    )
                )
                client = stack.enter_context(Client(cluster))
            else:
                try:
                    client = stack.enter_context(Client(args.scheduler, timeout="10s"))
                except OSError as exc:
                    raise CliError(f"--scheduler {args.scheduler}: unreachable ({exc})") from exc
        df = sw.run_sweep(
            cases,
            args.results,
            options=options,
            client=client,
            progress=not args.no_progress,
            runner=sw.run_case,
        )
    cols = [c for c in df.columns if c not in ("case", "vehicle", "worst_part", "error")]
    print(df[cols].to_string(float_format=lambda x: f"{x:.4g}"))
    for _, row in df[df["error"] != ""].iterrows():
        print(f"  error in {row['case']}: {row['error']}")
    print(f"results folder: {args.results} ({len(df)} cases)")
    return 0


def _mu_png(a):
    from ifl_nb.plots import plot_robustness

    return plot_robustness(a)


def _loop_figures(a) -> dict:
    """Nichols chart and margins of each loop-at-a-time open loop (printed too)."""
    import numpy as np

    from ifl_nb.analysis import margins
    from ifl_nb.plots import plot_nichols

    figs = {}
    ctrl = a.controller
    w = np.logspace(-3, 3, 6000)
    for loop in getattr(ctrl, "loops", {}):
        L = ctrl.open_loop(a.plant.nominal, loop)
        m = margins(L, w)
        print(
            f"  {loop:5s} loop: gain margin {m.gain_margin_db:.4g} dB at "
            f"{m.gain_margin_frequency:.4g} rad/s, phase margin {m.phase_margin_deg:.4g} deg "
            f"at {m.phase_margin_frequency:.4g} rad/s"
        )
        figs[f"nichols_{loop}"] = plot_nichols(L, w, title=f"{loop} loop", label=loop)
    return figs


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ifl-nb",
        description="Flight-vehicle robustness analysis: .Inp files, vehicle models, "
        "IFL uncertainty extraction and mu-analysis.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("inspect", help="list the datasets of an .Inp file with kinds and titles")
    p.add_argument("file", help="path to the .Inp file")
    p.add_argument("-v", "--verbose", action="store_true", help="also show line spans and contents")
    p.add_argument(
        "--check",
        action="store_true",
        help="print the authoring findings instead (label name lists and signs, CMG "
        "directions, sensor nodes, magnitudes beyond 1e30); exit status 0 without "
        "findings, 1 with findings, 2 when the file does not read",
    )
    p.set_defaults(func=_cmd_inspect)

    p = sub.add_parser("model", help="build a vehicle's uncertainty model and print its pairs")
    p.add_argument("file", help="path to the .Inp file")
    p.add_argument("--vehicle", required=True, help="title of the vehicle dataset")
    p.add_argument("--uncertainties", default=None, help="title of the uncertainty dataset")
    p.add_argument("--method", choices=("one-sided", "central"), default="one-sided")
    p.add_argument("--check", action="store_true", help="also print the +/-1 check table")
    p.set_defaults(func=_cmd_model)

    p = sub.add_parser("batch", help="run a batch dataset: systems file and m-files")
    p.add_argument("file", help="path to the .Inp file")
    p.add_argument("--title", default=None, help="batch title (default: the first batch)")
    p.add_argument("--out", default=None, help="output directory (default: the file's)")
    p.set_defaults(func=_cmd_batch)

    p = sub.add_parser(
        "demo",
        help="robustness analysis end to end (default: the lifting body): verdict, mu, margins",
    )
    p.add_argument("file", nargs="?", default=None, help="an .Inp file (default: the lifting body)")
    p.add_argument("--vehicle", default=None, help="title of the vehicle dataset")
    p.add_argument("--out", default="ifl_nb_demo", help="folder for the PNG plots")
    p.add_argument(
        "--points",
        type=int,
        default=None,
        help="mu frequencies, log-spaced 1e-3 to 1e2 rad/s (default: the example's grid)",
    )
    p.set_defaults(func=_cmd_demo)

    p = sub.add_parser(
        "sweep",
        help="robustness over many cases: every vehicle dataset of the files, or a grid of "
        "field values (--set); results in a folder of Parquet parts that resumes",
    )
    p.add_argument("file", nargs="+", help=".Inp file(s)")
    p.add_argument(
        "--results",
        required=True,
        help="results folder, one Parquet part per case (resumed if it exists)",
    )
    p.add_argument("--vehicle", default=None, help="vehicle dataset swept with --set")
    p.add_argument(
        "--set",
        action="append",
        metavar="FIELD=V1,V2,...",
        help="values of a field path (mass.ixx, cmgs[0].delta0, uncertainty.scale); "
        "repeat for a grid",
    )
    p.add_argument(
        "--keep-controller",
        action="store_true",
        help="design the controller once on the file's nominal model (default: per case)",
    )
    p.add_argument("--points", type=int, default=None, help="mu frequencies (default: example's)")
    p.add_argument("--wmin", type=float, default=1e-2, help="lowest mu frequency, rad/s")
    p.add_argument("--wmax", type=float, default=1e2, help="highest mu frequency, rad/s")
    p.add_argument("--scheduler", default=None, help="address of a Dask scheduler to run on")
    p.add_argument("--workers", type=int, default=None, help="start a local Dask cluster of N")
    p.add_argument(
        "--no-progress", action="store_true", help="no progress bar (it counts cases on stderr)"
    )
    p.set_defaults(func=_cmd_sweep)

    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "func"):
        parser.print_help()
        return 0
    from ifl_nb.inp import InpError

    try:
        return int(args.func(args) or 0)
    except (CliError, InpError) as exc:
        print(f"ifl-nb: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a file or folder the command was pointed at
        where = f" {exc.filename}" if exc.filename else ""
        print(f"ifl-nb: error:{where}: {exc.strerror or exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
