"""Benchmark: the uncertainty dialog's Run, driven headless as a user would (issue 18, item 4).

For each reference file in data/ it opens the dialog on the file's uncertain vehicle and
its set (`ifl_nb.widgets.open_dialog`, the example's own μ grid), clicks Run and waits,
printing

* ``open``      -- building the dialog's widgets (Python side),
* ``first mu``  -- from the click to the first μ frequency solved (given to the live chart),
* ``drawn``     -- from the click to the first live μ chart on screen (its Image widget),
* ``verdict``   -- from the click to the verdict line on screen (the dialog's verdict
  widget set; the final charts are drawn after it),
* ``done``      -- from the click to the Run's end (final charts shown), with the number of
  live μ charts drawn meanwhile and the time spent drawing them,

and, as the peer measured in the same run, ``analyse`` -- the same analysis called
directly (`ifl_nb.robustness.analyse`, as the notebooks do), without the dialog.  The
issue's targets: first μ points within 5 s of Run for every file; the verdict within 15 s
for the lifting body, Shuttle and satellite, 60 s for the CMG spacecraft.

Run:  python bench/bench_dialog.py [--files Lifting_Body Shuttle_Stg2 ...] [--no-peer]
      [--live process thread off] [--repeat N]

``--live`` compares where the live μ chart is drawn (the helper process, the drawing thread,
or only once); run it as a user's kernel runs (without ``OPENBLAS_NUM_THREADS``) and with
``OPENBLAS_NUM_THREADS=1``: on a busy 2-core machine the default BLAS threads made the
direct ``analyse`` 5-15x slower (the dialog's Run limits itself to one).

The whole set takes many minutes (the CMG spacecraft alone ~10 min on a loaded 2-core
machine); pass ``--files`` to time some.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FILES = ("Lifting_Body", "Shuttle_Stg2", "Satellite_RW", "FlexSc_4CMG")


def _dialog_module():
    """``ifl_nb.widgets`` of this tree (an editable install of another checkout would
    otherwise provide it)."""
    sys.path.insert(0, str(ROOT / "tests"))
    from treeimport import widgets_from_this_tree

    widgets_from_this_tree()
    import ifl_nb.widgets

    return ifl_nb.widgets


def titles(stem: str) -> tuple[str, str]:
    """(vehicle title, uncertainty title) of the file's uncertain vehicle."""
    from ifl_nb.inp import read_inp

    inp = read_inp(ROOT / "data" / f"{stem}.Inp")
    for t in inp.titles("vehicle"):
        unc = inp.vehicle(t).uncertainty_title
        if unc:
            return t, unc
    raise LookupError(f"{stem}: no vehicle references an uncertainty set")


def time_dialog(stem: str, timeout: float = 3600.0) -> dict[str, float | str]:
    """Open, Run, wait: the times of one file."""
    widgets = _dialog_module()
    veh, unc = titles(stem)
    t0 = time.perf_counter()
    d = widgets.open_dialog(ROOT / "data" / f"{stem}.Inp", veh, unc)
    t_open = time.perf_counter() - t0
    first = threading.Event()
    t_first: list[float] = []
    t_click = time.perf_counter()
    d.buttons["run"].click()
    live = d.live

    t_chart: list[float] = []
    t_line: list[float] = []

    def watch() -> None:
        while not d.job.done.is_set() or not t_line:
            if live.n_points and not t_first:
                t_first.append(time.perf_counter() - t_click)
            if d.charts["mu"].value and not t_chart:
                t_chart.append(time.perf_counter() - t_click)
            if d.verdict.value and not t_line:  # the verdict line is on screen
                t_line.append(time.perf_counter() - t_click)
            if t_first and t_chart and t_line:
                break
            if d.job.done.is_set() and not d.verdict.value:
                break  # failed or cancelled: no verdict line
            time.sleep(0.02)
        first.set()

    threading.Thread(target=watch, daemon=True).start()
    if not d.job.join(timeout):
        d.on_cancel()
        nan = float("nan")
        return {"open": t_open, "first mu": nan, "chart": nan, "verdict": nan, "done": nan,
                "v": "timeout", "live": ""}  # fmt: skip
    t_done = time.perf_counter() - t_click
    first.wait(1.0)
    run = d.last_run
    return {
        "open": t_open,
        "first mu": t_first[0] if t_first else float("nan"),
        "chart": t_chart[0] if t_chart else float("nan"),
        "verdict": t_line[0] if t_line else float("nan"),
        "done": t_done,
        "v": run.verdict if run.ok else f"failed: {run.message[:60]}",
        "live": f"{live.drawings} live charts ({live.process_drawings} in the helper "
        f"process), {live.draw_seconds:.1f} s drawing",
    }


@contextlib.contextmanager
def live_mode(mode: str):
    """The live μ chart drawn in the helper process ("process", the dialog's way), in the
    drawing thread ("thread": as without a helper process) or only once ("off")."""
    from ifl_nb.render import Renderer

    figures = _dialog_module().figures
    live_chart, helper = figures.LiveMuChart, figures.renderer
    gaps = live_chart.GAP, live_chart.GAP_PROCESS
    if mode == "thread":
        none = Renderer()
        none.shutdown()
        figures.renderer = lambda: none
    elif mode == "off":
        live_chart.GAP = live_chart.GAP_PROCESS = 1e9
    try:
        yield
    finally:
        live_chart.GAP, live_chart.GAP_PROCESS = gaps
        figures.renderer = helper


def time_analyse(stem: str) -> float:
    """The peer: `analyse` on the same file and set, called directly."""
    from ifl_nb.robustness import analyse

    veh, unc = titles(stem)
    t0 = time.perf_counter()
    analyse(ROOT / "data" / f"{stem}.Inp", veh, unc)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--files", nargs="+", default=list(FILES), choices=FILES)
    ap.add_argument("--no-peer", action="store_true", help="skip the direct analyse() timing")
    ap.add_argument(
        "--live",
        choices=("process", "thread", "off"),
        nargs="+",
        default=["process"],
        help="where the live mu chart is drawn: the helper process (the dialog's way), the "
        "drawing thread (no helper process), or once only (off); several: each in turn",
    )
    ap.add_argument("--repeat", type=int, default=1, help="rounds over the files and --live")
    args = ap.parse_args()
    # the imports and the first controller design are paid once, before the first timing
    _dialog_module()
    import ifl_nb.robustness  # noqa: F401

    print(
        f"{'file':14s} {'open':>7s} {'first mu':>9s} {'drawn':>7s} {'verdict':>8s} "
        f"{'done':>7s} {'analyse':>8s}  verdict"
    )
    for _ in range(args.repeat):
        for stem in args.files:
            for live in args.live:
                with live_mode(live):
                    r = time_dialog(stem)
                peer = float("nan") if args.no_peer else time_analyse(stem)
                name = stem if args.live == ["process"] else f"{stem[:6]}/{live}"
                print(
                    f"{name:14s} {r['open']:6.2f}s {r['first mu']:8.1f}s {r['chart']:6.1f}s "
                    f"{r['verdict']:7.1f}s {r['done']:6.1f}s "
                    f"{peer:7.1f}s  {r['v']} ({r['live']})",
                    flush=True,
                )


if __name__ == "__main__":
    main()
