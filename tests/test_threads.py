"""The public entry points run their dense linear algebra with one BLAS thread
(``ifl_nb.threads``): seen from inside a call, through the callbacks they offer.

Run in a fresh interpreter without the suite's ``OPENBLAS_NUM_THREADS=1`` (conftest), as in
a user's kernel, so that the BLAS libraries have more than one thread to give.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

SCRIPT = r"""
import json
import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits
from ifl_nb.mu import robust_stability
from ifl_nb.mu.problems import random_modal_lft
from ifl_nb.examples import data_path
from ifl_nb.examples import lifting_body as lb
from ifl_nb.robustness import analyse
from ifl_nb.verdict import verdict_line

def blas():
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]

out = {"outside": blas(), "rs": [], "analyse": []}
with threadpool_limits(limits=2, user_api="blas"):
    out["before"] = blas()
    robust_stability(random_modal_lft(2, 3, seed=1), [[-1, 0]] * 2, np.logspace(-1, 2, 8),
                     refine=False, on_point=lambda w, up, lo: out["rs"].append(blas()))
    out["after"] = blas()
    a = analyse(data_path(lb.DATA_FILE), lb.UNCERTAIN_TITLE, complex_mu=False, certify=False,
                mu_options={"refine": False}, omega=np.logspace(-1, 1.5, 6),
                progress=lambda f, msg: out["analyse"].append(blas()))
print(json.dumps(out))
"""


def test_entry_points_run_with_one_blas_thread_and_restore_the_callers():
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    env.pop("MPLBACKEND", None)
    res = subprocess.run(
        [sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, timeout=300
    )
    assert res.returncode == 0, res.stderr[-2000:]
    out = json.loads(res.stdout.strip().splitlines()[-1])
    if max(out["before"], default=1) < 2:
        pytest.skip(f"the BLAS libraries give one thread only here: {out['before']}")
    assert out["rs"] and all(max(t) == 1 for t in out["rs"])
    assert out["analyse"] and all(max(t) == 1 for t in out["analyse"])
    assert out["after"] == out["before"]  # the caller's setting is back
