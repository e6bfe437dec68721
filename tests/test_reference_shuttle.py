"""The Shuttle second stage (seed 8.6) against the seed's terms: its pair structure, its verdict
with its structure (one independent real delta per pair: real mu "barely" below 1, complex mu
above it) and the experiment that isolates the omega = 0 divergence of the earlier
reconstruction (the roll attitude loop's stiffness against the seed's Cl_beta range).

The physics check does not use the IFL pairs or mu: the vehicle is rebuilt with Cl_beta at the
end of the seed's range and the closed loop's poles are computed directly.
"""

from __future__ import annotations

import dataclasses
import warnings

import control as ct
import numpy as np
import pytest

from ifl_nb.examples import data_path
from ifl_nb.examples import shuttle as sh
from ifl_nb.ifl import uncertainty_model
from ifl_nb.inp import read_inp
from ifl_nb.mu import mussv
from ifl_nb.parameters import perturbed, uncertain_parameters
from ifl_nb.vehicle import linear_vehicle, vehicle_ss

#: The roll attitude bandwidth of the earlier reconstructed FCS (rad/s).
OLD_ROLL_BANDWIDTH = 0.8


@pytest.fixture(scope="module")
def inp():
    return read_inp(data_path(sh.DATA_FILE))


@pytest.fixture(scope="module")
def plant(inp):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return uncertainty_model(inp, sh.UNCERTAIN_TITLE, rtol=sh.RTOL)


def _design(roll_bandwidth: float) -> sh.FCSDesign:
    d = sh.FCSDesign()
    return dataclasses.replace(d, bandwidth=(roll_bandwidth, *d.bandwidth[1:]))


def _vehicle(inp, changes: dict[str, float]) -> ct.StateSpace:
    """The nominal vehicle rebuilt with parameters moved to nominal + sign * variation."""
    veh = inp.vehicle(sh.NOMINAL_TITLE)
    modal = inp.modes(veh.modal_title)
    unc_veh = inp.vehicle(sh.UNCERTAIN_TITLE)
    specs = {
        s.key: s
        for s in uncertain_parameters(unc_veh, inp.uncertainties(unc_veh.uncertainty_title), modal)
    }
    for key, sign in changes.items():
        s = specs[key]
        veh, modal = perturbed(veh, modal, s, s.nominal + sign * s.variation)
    lv = linear_vehicle(veh, modes=modal)
    return vehicle_ss(lv)


def _slow_lateral(closed: ct.StateSpace) -> tuple[complex, list[str]]:
    """The slowest closed-loop pole and the rigid-body states its eigenvector moves most."""
    ev, vec = np.linalg.eig(np.asarray(closed.A, float))
    k = int(np.argmin(np.abs(ev)))
    names = [str(s) for s in closed.state_labels]
    rigid = [i for i, s in enumerate(names) if s.split(" (")[0] in ("Beta", "Roll Attitude")]
    return ev[k], [names[i] for i in rigid if abs(vec[i, k]) > 0]


def _mu_at_zero(plant, ctrl) -> float:
    """Certified real mu (upper bound) of the closed loop's T11 at omega = 0."""
    cu = ctrl.close(plant)
    names = plant.pair_names
    t11 = cu[names, names]
    a, b, c, d = (np.asarray(x, float) for x in (t11.A, t11.B, t11.C, t11.D))
    m0 = d - c @ np.linalg.solve(a, b)
    bnd, _ = mussv(m0, plant.blk)
    return float(bnd[0])


# ------------------------------------------------------------------------------ pairs
#: Per-parameter ranks above 1 at the default rtol, by slosh formulation (data/README.md,
#: Shuttle): "force" (the default, the seed's "pitch and lateral" slosh masses) and "total"
MULTI_RANKS = {
    "force": {"mass.xcg": 3, "slosh[0].mass": 2, "slosh[1].mass": 2},
    "total": {"mass.xcg": 3, "slosh[0].mass": 4, "slosh[1].mass": 4},
}
COMMON_RANKS = {
    **{f"engines[{k}].thrust": 2 for k in range(3)},
    **{f"slosh[{k}].x": 4 for k in range(2)},
    **{f"slosh[{k}].z": 2 for k in range(2)},
}
PAIRS = {"force": 48, "total": 52}


