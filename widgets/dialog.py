"""The "Flight Vehicle Parameter Uncertainties" dialog as ipywidgets (seed 8.4, 8.6-8.7).

The view only: every rule (validation, pending/committed values, saving, running) lives
in `ifl_nb.editor.UncertaintyEditor`; the widgets call its methods and show its answers.
"""

from __future__ import annotations

import html
import re
import threading
from collections.abc import Callable
from pathlib import Path

import ipywidgets as w
from ifl_nb.widgets.figures import LiveMuChart
from ifl_nb.widgets.worker import BackgroundRun, RunState
from ipywidgets.widgets.widget_string import HTMLStyle, LabelStyle, TextStyle

from ifl_nb.editor import TABS, ModelFiles, RunResult, UncertaintyEditor, ValidationResult
from ifl_nb.fields import dialog_rows, dialog_tabs
from ifl_nb.render import renderer

#: Background of the read-only nominal fields (the seed's "light blue").
NOMINAL_BACKGROUND = "#d6ecff"
#: Columns of the flex-mode grid and of its fixed header (the same, so they line up).
FLEX_COLUMNS = "100px 215px 230px 170px 230px"
#: Seconds after opening when the analysis modules start to be imported (background).
PRELOAD_DELAY = 2.0
#: Label of the "new set" choice in the picker (also accepted as ``uncertainties=``).
CREATE_NEW = "Create New"

_ITEM_NOUN = {
    "Control Surfaces": "Surface",
    "Gimbal Engines/RCS": "Engine",
    "Reaction Wheels": "RW",
    "Single Gimbal CMGs": "CMG",
    "Fuel Slosh": "Slosh",
}
_SUMMARY = (
    ("engines", "Gimbal Engines or Jets"),
    ("engines_twd", "Engines: Tail-Wags-Dog?"),
    ("wheels", "Reaction Wheels?"),
    ("bending_modes", "Structure Bending Modes"),
    ("surfaces", "Rotating Control Surfaces"),
    ("surfaces_twd", "Surfaces: Tail-Wags-Dog?"),
    ("cmgs", "Single Gimbal CMGs?"),
    ("slosh", "Fuel Sloshing Modes"),
)

#: Page style of the dialog: whole tab titles on two rows (as the seed's dialog has them).
_CSS = """<style>
.ifl-dialog .lm-TabBar-content, .ifl-dialog .p-TabBar-content { flex-wrap: wrap; }
.ifl-dialog .lm-TabBar-tab, .ifl-dialog .p-TabBar-tab {
  flex: 0 0 auto !important; min-width: 0 !important; max-width: none !important; }
.ifl-dialog .lm-TabBar-tabLabel, .ifl-dialog .p-TabBar-tabLabel {
  overflow: visible !important; text-overflow: clip !important; }
.ifl-dialog .ifl-nominal input, .ifl-dialog .ifl-nominal input:disabled {
  color: #1a1a1a !important; opacity: 1 !important; }
</style>"""


def fmt(value: float) -> str:
    """Shortest text that reads back as the same float (``0.1``, ``1045.3``, ``3000000.0``)."""
    v = float(value)
    if v == 0.0:
        return "0.0"
    return repr(v)


def _message_html(result) -> str:
    if result.error:
        return f'<span class="ifl-error" style="color:#b00020">{html.escape(result.error)}</span>'
    if result.warnings:
        text = html.escape("; ".join(result.warnings))
        return f'<span class="ifl-warning" style="color:#a05a00">{text}</span>'
    return ""


class FieldRow:
    """Widgets of one field: nominal (read only, light blue) and variation (white Text)."""

    def __init__(self, dialog: UncertaintyDialog, f, *, compact: bool = False) -> None:
        self.key = f.key
        self.dialog = dialog
        self.result: ValidationResult | None = None  # of the last typed text
        shared = dialog.shared  # one Layout / Style model for all the rows (fewer models)
        self.nominal = w.Text(
            value=f"{f.nominal:.7g}",
            disabled=True,
            style=shared["nominal_style"],
            layout=shared["value"],
        )
        self.nominal.add_class("ifl-nominal")
        self.variation = w.Text(
            value=fmt(f.variation), style=shared["variation_style"], layout=shared["value"]
        )
        self.variation.add_class("ifl-variation")
        self.variation.add_class("ifl-key-" + _css_key(f.key))
        self.message = w.HTML(value="", layout=shared["message"], style=shared["html_style"])
        self.variation.observe(self._typed, names="value")
        self.label: w.HTML | None = None
        self.box: w.HBox | None = None
        if not compact:  # the flex grid has its own column headings
            label = f"{f.label} ({f.unit})" if f.unit and f.unit != "-" else f.label
            self.label = w.HTML(
                value=html.escape(label), layout=shared["label"], style=shared["html_style"]
            )
            self.box = w.HBox(
                [self.label, self.nominal, self.variation, self.message], layout=shared["row"]
            )

    def _typed(self, change) -> None:
        if self.dialog._refreshing:
            return
        result = self.dialog.editor.set_variation(self.key, change["new"])
        self.result = result
        self.message.value = _message_html(result)

    def refresh(self) -> None:
        ed = self.dialog.editor
        if self.key in ed.invalid:
            return
        text = fmt(ed.variation(self.key))
        try:
            same = float(self.variation.value.replace("D", "E")) == ed.variation(self.key)
        except ValueError:
            same = False
        if not same:
            self.variation.value = text
        warnings = ed.check(self.key, ed.variation(self.key))
        self.message.value = _message_html(ValidationResult(self.key, True, warnings=warnings))


