"""The state is what the screen shows (headless): Update refusals by label, Edit Input File
(refreshed after Save, validated on Apply), Exit's question, the picker's failed load, and
the plausibility warnings beside the fields."""

from __future__ import annotations

import shutil

import pytest
from ifl_nb.widgets import UncertaintyDialog, open_dialog
from test_editor import satellite

from ifl_nb.editor import TABS, UncertaintyEditor
from ifl_nb.inp import parse_inp, read_inp

SAT = "Flex Satellite with Reaction Wheels"
SAT_SET = "Uncertainties for the Flex Satellite with Reaction Wheels"
CMG = "Flexible Agile Spacecraft with 4 SG-CMG (Uncertainties)"
CMG_SET = "Uncertainties for Flexible Agile Spacecraft with 4 SG-CMG"


@pytest.fixture
def dialog():
    v, m = satellite(n_modes=20)
    return UncertaintyDialog(UncertaintyEditor.from_datasets(v, m))


@pytest.fixture
def sat_path(tmp_path, data_dir):
    path = tmp_path / "Satellite_RW.Inp"
    shutil.copyfile(data_dir / "Satellite_RW.Inp", path)
    return path


def test_update_refuses_an_invalid_field_and_names_it_by_its_label(dialog):
    ed, row = dialog.editor, dialog.rows["mass.ixx"]
    row.variation.value = " 12 "
    row.variation.value = "abc"
    dialog.buttons["update"].click()
    assert ed.committed("mass.ixx") == 0.0  # 12 is not on the screen: not committed
    assert dialog.status_text.startswith("not updated")
    assert "Ixx (slug-ft^2) holds 'abc'" in dialog.status_text
    assert "mass.ixx" not in dialog.status_text and "b00020" in dialog.status.value
    # another valid field is not committed either while one is invalid
    dialog.rows["mass.iyy"].variation.value = "30"
    dialog.buttons["update"].click()
    assert ed.committed("mass.iyy") == 0.0 and "not updated" in dialog.status_text
    row.variation.value = "13"
    dialog.buttons["update"].click()
    assert ed.committed("mass.ixx") == 13.0 and ed.committed("mass.iyy") == 30.0
    assert dialog.status_text == "updated 2 value(s)"


def test_edit_input_file_refreshes_after_save_and_applies_typed_text(sat_path, data_dir):
    d = open_dialog(sat_path, SAT, SAT_SET)
    d.buttons["edit"].click()
    assert d.text.layout.display is None and not d.text.disabled
    assert parse_inp(d.text.value, validate=False).uncertainties(SAT_SET) == d.editor.dataset
    d.rows["mass.izz"].variation.value = "77.5"
    d.buttons["save"].click()
    assert d.last_save.ok, d.last_save.message
    shown = parse_inp(d.text.value, validate=False).uncertainties(SAT_SET)
    assert shown.mass.izz == 77.5 and shown == read_inp(sat_path).uncertainties(SAT_SET)
    # edit the text itself: Apply validates it and the fields show it
    d.text.value = d.text.value.replace("77.5", "88.25", 1)
    d.apply.click()
    assert "applied" in d.status_text and d.editor.committed("mass.izz") == 88.25
    assert d.rows["mass.izz"].variation.value == "88.25"
    assert d.editor.unsaved
    # a text that is not a dataset, or a set that does not fit this vehicle, is refused
    d.text.value = "nonsense 1 2 3"
    d.apply.click()
    assert d.status_text.startswith("not applied") and d.editor.committed("mass.izz") == 88.25
    lb = read_inp(data_dir / "Lifting_Body.Inp")
    e = lb.entry("Uncertainties at Mach=0.8, Alpha=20", "uncertainty")
    d.text.value = lb.text[e.start : e.end]
    d.apply.click()
    assert d.status_text.startswith("not applied: expected") and "control surfaces" in (
        d.status_text.lower()
    )
    assert d.editor.committed("mass.izz") == 88.25


def test_exit_with_unsaved_edits_asks_first(sat_path):
    d = open_dialog(sat_path, SAT, SAT_SET)
    assert not d.editor.unsaved
    d.rows["mass.izz"].variation.value = "12"
    d.buttons["exit"].click()
    assert not d.closed and d.exit_confirm.layout.display is None
    assert "unsaved edits" in d.status_text
    d.exit_no.click()
    assert not d.closed and d.exit_confirm.layout.display == "none"
    d.buttons["update"].click()  # updated but not saved: still unsaved
    d.buttons["exit"].click()
    assert not d.closed and d.exit_confirm.layout.display is None
    d.exit_yes.click()
    assert d.closed and d.widget.layout.display == "none"
    # after Save, Exit closes at once
    d2 = open_dialog(sat_path, SAT, SAT_SET)
    d2.rows["mass.izz"].variation.value = "14"
    d2.buttons["save"].click()
    assert d2.last_save.ok and not d2.editor.unsaved
    d2.buttons["exit"].click()
    assert d2.closed