@pytest.fixture(scope="module")
def plant_total(inp):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return uncertainty_model(inp, sh.UNCERTAIN_TITLE, rtol=sh.RTOL, slosh_model="total")


def test_pair_structure_follows_the_seed(plant, plant_total, inp):
    """The seed: engine thrusts, slosh masses and slosh positions are above rank 1 (they
    couple pitch and lateral); trim alpha/beta are not pulled out by default.  Every other
    parameter (aero, inertias, slosh frequencies, flex) is rank 1: 23 parameters."""
    for model, p in (("force", plant), ("total", plant_total)):
        tab = p.table.set_index("parameter")
        ranks = tab["rank"].to_dict()
        multi = {k: v for k, v in ranks.items() if v > 1}
        assert multi == {**COMMON_RANKS, **MULTI_RANKS[model]}, model
        assert sum(v == 1 for v in ranks.values()) == 23
        assert not any(k.startswith("trajectory.") for k in ranks)
        assert p.n_pairs == int(tab["rank"].sum()) == PAIRS[model] == 23 + sum(multi.values())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with_trim = uncertainty_model(inp, sh.UNCERTAIN_TITLE, rtol=sh.RTOL, trim=True)
    ranks = with_trim.table.set_index("parameter")["rank"]
    assert ranks["trajectory.alpha"] + ranks["trajectory.beta"] == with_trim.n_pairs - 48


@pytest.mark.xfail(
    strict=True,
    reason="the seed's 45 pairs are not reached (48): slosh x is rank 4 (spring moment arm "
    "and tank acceleration, each in pitch and yaw) and Xcg rank 3, see data/README.md",
)
def test_pair_count_is_the_seeds(plant):
    assert plant.n_pairs == 45


def _dP(inp, key: str, slosh_model: str) -> tuple[np.ndarray, list[str], list[str]]:
    """[dA dB; dC dD] of one parameter at +1 variation, with row and column names."""
    veh = inp.vehicle(sh.UNCERTAIN_TITLE)
    modal = inp.modes(veh.modal_title)
    unc = inp.uncertainties(veh.uncertainty_title)
    spec = {s.key: s for s in uncertain_parameters(veh, unc, modal)}[key]
    lv0 = linear_vehicle(veh, modes=modal, slosh_model=slosh_model)
    v2, m2 = perturbed(veh, modal, spec, spec.nominal + spec.variation)
    lv1 = linear_vehicle(v2, modes=m2, slosh_model=slosh_model)
    p0 = np.block([[lv0.A, lv0.B], [lv0.C, lv0.D]])
    p1 = np.block([[lv1.A, lv1.B], [lv1.C, lv1.D]])
    return p1 - p0, list(lv0.states) + list(lv0.outputs), list(lv0.states) + list(lv0.inputs)


@pytest.mark.parametrize("k", [1, 2])
def test_slosh_mass_isolated(inp, k):
    """Slosh mass of tank k.  "force": the change reads only the tank's own displacement and
    rate states (its spring and damper forces and the axial-load moment): per slosh axis one
    direction above rtol (pitch z, lateral y), the damping/axial-load remainder below it.
    "total" (vehicle mass fixed, the slosh mass taken out of the rigid body): also the whole
    acceleration of the tank (the mass matrix's eta_ddot column, read by the flex and engine
    columns): two directions per axis."""
    tank = {f"Slosh Mass {k} {d}" for d in ("Z-Displacement (ft)", "Z-Rate (ft/sec)")}
    tank |= {f"Slosh Mass {k} {d}" for d in ("Y-Displacement (ft)", "Y-Rate (ft/sec)")}
    dp, _, cols = _dP(inp, f"slosh[{k - 1}].mass", "force")
    tol = 1e-12 * np.abs(dp).max()
    assert {cols[j] for j in np.flatnonzero(np.abs(dp).max(axis=0) > tol)} == tank
    s = np.linalg.svd(dp, compute_uv=False)
    assert np.sum(s > sh.RTOL * s[0]) == 2 and np.sum(s > 1e-9 * s[0]) == 4
    dt, _, cols_t = _dP(inp, f"slosh[{k - 1}].mass", "total")
    support = {cols_t[j] for j in np.flatnonzero(np.abs(dt).max(axis=0) > tol)}
    assert tank < support and any(c.startswith("Flex Mode") for c in support)
    st = np.linalg.svd(dt, compute_uv=False)
    assert np.sum(st > sh.RTOL * st[0]) == 4


