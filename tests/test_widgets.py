"""The dialog view (`ifl_nb.widgets`), headless: widgets driven through ``.value`` and
``Button.click()``; the model and the file on disk are checked."""

from __future__ import annotations

import shutil

import ipywidgets as w
import pytest
from ifl_nb.widgets import UncertaintyDialog
from ifl_nb.widgets.dialog import NOMINAL_BACKGROUND
from test_editor import satellite, shuttle

from ifl_nb.editor import NO_CONTROLLER, TABS, UncertaintyEditor


def _texts(widget) -> list[w.Text]:
    """All Text widgets under ``widget`` (depth first)."""
    out = []
    stack = [widget]
    while stack:
        x = stack.pop()
        if isinstance(x, w.Text):
            out.append(x)
        stack.extend(getattr(x, "children", ()))
    return out


@pytest.fixture
def dialog():
    v, m = satellite(n_modes=60)
    return UncertaintyDialog(UncertaintyEditor.from_datasets(v, m))


def test_layout(dialog):
    assert [dialog.tab.get_title(i) for i in range(len(TABS))] == list(TABS)
    assert set(dialog.buttons) == {"update", "save", "run", "edit", "exit"}
    assert [b.description for b in dialog.buttons.values()] == [
        "Update Data", "Save in File", "Run", "Edit Input File", "Exit",
    ]  # fmt: skip
    checks = {k: c.value for k, c in dialog.checks.items()}
    assert checks["wheels"] and checks["bending_modes"] and not checks["surfaces"]
    assert all(c.disabled for c in dialog.checks.values())
    # an absent component's tab only says so
    panel = dialog.tab.children[TABS.index("Control Surfaces")]
    assert panel.children[0].value == "<b>This vehicle has no control surfaces</b>"
    assert _texts(panel) == []


def test_nominal_read_only_and_light_blue(dialog):
    row = dialog.rows["mass.ixx"]
    assert row.nominal.disabled and row.nominal.value == "1045.3"
    assert row.nominal.style.background == NOMINAL_BACKGROUND
    assert "ifl-nominal" in row.nominal._dom_classes
    assert not row.variation.disabled and row.variation.style.background == "white"
    assert "Ixx" in row.label.value and "slug-ft^2" in row.label.value


def test_flex_grid_has_every_mode(dialog):
    panel = dialog.tab.children[TABS.index("Flex Modes")]
    assert panel.children == ()  # built when first shown
    assert "flex[1].freq" not in dialog.rows
    dialog.tab.selected_index = TABS.index("Flex Modes")
    assert panel.children[0].value == "<b>This Vehicle has 60 Flexible Modes</b>"
    header, grid = panel.children[1].children[1:]
    assert "ifl-flex-grid" in grid._dom_classes
    assert len(grid.children) == 5 * 60  # 60 rows, 5 columns
    assert grid.layout.overflow == "auto"
    # the header stays above the scrolled rows, with the units, in the same columns
    assert "ifl-flex-header" in header._dom_classes and header.layout.overflow is None
    assert [h.value for h in header.children] == [
        "<b>Mode Num</b>", "<b>Mode Frequency (rad/sec)</b>", "<b>Frequ. Variation (rad/sec)</b>",
        "<b>Mode Damping (-)</b>", "<b>Damp. Variation (-)</b>",
    ]  # fmt: skip
    assert header.layout.grid_template_columns == grid.layout.grid_template_columns
    editable = [t for t in _texts(grid) if not t.disabled]
    assert len(editable) == 120
    assert dialog.rows["flex[60].freq"].nominal.disabled


def test_typing_validates_and_update_commits(dialog):
    ed = dialog.editor
    dialog.rows["mass.iyy"].variation.value = "30"
    assert ed.pending == {"mass.iyy": 30.0} and ed.committed("mass.iyy") == 0.0
    dialog.rows["mass.izz"].variation.value = "2x"
    assert "not a number" in dialog.rows["mass.izz"].message.value
    dialog.rows["mass.izz"].variation.value = "25"
    assert dialog.rows["mass.izz"].message.value == ""
    dialog.rows["flex[1].zeta"].variation.value = "0.01"
    assert "exceeds the nominal damping" in dialog.rows["flex[1].zeta"].message.value
    dialog.title.value = "New Uncertainties for Satellite"
    dialog.buttons["update"].click()
    assert ed.committed("mass.iyy") == 30.0 and ed.committed("mass.izz") == 25.0
    assert ed.dataset.title == "New Uncertainties for Satellite"
    assert "updated 3 value(s)" in dialog.status.value


