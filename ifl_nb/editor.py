"""Model of the "Flight Vehicle Parameter Uncertainties" dialog (seed 8.4, 8.6-8.7).

`UncertaintyEditor` is plain Python: it holds the nominal vehicle (read only), its modal
data and the uncertainty dataset being edited, validates what the user types, keeps typed
values *pending* until `update` commits them (as the dialog's "Update Data" button does),
saves through `ifl_nb.inp.save_uncertainties` and runs the robustness analysis.  The
ipywidgets view (`ifl_nb.widgets`) only observes it and calls its methods; every rule lives
here, so the whole behaviour is testable without widgets.

Field keys
----------
Every editable number is addressed by a stable key, the attribute path inside
`UncertaintyDataset`:

``"mass.ixx"``, ``"trajectory.alpha"``, ``"aero.cl_beta"``
    scalar groups;
``"surfaces[2].cm_del"``, ``"engines[0].thrust"``, ``"slosh[1].freq_z"``
    list items, indexed from 0 in the order of the file;
``"wheels[1].spin_axis[0]"``, ``"cmgs[3].momentum_ref[2]"``
    one component of a vector;
``"flex[5].freq"``, ``"flex[5].zeta"``
    flex mode *number* 5 (1-based, as in the modal data and the file).

Variations are maximum additive variations in the unit of the nominal value (zero means
"known"), exactly as the uncertainty dataset stores them.
"""

from __future__ import annotations

import copy
import math
import os
import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ifl_nb.fields import assign, dialog_rows, dialog_tabs, value_at
from ifl_nb.inp.datasets import (
    ControlSurface,
    Engine,
    FlexUncertainty,
    ModalDataset,
    ReactionWheel,
    SingleGimbalCMG,
    SloshTank,
    UncertaintyDataset,
    VehicleDataset,
)

#: Tabs of the dialog, in the seed's order.
TABS: tuple[str, ...] = (
    "Mass Properties",
    "Trajectory Data",
    "Aero Force Coeffs",
    "Aero Moment Coeffs",
    "Control Surfaces",
    "Gimbal Engines/RCS",
    "Reaction Wheels",
    "Single Gimbal CMGs",
    "Double Gimbal CMG System",
    "Fuel Slosh",
    "Flex Modes",
    "User Comments",
)

NO_CONTROLLER = "no controller available for this vehicle"


class RunCancelled(BaseException):
    """Raised inside a Run (by its progress callback, or asynchronously in its thread) when
    the user pressed Cancel.  A ``BaseException``, like ``KeyboardInterrupt``, so that no
    ``except Exception`` of the numerical code swallows it; `UncertaintyEditor.run` lets
    it through."""


# tab -> (dataset group, [(attr or "attr[c]", label, unit, check), ...]) of every tab with
# fields in the one field registry (ifl_nb.fields), in the tabs' order; check: "mass" (must
# stay > 0), "damping" (variation should not exceed the nominal damping) or "" (none)
_GROUPS: dict[str, tuple[str, list[tuple[str, str, str, str]]]] = {
    tab: dialog_rows(tab) for tab in TABS if tab in dialog_tabs()
}
_LIST_TABS = {
    "Control Surfaces": ("surfaces", "Control Surfaces", "Control Surface"),
    "Gimbal Engines/RCS": ("engines", "Engines/RCS Jets", "Engine"),
    "Reaction Wheels": ("wheels", "Reaction/Momentum Wheels", "RW"),
    "Single Gimbal CMGs": ("cmgs", "Single Gimbal CMGs", "CMG"),
    "Fuel Slosh": ("slosh", "Slosh Modes", "Slosh Mode"),
}
_NO_TEXT = {
    "Control Surfaces": "This vehicle has no control surfaces",
    "Gimbal Engines/RCS": "This vehicle has no gimbaling engines or RCS jets",
    "Reaction Wheels": "This vehicle has no reaction wheels",
    "Single Gimbal CMGs": "This vehicle has no single gimbal CMGs",
    "Double Gimbal CMG System": "This vehicle has no double gimbal CMG system",
    "Fuel Slosh": "This vehicle has no fuel slosh modes",
    "Flex Modes": "This vehicle has no flexible modes",
}

_KEY_RE = re.compile(
    r"^(?P<group>[a-z_]+)(?:\[(?P<index>\d+)\])?\.(?P<attr>[a-z_0-9]+)(?:\[(?P<comp>[0-2])\])?$"
)


@dataclass(frozen=True)
class Field:
    """One row of a tab: the nominal value (read only) beside its variation.

    ``variation`` is the value the dialog shows: the pending (typed, not yet updated)
    value when there is one, else the committed one.  ``item`` is the 0-based index of
    the surface/engine/wheel/CMG/tank (or the flex mode number), None for scalar groups.
    """

    key: str
    label: str
    unit: str
    nominal: float
    variation: float
    item: int | None = None
    check: str = ""