def _css_key(key: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in key)


#: (dataset group, attribute) of a field key (("mass", "ixx"), ("aero", "cl_beta")) -> its tab
_TAB_OF_FIELD = {
    (dialog_rows(t)[0], spec[0].split("[")[0]): t
    for t in TABS
    if t in dialog_tabs()
    for spec in dialog_rows(t)[1]
}


class LazyTabs(dict):
    """``UncertaintyDialog.nav``: tab -> its (Previous, Next) buttons; asking for a tab not
    built yet builds it."""

    def __init__(self, dialog: UncertaintyDialog) -> None:
        super().__init__()
        self._dialog = dialog

    def __missing__(self, tab: str):
        if tab in TABS and self._dialog.editor.tab_available(tab):
            self._dialog.build_tab(tab)
        if dict.__contains__(self, tab):
            return dict.__getitem__(self, tab)
        raise KeyError(tab)


class LazyRows(dict):
    """``UncertaintyDialog.rows``: field key -> `FieldRow`, the rows built so far; asking
    for the row of a tab not built yet builds that tab (``key in rows`` does not)."""

    def __init__(self, dialog: UncertaintyDialog) -> None:
        super().__init__()
        self._dialog = dialog

    def __missing__(self, key: str) -> FieldRow:
        self._dialog._build_for_key(key)
        if dict.__contains__(self, key):
            return dict.__getitem__(self, key)
        raise KeyError(key)


