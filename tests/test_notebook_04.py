"""Notebook 04 (four-CMG agile spacecraft): the executed notebook's results against values
computed independently here (pair counts and the seed's layout, the momentum-mode count,
nominal stability, μ bound ordering incl. repeated ≤ independent scalars, the attitude step's
final value, a margin from a dense control.frequency_response)."""

from __future__ import annotations

import warnings

import control as ct
import nbrun
import numpy as np
import pytest

from ifl_nb.examples import cmg_spacecraft as cm

NB = "04_agile_spacecraft_cmg.ipynb"


@pytest.fixture(scope="module")
def res():
    nb = nbrun.execute(NB)
    assert not nbrun.errors(nb)
    return nbrun.results(nb)


@pytest.fixture(scope="module")
def models():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return cm.load()


@pytest.mark.slow
def test_pair_counts_and_layout(res, models):
    unc = models.uncertain
    assert res["n_pairs"] == unc.n_pairs == int(unc.table["rank"].sum())
    assert res["n_inputs_uncertain"] == 5 + res["n_pairs"]  # seed: 66 = 5 + 61
    assert res["n_outputs_uncertain"] == 37 + res["n_pairs"]  # seed: 98 = 37 + 61
    assert (res["n_pairs_mass"], res["n_pairs_flex"]) == (9, 8)  # the seed's 9 and 8
    assert res["n_pairs_all_directions"] >= res["n_pairs"]


@pytest.mark.slow
def test_nominal_stability_and_momentum_modes(res, models):
    ctrl = cm.design_controller(models.nominal, models.vehicle)
    cl = ctrl.close(models.nominal)
    p = np.linalg.eigvals(np.asarray(cl.A))
    # the rank deficiency of A is the number of conserved momentum components
    A = np.asarray(cl.A)
    assert A.shape[0] - np.linalg.matrix_rank(A) == 3 == res["n_neutral_poles"]
    nn = p[np.abs(p) >= 1e-8]
    assert res["nominally_stable"] and np.max(nn.real) < 0
    assert abs(np.max(nn.real) - res["max_real_pole_nonneutral"]) < 1e-8


@pytest.mark.slow
def test_mu_bounds_are_ordered(res):
    for tag in ("real", "complex", "repeated"):
        assert res[f"mu_{tag}_upper"] >= res[f"mu_{tag}_lower"] >= 0
    assert res["mu_real_lower"] <= res["mu_complex_upper"] * (1 + 1e-6)
    # one repeated delta per parameter admits fewer perturbations than one per pair
    assert res["mu_repeated_lower"] <= res["mu_real_upper"] * (1 + 1e-6)
    assert res["mu_repeated_upper"] <= res["mu_real_upper"] * (1 + 1e-3)
    assert res["mu_repeated_bound_all_frequencies"] >= res["mu_repeated_upper"]
    assert res["mu_real_seconds"] > 0 and res["mu_repeated_seconds"] > 0


@pytest.mark.slow
def test_worst_case_pole_on_the_imaginary_axis(res):
    if res["worst_case_pole"] is None:
        pytest.skip("no destabilising Delta found")
    re, im = res["worst_case_pole"]
    w = res["mu_real_critical_frequency"]
    assert abs(re) < 1e-6 * max(1.0, w)
    assert abs(im - w) < 1e-5 * max(1.0, w)


@pytest.mark.slow
def test_step_reaches_the_command(res):
    # PI attitude law: no steady-state error to a 1 deg command
    np.testing.assert_allclose(res["step_final_deg"], 1.0, atol=0.02)


@pytest.mark.slow
def test_yaw_phase_margin_from_a_dense_response(res, models):
    ctrl = cm.design_controller(models.nominal, models.vehicle)
    L = ctrl.open_loop(models.nominal, "yaw")
    wc = res["yaw_pm_rad_s"]
    w = np.logspace(np.log10(wc) - 0.02, np.log10(wc) + 0.02, 2001)
    g = np.asarray(ct.frequency_response(L, w, squeeze=False).complex)[0, 0]
    k = int(np.argmin(np.abs(np.abs(g) - 1.0)))
    pm = np.remainder(np.degrees(np.angle(g[k])), 360.0) - 180.0
    assert abs(pm - res["yaw_pm_deg"]) < 0.2


@pytest.mark.slow
def test_real_mu_peak_not_below_a_bound_at_the_fastest_gimbal_mode(res, models):
    # independent of the notebook's grid: certified lower bound at the fastest lightly
    # damped closed-loop mode; the notebook's per-pair real μ peak must not be below it
    from ifl_nb.mu import mussv

    T11 = cm.uncertain_t11(models)
    p = np.linalg.eigvals(np.asarray(T11.A))
    p = p[(p.imag > 0) & (-p.real / np.abs(p) < 0.08)]
    wk = float(np.abs(p).max())
    m = np.asarray(ct.frequency_response(T11, [wk * 1.005], squeeze=False).complex)
    bounds, _ = mussv(np.moveaxis(m, -1, 0), models.uncertain.blk)
    lower = float(bounds[0, 1])
    assert lower > 1.0
    assert res["mu_real_upper"] >= lower * (1 - 1e-6)
