"""The dialog in a real browser: Voilà serves a notebook that opens it on a copy of
data/Satellite_RW.Inp; Playwright (Python API) drives Debian's /usr/bin/chromium.

Never runs ``playwright install``: the browser is the system's chromium (``.ci/run``
installs it with apt-get when missing).
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest
from browserlab import ARGS, CHROMIUM, stop
from browserlab import free_port as _free_port

ROOT = Path(__file__).resolve().parent.parent
DATA_FILE = ROOT / "data" / "Satellite_RW.Inp"
VEHICLE = "Flex Satellite with Reaction Wheels"
NEW_TITLE = "Browser Test Uncertainties for Satellite"
SET = "Uncertainties for the Flex Satellite with Reaction Wheels"
INERTIA = "Moments and products of Inertias Ixx, Iyy, Izz"

pytestmark = pytest.mark.browser

#: first lines of a test notebook's cell: this tree's ifl_nb.widgets (worktrees)
PREAMBLE = (
    "import sys\n"
    f"sys.path.insert(0, {str(ROOT / 'tests')!r})\n"
    "from treeimport import widgets_from_this_tree\n"
    "widgets_from_this_tree()\n"
)


def _requirements():
    if not CHROMIUM.exists():
        pytest.skip(f"{CHROMIUM} is missing (install Debian's chromium: apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("the playwright Python package is missing (pip install -e '.[dev]')")
    try:
        import voila  # noqa: F401
    except ImportError:
        pytest.skip("voila is missing (pip install -e '.[dev]')")
    return sync_playwright


def _wait_port(port: int, proc: subprocess.Popen, timeout: float = 90.0) -> None:
    """Probe the TCP port (a GET of / would start a kernel each time)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if proc.poll() is not None:
            raise RuntimeError(f"voila exited with code {proc.returncode}")
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return
        except OSError:
            time.sleep(0.25)
    raise TimeoutError(f"voila did not listen on port {port} within {timeout} s")


@contextlib.contextmanager
def _voila(folder: Path, port: int, token: str):
    """Voilà serving ``folder/dialog.ipynb`` on 127.0.0.1:``port`` (log in
    ``folder/voila.log``), stopped on exit."""
    with open(folder / "voila.log", "w") as log:
        proc = subprocess.Popen(
            [sys.executable, "-m", "voila", "dialog.ipynb", "--no-browser", f"--port={port}",
             "--Voila.ip=127.0.0.1", f"--token={token}"],
            cwd=folder, stdout=log, stderr=subprocess.STDOUT,
            env={**os.environ, "MPLBACKEND": "Agg"},
        )  # fmt: skip
        try:
            _wait_port(port, proc)
            yield proc
        finally:
            stop(proc)