class UncertaintyDialog:
    """The dialog on one `UncertaintyEditor`.  ``.widget`` is the displayable VBox.

    Attributes used by tests and notebooks: ``title``, ``tab``, ``rows`` (key ->
    `FieldRow`), ``buttons`` (name -> Button: "update", "save", "run", "edit", "exit"),
    ``status`` (HTML; ``status_text`` the same as plain text), ``progress``
    (FloatProgress) and ``progress_text`` (step and time left), ``cancel`` (Button, shown
    while a Run works), ``job`` (the `BackgroundRun` of the last Run), ``verdict`` (HTML;
    ``verdict_text`` the same as plain text), ``output`` (VBox with the run's plots),
    ``text`` (Textarea with the dataset text, editable) and ``apply`` (its Button),
    ``comments`` (Textarea), ``exit_confirm`` (the "unsaved edits" row; ``exit_yes`` /
    ``exit_no``), ``nav`` (tab -> (Previous, Next) buttons of the multi-item tabs),
    ``item`` (tab -> the item shown), ``last_save`` / ``last_run`` (the model's last
    `SaveResult` / `RunResult`), ``write_model`` (Checkbox "also write the uncertain model
    to a systems file and an m-file"), ``model_folder`` (Text, default the ``.Inp``'s
    folder), ``model_message`` (HTML: what was written where, or why not), ``last_files``
    (the `ModelFiles` of the last Run; None when not asked), ``live`` (the
    `ifl_nb.widgets.figures.LiveMuChart` of the last Run), ``charts`` (name -> the Image
    widget of "mu", "nichols", "bode", updated in place), ``built`` (the tabs whose
    widgets exist).

    A tab's widgets (and a multi-item tab's items) are built when first shown; ``rows``
    and ``nav`` build a tab when one of its fields or buttons is asked for (``key in
    rows`` only tells whether it is built).  The values live in the model, so Update and
    Save see every edit whether its tab was opened or not.

    Run works in a background thread (`ifl_nb.widgets.worker.BackgroundRun`): the kernel
    stays free, the progress bar shows the step and the time left, Cancel stops it within
    a second.  The μ chart grows as the grid's frequencies are solved (redrawn at most
    twice a second), Nichols and Bode appear as soon as the loop responses are computed,
    and the final charts replace them in the same widgets.  With ``write_model`` ticked
    (when Run is pressed), the Run's uncertain model is written as Flixan's Run does
    (`ifl_nb.editor.UncertaintyEditor.write_model`).  ``job.join()`` waits for its end
    (tests).
    """

    def __init__(self, editor: UncertaintyEditor, *, omega=None) -> None:
        self.editor = editor
        self.omega = omega
        self._refreshing = False
        self.closed = False
        # Layout and Style models shared by every field row (never changed per row)
        self.shared = {
            "value": w.Layout(width="130px", flex="0 0 auto"),
            "message": w.Layout(min_width="0px", flex="1 1 auto"),
            "label": w.Layout(width="300px", flex="0 0 300px"),
            "row": w.Layout(),
            "nominal_style": TextStyle(background=NOMINAL_BACKGROUND),
            "variation_style": TextStyle(background="white"),
            "html_style": HTMLStyle(),
            "label_style": LabelStyle(),
        }
        self.rows: dict[str, FieldRow] = LazyRows(self)
        self.built: set[str] = set()
        self._blocks: dict[str, Callable[[int], w.Widget]] = {}
        self.item: dict[str, int] = {}
        self.nav: dict[str, tuple[w.Button, w.Button]] = LazyTabs(self)
        self.last_run = None
        self.last_save = None
        self.status_text = ""
        self.verdict_text = ""
        self.job: BackgroundRun | None = None
        self._write_to: str | None = None
        self.live: LiveMuChart | None = None
        self.charts: dict[str, w.Image] = {}
        self._loop_pngs: dict[str, bytes] = {}  # Nichols and Bode, drawn once per Run

        self.title = w.Text(
            value=editor.title,
            placeholder="enter the title of the uncertainties set",
            layout=w.Layout(width="640px"),
        )
        self.title.add_class("ifl-title")
        self.title.observe(lambda ch: self._guard(editor.set_title, ch["new"]), names="value")

        summary = editor.summary()
        self.checks = {
            k: w.Checkbox(value=summary[k], description=text, disabled=True, indent=False)
            for k, text in _SUMMARY
        }
        checks = w.GridBox(
            list(self.checks.values()),
            layout=w.Layout(grid_template_columns="repeat(4, 250px)"),
        )

        # a tab's widgets are built when it is first shown (or a field of it is asked for
        # through ``rows``): the CMG file's ~3,100 widgets are not all built at open time
        self.tab = w.Tab()
        holders = []
        for t in TABS:
            holder = w.VBox([])
            holder.add_class("ifl-tab-" + _css_key(t))
            holders.append(holder)
        self.tab.children = holders
        for i, t in enumerate(TABS):
            self.tab.set_title(i, t)
        for t in TABS:  # the cheap ones at once: a "no such component" line, the comments
            if not editor.tab_available(t) or t == "User Comments":
                self.build_tab(t)
        self.build_tab(TABS[self.tab.selected_index or 0])
        self.tab.observe(self._tab_shown, names="selected_index")

        self.buttons = {
            "update": w.Button(description="Update Data"),
            "save": w.Button(description="Save in File"),
            "run": w.Button(description="Run"),
            "edit": w.Button(description="Edit Input File"),
            "exit": w.Button(description="Exit"),
        }
        for name, b in self.buttons.items():
            b.add_class("ifl-" + name)
        self.buttons["update"].on_click(lambda _b: self.on_update())
        self.buttons["save"].on_click(lambda _b: self.on_save())
        self.buttons["run"].on_click(lambda _b: self.on_run())
        self.buttons["edit"].on_click(lambda _b: self.on_edit())
        self.buttons["exit"].on_click(lambda _b: self.on_exit())

        self.status = w.HTML(value="")
        self.status.add_class("ifl-status")
        self.progress = w.FloatProgress(
            value=0.0, min=0.0, max=1.0, layout=w.Layout(width="300px", display="none")
        )
        self.progress_text = w.Label(value="")
        self.cancel = w.Button(description="Cancel", layout=w.Layout(display="none"))
        self.cancel.add_class("ifl-cancel")
        self.cancel.on_click(lambda _b: self.on_cancel())
        self.verdict = w.HTML(value="")
        self.verdict.add_class("ifl-verdict")
        self.text = w.Textarea(
            value="", layout=w.Layout(width="100%", height="300px", display="none")
        )
        self.text.add_class("ifl-dataset-text")
        self.apply = w.Button(description="Apply Text", layout=w.Layout(display="none"))
        self.apply.add_class("ifl-apply")
        self.apply.on_click(lambda _b: self.on_apply())
        self.exit_yes = w.Button(description="Yes, exit without saving")
        self.exit_no = w.Button(description="No, back to the dialog")
        self.exit_yes.add_class("ifl-exit-yes")
        self.exit_no.add_class("ifl-exit-no")
        self.exit_yes.on_click(lambda _b: self.close())
        self.exit_no.on_click(lambda _b: self._hide_exit_confirm())
        self.exit_confirm = w.HBox(
            [w.HTML("There are unsaved edits. Exit anyway?"), self.exit_yes, self.exit_no],
            layout=w.Layout(display="none"),
        )
        self.exit_confirm.add_class("ifl-exit-confirm")
        self.output = w.VBox([])
        self.output.add_class("ifl-output")
        # Flixan's Run output: the uncertain model to a systems file and an m-file
        folder = editor.model_folder()
        self.write_model = w.Checkbox(
            value=False,
            description="Also write the uncertain model to a systems file (.Qdr) and an m-file",
            indent=False,
            layout=w.Layout(width="auto"),
        )
        self.write_model.add_class("ifl-write-model")
        self.model_folder = w.Text(
            value="" if folder is None else str(folder),
            placeholder="folder of the systems file and the m-file",
            description="in folder",
            style={"description_width": "initial"},
            layout=w.Layout(width="520px"),
        )
        self.model_folder.add_class("ifl-model-folder")
        self.model_message = w.HTML(value="")
        self.model_message.add_class("ifl-model-files")
        self.last_files: ModelFiles | None = None

        self.widget = w.VBox(
            [
                w.HTML(_CSS + "<b>Flight Vehicle Parameter Uncertainties</b>"),
                w.HBox(
                    [
                        w.Label("Uncertainties Title", layout=w.Layout(flex="0 0 auto")),
                        self.title,
                    ]
                ),
                checks,
                self.tab,
                w.HBox(list(self.buttons.values())),
                w.HBox([self.write_model, self.model_folder]),
                self.exit_confirm,
                w.HBox([self.progress, self.cancel, self.progress_text]),
                self.status,
                self.verdict,
                self.model_message,
                self.text,
                self.apply,
                self.output,
            ]
        )
        self.widget.add_class("ifl-dialog")
        editor.observe(self._model_changed)
        # the analysis' imports (seconds on a first Run) in the background, once the
        # browser has had time to draw the dialog
        preload = threading.Timer(PRELOAD_DELAY, _preload_analysis)
        preload.daemon = True
        preload.start()

    # --------------------------------------------------------------------- building
    def build_tab(self, tab: str) -> w.VBox:
        """Build the widgets of ``tab`` (once; shown tabs are built on their own) and
        return its panel (``tab.children[i]``)."""
        holder = self.tab.children[TABS.index(tab)]
        if tab not in self.built:
            self.built.add(tab)
            holder.children = self._panel(tab).children
        return holder

    def _tab_shown(self, change) -> None:
        i = change["new"]
        if i is not None and 0 <= i < len(TABS):
            self.build_tab(TABS[i])

    def _build_for_key(self, key: str) -> None:
        """Build the tab (and item) that holds field ``key`` (`LazyRows`)."""
        m = re.match(r"^([a-z_]+)(?:\[(\d+)\])?\.([a-z_0-9]+)", key)
        if m is None:
            return
        group, index, attr = m.groups()
        tab = "Flex Modes" if group == "flex" else _TAB_OF_FIELD.get((group, attr))
        if tab is None or not self.editor.tab_available(tab):
            return
        self.build_tab(tab)
        if tab in self._blocks and index is not None:
            self._blocks[tab](int(index))

    def _panel(self, tab: str) -> w.Widget:
        ed = self.editor
        head = w.HTML(f"<b>{html.escape(ed.tab_message(tab))}</b>" if ed.tab_message(tab) else "")
        if not ed.tab_available(tab):
            return w.VBox([head])
        if tab == "User Comments":
            self.comments = w.Textarea(
                value=ed.comments,
                placeholder="a short description of this set (saved as ! comment lines)",
                layout=w.Layout(width="640px", height="160px"),
            )
            self.comments.add_class("ifl-comments")
            self.comments.observe(lambda ch: self._guard(ed.set_comments, ch["new"]), names="value")
            return w.VBox([w.HTML("<b>User Comments</b>"), self.comments])
        if tab == "Flex Modes":
            return w.VBox([head, self._flex_grid()])
        columns = w.HBox(
            [
                w.HTML("", layout=w.Layout(width="300px")),
                w.HTML("<b>Nominal Data</b>", layout=w.Layout(width="134px")),
                w.HTML("<b>Variations</b>", layout=w.Layout(width="134px")),
            ]
        )
        if ed.item_count(tab) > 1 or tab in _ITEM_NOUN:
            return self._item_panel(tab, head, columns)
        rows = [self._row(f) for f in ed.fields(tab)]
        return w.VBox([head, columns] + [r.box for r in rows])

    def _row(self, f) -> FieldRow:
        row = FieldRow(self, f)
        self.rows[f.key] = row
        return row

    def _item_panel(self, tab: str, head, columns) -> w.Widget:
        ed = self.editor
        n = ed.item_count(tab)
        blocks: list[w.Widget | None] = [None] * n

        def block(i: int) -> w.Widget:  # an item's widgets when it is first shown
            if blocks[i] is None:
                rows = [self._row(f) for f in ed.fields(tab, i)]
                blocks[i] = w.VBox(
                    [w.HTML(f"<b>{html.escape(ed.item_label(tab, i))}</b>"), columns]
                    + [r.box for r in rows]
                )
            return blocks[i]

        self._blocks[tab] = block
        holder = w.VBox([])
        noun = _ITEM_NOUN.get(tab, "Item")
        prev_b = w.Button(description=f"Previous {noun}")
        next_b = w.Button(description=f"Next {noun}")
        prev_b.add_class("ifl-prev")
        next_b.add_class("ifl-next")
        self.item[tab] = 0

        def show(i: int) -> None:
            self.item[tab] = i % n
            holder.children = [block(self.item[tab])]
            prev_b.disabled = n == 1
            next_b.disabled = n == 1

        prev_b.on_click(lambda _b: show(self.item[tab] - 1))
        next_b.on_click(lambda _b: show(self.item[tab] + 1))
        show(0)
        self.nav[tab] = (prev_b, next_b)
        return w.VBox([head, w.HBox([prev_b, next_b]), holder])

    def _flex_grid(self) -> w.Widget:
        """The modes' grid: a fixed header (titles with units) above the scrolled rows."""
        ed = self.editor
        fr1, ze1 = ed.fields("Flex Modes", 1)
        titles = (
            "Mode Num",
            f"Mode Frequency ({fr1.unit})",
            f"Frequ. Variation ({fr1.unit})",
            f"Mode Damping ({ze1.unit})",
            f"Damp. Variation ({ze1.unit})",
        )
        header = w.GridBox(
            [w.HTML(f"<b>{html.escape(t)}</b>") for t in titles],
            layout=w.Layout(grid_template_columns=FLEX_COLUMNS),
        )
        header.add_class("ifl-flex-header")
        cells: list[w.Widget] = []
        for n in range(1, ed.n_modes + 1):
            fr, ze = ed.fields("Flex Modes", n)
            rf, rz = FieldRow(self, fr, compact=True), FieldRow(self, ze, compact=True)
            self.rows[fr.key], self.rows[ze.key] = rf, rz
            sh = self.shared
            cells += [
                w.Label(str(n), layout=sh["row"], style=sh["label_style"]),
                rf.nominal,
                w.VBox([rf.variation, rf.message], layout=sh["row"]),
                rz.nominal,
                w.VBox([rz.variation, rz.message], layout=sh["row"]),
            ]
        grid = w.GridBox(
            cells,
            layout=w.Layout(
                grid_template_columns=FLEX_COLUMNS,
                max_height="420px",
                overflow="auto",
            ),
        )
        grid.add_class("ifl-flex-grid")
        return w.VBox(
            [
                w.HTML(
                    "Enter the frequency (3rd column) and damping (5th column) variations of "
                    "the modes that dominate the flex dynamics."
                ),
                header,
                grid,
            ]
        )

    # --------------------------------------------------------------------- events
    def _guard(self, func, *args) -> None:
        if not self._refreshing:
            func(*args)

    def _model_changed(self, event: str, key: str | None) -> None:
        if event in ("update", "save"):
            self.refresh()
            if event == "save" or self.text.layout.display != "none":
                self._show_text()
        elif event == "variation" and key in self.rows:
            # a value set on the model (e.g. from code) shows in its field; typing in the
            # field itself round-trips to the same number and leaves the text alone
            self._refreshing = True
            try:
                self.rows[key].refresh()
            finally:
                self._refreshing = False

    def refresh(self) -> None:
        """Show the model's current values in every field (after update/discard/save)."""
        self._refreshing = True
        try:
            for row in self.rows.values():
                row.refresh()
            if self.title.value != self.editor.title:
                self.title.value = self.editor.title
        finally:
            self._refreshing = False

    def _say(self, text: str, ok: bool = True) -> None:
        self.status_text = text
        color = "#1b5e20" if ok else "#b00020"
        self.status.value = f'<span style="color:{color}">{html.escape(text, quote=False)}</span>'

    def on_update(self) -> None:
        """Update Data: commit exactly what the fields show, or refuse (nothing committed)
        while a field holds text that is not a number, naming it by its label and unit."""
        refused = self.editor.refusal("updated")
        if refused:
            self._say(refused, False)
            return
        done = self.editor.update()
        self._say(f"updated {len(done)} value(s)")

    def on_save(self) -> None:
        result = self.editor.save()
        self.last_save = result
        self._say(result.message, result.ok)

    def _show_text(self) -> None:
        self.text.value = self.editor.dataset_text()

    def on_edit(self) -> None:
        """Edit Input File: the dataset's text as it will be written, editable; Apply Text
        validates it and makes it the set on screen."""
        self._show_text()
        self.text.layout.display = None
        self.apply.layout.display = None

    def on_apply(self) -> None:
        result = self.editor.apply_text(self.text.value)
        self._say(result.message, result.ok)

    def on_exit(self) -> None:
        """Exit: close the dialog; with unsaved edits ask first (Yes / No)."""
        if self.editor.unsaved:
            self.exit_confirm.layout.display = None
            self._say("there are unsaved edits: exit without saving them?", False)
            return
        self.close()

    def _hide_exit_confirm(self) -> None:
        self.exit_confirm.layout.display = "none"
        self._say("")

    def close(self) -> None:
        """Close the dialog: cancel a Run, hide it, close its widgets (the model is kept)."""
        if self.job is not None and self.job.running:
            self.job.cancel()
        for b in self.buttons.values():
            b.disabled = True
        self.widget.layout.display = "none"
        self.closed = True
        self.widget.close()

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    # --------------------------------------------------------------------- run
    def on_run(self) -> BackgroundRun | None:
        """Run: clear the previous messages and start the analysis in a background thread
        (returns at once with the `BackgroundRun`; None when refused or already running)."""
        if self.job is not None and self.job.running:
            return None
        self._say("")
        self._set_verdict("", True)
        self.output.children = []
        self.model_message.value = ""
        self.last_run = None
        self.last_files = None
        refused = self.editor.refusal("run")
        if refused:
            self._finish(RunResult(False, refused))
            return None
        self.editor.update()  # commit on the kernel's thread, before the worker starts
        self.buttons["run"].disabled = True
        self.progress.value = 0.0
        self.progress.layout.display = None
        self.progress_text.value = "starting"
        self.cancel.disabled = False
        self.cancel.layout.display = None
        ed, omega = self.editor, self.omega
        # the output option as it is when Run is pressed
        self._write_to = self.model_folder.value if self.write_model.value else None
        # the charts of this Run, drawn as the results come (updated in place at the end)
        self.charts = {}
        self._loop_pngs = {}
        for name in ("mu", "nichols", "bode"):
            img = w.Image(format="png", layout=w.Layout(max_width="700px", display="none"))
            img.add_class("ifl-plot-" + name)
            self.charts[name] = img
        self.output.children = list(self.charts.values())
        mu_img = self.charts["mu"]
        renderer().start()  # (at once if the dialog's preload has not started it yet)
        self.live = LiveMuChart().start(lambda png: _show_image(mu_img, png))

        def work(progress):
            with _one_blas_thread():
                return ed.run(
                    progress=progress, omega=omega, on_point=self._point, on_loops=self._loops
                )

        self.job = BackgroundRun(
            work,
            on_progress=self._show_progress,
            on_done=self._run_done,
            prepare=_import_analysis,
        )
        return self.job.start()

    def on_cancel(self) -> None:
        """Cancel: stop the Run (within a second); the result of a cancelled Run is
        dropped."""
        if self.job is None or not self.job.running:
            return
        self.cancel.disabled = True
        self.progress_text.value = "cancelling"
        self.job.cancel()

    def _point(self, part: str, kind: str, omega: float, upper: float, lower: float) -> None:
        """A μ frequency solved (worker thread): the live μ chart grows."""
        try:
            self.live.add(part, kind, omega, upper, lower)  # drawn by the chart's thread
        except Exception:  # noqa: S110 - a failing chart must not stop the Run
            pass

    def _loops(self, loop_omega, loops) -> None:
        """The loop-at-a-time responses computed (worker thread): Nichols and Bode now."""
        from types import SimpleNamespace

        from ifl_nb.widgets.figures import bode_figure, nichols_figure, png_of

        if not loops:
            return
        try:
            run = SimpleNamespace(loops=loops, loop_omega=loop_omega)
            for name, figure in (("nichols", nichols_figure), ("bode", bode_figure)):
                png = png_of(figure(run))
                self._loop_pngs[name] = png
                _show_image(self.charts[name], png)
        except Exception:  # noqa: S110 - a failing chart must not stop the Run
            pass

    def _show_progress(self, state: RunState) -> None:
        self.progress.value = state.fraction
        self.progress_text.value = state.text

    def _run_done(self, job: BackgroundRun) -> None:
        with _one_blas_thread():  # the verdict line and the final charts
            self._run_done_here(job)

    def _run_done_here(self, job: BackgroundRun) -> None:
        if self.live is not None:
            self.live.stop()  # no live frame after this: the final charts replace it
        if job.cancelled:
            result = RunResult(
                False, f"Run cancelled after {job.seconds:.1f} s: no result", cancelled=True
            )
        elif job.error is not None:
            result = RunResult(False, f"run failed: {type(job.error).__name__}: {job.error}")
        else:
            result = job.result
            if result.ok and self._write_to is not None:
                self._show_files(self.editor.write_model(result, self._write_to))
        self._finish(result)

    def _show_files(self, files: ModelFiles) -> None:
        self.last_files = files
        color = "#1b5e20" if files.ok else "#b00020"
        text = html.escape(files.message, quote=False)
        self.model_message.value = f'<span style="color:{color}">{text}</span>'

    def _finish(self, result: RunResult) -> None:
        self.last_run = result
        self._say(result.message, result.ok)
        if result.ok:
            try:
                line = result.verdict_line
            except Exception as exc:  # the verdict line must not hide the result
                line = f"(no verdict line: {type(exc).__name__}: {exc})"
            self._set_verdict(line, result.verdict == "robust")
        self.output.children = _result_widgets(result, self.charts, self._loop_pngs)
        self.progress.layout.display = "none"
        self.progress_text.value = ""
        self.cancel.layout.display = "none"
        self.buttons["run"].disabled = False

    def _set_verdict(self, text: str, good: bool) -> None:
        self.verdict_text = text
        if not text:
            self.verdict.value = ""
            return
        color = "#1b5e20" if good else "#b00020"
        lines = "<br>".join(html.escape(x, quote=False) for x in text.splitlines())
        self.verdict.value = f'<b style="color:{color}">{lines}</b>'


