"""Notebook 03 (satellite with reaction wheels): executed top to bottom; its reported
figures are checked against values recomputed here independently of the notebook."""

from __future__ import annotations

import numpy as np
import pytest
from nbrun import errors, execute, results


@pytest.fixture(scope="module")
def nb03():
    nb = execute("03_satellite_reaction_wheels.ipynb")
    return nb, results(nb)


@pytest.mark.slow
def test_notebook_03_runs_cleanly(nb03):
    nb, res = nb03
    assert errors(nb) == []
    assert res


@pytest.mark.slow
def test_notebook_03_counts_match_the_model(nb03):
    from ifl_nb.examples import data_path
    from ifl_nb.examples import satellite_rw as sr
    from ifl_nb.inp import read_inp

    _, res = nb03
    inp = read_inp(data_path(sr.DATA_FILE))
    veh = inp.vehicle(sr.VEHICLE_TITLE)
    assert res["n_modes"] == veh.n_modes == 60
    # 10 rigid states + one speed per wheel + two states per flex mode
    assert res["n_states"] == 10 + len(veh.wheels) + 2 * veh.n_modes
    from ifl_nb.ifl import uncertainty_model

    unc = uncertainty_model(inp, sr.VEHICLE_TITLE)
    assert res["n_pairs"] == unc.n_pairs
    assert res["n_parameters"] == len(unc.parameters)


@pytest.mark.slow
def test_notebook_03_mu_bounds_and_manoeuvre(nb03):
    _, res = nb03
    assert res["mu_real_upper"] >= res["mu_real_lower"] - 1e-9
    assert res["mu_complex_upper"] >= res["mu_complex_lower"] - 1e-9
    assert res["mu_complex_upper"] >= res["mu_real_lower"] - 1e-6
    # the seed's conclusion for this example (its Figure 7.5): complex μ > 1 (too conservative)
    # while real μ < 1.  With one δ per parameter the real-μ upper bound must prove it (it
    # stalled at 1.43-1.69 before the method of centers; measured now 0.291)
    assert res["mu_complex_upper"] > 1.0
    assert res["mu_real_upper"] < 1.0
    # the 20 deg command is reached in every axis (PD: small gyroscopic offset only)
    np.testing.assert_allclose(res["final_attitude_deg"], 20.0, rtol=1e-2)
    # equal bandwidth in every axis: the rigid crossovers agree within 10 %
    wc = [res[f"crossover_{k}"] for k in ("roll", "pitch", "yaw")]
    assert max(wc) / min(wc) < 1.1
