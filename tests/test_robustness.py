"""The one path from a data file to a verdict (ifl_nb.robustness.analyse)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ifl_nb.examples import data_path, example_modules
from ifl_nb.inp import read_inp
from ifl_nb.robustness import analyse, find_example, verdict_of

LB = "Lifting-Body at Mach 0.8, Alpha 20, Qbar 400, h=3000 (ft) with 35 Uncertainties"
FILES = {
    "ifl_nb.examples.lifting_body": "Lifting_Body.Inp",
    "ifl_nb.examples.shuttle": "Shuttle_Stg2.Inp",
    "ifl_nb.examples.satellite_rw": "Satellite_RW.Inp",
    "ifl_nb.examples.cmg_spacecraft": "FlexSc_4CMG.Inp",
}


@pytest.fixture(scope="module")
def lb_small():
    # a short grid: the point is the plumbing, the reference tests check the verdicts
    return analyse(data_path("Lifting_Body.Inp"), LB, omega=np.logspace(-2, 1, 6))


@pytest.mark.parametrize("module", list(FILES))
def test_every_reference_vehicle_finds_its_example_by_content(module):
    inp = read_inp(data_path(FILES[module]))
    for title in inp.titles("vehicle"):
        veh = inp.vehicle(title)
        assert find_example(veh).__name__ == module
        # a renamed copy still finds it: the title plays no part
        renamed = dataclasses.replace(veh, title="my own copy")
        assert find_example(renamed).__name__ == module


def test_every_example_module_has_the_hooks():
    for mod in example_modules():
        assert callable(mod.matches) and callable(mod.controller)


def test_analyse_states_a_verdict_consistent_with_the_bounds(lb_small):
    a = lb_small
    assert a.example.__name__ == "ifl_nb.examples.lifting_body"
    assert a.n_pairs == a.plant.n_pairs > 0
    for part in a.parts.values():
        r = part.real
        assert r.mu_upper >= r.mu_lower - 1e-9
        assert part.verdict == verdict_of(r.robustly_stable)
        assert (r.mu_upper < 1) == (part.verdict == "robust")
        text = part.statement()
        assert part.verdict.upper() in text and f"{r.mu_upper:.4g}" in text
        # complex deltas contain the real ones
        assert part.complex.mu_upper >= r.mu_lower - 1e-6
        assert set(part.pairs) <= set(range(a.n_pairs))
        assert part.pair_labels == [a.plant.pair_labels[k] for k in part.pairs]
    assert a.verdict in a.statement().lower()
    tab = a.summary()
    assert list(tab.index) == list(a.parts)
    assert tab["verdict"].tolist() == [p.verdict for p in a.parts.values()]


def test_the_worst_part_decides(lb_small):
    a = dataclasses.replace(lb_small, parts=dict(lb_small.parts))
    part = next(iter(a.parts.values()))
    bad = dataclasses.replace(part, real=dataclasses.replace(part.real, robustly_stable=False))
    a.parts["bad"] = bad
    assert a.verdict == "not robust" and a.robust is False
    unknown = dataclasses.replace(part, real=dataclasses.replace(part.real, robustly_stable=None))
    b = dataclasses.replace(lb_small, parts={"x": part, "y": unknown})
    assert b.verdict == ("inconclusive" if part.verdict == "robust" else part.verdict)


def test_progress_runs_from_zero_to_one():
    seen = []
    analyse(
        data_path("Lifting_Body.Inp"),
        LB,
        omega=np.array([0.1, 1.0]),
        complex_mu=False,
        progress=lambda f, msg: seen.append((f, msg)),
    )
    fr = [f for f, _ in seen]
    assert fr[0] == 0.0 and fr[-1] == 1.0 and fr == sorted(fr)


def test_no_example_and_no_controller_says_how_to_supply_one():
    inp = read_inp(data_path("Lifting_Body.Inp"))
    veh = inp.vehicle(LB)
    odd = dataclasses.replace(veh, surfaces=veh.surfaces[:3])
    assert find_example(odd) is None
    with pytest.raises(LookupError, match="controller="):
        analyse(odd, uncertainties=inp.uncertainties(veh.uncertainty_title))


def test_a_file_with_several_vehicles_needs_the_title():
    with pytest.raises(ValueError, match="name the vehicle dataset"):
        analyse(data_path("FlexSc_4CMG.Inp"), uncertainties="nothing")


def test_plot_robustness_draws_one_axes_per_part(lb_small):
    from ifl_nb.plots import plot_robustness

    fig = plot_robustness(lb_small)
    assert len(fig.axes) == len(lb_small.parts)
    for ax, part in zip(fig.axes, lb_small.parts.values(), strict=True):
        assert part.verdict in ax.get_title()


def test_the_peak_label_is_the_printed_peak_omega_zero_included(lb_small):
    from ifl_nb.plots import plot_mu

    part = next(iter(lb_small.parts.values()))
    r = part.real
    fig = plot_mu({"real Δ": r})
    texts = [t.get_text() for t in fig.axes[0].texts]
    peak = float(np.max(r.bounds[:, 0]))  # the pointwise peak (omega = 0 included)
    assert any(f"peak {peak:.4g} at" in t for t in texts), texts
    if r.axis_certified:  # the certified whole-axis bound is stated beside it
        assert any(f"certified μ ≤ {r.mu_upper:.4g} for every ω" in t for t in texts), texts
    if r.peak_frequency == 0:  # the lifting body's peak sits at omega = 0
        assert any(t.splitlines()[0].endswith("at ω = 0") for t in texts), texts
