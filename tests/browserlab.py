"""A JupyterLab server for browser tests and benchmarks: localhost only, a token, a free
port, a temporary root folder; stopped on exit, even when the caller fails.

Used by ``tests/test_browser.py`` (a cell executing during a Run) and
``bench/bench_browser.py`` (the dialog's timings per reference file in a real browser).
Playwright drives Debian's ``/usr/bin/chromium`` (never ``playwright install``).
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
#: the dialog's root element in a JupyterLab notebook page
DIALOG = ".jp-Notebook .ifl-dialog"
CHROMIUM = Path("/usr/bin/chromium")
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def stop(proc: subprocess.Popen) -> None:
    """End a server process: terminate, then kill if it has not exited within 20 s."""
    proc.terminate()
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=10)


def free_port() -> int:
    """A TCP port free on 127.0.0.1 now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass(frozen=True)
class Lab:
    """A running JupyterLab: its base URL, token and root folder."""

    url: str
    token: str
    root: Path

    def notebook_url(self, name: str, workspace: str | None = None) -> str:
        """The page of notebook ``name`` (relative to the root folder); in a workspace of
        its own when ``workspace`` is given (no notebook of an earlier page reopened)."""
        where = f"/lab/workspaces/{workspace}" if workspace else "/lab"
        return f"{self.url}{where}/tree/{name}?token={self.token}"

    def api(self, path: str):
        """GET ``/api/<path>`` (JSON)."""
        req = urllib.request.Request(
            f"{self.url}/api/{path}", headers={"Authorization": f"token {self.token}"}
        )
        with urllib.request.urlopen(req, timeout=10) as r:  # noqa: S310 - localhost
            return json.loads(r.read())

    def shutdown_kernels(self) -> None:
        """Shut down every running kernel."""
        for k in self.api("kernels"):
            req = urllib.request.Request(
                f"{self.url}/api/kernels/{k['id']}",
                method="DELETE",
                headers={"Authorization": f"token {self.token}"},
            )
            urllib.request.urlopen(req, timeout=30).close()  # noqa: S310 - localhost

    def kernel_states(self) -> list[str]:
        """Execution state of every running kernel ("starting", "idle", "busy")."""
        return [k.get("execution_state", "") for k in self.api("kernels")]


@contextlib.contextmanager
def jupyterlab(root: Path, timeout: float = 120.0) -> Iterator[Lab]:
    """JupyterLab on 127.0.0.1 serving ``root`` (its log in ``root/lab.log``; its config,
    runtime, settings and workspaces folders under ``root/.lab``), stopped on exit.

    The kernels import this tree's ``ifl_nb`` (``PYTHONPATH`` starts with the tree's
    root), whichever checkout is installed.
    """
    root = Path(root)
    state = root / ".lab"
    for sub in ("config", "runtime", "settings", "workspaces"):
        (state / sub).mkdir(parents=True, exist_ok=True)
    port, token = free_port(), secrets.token_hex(16)
    env = {
        **os.environ,
        "MPLBACKEND": "Agg",
        "JUPYTER_CONFIG_DIR": str(state / "config"),
        "JUPYTER_RUNTIME_DIR": str(state / "runtime"),
        "PYTHONPATH": os.pathsep.join(
            [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
        ),
    }
    cmd = [
        sys.executable, "-m", "jupyterlab", "--no-browser", f"--port={port}",
        "--ServerApp.ip=127.0.0.1", "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}",
        f"--LabApp.user_settings_dir={state / 'settings'}",
        f"--LabApp.workspaces_dir={state / 'workspaces'}",
        "--LabApp.news_url=", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        "--ServerApp.terminals_enabled=False",
    ]  # fmt: skip
    if hasattr(os, "geteuid") and os.geteuid() == 0:  # CI containers run as root
        cmd.append("--allow-root")
    with open(root / "lab.log", "w") as log:
        proc = subprocess.Popen(cmd, cwd=root, stdout=log, stderr=subprocess.STDOUT, env=env)
        try:
            lab = Lab(f"http://127.0.0.1:{port}", token, root)
            t0 = time.monotonic()
            while True:
                if proc.poll() is not None:
                    raise RuntimeError(
                        f"jupyterlab exited with code {proc.returncode}:\n"
                        + (root / "lab.log").read_text()[-2000:]
                    )
                try:
                    lab.api("status")
                    break
                except OSError:
                    if time.monotonic() - t0 > timeout:
                        raise TimeoutError(f"no answer from jupyterlab in {timeout} s") from None
                    time.sleep(0.25)
            yield lab
        finally:
            stop(proc)


def write_notebook(path: Path, *cells: str) -> Path:
    """A notebook of code cells (python3 kernel) at ``path``."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(c) for c in cells]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    nbformat.write(nb, path)
    return path


def dialog_cell(inp: Path, vehicle: str, unc: str) -> str:
    """A cell that shows the dialog on ``inp`` (this tree's widgets) as ``dlg``."""
    return (
        "import sys\n"
        f"sys.path.insert(0, {str(ROOT / 'tests')!r})\n"
        "from treeimport import widgets_from_this_tree\n"
        "widgets_from_this_tree()  # this tree's ifl_nb.widgets (worktrees)\n"
        "from ifl_nb.widgets import open_dialog\n"
        f"dlg = open_dialog({str(inp)!r}, {vehicle!r}, {unc!r})\n"
        "display(dlg)"
    )


def wait_kernel_idle(page, lab: Lab, timeout: float = 120.0) -> None:
    """Wait until the notebook page is connected to an idle kernel (JupyterLab's toolbar
    says so and the server agrees): cells typed before that may be dropped."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        try:
            states = lab.kernel_states()
        except OSError:
            states = []
        shown = page.evaluate(
            "() => { const e = document.querySelector('.jp-Notebook-ExecutionIndicator');"
            " return e ? e.getAttribute('data-status') : null; }"
        )
        if states and all(s == "idle" for s in states) and shown == "idle":
            return
        time.sleep(0.25)
    raise TimeoutError(f"the notebook's kernel was not idle within {timeout} s")


def run_cell(page, index: int) -> None:
    """Run cell ``index`` (0-based) as a user does: select it, press Shift+Enter."""
    cell = page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook .jp-Cell").nth(index)
    cell.locator(".jp-InputPrompt").click()
    page.keyboard.press("Shift+Enter")


def cell_output(page, index: int) -> str:
    """The text of cell ``index``'s outputs."""
    cell = page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook .jp-Cell").nth(index)
    return cell.locator(".jp-OutputArea").inner_text()


def open_dialog(page, lab: Lab, name: str, workspace: str | None = None) -> tuple[float, float]:
    """Open notebook ``name`` and run its first cell (the dialog); returns the seconds until
    the notebook is ready (kernel idle) and from running the cell until the fields show."""
    t0 = time.perf_counter()
    page.goto(lab.notebook_url(name, workspace=workspace), timeout=120_000)
    page.wait_for_selector(".jp-Notebook .jp-Cell .jp-InputPrompt", timeout=120_000)
    wait_kernel_idle(page, lab)
    t_lab = time.perf_counter() - t0
    t1 = time.perf_counter()
    run_cell(page, 0)
    page.wait_for_selector(f"{DIALOG} .ifl-variation input", timeout=120_000)
    return t_lab, time.perf_counter() - t1
