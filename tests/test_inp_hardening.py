"""Issue #19 items 1, 6 and 9: extreme values, count-line errors, authoring traps."""

from __future__ import annotations

import copy
import dataclasses
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from ifl_nb.cli import main
from ifl_nb.ifl import IFLError, uncertainty_model
from ifl_nb.inp import InpError, parse_inp, read_inp
from ifl_nb.inp.errors import InpWarning
from ifl_nb.vehicle import VehicleModelError, linear_vehicle

DATA = Path(__file__).resolve().parent.parent / "data"
FILES = ("FlexSc_4CMG.Inp", "Lifting_Body.Inp", "Satellite_RW.Inp", "Shuttle_Stg2.Inp")
SHUTTLE = "Space Shuttle Second Stage at T=123 sec (With Uncertain Param)"
LB = "Lifting-Body at Mach 0.8, Alpha 20, Qbar 400, h=3000 (ft)"


def text_of(name: str) -> str:
    return (DATA / name).read_text(encoding="latin-1")


def set_line(text: str, no: int, new: str) -> str:
    lines = text.split("\n")
    lines[no - 1] = new
    return "\n".join(lines)


def edit_count(text: str, no: int, delta: int) -> str:
    """Change the count on line ``no`` (a 'Number of ...' line) by ``delta``."""
    line = text.split("\n")[no - 1]
    head, _, tail = line.rpartition(":")
    m = re.search(r"\d+", tail)
    assert m is not None and head.lower().startswith("number of"), line
    new = tail[: m.start()] + str(int(m.group()) + delta) + tail[m.end() :]
    return set_line(text, no, f"{head}:{new}")


def parse_quiet(text: str, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InpWarning)
        return parse_inp(text, **kw)


# -- item 1: extreme values ---------------------------------------------------------------


@pytest.fixture(scope="module")
def shuttle():
    return read_inp(DATA / "Shuttle_Stg2.Inp")


@pytest.mark.parametrize(
    ("field", "value", "words"),
    [
        ("velocity", 1e300, "trajectory.velocity = 1e+300 is beyond"),
        ("velocity", 1e-320, "trajectory.velocity = 9.99989e-321 must be positive"),
        ("velocity", 1e-300, "trajectory.velocity = 1e-300 must be positive"),
        ("qbar", 1e300, "trajectory.qbar = 1e+300 is beyond"),
    ],
)
def test_extreme_trajectory_values_are_vehicle_model_errors(field, value, words):
    inp = read_inp(DATA / "Lifting_Body.Inp")
    v = copy.deepcopy(inp.vehicle(LB))
    setattr(v.trajectory, field, value)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # no silent NaN/inf
        with pytest.raises(VehicleModelError, match=re.escape(words)) as ei:
            linear_vehicle(v)
    assert LB in str(ei.value)


@pytest.mark.parametrize(
    ("field", "value", "words"),
    [
        ("generalized_mass", 1e-320, "modes[1].generalized_mass = 9.99989e-321 must be positive"),
        ("frequency", 1e300, "modes[1].frequency = 1e+300 is beyond"),
    ],
)
def test_extreme_modal_values_are_vehicle_model_errors(shuttle, field, value, words):
    v = shuttle.vehicle(SHUTTLE)
    m = copy.deepcopy(shuttle.modes(v.modal_title))
    setattr(m.modes[0], field, value)
    with pytest.raises(VehicleModelError, match=re.escape(words)) as ei:
        linear_vehicle(v, modes=m)
    assert m.title in str(ei.value)


@pytest.mark.parametrize(
    ("value", "words"), [(float("nan"), "= nan is not a finite number"), (1e300, "is beyond")]
)
def test_a_bad_mode_shape_number_is_named_by_its_path(shuttle, value, words):
    """The mode shapes are checked by a fast vectorised pass; a bad number still gets the
    message naming its mode, node group, row and component."""
    v = shuttle.vehicle(SHUTTLE)
    m = copy.deepcopy(shuttle.modes(v.modal_title))
    group, rows = next((g, r) for g, r in m.modes[2].nodes.items() if r)
    row = rows[-1]
    rows[-1] = dataclasses.replace(row, sigma=(row.sigma[0], value, row.sigma[2]))
    path = f"modes[3].nodes.{group}[{len(rows)}].sigma[1]"
    with pytest.raises(VehicleModelError, match=re.escape(path) + ".*" + re.escape(words)):
        linear_vehicle(v, modes=m)


def test_a_non_finite_model_is_refused_naming_the_extreme_fields(monkeypatch):
    """The safety net after assembly: a non-finite entry names the matrix entry and the
    dataset's extreme fields."""
    import ifl_nb.vehicle.model as model

    inp = read_inp(DATA / "Lifting_Body.Inp")
    v = inp.vehicle(LB)
    real = model.solve_descriptor

    def overflowing(req, n):
        a, b = real(req, n)
        a = a.copy()
        a[0, 0] = np.inf
        return a, b

    monkeypatch.setattr(model, "solve_descriptor", overflowing)
    with pytest.raises(VehicleModelError, match=r"non-finite entry A\[0, 0\] = inf.*spans"):
        linear_vehicle(v)


