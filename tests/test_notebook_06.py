"""Notebook 06 (the CMG spacecraft over its gimbal configurations): executed top to bottom;
its reported worst configuration is checked against the momentum Jacobian recomputed here,
and the notebook stays the coarse look CI can afford (its time is printed by
conftest.py with the other notebooks'; speed is not asserted by a unit test)."""

from __future__ import annotations

import numpy as np
import pytest
from nbrun import cells_without_images, errors, execute, results

NAME = "06_cmg_configurations.ipynb"


@pytest.fixture(scope="module")
def nb06():
    nb = execute(NAME)
    return nb, results(nb)


def _sigma_min(d1: float, d3: float) -> float:
    """Smallest singular value of the CMG momentum Jacobian with CMG 1 and 3 at d1, d3 deg."""
    from ifl_nb.examples import data_path
    from ifl_nb.inp import read_inp

    inp = read_inp(data_path("FlexSc_4CMG.Inp"))
    veh = next(inp.vehicle(t) for t in inp.titles("vehicle") if inp.vehicle(t).uncertainty_title)
    cols = []
    for i, c in enumerate(veh.cmgs):
        d = np.radians({0: d1, 2: d3}.get(i, c.delta0))
        m, r = np.asarray(c.gimbal_axis), np.asarray(c.momentum_ref)
        cols.append(c.h0 * (-np.sin(d) * r + np.cos(d) * np.cross(m, r)))
    return float(np.linalg.svd(np.array(cols).T, compute_uv=False)[-1])


@pytest.mark.slow
def test_notebook_06_runs_cleanly_and_shows_every_chart(nb06):
    nb, res = nb06
    assert errors(nb) == [] and res["errors"] == 0
    assert cells_without_images(nb) == []
    assert res["cases"] == 4


@pytest.mark.slow
def test_notebook_06_worst_configuration_is_the_one_nearest_a_singularity(nb06):
    _, res = nb06
    grid = [(0.0, 0.0), (0.0, 60.0), (60.0, 0.0), (60.0, 60.0)]
    sig = {g: _sigma_min(*g) for g in grid}
    nearest = min(sig, key=sig.get)
    assert res["worst_case"].endswith(
        f"cmgs[0].delta0={nearest[0]:g}, cmgs[2].delta0={nearest[1]:g}"
    )
    assert res["worst_verdict"] == "nominally unstable" and res["worst_margin_lower"] == 0.0
    assert res["corr_margin_sigma_min"] > 0.9
