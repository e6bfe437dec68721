"""The four-CMG agile spacecraft (seed 8.8) on the seed's terms.

Pair count, labels and order against the seed's printed list (``% Variations = 61``), the
experiments that isolate where our pairs differ from the seed's, and the verdict with the
seed's structure (one independent real delta per pair).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

from ifl_nb.examples import cmg_spacecraft as cm
from ifl_nb.examples import data_path
from ifl_nb.ifl import _matrices, uncertainty_model
from ifl_nb.inp import read_inp
from ifl_nb.parameters import perturbed, uncertain_parameters
from ifl_nb.vehicle import linear_vehicle

TITLE = cm.UNCERTAIN_TITLE


def seed_labels() -> list[str]:
    """The short labels of the seed's 61 pairs, in its order (seed lines 1605-1676)."""
    out = ["L_xx", "L_yy", "L_zz"] + ["L_xz"] * 2 + ["L_yz"] * 2 + ["L_xy"] * 2
    for k in range(1, 5):
        out += [f"Jgimbl-{k}"] + [f"Hrng-{k}"] * 2 + [f"Delta0-{k}"] * 2
        out += [f"Beta -{k}"] * 2 + [f"Gamma -{k}"] * 2 + [f"HDirect-{k}"] * 2
    return out + [f"W_flex {k}" for k in range(1, 9)]


def short(label: str) -> str:
    return label.split(":")[0].strip()


@pytest.fixture(scope="module")
def inp():
    return read_inp(data_path(cm.DATA_FILE))


@pytest.fixture(scope="module")
def plant(inp):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return uncertainty_model(inp, TITLE, **cm.IFL_OPTIONS)


@pytest.fixture(scope="module")
def changes(inp):
    """dP = [dA dB; dC dD] of every parameter, rebuilt from the vehicle model directly."""
    veh = inp.vehicle(TITLE)
    modal = inp.modes(veh.modal_title)
    specs = uncertain_parameters(veh, inp.uncertainties(veh.uncertainty_title), modal)
    lv = linear_vehicle(veh, modes=modal)
    p0 = _matrices((lv.A, lv.B, lv.C, lv.D))
    out = {}
    for s in specs:
        v2, m2 = perturbed(veh, modal, s, s.nominal + s.variation)
        l2 = linear_vehicle(v2, modes=m2)
        out[s.key] = _matrices((l2.A, l2.B, l2.C, l2.D)) - p0
    return lv, out


def test_pair_count_labels_and_order_against_the_seed(plant):
    ours = [short(x) for x in plant.pair_labels]
    seed = seed_labels()
    assert len(seed) == 61
    # the seed's list with one more pair for Beta -1 and Beta -3 (see data/README.md: the
    # gimbal's inertial coupling to the structure changes with the gimbal axis)
    expected = []
    for lab in seed:
        expected.append(lab)
        if lab in ("Beta -1", "Beta -3") and expected.count(lab) == 2:
            expected.append(lab)
    assert ours == expected
    assert plant.n_pairs == 63
    # input/output layout of the seed's sc_4cmg_flex_unc: 5 + pairs inputs, 37 + pairs outputs
    assert plant.augmented.ninputs == 5 + plant.n_pairs
    assert plant.augmented.noutputs == 37 + plant.n_pairs
    # the seed's label values where our data agree with its listing
    assert plant.pair_labels[9].startswith("Jgimbl-1: 10.000 % Variation")
    assert plant.pair_labels[-8:][0] == "W_flex 1: 0.4000 Addit. Variat."


def test_gimbal_inertia_is_one_symmetric_term(changes):
    """Jg enters the mass matrix as its kinetic energy Jg/2 (delta_dot + m.(w + sigma q_dot))^2:
    its change of the whole plant is exactly rank 1 (the seed's Jgimbl-k x 1).  With the
    vehicle's total inertia held fixed while Jg varies (the earlier model) it was rank 2,
    second singular value 3 % (CMG 1) and 46 % (CMG 2) of the first."""
    _, dps = changes
    for k in range(4):
        s = np.linalg.svd(dps[f"cmgs[{k}].jg"], compute_uv=False)
        assert s[1] < 1e-10 * s[0]


def test_momentum_read_out_and_net_momentum_are_the_extra_h0_directions(changes):
    """H0 changes the equations of motion in two directions (torque h0 o delta_dot on the
    body, gyroscopic reaction h0 (h x m).w on the gimbal) plus two tiny ones (the variation's
    own net momentum, w x dh: dh/J = 3.5e-3 rad/s); the array-momentum read-out adds one
    output-only direction.  The seed's 2 pairs are the first two."""
    lv, dps = changes
    n = lv.A.shape[0]
    mom = [n + lv.outputs.index(f"SGCIMG Array Momentum in {a}-axis (ft-lb-sec)") for a in "XYZ"]
    for k in range(4):
        dP = dps[f"cmgs[{k}].h0"]
        s_all = np.linalg.svd(dP, compute_uv=False)
        s_st = np.linalg.svd(dP[:n], compute_uv=False)
        assert np.sum(s_all > 1e-9 * s_all[0]) == 5
        assert np.sum(s_st > 1e-9 * s_st[0]) == 4
        # the 3rd and 4th state directions are below 1e-3 of the first: the default drops them
        assert s_st[1] > 1e-2 * s_st[0] and s_st[2] < 1e-3 * s_st[0]
        # without the momentum read-out rows the whole change has the state equations' rank
        rest = np.delete(dP, mom, axis=0)
        s_rest = np.linalg.svd(rest, compute_uv=False)
        assert np.sum(s_rest > 1e-9 * s_rest[0]) == 4