@pytest.mark.parametrize(("where", "name"), [("aero", "aero.cm_alfa"), ("flex", "flex[1].freq")])
def test_extreme_variations_are_ifl_errors_naming_the_parameter(shuttle, where, name):
    v = shuttle.vehicle(SHUTTLE)
    u = copy.deepcopy(shuttle.uncertainties(v.uncertainty_title))
    if where == "aero":
        u.aero.cm_alfa = 1e300
    else:
        u.flex[0].freq = 1e300
    with pytest.raises(IFLError, match=re.escape(f"parameter {name!r}")):
        uncertainty_model(shuttle, SHUTTLE, u)


def test_svd_failure_is_an_ifl_error(monkeypatch):
    import ifl_nb.ifl as ifl

    def no_svd(*a, **k):
        raise np.linalg.LinAlgError("SVD did not converge")

    monkeypatch.setattr(ifl.np.linalg, "svd", no_svd)
    with pytest.raises(
        IFLError, match=r"parameter '.*' \(nominal .*\): the SVD of its plant change fails"
    ):
        uncertainty_model(DATA / "Lifting_Body.Inp", LB + " with 35 Uncertainties")


@pytest.mark.parametrize(
    ("old", "new", "words"),
    [
        (" : 550.0 32.17 0.20896E+08", " : -550.0 32.17 0.20896E+08", "mass >= 0"),
        (" : 0.8 700.0 400.00 3000.0", " : 0.8 -700.0 400.00 3000.0", "velocity >= 0"),
    ],
)
def test_reader_refuses_negative_mass_and_velocity_at_the_line(old, new, words):
    text = text_of("Lifting_Body.Inp")
    assert old in text
    no = text[: text.index(old)].count("\n") + 1
    with pytest.raises(InpError, match=re.escape(words)) as ei:
        parse_quiet(text.replace(old, new, 1))
    assert ei.value.line == no and ei.value.dataset == LB


def test_reader_refuses_negative_mode_frequency_at_its_line():
    text = text_of("Shuttle_Stg2.Inp")
    lines = text.split("\n")
    no = next(i for i, s in enumerate(lines, 1) if re.match(r"MODE#\s*1/", s))
    head, _, vals = lines[no - 1].partition("=")
    toks = vals.split()
    bad = set_line(text, no, f"{head}= -{toks[0]} {' '.join(toks[1:])}")
    with pytest.raises(InpError, match="frequency >= 0") as ei:
        parse_quiet(bad)
    assert ei.value.line == no


def test_magnitude_beyond_1e30_is_flagged_at_its_line():
    text = text_of("Lifting_Body.Inp")
    lines = text.split("\n")
    no = next(
        i
        for i, s in enumerate(lines, 1)
        if s.startswith("Aero Moment Coeff/Derivat (1/deg), Pitch")
    )
    bad = set_line(text, no, lines[no - 1].replace("-0.0006", "-6e40"))
    with pytest.warns(InpWarning, match=rf"line {no}, .*cm_alfa = -6e\+40 is beyond 1e\+30"):
        parse_inp(bad)


# -- item 6: count lines --------------------------------------------------------------------

# (file, count line, delta): every count line of the Shuttle and CMG files, up and down
COUNT_LINES = [
    ("Shuttle_Stg2.Inp", 35, +1),
    ("Shuttle_Stg2.Inp", 35, -1),
    ("Shuttle_Stg2.Inp", 52, +1),
    ("Shuttle_Stg2.Inp", 52, -1),
    ("Shuttle_Stg2.Inp", 60, +1),
    ("Shuttle_Stg2.Inp", 60, -1),
    ("Shuttle_Stg2.Inp", 68, +1),
    ("Shuttle_Stg2.Inp", 68, -1),
    ("Shuttle_Stg2.Inp", 72, +1),
    ("Shuttle_Stg2.Inp", 136, +1),
    ("Shuttle_Stg2.Inp", 160, +1),
    ("Shuttle_Stg2.Inp", 174, -1),
    ("FlexSc_4CMG.Inp", 33, +1),
    ("FlexSc_4CMG.Inp", 33, -1),
    ("FlexSc_4CMG.Inp", 74, +1),
]


@pytest.mark.parametrize(("name", "no", "delta"), COUNT_LINES)
def test_a_changed_count_is_reported_at_the_count_line(name, no, delta):
    text = text_of(name)
    with pytest.raises(InpError) as ei:
        parse_quiet(edit_count(text, no, delta))
    assert ei.value.line == no, str(ei.value)
    assert ei.value.found is not None and ei.value.found.lower().startswith("number of")