# ------------------------------------------------------------------------------ omega = 0
def test_cl_beta_range_diverges_the_old_fcs_and_not_the_revised_one(inp):
    """The isolating experiment of the omega = 0 divergence, without IFL or mu.

    Cl_beta at the end of the seed's range (-0.0045125 - 0.002 per deg) rolls the vehicle
    in a sideslip; a PD roll loop holds that roll moment with a steady roll-attitude error
    of (roll acceleration)/Kp, and gravity then feeds the sideslip.  With the earlier roll
    bandwidth the slow lateral mode crosses into the right half plane; with the revised one
    it stays stable.  At the nominal Cl_beta both are stable.
    """
    nominal = _vehicle(inp, {})
    extreme = _vehicle(inp, {"aero.cl_beta": -1.0})
    old = sh.design_controller(nominal, _design(OLD_ROLL_BANDWIDTH))
    new = sh.design_controller(nominal)
    assert new.design["fcs_design"].bandwidth[0] > OLD_ROLL_BANDWIDTH
    for ctrl in (old, new):
        assert np.max(np.linalg.eigvals(np.asarray(ctrl.close(nominal).A)).real) < 0
    p_old, moved = _slow_lateral(old.close(extreme))
    assert p_old.real > 0 and abs(p_old.imag) < 1e-9 and abs(p_old) < 1e-2
    assert moved  # the diverging mode carries sideslip and roll attitude
    p_new = np.linalg.eigvals(np.asarray(new.close(extreme).A))
    assert np.max(p_new.real) < 0
    # the other end of the range is benign for both designs
    other = _vehicle(inp, {"aero.cl_beta": +1.0})
    assert np.max(np.linalg.eigvals(np.asarray(old.close(other).A)).real) < 0


def test_real_mu_at_zero_with_the_old_and_the_revised_fcs(plant, inp):
    """The same experiment through the seed's structure: real mu of T11(0) is above 1 with
    the earlier roll bandwidth, below 1 with the revised one, and without the Cl_beta
    pair the old design's value falls below 1 too (that pair carries the divergence)."""
    nominal = _vehicle(inp, {})
    old = sh.design_controller(nominal, _design(OLD_ROLL_BANDWIDTH))
    new = sh.design_controller(nominal)
    mu_old, mu_new = _mu_at_zero(plant, old), _mu_at_zero(plant, new)
    assert mu_old > 1.0 > mu_new
    k = plant.blocks["aero.cl_beta"]
    keep = [i for i in range(plant.n_pairs) if i not in k]
    cu = old.close(plant)
    names = [plant.pair_names[i] for i in keep]
    t11 = cu[names, names]
    a, b, c, d = (np.asarray(x, float) for x in (t11.A, t11.B, t11.C, t11.D))
    bnd, _ = mussv(d - c @ np.linalg.solve(a, b), plant.blk[keep])
    assert bnd[0] < 1.0


# ------------------------------------------------------------------------------ verdict
@pytest.fixture(scope="module")
def analysis():
    from ifl_nb.robustness import analyse

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # a coarser certificate (5 % above the solved points, no local peak search) keeps the
        # claim the same (the whole-axis upper bound is certified below 1) at a fifth of the
        # cost; notebook 02 and its test run the default options
        return analyse(
            data_path(sh.DATA_FILE),
            rtol=sh.RTOL,
            mu_options={"cert_tol": 0.05, "refine": False},
        )


@pytest.mark.slow
def test_verdict_real_mu_barely_below_one_complex_above(analysis):
    """The seed's Figure 6.6: real mu "barely" satisfies mu < 1; complex mu violates it."""
    assert analysis.example is sh
    (part,) = analysis.parts.values()
    r, c = part.real, part.complex
    assert analysis.verdict == "robust" and r.robustly_stable
    assert 0.85 < r.mu_lower <= r.mu_upper < 1.0
    assert c.mu_lower > 1.0
    # the destabilising delta of the lower bound, scaled to 1/mu_lower, is outside the box
    # but puts a closed-loop pole on the imaginary axis at the critical frequency
    assert r.margin_upper > 1.0
