"""Benchmark: the uncertainty dialog in a real browser (issue 18's closing note).

JupyterLab on localhost (``tests/browserlab.py``) and Debian's chromium driven by
Playwright.  For each reference file in data/ a notebook whose cell opens the dialog on the
file's uncertain vehicle and its set; the times printed are

* ``lab``      -- from the request to the notebook page with its kernel idle,
* ``fields``   -- from running the cell to the dialog's fields on screen,
* ``first mu`` -- from the click on Run to the first live μ chart on screen,
* ``verdict``  -- from the click on Run to the verdict line on screen.

Run:  python bench/bench_browser.py [--files Lifting_Body FlexSc_4CMG ...]

Needs /usr/bin/chromium and the playwright package (never ``playwright install``).  About
a minute per file plus the CMG spacecraft's Run (about a minute on a quiet 2-core machine).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "bench"))

from bench_dialog import FILES, titles  # noqa: E402
from browserlab import (  # noqa: E402
    ARGS,
    CHROMIUM,
    DIALOG,
    dialog_cell,
    jupyterlab,
    open_dialog,
    write_notebook,
)


def time_file(page, lab, stem: str, folder: Path) -> dict[str, float]:
    """Open the file's notebook, run its cell, click Run: the times of one file."""
    veh, unc = titles(stem)
    inp = folder / f"{stem}.Inp"
    shutil.copyfile(ROOT / "data" / f"{stem}.Inp", inp)
    write_notebook(folder / f"{stem}.ipynb", dialog_cell(inp, veh, unc))
    t_lab, t_fields = open_dialog(page, lab, f"{stem}.ipynb", workspace=stem)
    dlg = DIALOG
    time.sleep(3.0)  # as a user would: the dialog's preload runs meanwhile
    t_run = time.perf_counter()
    page.click(f"{dlg} .ifl-run")
    page.wait_for_selector(f"{dlg} img.ifl-plot-mu", state="visible", timeout=600_000)
    t_mu = time.perf_counter() - t_run
    page.wait_for_function(
        f"document.querySelector('{dlg} .ifl-verdict').innerText.includes('real mu in [')",
        timeout=1_800_000,
    )
    t_verdict = time.perf_counter() - t_run
    return {"lab": t_lab, "fields": t_fields, "first mu": t_mu, "verdict": t_verdict}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--files", nargs="+", default=list(FILES), choices=FILES)
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    print(f"{'file':14s} {'lab':>6s} {'fields':>7s} {'first mu':>9s} {'verdict':>8s}")
    with tempfile.TemporaryDirectory(prefix="ifl-bench-browser-") as tmp:
        folder = Path(tmp)
        with jupyterlab(folder) as lab, sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
            try:
                for stem in args.files:
                    page = browser.new_page(viewport={"width": 1200, "height": 1000})
                    try:
                        r = time_file(page, lab, stem, folder)
                    finally:
                        page.close()
                        lab.shutdown_kernels()
                    print(
                        f"{stem:14s} {r['lab']:5.1f}s {r['fields']:6.1f}s "
                        f"{r['first mu']:8.1f}s {r['verdict']:7.1f}s",
                        flush=True,
                    )
            finally:
                browser.close()


if __name__ == "__main__":
    main()