def _one_blas_thread():
    """One BLAS thread while a Run works and ends, as the μ engine's own calls use: a kernel
    has OpenBLAS's default (a thread per core), and on a busy 2-core machine its threads
    made a Run many times slower (measured: the satellite's verdict line 51 s instead of
    0.5 s, the Shuttle's Run 60 s instead of 14 s in JupyterLab)."""
    from ifl_nb.threads import blas_one_thread

    return blas_one_thread()


def _import_analysis() -> None:
    """Import the analysis modules (in the worker, before Cancel can interrupt it)."""
    import ifl_nb.analysis  # noqa: F401
    import ifl_nb.frequency  # noqa: F401
    import ifl_nb.ifl  # noqa: F401
    import ifl_nb.mu.analysis  # noqa: F401
    import ifl_nb.robustness  # noqa: F401
    import ifl_nb.verdict  # noqa: F401
    from ifl_nb.examples import example_modules

    example_modules()


def _show_image(img: w.Image, png: bytes) -> None:
    img.value = png
    img.layout.display = None


def _preload_analysis() -> None:
    try:
        _import_analysis()
    except Exception:  # noqa: S110 - Run imports them again and reports a failure
        pass
    renderer().start()  # the live charts' helper process (ifl_nb.render)


def _result_widgets(
    result, charts: dict[str, w.Image] | None = None, drawn: dict[str, bytes] | None = None
) -> list[w.Widget]:
    """The run's report: its message, then the μ, Nichols and Bode charts as images (the
    live charts' Image widgets, given, updated in place with the final charts; ``drawn``:
    charts of this run already drawn, e.g. Nichols and Bode when the loops were ready)."""
    out: list[w.Widget] = [w.HTML(f"<pre>{html.escape(result.message)}</pre>")]
    if not result.ok:
        return out
    from ifl_nb.widgets.figures import run_pngs

    charts = charts or {}
    for name, png in run_pngs(result, drawn).items():
        img = charts.get(name)
        if img is None:
            img = w.Image(format="png", layout=w.Layout(max_width="700px"))
            img.add_class("ifl-plot-" + name)
        _show_image(img, png)
        out.append(img)
    return out


