import os
import sys

# Non-interactive backend for the test process only (never set globally: notebooks
# must keep their inline plots).
os.environ.setdefault("MPLBACKEND", "Agg")
# One BLAS thread in every OpenBLAS this process loads later (slycot bundles its own copy,
# loaded by the test modules: threadpoolctl below cannot reach it); see "parallel runs".
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"

# ifl_nb.widgets from this tree's widgets/ even when another checkout is installed editable
sys.path.insert(0, str(ROOT / "tests"))
from treeimport import widgets_from_this_tree  # noqa: E402

widgets_from_this_tree()


@pytest.fixture
def data_dir() -> Path:
    return DATA


# ---- parallel runs (pytest-xdist) -------------------------------------------------------
# ``-n auto --dist loadgroup`` (pyproject.toml): each test file runs on one worker, so its
# module fixtures are built once; all notebook tests share one worker, so each notebook is
# executed once (tests/nbrun.py caches the executed notebooks per process).  Each worker uses
# one BLAS thread: the workers already fill the cores.  A single process (``-n 0``) uses
# one too: the μ problems are small, and on a loaded 2-core machine a second BLAS thread
# made them 5-20× slower (measured on the branch-and-bound and method-of-centers tests).
# The BLAS libraries must be loaded first: threadpoolctl limits only loaded libraries (numpy
# and scipy each bring their own OpenBLAS), and nothing had loaded them at this point.
import numpy  # noqa: E402, F401
import scipy.linalg  # noqa: E402, F401
from threadpoolctl import threadpool_limits  # noqa: E402

threadpool_limits(1)


def pytest_collection_modifyitems(config, items):
    for item in items:
        name = item.path.name
        group = "notebooks" if name.startswith("test_notebook") else name
        item.add_marker(pytest.mark.xdist_group(group))


# ---- time per group (unit, notebooks, browser), printed at the end of every run ----------
_GROUP_SECONDS: dict[str, float] = {}
_NOTEBOOK_SECONDS: dict[str, float] = {}
_REPORTED: set[str] = set()
_START: list[float] = []


def _group(report) -> str:
    if "browser" in report.keywords:
        return "browser"
    if "/test_notebook" in report.nodeid or report.nodeid.startswith("test_notebook"):
        return "notebooks"
    return "unit"


def pytest_sessionstart(session):
    _START.append(time.perf_counter())


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Carry the wall time of each notebook executed by this process on its report (a
    worker's reports reach the controlling process; its module globals do not)."""
    outcome = yield
    rep = outcome.get_result()
    try:
        from nbrun import TIMES
    except ImportError:  # pragma: no cover - tests/ not on the path
        return
    new = {k: v for k, v in TIMES.items() if k not in _REPORTED}
    if new:
        _REPORTED.update(new)
        rep.user_properties.append(("notebook_seconds", new))


def pytest_runtest_logreport(report):
    g = _group(report)
    _GROUP_SECONDS[g] = _GROUP_SECONDS.get(g, 0.0) + float(report.duration)
    for key, value in report.user_properties:
        if key == "notebook_seconds":
            _NOTEBOOK_SECONDS.update(value)


def pytest_terminal_summary(terminalreporter):
    if not _GROUP_SECONDS:
        return
    tr = terminalreporter
    tr.write_sep("-", "time per group (test durations summed over the workers)")
    for g in ("unit", "notebooks", "browser"):
        if g in _GROUP_SECONDS:
            tr.write_line(f"{g:10s} {_GROUP_SECONDS[g]:8.1f} s")
    for name, sec in sorted(_NOTEBOOK_SECONDS.items()):
        tr.write_line(f"  notebook {name}: {sec:.1f} s")
    if _NOTEBOOK_SECONDS:
        tr.write_line(f"  notebooks in all: {sum(_NOTEBOOK_SECONDS.values()):.1f} s")
    if _START:
        tr.write_line(f"wall time of the run: {time.perf_counter() - _START[0]:.1f} s")