def test_values_survive_switching_tabs(dialog):
    dialog.rows["wheels[0].speed_rpm"].variation.value = "10"
    dialog.tab.selected_index = TABS.index("Flex Modes")
    dialog.tab.selected_index = TABS.index("Reaction Wheels")
    assert dialog.rows["wheels[0].speed_rpm"].variation.value == "10"
    assert dialog.editor.variation("wheels[0].speed_rpm") == 10.0


def test_next_and_previous_item():
    ed = UncertaintyEditor.from_datasets(shuttle())
    d = UncertaintyDialog(ed)
    d.tab.selected_index = TABS.index("Fuel Slosh")
    panel = d.tab.children[TABS.index("Fuel Slosh")]
    nav, holder = panel.children[1], panel.children[2]
    prev_b, next_b = nav.children
    assert next_b.description == "Next Slosh"
    assert "No: 1" in holder.children[0].children[0].value
    next_b.click()
    assert "Slosh Mode No: 2 (LOX)" in holder.children[0].children[0].value
    d.rows["slosh[1].freq_z"].variation.value = "0.05"
    next_b.click()  # wraps around to tank 1
    assert "No: 1" in holder.children[0].children[0].value
    prev_b.click()
    assert d.rows["slosh[1].freq_z"].variation.value == "0.05"
    d.buttons["update"].click()
    assert ed.dataset.slosh[1].freq_z == 0.05 and ed.dataset.slosh[0].freq_z == 0.0


def test_model_changes_show_in_the_fields(dialog):
    dialog.editor.set_variation("mass.ixx", "7")
    assert dialog.rows["mass.ixx"].variation.value == "7.0"
    dialog.rows["mass.ixx"].variation.value = "7."  # typing: the text is left as typed
    assert dialog.rows["mass.ixx"].variation.value == "7."
    dialog.editor.set_variation("flex[2].zeta", "0.001")
    assert dialog.rows["flex[2].zeta"].variation.value == "0.001"


def test_discard_refreshes_the_fields(dialog):
    dialog.rows["mass.ixx"].variation.value = "5"
    dialog.editor.discard()
    dialog.refresh()
    assert dialog.rows["mass.ixx"].variation.value == "0.0"


def test_comments_tab(dialog):
    dialog.comments.value = "New set\nfor the test"
    dialog.buttons["update"].click()
    assert dialog.editor.dataset.comments == ["! New set", "! for the test"]


def test_run_without_controller():
    v, m = satellite(n_modes=60)
    v.wheels = v.wheels[:2]  # a two-wheel satellite: no reference example matches it
    dialog = UncertaintyDialog(UncertaintyEditor.from_datasets(v, m))
    seen = []
    dialog.progress.observe(lambda ch: seen.append(ch["new"]), names="value")
    dialog.buttons["run"].click()
    assert dialog.job.join(120)
    assert seen and seen[-1] == 1.0  # the progress bar moved
    assert NO_CONTROLLER in dialog.status.value
    assert NO_CONTROLLER in dialog.output.children[0].value
    assert dialog.progress.layout.display == "none"
    assert not dialog.buttons["run"].disabled


def test_save_without_file_reports(dialog):
    dialog.title.value = "T"
    dialog.buttons["save"].click()
    assert "no input file" in dialog.status.value


def test_exit_closes(dialog):
    dialog.buttons["exit"].click()
    assert dialog.closed and dialog.widget.layout.display == "none"
    assert dialog.widget.comm is None


# ----------------------------------------------------------------------- the picker
LB_NOM = "Lifting-Body at Mach 0.8, Alpha 20, Qbar 400, h=3000 (ft)"
LB_UNC = LB_NOM + " with 35 Uncertainties"
LB_SET = "Uncertainties at Mach=0.8, Alpha=20"


@pytest.fixture
def lb_file_copy(tmp_path, data_dir):
    src = data_dir / "Lifting_Body.Inp"
    if not src.exists():
        pytest.fail(f"{src} is missing")
    path = tmp_path / "Lifting_Body.Inp"
    shutil.copyfile(src, path)
    return path