class DialogLauncher:
    """The picker shown before the dialog: input file, vehicle title, then an existing
    uncertainty title or "Create New" (with a confirmation when the file has none).

    ``.widget`` is displayable; ``.dialog`` is the `UncertaintyDialog` once chosen.
    """

    def __init__(self, path: str | Path, vehicle: str | None = None, *, omega=None) -> None:
        self.dialog: UncertaintyDialog | None = None
        self.omega = omega
        wide = w.Layout(width="640px")
        self.file = w.Text(value=str(path), description="Input file", layout=wide)
        self.vehicle = w.Dropdown(description="Vehicle", layout=w.Layout(width="640px"))
        self.uncertainties = w.Dropdown(description="Uncertainties", layout=w.Layout(width="640px"))
        self.load_b = w.Button(description="Process File")
        self.open_b = w.Button(description="Run Input Set")
        self.new_b = w.Button(description=CREATE_NEW)
        self.confirm = w.HTML("")
        self.yes_b = w.Button(description="Yes, create a new set", layout=w.Layout(display="none"))
        self.message = w.HTML("")
        for b, cls in (
            (self.load_b, "ifl-load"),
            (self.open_b, "ifl-open"),
            (self.new_b, "ifl-new"),
            (self.yes_b, "ifl-yes"),
        ):
            b.add_class(cls)
        self.load_b.on_click(lambda _b: self.load())
        self.open_b.on_click(lambda _b: self.open_selected())
        self.new_b.on_click(lambda _b: self.ask_new())
        self.yes_b.on_click(lambda _b: self.create_new())
        self.vehicle.observe(lambda _ch: self._vehicle_changed(), names="value")
        self.widget = w.VBox(
            [
                w.HTML("<b>Modeling Vehicle Parameter Uncertainties</b>"),
                w.HBox([self.file, self.load_b]),
                self.vehicle,
                self.uncertainties,
                w.HBox([self.open_b, self.new_b]),
                self.confirm,
                self.yes_b,
                self.message,
            ]
        )
        self.widget.add_class("ifl-picker")
        self._inp = None
        self.load(vehicle)

    def load(self, vehicle: str | None = None) -> None:
        from ifl_nb.inp import InpError, read_inp

        try:
            self._inp = read_inp(self.file.value)
        except (InpError, OSError) as exc:
            # nothing of the previous file stays selectable: the lists are emptied
            self._inp = None
            self.vehicle.options = []
            self.uncertainties.options = []
            self.open_b.disabled = True
            self.new_b.disabled = True
            self.confirm.value = ""
            self.yes_b.layout.display = "none"
            why = f"could not read {self.file.value}: {exc}"
            self.message.value = f'<span style="color:#b00020">{html.escape(why)}</span>'
            return
        self.new_b.disabled = False
        self.message.value = ""
        titles = self._inp.titles("vehicle")
        self.vehicle.options = titles
        if titles and self.vehicle.value is None:
            self.vehicle.value = titles[0]
        if vehicle is not None:
            if vehicle not in titles:
                self.message.value = html.escape(
                    f"no vehicle titled {vehicle!r} in {self.file.value}; choose one"
                )
            else:
                self.vehicle.value = vehicle
        self._vehicle_changed()

    def _vehicle_changed(self) -> None:
        if self._inp is None:
            return
        titles = self._inp.titles("uncertainty")
        self.uncertainties.options = titles
        v = self.vehicle.value
        ref = self._inp.vehicle(v).uncertainty_title if v else None
        if ref in titles:
            self.uncertainties.value = ref
        elif titles and self.uncertainties.value is None:
            self.uncertainties.value = titles[0]
        self.open_b.disabled = not titles
        if not titles:
            self.ask_new(no_sets=True)

    def _start(self, unc_title: str | None) -> UncertaintyDialog:
        editor = UncertaintyEditor(self._inp, self.vehicle.value, unc_title)
        self.dialog = UncertaintyDialog(editor, omega=self.omega)
        self.widget.children = [self.dialog.widget]
        return self.dialog

    def open_selected(self) -> UncertaintyDialog | None:
        if self._inp is None or not self.uncertainties.value:
            return None
        return self._start(self.uncertainties.value)

    def ask_new(self, no_sets: bool = False) -> None:
        why = "The file has no uncertainties data set. " if no_sets else ""
        self.confirm.value = html.escape(
            why + "Create a new parameter uncertainties set for this vehicle interactively?"
        )
        self.yes_b.layout.display = None

    def create_new(self) -> UncertaintyDialog | None:
        if self._inp is None or not self.vehicle.value:
            return None
        return self._start(None)

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)


def open_dialog(
    path: str | Path,
    vehicle: str | None = None,
    uncertainties: str | None = None,
    *,
    omega=None,
) -> UncertaintyDialog | DialogLauncher:
    """Open the uncertainties dialog on input file ``path``.

    With both titles, the dialog on that set (``uncertainties="Create New"`` starts a new
    set for ``vehicle``).  Otherwise a `DialogLauncher` picks the vehicle and the set first;
    its ``.dialog`` appears once chosen.  Both results are displayable and hold the
    ipywidgets object as ``.widget``.  ``omega`` (rad/sec) is the frequency grid of Run
    (default: `ifl_nb.editor.UncertaintyEditor.run`'s).
    """
    if vehicle is not None and uncertainties is not None:
        unc = None if uncertainties == CREATE_NEW else uncertainties
        return UncertaintyDialog(UncertaintyEditor(path, vehicle, unc), omega=omega)
    return DialogLauncher(path, vehicle, omega=omega)