def test_a_failed_picker_load_clears_the_lists(sat_path, tmp_path):
    launcher = open_dialog(sat_path)
    assert list(launcher.vehicle.options) == [SAT] and launcher.uncertainties.options
    launcher.file.value = str(tmp_path / "missing.Inp")
    launcher.load_b.click()
    assert list(launcher.vehicle.options) == [] and list(launcher.uncertainties.options) == []
    assert launcher.open_b.disabled and launcher.new_b.disabled
    assert "could not read" in launcher.message.value and "missing.Inp" in launcher.message.value
    assert launcher.open_selected() is None and launcher.dialog is None
    launcher.file.value = str(sat_path)
    launcher.load_b.click()
    assert list(launcher.vehicle.options) == [SAT] and not launcher.open_b.disabled


def test_plausibility_warnings_beside_the_fields(dialog, data_dir):
    ed = dialog.editor
    f1 = ed.nominal("flex[1].freq")
    row = dialog.rows["flex[1].freq"]
    row.variation.value = str(f1 * 1.5)
    assert "would go below zero" in row.message.value and "ifl-warning" in row.message.value
    assert ed.pending["flex[1].freq"] == f1 * 1.5  # a warning, not a refusal
    row.variation.value = str(f1 * 0.5)
    assert row.message.value == ""
    # a wheel inertia variation larger than its nominal: the mass/inertia check
    inertia = ed.nominal("wheels[0].inertia")
    dialog.rows["wheels[0].inertia"].variation.value = str(2 * inertia)
    assert "not positive" in dialog.rows["wheels[0].inertia"].message.value
    # CMG momentum H0 and a slosh frequency (the CMG file and the Shuttle)
    cmg = UncertaintyEditor(data_dir / "FlexSc_4CMG.Inp", CMG, CMG_SET)
    h0 = cmg.nominal("cmgs[0].h0")
    r = cmg.set_variation("cmgs[0].h0", str(h0 + 800))
    assert r.ok and "exceeds the nominal momentum" in r.message
    assert not cmg.set_variation("cmgs[0].h0", str(h0 / 2)).warnings
    from test_editor import shuttle

    sh = UncertaintyEditor.from_datasets(shuttle())
    fz = sh.nominal("slosh[0].freq_z")
    assert "would go below zero" in sh.set_variation("slosh[0].freq_z", str(fz + 1)).message
    assert not sh.set_variation("slosh[0].freq_z", str(fz / 2)).warnings


def _widget_count(widget) -> int:
    seen, stack = set(), [widget]
    while stack:
        x = stack.pop()
        if id(x) in seen:
            continue
        seen.add(id(x))
        stack.extend(getattr(x, "children", ()))
    return len(seen)


def test_tabs_are_built_when_first_shown_and_nothing_is_lost(tmp_path, data_dir):
    """The CMG file opens with only the first tab's widgets; an edit made in a tab never
    opened (from the model) is committed and saved; a Save with no edit changes nothing;
    a tab opened later shows the model's values."""
    import time

    path = tmp_path / "FlexSc_4CMG.Inp"
    shutil.copyfile(data_dir / "FlexSc_4CMG.Inp", path)
    before = path.read_bytes()
    ed = UncertaintyEditor(path, CMG, CMG_SET)
    t0 = time.perf_counter()
    d = UncertaintyDialog(ed)
    seconds = time.perf_counter() - t0
    assert "Mass Properties" in d.built and "Single Gimbal CMGs" not in d.built
    assert "Flex Modes" not in d.built and "cmgs[0].h0" not in d.rows
    assert _widget_count(d.widget) < 600, _widget_count(d.widget)  # 3,100 when all built
    assert seconds < 5.0
    # Save with nothing edited: the file is not changed
    d.buttons["save"].click()
    assert path.read_bytes() == before
    # an edit in never-opened tabs (the model's, e.g. from code or Edit Input File)
    ed.set_variation("cmgs[2].h0", "40")
    ed.set_variation("flex[4].freq", "0.5")
    assert "Single Gimbal CMGs" not in d.built and "Flex Modes" not in d.built
    d.buttons["update"].click()
    assert d.status_text == "updated 2 value(s)"
    d.buttons["save"].click()
    assert d.status_text.startswith("saved"), d.status_text
    saved = read_inp(path).uncertainties(CMG_SET)
    assert saved.cmgs[2].h0 == 40.0 and saved.cmgs[0].h0 == 50.0
    assert {f.mode: f.freq for f in saved.flex}[4] == 0.5
    changed = [
        (a, b)
        for a, b in zip(before.decode().splitlines(), path.read_text().splitlines(), strict=True)
        if a != b
    ]
    assert len(changed) == 2, changed  # the CMG 3 line and the flex frequencies line
    # opened later, the tabs show the saved values; the third CMG is built when shown
    d.tab.selected_index = TABS.index("Single Gimbal CMGs")
    assert "cmgs[2].h0" not in d.rows
    nxt = d.nav["Single Gimbal CMGs"][1]
    nxt.click()
    nxt.click()
    assert d.rows["cmgs[2].h0"].variation.value == "40.0"
    d.tab.selected_index = TABS.index("Flex Modes")
    assert d.rows["flex[4].freq"].variation.value == "0.5"
    assert d.rows["flex[1].freq"].variation.value == "0.4"