def test_picker_lists_titles_and_opens_the_referenced_set(lb_file_copy):
    from ifl_nb.widgets import DialogLauncher, open_dialog

    launcher = open_dialog(lb_file_copy)
    assert isinstance(launcher, DialogLauncher) and launcher.dialog is None
    assert list(launcher.vehicle.options) == [LB_NOM, LB_UNC]
    assert list(launcher.uncertainties.options) == [LB_SET]
    launcher.vehicle.value = LB_UNC
    assert launcher.uncertainties.value == LB_SET  # the set the vehicle references
    launcher.open_b.click()
    d = launcher.dialog
    assert d is not None and launcher.widget.children == (d.widget,)
    assert d.title.value == LB_SET and d.editor.existing
    assert d.rows["mass.iyy"].variation.value == "1000.0"  # seed 8.2: Iyy variation 1000
    assert d.rows["surfaces[0].cm_del"].variation.value == "-0.0002"
    assert d.rows["mass.iyy"].nominal.value == "30000"  # seed: Iyy = 30000


def test_picker_create_new_asks_first(lb_file_copy):
    from ifl_nb.widgets import open_dialog

    launcher = open_dialog(lb_file_copy, LB_NOM)
    assert launcher.vehicle.value == LB_NOM
    launcher.new_b.click()
    assert launcher.dialog is None and "Create a new" in launcher.confirm.value
    assert launcher.yes_b.layout.display is None
    launcher.yes_b.click()
    d = launcher.dialog
    assert d.title.value == "" and not d.editor.existing
    assert d.editor.nonzero() == {}
    d.tab.selected_index = 4
    assert "This Vehicle has 4 Control Surfaces" in d.tab.children[4].children[0].value


def test_picker_confirms_when_the_file_has_no_set(tmp_path, lb_file_copy):
    from ifl_nb.widgets import open_dialog

    from ifl_nb.inp import read_inp

    inp = read_inp(lb_file_copy)
    e = inp.entry(LB_NOM, "vehicle")
    only = tmp_path / "Only_Vehicle.Inp"
    only.write_text(inp.text[e.start : e.end], encoding=inp.encoding)
    launcher = open_dialog(only)
    assert list(launcher.uncertainties.options) == [] and launcher.open_b.disabled
    assert "has no uncertainties data set" in launcher.confirm.value
    launcher.yes_b.click()
    assert launcher.dialog is not None and launcher.dialog.editor.vehicle.title == LB_NOM


def test_picker_reports_a_bad_file(tmp_path):
    from ifl_nb.widgets import open_dialog

    bad = tmp_path / "Bad.Inp"
    bad.write_text("FLIGHT VEHICLE INPUT DATA\nX\nVehicle Mass (slug) : abc\n")
    launcher = open_dialog(bad)
    assert "Bad.Inp" in launcher.message.value and launcher.dialog is None
    missing = open_dialog(tmp_path / "Nope.Inp")
    assert "Nope.Inp" in missing.message.value


def test_open_dialog_with_both_titles(lb_file_copy):
    from ifl_nb.widgets import CREATE_NEW, UncertaintyDialog, open_dialog

    d = open_dialog(lb_file_copy, LB_UNC, LB_SET)
    assert isinstance(d, UncertaintyDialog) and d.editor.existing
    assert "application/vnd.jupyter.widget-view+json" in d._repr_mimebundle_()
    new = open_dialog(lb_file_copy, LB_NOM, CREATE_NEW)
    assert not new.editor.existing


# ----------------------------------------------------------------------- Save, Edit
SAT = "Flex Satellite with Reaction Wheels"