def test_net_momentum_term_cancels_for_opposite_cmgs(inp):
    """Isolating experiment for the w x dh term: H0 of CMG 1 and CMG 3 varied together
    (opposite momentum directions, dh = 0) changes the state equations in 4 directions (two
    per CMG); each alone in 4 (2 + the 2 of w x dh)."""
    veh = inp.vehicle(TITLE)
    modal = inp.modes(veh.modal_title)
    lv = linear_vehicle(veh, modes=modal)
    n = lv.A.shape[0]
    p0 = _matrices((lv.A, lv.B, lv.C, lv.D))

    def state_rank(cmgs):
        v2 = dataclasses.replace(veh, cmgs=cmgs)
        l2 = linear_vehicle(v2, modes=modal)
        s = np.linalg.svd((_matrices((l2.A, l2.B, l2.C, l2.D)) - p0)[:n], compute_uv=False)
        return int(np.sum(s > 1e-9 * s[0]))

    c = list(veh.cmgs)
    both = [dataclasses.replace(x, h0=x.h0 + 50.0) if i in (0, 2) else x for i, x in enumerate(c)]
    one = [dataclasses.replace(x, h0=x.h0 + 50.0) if i == 0 else x for i, x in enumerate(c)]
    assert state_rank(both) == 4
    assert state_rank(one) == 4


def test_directions_all_keeps_every_output_change(inp, plant):
    """``directions="all"`` (every output change modelled) at the same tolerance adds the
    momentum read-out pairs; ``rtol=1e-9`` keeps every numerical direction (ours)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        full = uncertainty_model(inp, TITLE, rtol=cm.RTOL, directions="all")
        every = uncertainty_model(inp, TITLE, rtol=1e-9, directions="all")
        default = uncertainty_model(inp, TITLE)  # the library's: all rows, rtol 1e-2
    assert plant.n_pairs < full.n_pairs < every.n_pairs
    assert (full.n_pairs, every.n_pairs) == (83, 123)
    # the library's default structure: one pair more than the seed's count, other
    # multiplicities (H0 x3, Beta and Gamma x1)
    assert default.n_pairs == 62
    ranks = default.table.set_index("label")["rank"]
    assert ranks["Hrng-1"] == 3 and ranks["Beta -1"] == 1 and ranks["Jgimbl-1"] == 1
    chk = plant.check().set_index("parameter")
    # the default model misses only output changes outside the state directions
    assert chk.loc["mass.ixx", "rel_err_plus"] < 1e-3
    assert chk.loc["cmgs[0].h0", "rel_err_plus"] > 0.1  # the momentum read-out


def test_grid_covers_omega_zero_side_and_the_fastest_lightly_damped_mode(plant):
    ctrl = cm.controller()
    (t11, pairs) = cm.parts(plant, ctrl)["coupled"]
    assert pairs == list(range(plant.n_pairs))
    p = np.linalg.eigvals(np.asarray(t11.A))
    assert p.real.max() < 0  # momentum poles moved to -1e-4 rad/s
    w = cm.frequencies(t11)
    wn = np.abs(p)
    z = -p.real / np.maximum(wn, 1e-12)
    light = wn[(z < 0.2) & (p.imag > 0)]
    assert w.max() >= 1.2 * light.max() and w.min() <= 0.05
    # every lightly damped mode (zeta < 0.08) is a grid point
    for f in wn[(z < 0.08) & (p.imag > 0) & (wn >= 0.05)]:
        assert np.min(np.abs(w - f)) < 1e-6 * f


def test_matches_by_content(inp):
    veh = inp.vehicle(TITLE)
    assert cm.matches(veh) and cm.matches(dataclasses.replace(veh, title="x"))
    assert not cm.matches(dataclasses.replace(veh, cmgs=veh.cmgs[:3]))


@pytest.mark.slow
def test_verdict_robust_with_the_seed_structure():
    """Figure 8.8: real mu < 1 at all frequencies.  Certified upper bound < 1 on the
    example's grid (every lightly damped closed-loop mode, omega = 0 included)."""
    from ifl_nb.robustness import analyse

    # the whole-axis certificate chooses its own frequencies: started from two points, 5 %
    # above the solved points and without the local peak search, the claim is the same
    # (μ certified below 1 for every ω) at a fourteenth of the cost of the example's default
    # (notebook 04 and its test run the default)
    a = analyse(
        data_path(cm.DATA_FILE),
        complex_mu=False,
        omega=np.array([1.0, 500.0]),
        mu_options={"cert_tol": 0.05, "refine": False},
    )
    part = a.parts["coupled"]
    assert a.n_pairs == 63 and part.nominally_stable
    assert part.real.mu_upper < 1 and a.verdict == "robust"
    assert part.real.mu_lower <= part.real.mu_upper