@dataclass(frozen=True)
class ValidationResult:
    """Outcome of `UncertaintyEditor.set_variation`.

    ok : the text is a number and was stored as pending;  value : that number (None when
    rejected);  error : why it was rejected;  warnings : physically doubtful but accepted.
    """

    key: str
    ok: bool
    value: float | None = None
    error: str | None = None
    warnings: tuple[str, ...] = ()

    @property
    def message(self) -> str:
        """The text the dialog shows next to the field ("" when all is well)."""
        if self.error:
            return self.error
        return "; ".join(self.warnings)


@dataclass(frozen=True)
class SaveResult:
    """Outcome of `UncertaintyEditor.save`: ok, the message to show, the file path."""

    ok: bool
    message: str
    path: Path | None = None


@dataclass(frozen=True)
class ModelFiles:
    """Outcome of `UncertaintyEditor.write_model` (the Run's optional Flixan output).

    ok : both files were written;  message : what was written where, or why not;
    systems_file : the systems file (``<stem of the .Inp>.Qdr``);  mfile : the MATLAB
    function m-file;  title : the system's title in the systems file;  function_name : the
    m-file's function name.
    """

    ok: bool
    message: str
    systems_file: Path | None = None
    mfile: Path | None = None
    title: str = ""
    function_name: str = ""


def matlab_name(text: str, fallback: str = "Vehicle") -> str:
    """A MATLAB identifier made of ``text`` (letters, digits and ``_``; starts with a
    letter; at most 63 characters): ``"Lifting_Body"`` -> ``"Lifting_Body"``,
    ``"4CMG sat"`` -> ``"V4CMG_sat"``."""
    name = re.sub(r"[^A-Za-z0-9_]+", "_", str(text)).strip("_") or fallback
    if not name[0].isalpha():
        name = "V" + name
    return name[:63]


@dataclass
class RunResult:
    """Outcome of `UncertaintyEditor.run`.

    ok : the analysis ran;  message : what happened (the verdict in plain words when ok,
    the reason when not);  plant : the `ifl_nb.ifl.UncertainPlant`;  closed_loop : the
    closed-loop system with the Δ channels open;  analysis : the
    `ifl_nb.robustness.RobustnessAnalysis` (parts, μ results, verdict);
    loops : loop name ("roll", "pitch", ...) -> the loop-at-a-time open-loop frequency
        response L(jω) over ``loop_omega`` (complex array), for the Nichols and Bode charts;
    loop_omega : 2000 log-spaced frequencies, rad/sec, a decade beyond the μ grid each side;
    verdict : "robust", "not robust", "inconclusive" or "nominally unstable" (None when
        not run).
    cancelled : the user pressed Cancel (then nothing else is set: no stale result).
    """

    ok: bool
    message: str
    plant: Any = None
    closed_loop: Any = None
    analysis: Any = None
    loops: dict[str, Any] = field(default_factory=dict)
    loop_omega: Any = None
    verdict: str | None = None
    cancelled: bool = False

    @property
    def verdict_line(self) -> str:
        """One line for the dialog: verdict, margin, critical frequency, the worst Δ's largest
        contributors and warnings (`verdict_line`); "" when not run."""
        if not self.ok or self.analysis is None:
            return ""
        from ifl_nb.verdict import verdict_line

        return verdict_line(self.analysis)


