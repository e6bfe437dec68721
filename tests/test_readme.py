"""README.md is tested: every Python block runs as written in a fresh interpreter from the
repository root, and every shell line is run here or by ``.ci/run``."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"```(\w+)\n(.*?)```", README, flags=re.S)
PYTHON = [code for lang, code in BLOCKS if lang == "python"]
SHELL = [
    line.split("  #")[0].strip()
    for lang, code in BLOCKS
    if lang == "bash"
    for line in code.splitlines()
    if line.strip() and not line.strip().startswith("#")
]
CI = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
CI_LINES = {ln.strip() for ln in CI.splitlines()}


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    return env


def test_the_readme_has_blocks():
    assert len(PYTHON) >= 6 and len(SHELL) >= 5


def _block_id(code: str) -> str:
    first = next(ln for ln in code.splitlines() if ln.strip() and not ln.startswith("import"))
    return first[:40]


@pytest.mark.parametrize("code", PYTHON[1:], ids=[_block_id(c) for c in PYTHON[1:]])
def test_python_block_runs_as_written(code):
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=ROOT,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr[-3000:]


def test_the_first_example_states_a_verdict():
    code = PYTHON[0]
    assert "analyse(" in code and len([ln for ln in code.splitlines() if ln.strip()]) <= 10
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, env=_env(), capture_output=True, text=True,
        timeout=900,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr[-3000:]
    first = out.stdout.splitlines()[0]
    assert any(v in first for v in ("ROBUST", "NOT ROBUST", "INCONCLUSIVE")), first


CI_RUN = [line for line in SHELL if line in CI_LINES]


def test_install_and_test_lines_are_what_ci_runs():
    assert 'python -m pip install -e ".[dev]"' in CI_RUN
    assert "python -m pytest -q" in CI_RUN


@pytest.mark.parametrize("line", [ln for ln in SHELL if ln not in CI_LINES])
def test_shell_line_runs_as_written(line):
    assert not line.startswith(("python -m pytest", "pip ", "python -m pip"))
    args = shlex.split(line)
    if "--results" in args:  # a sweep: start from no results (an earlier run's would be
        # resumed, or refused when the sweep definition changed since)
        shutil.rmtree(ROOT / args[args.index("--results") + 1], ignore_errors=True)
    out = subprocess.run(args, cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, (out.stdout[-2000:], out.stderr[-2000:])