def test_save_button_writes_the_file(tmp_path, data_dir):
    from ifl_nb.widgets import CREATE_NEW, open_dialog

    from ifl_nb.inp import parse_inp, read_inp

    path = tmp_path / "Satellite_RW.Inp"
    shutil.copyfile(data_dir / "Satellite_RW.Inp", path)
    before = read_inp(path)
    d = open_dialog(path, SAT, CREATE_NEW)
    d.title.value = "Widget Set"
    d.rows["mass.izz"].variation.value = "25"
    next_rw = d.nav["Reaction Wheels"][1]
    assert next_rw.description == "Next RW"
    for i in range(3):
        assert d.item["Reaction Wheels"] == i
        d.rows[f"wheels[{i}].speed_rpm"].variation.value = "10"
        next_rw.click()
    d.rows["flex[50].freq"].variation.value = "25"
    d.rows["flex[50].zeta"].variation.value = "0.001"
    d.buttons["update"].click()
    d.buttons["save"].click()
    assert d.last_save.ok and "saved 'Widget Set'" in d.status.value
    after = read_inp(path)
    unc = after.uncertainties("Widget Set")
    assert unc.mass.izz == 25.0 and [wh.speed_rpm for wh in unc.wheels] == [10.0] * 3
    assert [(f.mode, f.freq, f.zeta) for f in unc.flex] == [(50, 25.0, 0.001)]
    for e in before.entries:
        f = after.entry(e.title, e.kind)
        assert after.text[f.start : f.end] == before.text[e.start : e.end]
    # Edit Input File shows the dataset as written
    d.buttons["edit"].click()
    assert d.text.layout.display is None
    assert parse_inp(d.text.value, validate=False).uncertainties("Widget Set") == unc


def test_save_button_reports_a_refusal(tmp_path, data_dir):
    from ifl_nb.widgets import CREATE_NEW, open_dialog

    path = tmp_path / "Satellite_RW.Inp"
    shutil.copyfile(data_dir / "Satellite_RW.Inp", path)
    original = path.read_bytes()
    d = open_dialog(path, SAT, CREATE_NEW)
    d.rows["mass.izz"].variation.value = "25"
    d.buttons["save"].click()
    assert not d.last_save.ok and "enter a title" in d.status.value
    d.title.value = "New Uncertainties for Satellite"
    d.buttons["save"].click()
    assert "already has an uncertainty set" in d.status.value
    assert path.read_bytes() == original


def test_picker_process_file_switches_files(lb_file_copy, tmp_path, data_dir):
    from ifl_nb.widgets import open_dialog

    launcher = open_dialog(lb_file_copy)
    sat = tmp_path / "Satellite_RW.Inp"
    shutil.copyfile(data_dir / "Satellite_RW.Inp", sat)
    launcher.file.value = str(sat)
    launcher.load_b.click()
    assert list(launcher.vehicle.options) == [SAT]
    assert (
        launcher.uncertainties.value == "Uncertainties for the Flex Satellite with Reaction Wheels"
    )
    assert "New Uncertainties for Satellite" in launcher.uncertainties.options
    launcher.uncertainties.value = "New Uncertainties for Satellite"
    launcher.open_b.click()
    assert launcher.dialog.editor.variation("flex[50].freq") == 25.0  # completed value


def test_rate_derivatives_show_their_units(lb_file_copy):
    """The aero tabs as the user reads them: static derivatives per degree, rate
    derivatives per radian of the non-dimensional rate (ifl_nb.fields' docstring)."""
    from ifl_nb.widgets import open_dialog

    d = open_dialog(lb_file_copy, LB_UNC, LB_SET)
    shown = {
        "aero.cm_q": "Cm_q (1/rad of qc/2V)",
        "aero.cz_q": "Cz_q (1/rad of qc/2V)",
        "aero.cl_p": "Cl_p (1/rad of pb/2V)",
        "aero.cn_p": "Cn_p (1/rad of pb/2V)",
        "aero.cn_r": "Cn_r (1/rad of rb/2V)",
        "aero.cy_r": "Cy_r (1/rad of rb/2V)",
        "aero.cm_alfdot": "Cm_alpha-dot (1/rad of alpha-dot c/2V)",
        "aero.cl_betdot": "Cl_beta-dot (1/rad of beta-dot b/2V)",
        "aero.cm_alfa": "Cm_alpha (1/deg)",
        "aero.cy_bet": "Cy_beta (1/deg)",
        "surfaces[0].cm_del": "Cm_delta (1/deg)",
        "surfaces[0].cm_deldot": "Cm_delta-dot (1/rad of delta-dot c/2V)",
        "surfaces[0].cl_deldot": "Cl_delta-dot (1/rad of delta-dot b/2V)",
    }
    for key, label in shown.items():
        assert d.rows[key].label.value == label, key
    assert d.rows["aero.cm_q"].nominal.value == "-0.5"  # the seed's Cm_q, as read