def test_bending_modes_beyond_the_modal_dataset_names_both():
    text = edit_count(text_of("Shuttle_Stg2.Inp"), 72, +1)
    with pytest.raises(InpError) as ei:
        parse_quiet(text)
    e = ei.value
    assert (e.line, e.dataset) == (72, "Space Shuttle Second Stage at T=123 sec")
    assert "at most 20 bending modes" in str(e) and "line 194" in str(e)


def test_a_truncated_modal_dataset_is_reported_at_the_count_line():
    text = text_of("Shuttle_Stg2.Inp")
    lines = text.split("\n")
    mode20 = next(i for i, s in enumerate(lines, 1) if re.match(r"MODE#\s*20/", s))
    with pytest.raises(InpError) as ei:
        parse_quiet("\n".join(lines[: mode20 - 1]) + "\n")
    assert ei.value.line == 72 and "at most 19 bending modes" in str(ei.value)


# -- item 9: authoring traps ------------------------------------------------------------------


def findings_of(text: str) -> list[InpWarning]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        parse_inp(text, "trap.Inp")
    return [w.message for w in caught if issubclass(w.category, InpWarning)]


def _line(text: str, start: str) -> int:
    return next(i for i, s in enumerate(text.split("\n"), 1) if s.startswith(start))


def test_a_name_list_in_another_order_warns_at_its_line():
    text = text_of("Lifting_Body.Inp")
    no = _line(text, "Aero Force Coeff/Derivat (1/deg), Along Z")
    bad = text.replace(
        "{Czo,Cz_alf,Cz_q,Cz_bet,PCz/Ph,Cz_alfdot,PCz/PV}",
        "{Czo,Cz_alf,Cz_q,Cz_bet,Cz_alfdot,PCz/Ph,PCz/PV}",
        1,
    )
    (w,) = findings_of(bad)
    assert (w.path, w.line, w.dataset) == ("trap.Inp", no, LB)
    assert "cz_alfdot" in str(w) and "read by position" in str(w)
    assert f"trap.Inp, line {no}, dataset {LB!r}" in str(w)


def test_mixed_product_signs_warn_at_the_inertia_line():
    text = text_of("Lifting_Body.Inp")
    no = _line(text, "Moments and products of Inertias")
    lines = text.split("\n")
    bad = set_line(text, no, lines[no - 1].replace("Ixy, Ixz, Iyz", "Ixy, -Ixz, Iyz"))
    (w,) = findings_of(bad)
    assert w.line == no and "-Ixy, -Ixz, -Iyz" in str(w) and "read as given" in str(w)


def test_a_contradicting_gimbal_direction_warns_at_its_line():
    text = text_of("FlexSc_4CMG.Inp")
    no = _line(text, "Gimbal Direction Vector (m) : 0.0 0.927 0.3746")
    bad = set_line(text, no, "Gimbal Direction Vector (m) : 0.0 -0.927 0.3746")
    (w,) = findings_of(bad)
    assert w.line == no and "CMG 2 contradicts its beta = 68, gamma = 180" in str(w)


def test_a_sensor_node_without_a_modal_row_warns_at_its_line():
    text = text_of("Shuttle_Stg2.Inp")
    no = _line(text, "Gyro No 2 ")
    lines = text.split("\n")
    bad = set_line(text, no, lines[no - 1].replace("Node 1 :", "Node 99 :"))
    ws = findings_of(bad)
    assert [w.line for w in ws] == [no] and "Node 99" in str(ws[0])


def test_inconsistent_renumbered_sensor_nodes_warn():
    """The satellite's labels renumber the rows (Node 6 for 31001): consistent, no finding;
    a second label for the same rows is one."""
    text = text_of("Satellite_RW.Inp")
    no = _line(text, "Gyro No 3 ")
    lines = text.split("\n")
    bad = set_line(text, no, lines[no - 1].replace("Node 6 :", "Node 99 :"))
    ws = findings_of(bad)
    assert [w.line for w in ws] == [no] and "gyro 3 is at Node 99" in str(ws[0])


@pytest.mark.parametrize("name", FILES)
def test_reference_files_have_no_findings(name):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        inp = read_inp(DATA / name)
    found = [str(w.message) for w in caught if issubclass(w.category, InpWarning)]
    assert found == [] and inp.findings == []


def test_inspect_check_exit_status(tmp_path, capsys):
    assert main(["inspect", "--check", str(DATA / "Lifting_Body.Inp")]) == 0
    assert "0 findings" in capsys.readouterr().out
    text = text_of("FlexSc_4CMG.Inp")
    no = _line(text, "Gimbal Direction Vector (m) : 0.0 0.927 0.3746")
    trap = tmp_path / "trap.Inp"
    trap.write_text(set_line(text, no, "Gimbal Direction Vector (m) : 1 0 0"), encoding="latin-1")
    assert main(["inspect", "--check", str(trap)]) == 1
    out = capsys.readouterr().out
    assert out.count("warning: ") == 1 and f"line {no}," in out and "1 finding" in out
    bad = tmp_path / "bad.Inp"
    bad.write_text("not an inp file\n")
    assert main(["inspect", "--check", str(bad)]) == 2