def parse_number(text: str) -> float:
    """Parse what a user typed into a variation field.

    Accepts ordinary floats and Fortran ``D`` exponents (``0.5D-01``); blanks around the
    number are ignored.  Raises ValueError with a message for the user otherwise.
    """
    s = str(text).strip()
    if not s:
        raise ValueError("enter a number (0 when the parameter is known)")
    try:
        value = float(s.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise ValueError(f"{s!r} is not a number") from None
    if not math.isfinite(value):
        raise ValueError(f"{s!r} is not a finite number")
    return value


def new_uncertainties(vehicle: VehicleDataset, title: str = "") -> UncertaintyDataset:
    """A new uncertainty dataset for ``vehicle``: the vehicle's counts, all variations zero.

    Item names (surfaces, engines, tanks) and engine kinds/labels are copied from the
    vehicle so that the written dataset reads like the seed's.
    """
    unc = UncertaintyDataset(title=title)
    unc.mass.products_negated = vehicle.mass.products_negated
    unc.surfaces = [ControlSurface(name=s.name) for s in vehicle.surfaces]
    unc.engines = [Engine(name=e.name, kind=e.kind, label=e.label) for e in vehicle.engines]
    unc.wheels = [ReactionWheel() for _ in vehicle.wheels]
    unc.cmgs = [SingleGimbalCMG() for _ in vehicle.cmgs]
    unc.slosh = [SloshTank(name=t.name) for t in vehicle.slosh]
    return unc


def _path(attr: str, comp: int | None) -> tuple[Any, ...]:
    return (attr,) if comp is None else (attr, comp)


class UncertaintyEditor:
    """The uncertainty dialog's model: nominal vehicle + modal data + the set being edited.

    Parameters
    ----------
    inp_file : path of the ``.Inp`` file, or an `ifl_nb.inp.InpFile` already read.
    vehicle_title : title of the ``FLIGHT VEHICLE INPUT DATA`` set.
    uncertainty_title : title of an existing uncertainty set to edit; None starts a new
        set (all variations zero, empty title: set it with `set_title`).

    Notes
    -----
    Typed values are *pending* until `update` commits them ("Update Data"); pending
    values survive switching tabs (they are kept here, not in the widgets).  `save`
    commits the pending values first.  Observers registered with `observe` are called
    as ``callback(event, key)`` with event one of ``"variation"``, ``"title"``,
    ``"comments"``, ``"update"``, ``"save"``, ``"run"``.
    """

    def __init__(
        self,
        inp_file: str | Path | Any,
        vehicle_title: str,
        uncertainty_title: str | None = None,
    ) -> None:
        from ifl_nb.inp import read_inp

        inp = read_inp(inp_file) if isinstance(inp_file, str | Path) else inp_file
        vehicle = inp.vehicle(vehicle_title)
        modes = None
        if vehicle.n_modes and vehicle.modal_title:
            modes = inp.modes(vehicle.modal_title)
        unc = inp.uncertainties(uncertainty_title) if uncertainty_title is not None else None
        self._init(vehicle, modes, unc, inp)

    @classmethod
    def from_datasets(
        cls,
        vehicle: VehicleDataset,
        modes: ModalDataset | None = None,
        uncertainties: UncertaintyDataset | None = None,
        inp: Any = None,
    ) -> UncertaintyEditor:
        """An editor on datasets already in memory (``inp``: the `InpFile` to save into,
        or a path; None when the set is not to be saved)."""
        self = cls.__new__(cls)
        self._init(vehicle, modes, uncertainties, inp)
        return self

    def _init(self, vehicle, modes, unc, inp) -> None:
        self.vehicle: VehicleDataset = vehicle
        self.modes: ModalDataset | None = modes
        if isinstance(inp, str | Path):  # read now: Save checks the file against this reading
            from ifl_nb.inp import read_inp

            inp = read_inp(inp, validate=False)
        self._inp = inp
        self.existing = unc is not None
        # the title the set has in the file (None for a set never saved)
        self._saved_title: str | None = unc.title if unc is not None else None
        self._committed: UncertaintyDataset = (
            copy.deepcopy(unc) if unc is not None else new_uncertainties(vehicle)
        )
        self._flex: dict[int, list[float]] = {
            f.mode: [float(f.freq), float(f.zeta)] for f in self._committed.flex
        }
        self._pending: dict[str, float] = {}
        self._invalid: dict[str, str] = {}
        self._pending_title: str | None = None
        self._pending_comments: list[str] | None = None
        self._observers: list[Callable[[str, str | None], None]] = []
        # the set as it is in the file (or as it started, for a new set): Exit asks first
        # when the screen differs from it
        self._saved_state: UncertaintyDataset = self.dataset

    # ----------------------------------------------------------------- observers
    def observe(self, callback: Callable[[str, str | None], None]) -> None:
        """Call ``callback(event, key)`` after every change of the model."""
        self._observers.append(callback)

    def _notify(self, event: str, key: str | None = None) -> None:
        for cb in list(self._observers):
            cb(event, key)

    # ----------------------------------------------------------------- file info
    @property
    def path(self) -> Path | None:
        """The input file this set is saved into (None for in-memory datasets)."""
        if self._inp is None:
            return None
        if isinstance(self._inp, str | Path):
            return Path(self._inp)
        return Path(self._inp.path)

    @property
    def dataset(self) -> UncertaintyDataset:
        """The committed uncertainty dataset (a copy; flex list rebuilt, sorted by mode)."""
        ds = copy.deepcopy(self._committed)
        ds.flex = [
            FlexUncertainty(mode=n, freq=f, zeta=z)
            for n, (f, z) in sorted(self._flex.items())
            if f != 0.0 or z != 0.0
        ]
        return ds

    # ----------------------------------------------------------------- title, comments
    @property
    def title(self) -> str:
        """The title as shown (pending if typed, else committed)."""
        return self._pending_title if self._pending_title is not None else self._committed.title

    def set_title(self, text: str) -> None:
        """Type a title (pending until `update`)."""
        self._pending_title = str(text).strip()
        self._notify("title")

    @property
    def comments(self) -> str:
        """User comments as one text, a line each, without the leading ``!``."""
        lines = (
            self._pending_comments
            if self._pending_comments is not None
            else self._committed.comments
        )
        return "\n".join(line[1:].lstrip() if line.startswith("!") else line for line in lines)

    def set_comments(self, text: str) -> None:
        """Type the user comments (pending until `update`); stored as ``! `` lines."""
        lines = [ln.rstrip() for ln in str(text).splitlines()]
        while lines and not lines[-1]:
            lines.pop()
        self._pending_comments = ["! " + ln if ln else "!" for ln in lines]
        self._notify("comments")

    # ----------------------------------------------------------------- tabs
    @property
    def tabs(self) -> tuple[str, ...]:
        return TABS

    def item_count(self, tab: str) -> int:
        """How many items a multi-item tab has (1 for single-group tabs)."""
        self._check_tab(tab)
        if tab in _LIST_TABS:
            return len(getattr(self.vehicle, _LIST_TABS[tab][0]))
        if tab == "Flex Modes":
            return self.n_modes
        if tab == "Double Gimbal CMG System":
            return 0
        return 1

    @property
    def n_modes(self) -> int:
        """Number of flex modes of the vehicle (0 when rigid or without modal data)."""
        if not self.vehicle.n_modes or self.modes is None:
            return 0
        return min(self.vehicle.n_modes, len(self.modes.modes))

    def tab_available(self, tab: str) -> bool:
        """False for tabs of components the vehicle does not have."""
        return self.item_count(tab) > 0

    def tab_message(self, tab: str) -> str:
        """The line at the top of a tab: "This Vehicle has 3 Reaction/Momentum Wheels",
        or "This vehicle has no ..." for an absent component ("" for the plain tabs)."""
        self._check_tab(tab)
        n = self.item_count(tab)
        if tab in _NO_TEXT and n == 0:
            return _NO_TEXT[tab]
        if tab in _LIST_TABS:
            return f"This Vehicle has {n} {_LIST_TABS[tab][1]}"
        if tab == "Flex Modes":
            return f"This Vehicle has {n} Flexible Modes"
        return ""

    def item_label(self, tab: str, item: int) -> str:
        """Heading of one item of a multi-item tab, e.g. "Parameters for RW No: 2"."""
        if tab not in _LIST_TABS:
            raise ValueError(f"tab {tab!r} has no items")
        attr, _, noun = _LIST_TABS[tab]
        items = getattr(self.vehicle, attr)
        if not 0 <= item < len(items):
            raise IndexError(f"{tab}: item {item} out of range 0..{len(items) - 1}")
        name = getattr(items[item], "name", "")
        return f"{noun} No: {item + 1}" + (f" ({name})" if name else "")

    def summary(self) -> dict[str, bool]:
        """The read-only check boxes at the top of the dialog."""
        v = self.vehicle
        return {
            "engines": bool(v.engines),
            "engines_twd": bool(v.engines and v.engines_twd),
            "wheels": bool(v.wheels),
            "bending_modes": self.n_modes > 0,
            "surfaces": bool(v.surfaces),
            "surfaces_twd": bool(v.surfaces and v.surfaces_twd),
            "cmgs": bool(v.cmgs),
            "slosh": bool(v.slosh),
        }

    def _check_tab(self, tab: str) -> None:
        if tab not in TABS:
            raise ValueError(f"unknown tab {tab!r}; the tabs are: {', '.join(TABS)}")

    def fields(self, tab: str, item: int | None = None) -> list[Field]:
        """The rows of ``tab`` (all items, or the one ``item``), in dialog order."""
        self._check_tab(tab)
        out: list[Field] = []
        if tab == "Flex Modes":
            numbers = range(1, self.n_modes + 1) if item is None else [item]
            for n in numbers:
                for part, label, unit, check in (
                    ("freq", f"Mode {n} Frequency", "rad/sec", ""),
                    ("zeta", f"Mode {n} Damping", "-", "damping"),
                ):
                    key = f"flex[{n}].{part}"
                    out.append(
                        Field(key, label, unit, self.nominal(key), self.variation(key), n, check)
                    )
            return out
        if tab not in _GROUPS:
            return out
        group, specs = _GROUPS[tab]
        if tab in _LIST_TABS:
            count = len(getattr(self.vehicle, group))
            indices = range(count) if item is None else [item]
            prefixes = [(f"{group}[{i}].", i) for i in indices]
        else:
            prefixes = [(f"{group}.", None)]
        for prefix, i in prefixes:
            for attr, label, unit, check in specs:
                key = prefix + attr
                out.append(
                    Field(key, label, unit, self.nominal(key), self.variation(key), i, check)
                )
        return out

    def keys(self) -> list[str]:
        """Every field key of the vehicle, in tab order."""
        return [f.key for tab in TABS for f in self.fields(tab)]

    # ----------------------------------------------------------------- values
    def _resolve(self, key: str) -> tuple[str, int | None, str, int | None]:
        m = _KEY_RE.match(key)
        if m is None:
            raise KeyError(f"malformed field key {key!r}")
        group, index, attr, comp = m["group"], m["index"], m["attr"], m["comp"]
        idx = int(index) if index is not None else None
        cmp = int(comp) if comp is not None else None
        if group == "flex":
            if idx is None or attr not in ("freq", "zeta") or cmp is not None:
                raise KeyError(f"malformed flex key {key!r} (expected 'flex[N].freq|zeta')")
            if not 1 <= idx <= self.n_modes:
                raise KeyError(f"{key!r}: the vehicle has flex modes 1..{self.n_modes}")
            return group, idx, attr, None
        specs = {s[0] for tab, (g, sp) in _GROUPS.items() if g == group for s in sp}
        full = attr + (f"[{cmp}]" if cmp is not None else "")
        if full not in specs:
            raise KeyError(f"unknown field key {key!r}")
        if group in ("surfaces", "engines", "wheels", "cmgs", "slosh"):
            n = len(getattr(self.vehicle, group))
            if idx is None or not 0 <= idx < n:
                raise KeyError(f"{key!r}: the vehicle has {n} {group} (indices 0..{n - 1})")
        elif idx is not None:
            raise KeyError(f"{key!r}: group {group!r} takes no index")
        return group, idx, attr, cmp

    def _spec(self, key: str) -> tuple[str, str, str]:
        group, idx, attr, comp = self._resolve(key)
        if group == "flex":
            if attr == "freq":
                return f"Mode {idx} Frequency", "rad/sec", ""
            return f"Mode {idx} Damping", "-", "damping"
        full = attr + (f"[{comp}]" if comp is not None else "")
        for g, specs in _GROUPS.values():
            if g == group:
                for a, label, unit, check in specs:
                    if a == full:
                        return label, unit, check
        raise KeyError(key)  # pragma: no cover - _resolve already checked

    def nominal(self, key: str) -> float:
        """The vehicle's nominal value of a field (rad/sec and zeta for flex modes)."""
        group, idx, attr, comp = self._resolve(key)
        if group == "flex":
            mode = self.modes.modes[idx - 1]
            return float(mode.frequency if attr == "freq" else mode.damping)
        obj = getattr(self.vehicle, group)
        if idx is not None:
            obj = obj[idx]
        return float(value_at(obj, _path(attr, comp)))

    def committed(self, key: str) -> float:
        """The committed (updated) variation of a field."""
        group, idx, attr, comp = self._resolve(key)
        if group == "flex":
            return self._flex.get(idx, [0.0, 0.0])[0 if attr == "freq" else 1]
        obj = getattr(self._committed, group)
        if idx is not None:
            obj = obj[idx]
        return float(value_at(obj, _path(attr, comp)))

    def variation(self, key: str) -> float:
        """The variation the dialog shows: pending when typed, else committed."""
        if key in self._pending:
            return self._pending[key]
        return self.committed(key)

    @property
    def pending(self) -> dict[str, float]:
        """Typed values not yet committed by `update` (a copy)."""
        return dict(self._pending)

    @property
    def invalid(self) -> dict[str, str]:
        """Fields whose last typed text was rejected: key -> text."""
        return dict(self._invalid)

    @property
    def dirty(self) -> bool:
        """True when there are typed values, a title or comments not yet updated."""
        return bool(
            self._pending or self._pending_title is not None or self._pending_comments is not None
        )

    def field_name(self, key: str) -> str:
        """The field as the dialog labels it, with its unit: ``"Ixx (slug-ft^2)"``."""
        label, unit, _ = self._spec(key)
        return f"{label} ({unit})" if unit and unit != "-" else label

    def refusal(self, action: str = "updated") -> str | None:
        """Why Update, Save or Run must refuse now (a field holds text that is not a
        number), naming each such field by its label and unit; None when all are valid."""
        if not self._invalid:
            return None
        bad = "; ".join(f"{self.field_name(k)} holds {v!r}" for k, v in self._invalid.items())
        return f"not {action}: correct the fields that are not numbers: {bad}"

    @property
    def unsaved(self) -> bool:
        """True when the screen differs from the set in the file (typed or updated values,
        title, comments not yet saved): Exit asks before discarding them."""
        return bool(self.dirty or self._invalid) or self.dataset != self._saved_state

    def check(self, key: str, value: float) -> tuple[str, ...]:
        """Warnings for a variation ``value`` of field ``key`` (accepted but doubtful).

        Masses and inertias must stay positive, a damping variation should not exceed the
        nominal damping, and a variation larger than its nominal value is doubtful for
        frequencies (the mode would go below zero) and angular momenta.
        """
        label, unit, kind = self._spec(key)
        nominal = self.nominal(key)
        out: list[str] = []
        big = value != 0.0 and abs(value) > abs(nominal)
        u = f" {unit}" if unit and unit != "-" else ""
        if kind == "mass" and value != 0.0 and nominal - abs(value) <= 0.0:
            out.append(
                f"{label}: nominal {nominal:g}{u} minus the variation {abs(value):g} is "
                "not positive (a mass or inertia must stay > 0)"
            )
        if kind == "damping" and abs(value) > abs(nominal):
            out.append(
                f"{label}: the variation {abs(value):g} exceeds the nominal damping {nominal:g}"
            )
        if big and unit == "rad/sec" and "Frequency" in label:
            out.append(
                f"{label}: the variation {abs(value):g}{u} exceeds the nominal frequency "
                f"{nominal:g}{u}; the mode would go below zero ({nominal:g} - {abs(value):g} "
                f"= {nominal - abs(value):g}{u})"
            )
        if big and unit == "ft-lb-sec":
            out.append(
                f"{label}: the variation {abs(value):g}{u} exceeds the nominal momentum "
                f"{nominal:g}{u} (the momentum could reverse)"
            )
        return tuple(out)

    def set_variation(self, key: str, text: str | float) -> ValidationResult:
        """Type ``text`` into the variation field ``key``.

        A number is stored as pending (committed by `update`) and returned with any
        warnings; anything else is rejected with a message and the field keeps its
        previous value (the rejected text is remembered: `save` refuses while any field
        holds one).  Unknown keys raise KeyError.
        """
        self._resolve(key)
        try:
            value = parse_number(text) if isinstance(text, str) else float(text)
            if not math.isfinite(value):
                raise ValueError(f"{text!r} is not a finite number")
        except (TypeError, ValueError) as exc:
            self._invalid[key] = str(text)
            self._notify("variation", key)
            return ValidationResult(key, False, error=str(exc))
        self._invalid.pop(key, None)
        if value == self.committed(key):
            self._pending.pop(key, None)
        else:
            self._pending[key] = value
        result = ValidationResult(key, True, value=value, warnings=self.check(key, value))
        self._notify("variation", key)
        return result

    def discard(self) -> None:
        """Drop every pending value, title and comment (back to the committed set)."""
        self._pending.clear()
        self._invalid.clear()
        self._pending_title = None
        self._pending_comments = None
        self._notify("update")

    def update(self) -> list[str]:
        """Commit the pending values, title and comments ("Update Data").

        Returns the list of committed keys.  Refused while a field holds a rejected text
        (nothing is committed, [] is returned; `refusal` says which fields): the dialog
        commits exactly what its fields show.
        """
        if self._invalid:
            return []
        done = []
        for key, value in self._pending.items():
            group, idx, attr, comp = self._resolve(key)
            if group == "flex":
                self._flex.setdefault(idx, [0.0, 0.0])[0 if attr == "freq" else 1] = value
            else:
                obj = getattr(self._committed, group)
                if idx is not None:
                    obj = obj[idx]
                assign(obj, _path(attr, comp), value)
            done.append(key)
        self._pending.clear()
        if self._pending_title is not None:
            self._committed.title = self._pending_title
            self._pending_title = None
        if self._pending_comments is not None:
            self._committed.comments = list(self._pending_comments)
            self._pending_comments = None
        self._notify("update")
        return done

    def nonzero(self) -> dict[str, float]:
        """The committed non-zero variations: key -> value (the parameters that vary)."""
        return {k: self.committed(k) for k in self.keys() if self.committed(k) != 0.0}

    # ----------------------------------------------------------------- text, save
    def dataset_text(self) -> str:
        """The committed dataset rendered as it will be written ("Edit Input File")."""
        from ifl_nb.inp import write_dataset

        return write_dataset(self.dataset)

    def apply_text(self, text: str) -> SaveResult:
        """Replace the set by the dataset ``text`` typed in "Edit Input File" (committed, not
        yet saved).

        Refused (ok False, the set unchanged) when the text does not parse as exactly one
        uncertainty dataset, or does not fit the vehicle (counts of surfaces, engines,
        wheels, CMGs, slosh masses; flex mode numbers).  Pending and rejected typed values
        are dropped: the text is what the screen shows.
        """
        from ifl_nb.inp import InpError, parse_inp
        from ifl_nb.inp.inpfile import uncertainty_mismatches

        try:
            inp = parse_inp(str(text), "<Edit Input File>", validate=False)
        except InpError as exc:
            return SaveResult(False, f"not applied: {exc}")
        sets = [e for e in inp.entries if e.kind == "uncertainty"]
        if len(sets) != 1 or len(inp.entries) != 1:
            return SaveResult(
                False,
                "not applied: the text must hold exactly one parameter uncertainties data set "
                f"(found {len(sets)} uncertainty set(s) among {len(inp.entries)} dataset(s))",
            )
        ds = inp.uncertainties(sets[0].title)
        bad = uncertainty_mismatches(self.vehicle, ds)
        if not bad and any(f.mode > self.n_modes for f in ds.flex):
            bad = [("flex", f"flex mode numbers within 1..{self.n_modes}", "")]
        if bad:
            _, expected, found = bad[0]
            return SaveResult(False, f"not applied: expected {expected}, found {found}")
        self._committed = ds
        self._flex = {f.mode: [float(f.freq), float(f.zeta)] for f in ds.flex}
        self._pending.clear()
        self._invalid.clear()
        self._pending_title = None
        self._pending_comments = None
        self._notify("update")
        return SaveResult(True, f"applied the edited text of {ds.title!r} (not saved yet)")

    def save(self) -> SaveResult:
        """Commit pending values and write the set into the input file ("Save in File").

        Refused (ok False, with the reason) when a field holds a rejected text, the title
        is empty, another uncertainty set of the file already has this title, the editor
        has no file, or `ifl_nb.inp.save_uncertainties` raises an `InpError` (its message
        is reported, e.g. the file changed on disk since it was read).
        """
        refused = self.refusal("saved")
        if refused:
            return SaveResult(False, refused)
        self.update()
        ds = self.dataset
        if not ds.title.strip():
            return SaveResult(False, "not saved: enter a title for the uncertainties set")
        if self._inp is None:
            return SaveResult(False, "not saved: this editor has no input file")
        from ifl_nb.inp import InpError, save_uncertainties

        inp = self._inp
        path = Path(inp.path)
        if ds.title != self._saved_title and ds.title in inp.titles("uncertainty"):
            return SaveResult(
                False,
                f"not saved: {path.name} already has an uncertainty set titled {ds.title!r}; "
                "choose another title",
                path,
            )
        try:
            self._inp = save_uncertainties(path, ds, expected=inp, original=self._saved_title)
        except InpError as exc:
            return SaveResult(False, f"not saved: {exc}", path)
        self._saved_title = ds.title
        self._saved_state = copy.deepcopy(ds)
        self.existing = True
        msg = f"saved {ds.title!r} in {path}"
        if path.is_symlink():
            msg += f" (a link: written to its target {Path(os.path.realpath(path))})"
        self._notify("save")
        return SaveResult(True, msg, path)

    # ----------------------------------------------------------------- run
    def run(
        self,
        progress: Callable[[float, str], None] | None = None,
        *,
        omega: Iterable[float] | None = None,
        on_point: Callable[[str, str, float, float, float], None] | None = None,
        on_loops: Callable[[Any, dict[str, Any]], None] | None = None,
    ) -> RunResult:
        """Analyse the committed set ("Run"): :func:`ifl_nb.robustness.analyse` on the
        vehicle, this set and its modal data, plus the loop-at-a-time open-loop frequency
        responses for the Nichols and Bode charts.

        The same call as the notebooks and ``ifl-nb demo`` make, so the dialog gives the
        same pairs, grid and verdict for a file.  ``progress(fraction, message)`` is called
        as the steps go (0 ... 1).  The controller is the reference example's that matches
        the vehicle's content (:func:`ifl_nb.robustness.find_example`); when none matches
        the result says plainly "no controller available for this vehicle".  ``omega``
        (rad/sec) overrides the example's μ grid.  Never raises: a failure is reported in
        ``RunResult.message`` (only `RunCancelled`, raised by ``progress`` or in the Run's
        thread when the user cancels, passes through).  Like `save`, it commits the pending
        values first (and refuses while a field holds a rejected text).

        For live charts: ``on_point(part, kind, omega, upper, lower)`` is called as each μ
        grid frequency is solved (`ifl_nb.robustness.analyse`'s ``on_point``), and
        ``on_loops(loop_omega, loops)`` as soon as the loop-at-a-time responses are
        computed (before the Run returns).  Neither changes the result.
        """

        def step(frac: float, msg: str) -> None:
            if progress is not None:
                progress(frac, msg)

        refused = self.refusal("run")
        if refused:
            return RunResult(False, refused)
        self.update()
        step(0.0, "looking up the controller")
        from ifl_nb.robustness import find_example

        if find_example(self.vehicle) is None:
            step(1.0, NO_CONTROLLER)
            return RunResult(False, NO_CONTROLLER)
        if not self.nonzero():
            step(1.0, "no parameter varies")
            return RunResult(False, "no parameter varies: enter some variations first")
        try:
            result = self._run(step, omega, on_point, on_loops)
        except Exception as exc:  # reported in the dialog, not raised into the event loop
            step(1.0, "run failed")
            return RunResult(False, f"run failed: {type(exc).__name__}: {exc}")
        self._notify("run")
        return result

    def model_folder(self) -> Path | None:
        """Default folder of the Run's systems file and m-file: the ``.Inp`` file's (None
        for a set that has no file)."""
        p = self.path
        return None if p is None else p.resolve().parent

    def write_model(self, result: RunResult, folder: str | Path | None = None) -> ModelFiles:
        """Write the uncertain (IFL-augmented) model of a Run as Flixan's Run does: to the
        systems file ``<folder>/<stem of the .Inp>.Qdr`` (the system titled as the vehicle
        replaced, others kept; `ifl_nb.systems.write_system`) and to the MATLAB function
        m-file ``<folder>/<stem>_<pairs>Unc.m`` (`ifl_nb.systems.write_mfile`).

        ``folder`` defaults to the ``.Inp`` file's (`model_folder`); it is created when
        missing.  Never raises for a file-system problem or an unreadable systems file:
        the result says what failed (``ok`` False), nothing is half written (atomic
        writes; the m-file is written only after the systems file).
        """
        from ifl_nb.systems import SystemRecord, write_mfile, write_system

        if not result.ok or result.plant is None:
            return ModelFiles(False, "no model written: the Run gave no model")
        if folder is None or not str(folder).strip():
            folder = self.model_folder()
            if folder is None:
                return ModelFiles(False, "no model written: choose a folder (the set has no file)")
        folder = Path(str(folder).strip()).expanduser()
        plant = result.plant
        stem = self.path.stem if self.path is not None else "Vehicle"
        title = self.vehicle.title
        func = matlab_name(f"{stem}_{plant.n_pairs}Unc")
        comments = [f"! Uncertainties: {self.dataset.title}", "! written by the dialog's Run"]
        record = SystemRecord.from_statespace(
            plant.augmented, title, n_pairs=plant.n_pairs, comments=comments
        )
        qdr = folder / f"{stem}.Qdr"
        mfile = folder / f"{func}.m"
        try:
            folder.mkdir(parents=True, exist_ok=True)
            write_system(qdr, record)
            write_mfile(mfile, record, func)
        except (OSError, ValueError) as exc:  # SystemsFileError is a ValueError
            why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            return ModelFiles(
                False,
                f"could not write the model to {folder}: {why}",
                title=title,
                function_name=func,
            )
        nu, ny, nx = record.shape
        msg = (
            f"uncertain model ({nx} states, {nu - plant.n_pairs} + {plant.n_pairs} inputs, "
            f"{ny - plant.n_pairs} + {plant.n_pairs} outputs) written to {qdr} "
            f"(system {title!r}) and {mfile}"
        )
        return ModelFiles(True, msg, qdr, mfile, title, func)

    def _run(self, step: Callable[[float, str], None], omega, on_point, on_loops) -> RunResult:
        import numpy as np

        from ifl_nb.frequency import freqresp
        from ifl_nb.robustness import analyse

        om = None if omega is None else np.asarray(list(omega), float)
        an = analyse(
            self.vehicle,
            uncertainties=self.dataset,
            modes=self.modes,
            omega=om,
            progress=lambda f, m: step(0.9 * f, m),
            on_point=on_point,
        )
        step(0.9, "loop transfers for the Nichols and Bode charts")
        grid = np.concatenate([p.omega for p in an.parts.values()])
        grid = grid[grid > 0]
        lo, hi = np.log10(grid.min()), np.log10(grid.max())
        loop_omega = np.logspace(lo - 1.0, hi + 1.0, 2000)
        ctrl = an.controller
        loops: dict[str, Any] = {}
        for name in ctrl.loops:
            lt = ctrl.open_loop(an.plant.nominal, name)
            loops[name] = freqresp(lt, loop_omega)[:, 0, 0]
        if on_loops is not None:
            on_loops(loop_omega, loops)
        step(1.0, "done")
        closed = ctrl.close(an.plant)
        return RunResult(
            True, an.statement(), an.plant, closed, an, loops, loop_omega, verdict=an.verdict
        )
