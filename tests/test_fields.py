"""The one field registry (ifl_nb.fields) against the datasets, the IFL labels and the dialog."""

from __future__ import annotations

import dataclasses

import pytest

from ifl_nb import editor, fields, parameters
from ifl_nb.inp import datasets as ds

GROUP_TYPES = {
    "mass": ds.MassProperties,
    "trajectory": ds.Trajectory,
    "aero": ds.AeroCoefficients,
    "surfaces": ds.ControlSurface,
    "engines": ds.Engine,
    "wheels": ds.ReactionWheel,
    "cmgs": ds.SingleGimbalCMG,
    "slosh": ds.SloshTank,
}


def _numeric(cls) -> set[str]:
    obj = cls()
    return {
        f.name
        for f in dataclasses.fields(cls)
        if isinstance(getattr(obj, f.name), int | float | tuple)
        and not isinstance(getattr(obj, f.name), bool)
    }


@pytest.mark.parametrize("group", list(GROUP_TYPES))
def test_every_numeric_dataset_field_is_registered(group):
    registered = {f.attr for f in fields.fields_of(group)}
    assert _numeric(GROUP_TYPES[group]) <= registered | {"products_negated"}
    assert len(registered) == len(fields.fields_of(group))  # no field twice


def test_parameters_and_editor_read_the_registry():
    assert parameters.MASS_LABELS == fields.ifl_labels("mass")
    assert parameters.AERO_ORDER[:3] == ("cl_beta", "cm_alfa", "cn_beta")  # the seed's order
    for tab, (group, rows) in editor._GROUPS.items():
        assert (group, rows) == fields.dialog_rows(tab)
    # every tab of the registry is a dialog tab, and has its rows in the editor
    assert list(editor._GROUPS) == [t for t in editor.TABS if t in fields.dialog_tabs()]
    assert set(fields.dialog_tabs()) == set(editor._GROUPS)
    # a vector is one registry entry, three dialog rows
    _, rows = fields.dialog_rows("Reaction Wheels")
    assert [r[0] for r in rows][:3] == ["spin_axis[0]", "spin_axis[1]", "spin_axis[2]"]


def test_paths_read_copy_and_assign():
    veh = ds.VehicleDataset(title="t", wheels=[ds.ReactionWheel(), ds.ReactionWheel()])
    path = ("wheels", 1, "spin_axis", 2)
    new = fields.with_value(veh, path, 0.5)
    assert fields.value_at(new, path) == 0.5 and fields.value_at(veh, path) == 0.0
    assert new.wheels[0] is veh.wheels[0] and new.mass is veh.mass  # only the path copied
    fields.assign(veh.wheels[1], ("spin_axis", 0), 0.25)
    assert veh.wheels[1].spin_axis[0] == 0.25 and isinstance(veh.wheels[1].spin_axis, tuple)
    fields.assign(veh.mass, ("ixx",), 12.0)
    assert veh.mass.ixx == 12.0
    with pytest.raises(KeyError, match="no field registered"):
        fields.dialog_rows("Nowhere")


def test_units_of_the_derivatives_are_the_models():
    """Each aero derivative's unit says what the model multiplies it by: per degree for a
    static derivative, per radian of the non-dimensional rate for a rate derivative (the
    rate and its c/2V or b/2V named in the unit)."""
    from ifl_nb.vehicle.layout import SURFACE_RATE_FIELDS
    from ifl_nb.vehicle.loads import AERO_DERIVATIVES, SURFACE_RATE_SCALES

    length = {"c2v": "c/2V", "b2v": "b/2V"}
    rate = {"q": "qc/2V", "p": "pb/2V", "r": "rb/2V", "alpha_dot": "alpha-dot c/2V",
            "beta_dot": "beta-dot b/2V"}  # fmt: skip
    aero = {f.attr: f for f in fields.fields_of("aero")}
    checked = 0
    for terms in AERO_DERIVATIVES:
        for name, scale, pert in terms:
            unit = aero[name].unit
            if scale == "deg":
                assert unit == "1/deg", (name, unit)
            elif scale:
                assert unit == f"1/rad of {rate[pert]}", (name, unit)
                assert unit.endswith(length[scale]), (name, unit)
                checked += 1
    assert checked == 15  # 3 per q, p, r ... : every rate and alpha/beta-dot derivative
    surf = {f.attr: f for f in fields.fields_of("surfaces")}
    for name, scale in zip(SURFACE_RATE_FIELDS, SURFACE_RATE_SCALES, strict=True):
        assert surf[name].unit == f"1/rad of delta-dot {length[scale]}", name


def test_the_pitch_and_roll_damping_terms_by_hand(data_dir):
    """The experiment behind the units (ifl_nb.fields' docstring): on the lifting body the
    model's pitch-rate damping due to Cm_q alone is qbar S c Cm_q (c/2V) / Iyy, its roll
    damping due to Cl_p alone qbar S b Cl_p (b/2V) / Ixx (the seed's numbers)."""
    from ifl_nb.inp import read_inp
    from ifl_nb.vehicle import linear_vehicle

    veh = read_inp(data_dir / "Lifting_Body.Inp").vehicle(
        "Lifting-Body at Mach 0.8, Alpha 20, Qbar 400, h=3000 (ft) with 35 Uncertainties"
    )
    a, tr, m = veh.aero, veh.trajectory, veh.mass
    assert (a.cm_q, a.cl_p, m.ixz) == (-0.5, -0.3, 0.0)

    def a_matrix(**aero):
        v = dataclasses.replace(veh, aero=dataclasses.replace(veh.aero, **aero))
        lv = linear_vehicle(v)
        return lv.A, list(lv.states)

    A, states = a_matrix()
    q, p = states.index("Pitch Rate (rad/sec)"), states.index("Roll Rate (rad/sec)")
    V, S, c, b = tr.velocity, veh.sref, veh.chord, veh.span
    mq = A[q, q] - a_matrix(cm_q=0.0)[0][q, q]
    lp = A[p, p] - a_matrix(cl_p=0.0)[0][p, p]
    assert mq == pytest.approx(tr.qbar * S * c * a.cm_q * (c / (2 * V)) / m.iyy, rel=1e-9)
    assert lp == pytest.approx(tr.qbar * S * b * a.cl_p * (b / (2 * V)) / m.ixx, rel=1e-9)
    assert mq == pytest.approx(-1.2857, abs=1e-4)  # not -3438 (per deg/sec) nor -60 (per rad/s)