def _notebook(path: Path, inp: Path, inp2: Path) -> None:
    """Two dialogs on the file (a new set, and the file's own set) and a "ping" button whose
    handler runs kernel code on demand (Voilà runs no new cells: a handler answered while a
    Run works shows the kernel executing code during the Run)."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(
            PREAMBLE + "import time\n"
            "import numpy as np\n"
            "import ipywidgets as w\n"
            "from ifl_nb.widgets import open_dialog\n"
            "t0 = time.perf_counter()\n"
            f"dlg = open_dialog({str(inp)!r}, {VEHICLE!r}, 'Create New',\n"
            "                  omega=np.logspace(-1, 1, 8))\n"
            "dlg.widget.add_class('dlg-new')\n"
            f"old = open_dialog({str(inp2)!r}, {VEHICLE!r}, {SET!r})\n"
            "old.widget.add_class('dlg-old')\n"
            "build = time.perf_counter() - t0\n"
            "ping, pong = w.Button(description='ping'), w.Label('')\n"
            "ping.add_class('ifl-ping'); pong.add_class('ifl-pong')\n"
            "calls = [0]\n"
            "def _ping(_b):\n"
            "    calls[0] += 1\n"
            "    busy = dlg.job is not None and dlg.job.running\n"
            "    pong.value = f'pong {calls[0]} ' + ('running' if busy else 'idle')\n"
            "ping.on_click(_ping)\n"
            "display(w.HBox([ping, pong]))\n"
            "display(dlg)\n"
            "display(old)"
        )
    ]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    nbformat.write(nb, path)


def _separators(line: str) -> list[str]:
    return re.split(r"[^\s,:]+", line)


def _wait_text(page, selector: str, text: str, timeout: float = 60_000) -> str:
    """Wait until the element's text includes ``text``; return that text, read in the same
    evaluation (``textContent``: JupyterLab may skip painting an off-screen cell, and a
    second read by ``innerText`` then returned '' although the text was there)."""
    return page.wait_for_function(
        f"""() => {{
          const el = document.querySelector({selector!r});
          const t = el ? el.textContent : '';
          return t.includes({text!r}) ? t : null;
        }}""",
        timeout=timeout,
    ).json_value()


def test_type_save_and_run_in_chromium(tmp_path):
    sync_playwright = _requirements()
    if not DATA_FILE.exists():
        pytest.fail(f"{DATA_FILE} is missing")
    from ifl_nb.inp import read_inp

    inp = tmp_path / "Satellite_RW.Inp"
    shutil.copyfile(DATA_FILE, inp)
    original = read_inp(inp)
    inp2 = tmp_path / "Satellite_RW_2.Inp"  # the second dialog's (Save checks its own file)
    shutil.copyfile(DATA_FILE, inp2)
    _notebook(tmp_path / "dialog.ipynb", inp, inp2)
    port, token = _free_port(), secrets.token_hex(16)
    with _voila(tmp_path, port, token):
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
            try:
                page = browser.new_page()
                # Voilà runs the notebook in its kernel before the page is served: once
                # the dialog is there the kernel is idle and waiting for widget messages
                t0 = time.perf_counter()
                page.goto(f"http://127.0.0.1:{port}/?token={token}", timeout=240_000)
                t_page = time.perf_counter()
                try:
                    page.wait_for_selector(".dlg-old .ifl-variation input", timeout=240_000)
                except Exception as exc:  # say what the page shows instead (an error?)
                    body = page.inner_text("body")[-3000:]
                    raise AssertionError(f"no dialog on the page; it shows:\n{body}") from exc
                print(
                    f"\nbrowser: two dialogs shown {time.perf_counter() - t0:.1f} s after "
                    f"the request ({time.perf_counter() - t_page:.1f} s after the page)"
                )
                new, old = ".dlg-new", ".dlg-old"
                # ---- a new set: typing, a refusal by label, Update, Save
                page.fill(f"{new} .ifl-title input", NEW_TITLE)
                page.fill(f"{new} .ifl-key-mass-ixx input", "50")
                page.fill(f"{new} .ifl-key-mass-iyy input", "abc")
                page.wait_for_selector(f"{new} .ifl-error", timeout=20_000)
                assert "not a number" in page.inner_text(f"{new} .ifl-error")
                page.fill(f"{new} .ifl-key-mass-iyy input", "30")
                page.click(f"{new} .ifl-update")
                _wait_text(page, f"{new} .ifl-status", "updated")
                page.click(f"{new} .ifl-save")
                _wait_text(page, f"{new} .ifl-status", "saved")
                status = page.inner_text(f"{new} .ifl-status")
                assert status.startswith("saved"), status
                # the file on disk: the new set is there, every other dataset unchanged
                saved = read_inp(inp)
                unc = saved.uncertainties(NEW_TITLE)
                assert (unc.mass.ixx, unc.mass.iyy) == (50.0, 30.0)
                for e in original.entries:
                    f = saved.entry(e.title, e.kind)
                    assert saved.text[f.start : f.end] == original.text[e.start : e.end]

                # ---- the file's own set: Save changes only the edited numbers
                before = inp2.read_bytes()
                page.fill(f"{old} .ifl-key-mass-ixx input", "55")
                page.fill(f"{old} .ifl-key-mass-izz input", "20")
                page.click(f"{old} .ifl-save")
                _wait_text(page, f"{old} .ifl-status", "saved '")
                after = inp2.read_bytes()
                diff = [
                    (a, b)
                    for a, b in zip(before.split(b"\n"), after.split(b"\n"), strict=True)
                    if a != b
                ]
                assert len(diff) == 1, diff  # one line: the set's inertia variations
                a, b = (x.decode() for x in diff[0])
                assert a.startswith(INERTIA) and a.endswith(": 50.0 30.0 25.0 0.0 0.0 0.0")
                assert b == a.replace(": 50.0 30.0 25.0", ": 55.0 30.0 20.0")
                assert _separators(a) == _separators(b)  # every byte between the numbers kept

                # ---- Edit Input File: the text as saved, edited, applied, saved again
                page.click(f"{old} .ifl-edit")
                area = f"{old} .ifl-dataset-text textarea"
                page.wait_for_selector(area, timeout=20_000)
                text = page.input_value(area)
                line = next(x for x in text.splitlines() if x.startswith(INERTIA))
                assert line.split(":")[-1].split()[:3] == ["55.0", "30.0", "20.0"], line
                page.fill(area, text.replace(line, line.replace("30.0", "33.0", 1)))
                page.click(f"{old} .ifl-apply")
                _wait_text(page, f"{old} .ifl-status", "applied")
                page.wait_for_function(
                    f"document.querySelector('{old} .ifl-key-mass-iyy input').value == '33.0'",
                    timeout=20_000,
                )
                # ---- Exit with unsaved edits asks first; No keeps the dialog
                page.click(f"{old} .ifl-exit")
                page.wait_for_selector(f"{old} .ifl-exit-confirm", state="visible", timeout=20_000)
                assert "unsaved edits" in page.inner_text(f"{old} .ifl-exit-confirm")
                page.click(f"{old} .ifl-exit-no")
                page.wait_for_selector(f"{old} .ifl-exit-confirm", state="hidden", timeout=20_000)
                page.click(f"{old} .ifl-save")
                _wait_text(page, f"{old} .ifl-status", "saved '")
                assert read_inp(inp2).uncertainties(SET).mass.iyy == 33.0
                page.wait_for_function(
                    f"document.querySelector('{area}').value.includes(': 55.0 33.0 20.0')",
                    timeout=20_000,
                )  # refreshed after the Save

                # ---- Run of the new set: live mu before the end, the kernel answers meanwhile
                t_run = time.perf_counter()
                page.click(f"{new} .ifl-run")
                page.wait_for_selector(f"{new} .ifl-cancel", state="visible", timeout=30_000)
                page.click(".ifl-ping")
                page.wait_for_function(
                    "document.querySelector('.ifl-pong').innerText.endsWith('running')",
                    timeout=60_000,
                )  # the button's handler ran in the kernel while the Run works
                live = page.wait_for_function(
                    f"""() => {{
                      const img = document.querySelector('{new} img.ifl-plot-mu');
                      const cancel = document.querySelector('{new} .ifl-cancel');
                      const verdict = document.querySelector('{new} .ifl-verdict').innerText;
                      if (!img || !img.offsetParent || !img.naturalWidth) return null;
                      return {{running: !!cancel.offsetParent, verdict: verdict}};
                    }}""",
                    timeout=600_000,
                ).json_value()
                t_mu = time.perf_counter() - t_run
                assert live["running"] and live["verdict"] == "", live
                page.wait_for_selector(f"{new} .ifl-output pre", timeout=600_000)
                t_verdict = time.perf_counter() - t_run
                print(f"browser Run: first mu point drawn {t_mu:.1f} s, verdict {t_verdict:.1f} s")
                verdict = page.inner_text(f"{new} .ifl-verdict")
                assert "real mu in [" in verdict and "stability margin in [" in verdict, verdict
                text = page.inner_text(f"{new} .ifl-output pre")
                # the verdict, stated as the notebooks state it
                assert "Real mu" in text and ("ROBUST" in text or "INCONCLUSIVE" in text), text
                for chart in ("mu", "nichols", "bode"):
                    assert page.locator(f"{new} .ifl-plot-{chart}").count() == 1
                # ---- Cancel: a second Run stopped, and said so
                page.click(f"{new} .ifl-run")
                page.wait_for_selector(f"{new} .ifl-cancel", state="visible", timeout=30_000)
                t_c = time.perf_counter()
                page.click(f"{new} .ifl-cancel")
                _wait_text(page, f"{new} .ifl-status", "Run cancelled")
                print(f"browser Cancel: said so {time.perf_counter() - t_c:.1f} s after the click")
                page.wait_for_function(  # no chart of the cancelled Run stays
                    f"document.querySelectorAll('{new} .ifl-plot-mu').length == 0",
                    timeout=20_000,
                )
            finally:
                browser.close()


CMG_FILE = ROOT / "data" / "FlexSc_4CMG.Inp"
CMG = "Flexible Agile Spacecraft with 4 SG-CMG (Uncertainties)"
CMG_SET = "Uncertainties for Flexible Agile Spacecraft with 4 SG-CMG"
#: Visible text elements of the dialog whose text is wider than their box (clipped).
CLIPPED_JS = """() => {
  const out = [];
  for (const el of document.querySelectorAll('.ifl-dialog *')) {
    if (!el.offsetParent) continue;
    const tab = el.classList.contains('lm-TabBar-tabLabel');
    if (el.children.length && !tab) continue;
    const t = (el.innerText || '').trim();
    if (t && el.scrollWidth > el.clientWidth + 1) out.push(t);
  }
  return out;
}"""


def test_cmg_file_opens_with_whole_labels_and_a_fixed_flex_header(tmp_path):
    """The CMG file's dialog (tabs built when first shown): the time from the page to the
    fields, no clipped label or tab title, the flex grid's header (with units) stays in
    place while its rows scroll."""
    sync_playwright = _requirements()
    inp = tmp_path / "FlexSc_4CMG.Inp"
    shutil.copyfile(CMG_FILE, inp)
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(
            PREAMBLE + "from ifl_nb.widgets import open_dialog\n"
            f"open_dialog({str(inp)!r}, {CMG!r}, {CMG_SET!r})"
        )
    ]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    nbformat.write(nb, tmp_path / "dialog.ipynb")
    port, token = _free_port(), secrets.token_hex(16)
    with _voila(tmp_path, port, token):
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
            try:
                page = browser.new_page(viewport={"width": 1000, "height": 900})
                t0 = time.perf_counter()
                page.goto(f"http://127.0.0.1:{port}/?token={token}", timeout=240_000)
                t_page = time.perf_counter()
                page.wait_for_selector(".ifl-variation input", timeout=240_000)
                t_open = time.perf_counter() - t_page
                print(
                    f"\nbrowser, CMG file: fields shown {t_open:.1f} s after the page "
                    f"({time.perf_counter() - t0:.1f} s after the request, the kernel's "
                    "start and the notebook's run included)"
                )
                assert t_open < 15.0  # the 1.5 s is measured on a quiet machine
                assert page.evaluate(CLIPPED_JS) == []
                t1 = time.perf_counter()
                page.click(".lm-TabBar-tab:has-text('Flex Modes')")
                page.wait_for_selector(".ifl-flex-grid:visible", timeout=60_000)
                print(f"browser, CMG file: Flex Modes tab built and shown in "
                      f"{time.perf_counter() - t1:.1f} s")  # fmt: skip
                head = page.inner_text(".ifl-flex-header")
                assert "Mode Frequency (rad/sec)" in head and "Frequ. Variation (rad/sec)" in head
                top = page.locator(".ifl-flex-header").bounding_box()["y"]
                page.evaluate("document.querySelector('.ifl-flex-grid').scrollTop = 600")
                page.wait_for_function(
                    "document.querySelector('.ifl-flex-grid').scrollTop > 0", timeout=10_000
                )
                assert page.locator(".ifl-flex-header").bounding_box()["y"] == top
                assert page.locator(".ifl-flex-header").is_visible()
                assert page.evaluate(CLIPPED_JS) == []
            finally:
                browser.close()


LB_FILE = ROOT / "data" / "Lifting_Body.Inp"
LB = "Lifting-Body at Mach 0.8, Alpha 20, Qbar 400, h=3000 (ft) with 35 Uncertainties"
LB_SET = "Uncertainties at Mach=0.8, Alpha=20"
#: The second cell: the kernel's clock and whether the dialog's Run is still working.
MARKER_CELL = (
    "import time\n"
    "from ifl_nb.render import renderer\n"
    "print(f'marker {time.strftime(\"%H:%M:%S\")} '\n"
    "      f'run working: {dlg.job is not None and dlg.job.running} '\n"
    "      f'(live chart helper process ready: {renderer().in_process})')"
)

#: The third cell: the live chart's helper process works in a Jupyter kernel.
HELPER_CELL = (
    "t = time.time()\n"
    "while not renderer().in_process and time.time() - t < 60:\n"
    "    time.sleep(0.1)\n"
    "print(f'helper process ready: {renderer().in_process}; '\n"
    "      f'live charts {dlg.live.drawings}, {dlg.live.process_drawings} drawn by it')"
)


def test_a_cell_executes_during_a_run_in_jupyterlab(tmp_path):
    """JupyterLab, the lifting body's dialog in the first cell: Run, then the second cell
    run while the Run works prints its marker before the verdict line appears."""
    sync_playwright = _requirements()
    from browserlab import (
        DIALOG,
        cell_output,
        dialog_cell,
        jupyterlab,
        open_dialog,
        run_cell,
        write_notebook,
    )

    inp = tmp_path / "Lifting_Body.Inp"
    shutil.copyfile(LB_FILE, inp)
    write_notebook(tmp_path / "run.ipynb", dialog_cell(inp, LB, LB_SET), MARKER_CELL, HELPER_CELL)
    with jupyterlab(tmp_path) as lab, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1200, "height": 1000})
            t_lab, t_open = open_dialog(page, lab, "run.ipynb")
            dlg = DIALOG
            t_run = time.perf_counter()
            page.click(f"{dlg} .ifl-run")
            page.wait_for_selector(f"{dlg} .ifl-cancel", state="visible", timeout=30_000)
            assert page.inner_text(f"{dlg} .ifl-verdict") == ""
            run_cell(page, 1)  # while the Run works
            seen = page.wait_for_function(
                f"""() => {{
                  const cells = document.querySelectorAll('.jp-Notebook .jp-Cell');
                  const out = cells[1].querySelector('.jp-OutputArea').innerText;
                  if (!out.includes('marker')) return null;
                  const cancel = document.querySelector('{dlg} .ifl-cancel');
                  const verdict = document.querySelector('{dlg} .ifl-verdict').innerText;
                  return {{out: out, running: !!cancel.offsetParent, verdict: verdict}};
                }}""",
                timeout=120_000,
            ).json_value()
            t_marker = time.perf_counter() - t_run
            # the cell ran in the kernel while the Run worked: it says so, and the page
            # still shows the Run going (Cancel shown, no verdict line yet)
            assert "run working: True" in seen["out"], seen
            assert seen["running"] and seen["verdict"] == "", seen
            page.wait_for_selector(f"{dlg} img.ifl-plot-mu", state="visible", timeout=300_000)
            t_mu = time.perf_counter() - t_run
            verdict = _wait_text(page, f"{dlg} .ifl-verdict", "real mu in [", timeout=600_000)
            t_verdict = time.perf_counter() - t_run
            assert "stability margin in [" in verdict, verdict
            assert "marker" in cell_output(page, 1)
            run_cell(page, 2)  # the helper process that draws the live chart started
            page.wait_for_function(
                "document.querySelectorAll('.jp-Notebook .jp-Cell')[2]"
                ".querySelector('.jp-OutputArea').innerText.includes('helper process ready')",
                timeout=120_000,
            )
            helper = cell_output(page, 2).strip()
            assert "helper process ready: True" in helper, helper
            # the aero tabs: whole labels, the rate derivatives' units as the model uses them
            for tab, unit in (
                ("Aero Moment Coeffs", "Cm_q (1/rad of qc/2V)"),
                ("Aero Force Coeffs", "Cy_r (1/rad of rb/2V)"),
                ("Control Surfaces", "Cm_delta-dot (1/rad of delta-dot c/2V)"),
            ):
                page.click(f"{dlg} .lm-TabBar-tab:has-text('{tab}')")
                page.wait_for_selector(f"{dlg} :text('{unit}')", timeout=60_000)
                assert page.evaluate(CLIPPED_JS) == [], tab
            print(
                f"\nJupyterLab, lifting body: notebook ready {t_lab:.1f} s, dialog shown "
                f"{t_open:.1f} s after running its cell; after Run: marker cell's output "
                f"{t_marker:.1f} s, first mu chart {t_mu:.1f} s, verdict {t_verdict:.1f} s"
                f"\n  the marker cell printed: {seen['out'].strip()}\n  then: {helper}"
            )
        finally:
            browser.close()
