"""Robustness sweeps: many cases, one :func:`ifl_nb.robustness.analyse` each.

A sweep is a list of :class:`Case` objects.  A case is shipped as *text*: the ``.Inp`` text
that holds its vehicle dataset, modal data and uncertainty set, the title of the vehicle to
analyse, the varied values (for the results table) and the controller policy:

``"redesign"`` (default)
    the reference example designs its controller on the case's own nominal model (the
    example's nominal dataset in the case text, which the varied values are applied to);
``"keep"``
    the controller is designed once on the sweep's *base* text (carried by the case as
    ``controller_text``) and kept for every case.

Case generators: :func:`dataset_cases` (every vehicle dataset of one or more files, in
file order), :func:`grid_cases` (the product of value lists by field path) and
:func:`list_cases` (explicit rows of values, e.g. CMG gimbal-angle configurations).  Field
paths are strings like ``"mass.ixx"``, ``"trajectory.qbar"``, ``"cmgs[0].delta0"``,
``"cmgs[2].gimbal_axis[1]"`` (the registry of :mod:`ifl_nb.fields`), and
``"uncertainty.scale"`` (a factor on every range of the uncertainty set).

:func:`run_sweep` runs the cases serially in-process, or on a Dask cluster with
``client=`` (a ``dask.distributed.Client``), with a progress bar counting cases.  Each
finished case is one row of a pandas DataFrame, written as it goes to a results *folder*:
one small Parquet part file per case (written atomically: a crash leaves no half-written
part), beside ``_sweep.json``, the sweep definition (a SHA-256 hash of the cases and
options) and its case keys.  Nothing is rewritten as the sweep grows.  An interrupted
sweep resumes without repeating a finished case; a results folder of a different sweep
definition is refused; :func:`read_results` (or ``pandas.read_parquet(folder)``) reads it
back as one DataFrame.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import itertools
import json
import math
import os
import re
import tempfile
import time
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

__all__ = [
    "Case",
    "SweepError",
    "SweepOptions",
    "check_results",
    "dataset_cases",
    "grid_cases",
    "list_cases",
    "parse_field_path",
    "plot_margin",
    "plot_margin_map",
    "read_results",
    "run_case",
    "run_sweep",
    "sweep_hash",
]

#: Name of the varied value that scales every range of the uncertainty set.
SCALE = "uncertainty.scale"
#: Parquet schema metadata key holding the sweep definition hash (in every part).
META_KEY = b"ifl_nb.sweep.definition"
#: The file of a results folder that names its sweep definition and case keys.
META_FILE = "_sweep.json"
#: Format name and version written in :data:`META_FILE`.
FORMAT = "ifl-nb sweep results"
VERSION = 2
#: File name prefix of the part files (one per finished case).
PART_PREFIX = "case-"
#: Result columns after the varied values.
RESULT_COLUMNS = (
    "case",
    "vehicle",
    "pairs",
    "mu_lower",
    "mu_upper",
    "margin_lower",
    "margin_upper",
    "critical_frequency_rad_s",
    "worst_part",
    "verdict",
    "seconds",
    "error",
)

Progress = Callable[[int, int], None]
Runner = Callable[["Case", "SweepOptions"], dict[str, Any]]


class SweepError(ValueError):
    """Bad sweep input (unknown field, value out of range, unusable results path...),
    raised before any case runs."""


@dataclass(frozen=True)
class Case:
    """One case of a sweep.

    Attributes
    ----------
    key : str
        Unique name of the case in its sweep (the resume key).
    text : str
        ``.Inp`` text with the vehicle dataset, its modal data and uncertainty set.
    vehicle : str
        Title of the vehicle dataset to analyse.
    values : dict
        Varied values, column name -> number (empty for a dataset case).
    controller_text : str or None
        None: the controller is re-designed on the case's nominal model; else the ``.Inp``
        text whose nominal model the (kept) controller is designed on.
    """

    key: str
    text: str
    vehicle: str
    values: dict[str, Any] = field(default_factory=dict)
    controller_text: str | None = None


@dataclass(frozen=True)
class SweepOptions:
    """Analysis options shared by every case (part of the sweep definition).

    Attributes
    ----------
    omega : tuple of float or None
        μ frequency grid, rad/s (None: the example's grid).  With ``certify`` the upper
        bound holds on the whole frequency axis whatever the grid; the grid only seeds it.
    complex_mu : bool
        Also compute complex μ (not in the row; costs time).
    ifl_options : dict
        Passed to :func:`ifl_nb.ifl.uncertainty_model`.
    certify : bool
        Certify the μ upper bound on the whole frequency axis (default True;
        :func:`ifl_nb.robustness.analyse`).  False: the bounds hold on the evaluated
        frequencies only.
    mu_options : dict
        Keyword arguments of :func:`ifl_nb.mu.robust_stability` (``cert_tol``,
        ``grid_accuracy``, ``refine``...), over the example's.  A coarse look can trade
        tightness for time, e.g. ``{"cert_tol": 0.05, "refine": False}``: a looser
        certified upper bound and no crossing search for a better lower bound.
    """

    omega: tuple[float, ...] | None = None
    complex_mu: bool = False
    ifl_options: dict[str, Any] = field(default_factory=dict)
    certify: bool = True
    mu_options: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if "certify" in self.mu_options:
            raise SweepError("SweepOptions: give certify=True/False, not mu_options['certify']")
        if not isinstance(self.certify, bool):
            raise SweepError(f"SweepOptions: certify must be True or False, got {self.certify!r}")

    def as_json(self) -> dict[str, Any]:
        """The options as JSON data (for the sweep definition hash; the options added
        later appear only when they differ from their defaults, so the hash of an earlier
        sweep is unchanged)."""
        out: dict[str, Any] = {
            "omega": None if self.omega is None else [float(w) for w in self.omega],
            "complex_mu": bool(self.complex_mu),
            "ifl_options": {k: repr(v) for k, v in sorted(self.ifl_options.items())},
        }
        if not self.certify:
            out["certify"] = False
        if self.mu_options:
            out["mu_options"] = {k: repr(v) for k, v in sorted(self.mu_options.items())}
        return out


# ------------------------------------------------------------------------ field paths
_TOKEN = re.compile(r"([A-Za-z_]\w*)((?:\[\d+\])*)")


def parse_field_path(path: str) -> tuple[Any, ...]:
    """``"cmgs[0].gimbal_axis[1]"`` -> ``("cmgs", 0, "gimbal_axis", 1)``.

    Raises
    ------
    SweepError
        When the text is not a field path.
    """
    out: list[Any] = []
    for part in path.split("."):
        m = _TOKEN.fullmatch(part)
        if m is None:
            raise SweepError(f"{path!r} is not a field path (e.g. 'mass.ixx', 'cmgs[0].delta0')")
        out.append(m.group(1))
        out += [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
    return tuple(out)


def _field_spec(path: str, vehicle: Any) -> tuple[tuple[Any, ...], Any]:
    """(path tuple, FieldSpec) of a vehicle field path, checked against the registry and
    the vehicle (list lengths, vector components)."""
    from ifl_nb.fields import FIELDS

    p = parse_field_path(path)
    group = p[0]
    items = [f for f in FIELDS if f.group == group]
    if not items:
        groups = ", ".join(dict.fromkeys(f.group for f in FIELDS))
        raise SweepError(f"unknown field path {path!r}: no group {group!r} (groups: {groups})")
    listed = isinstance(getattr(vehicle, group, None), list)
    rest = p[1:]
    if listed:
        if not rest or not isinstance(rest[0], int):
            raise SweepError(f"field path {path!r}: {group} is a list, give an index: {group}[0]")
        n = len(getattr(vehicle, group))
        if rest[0] >= n:
            raise SweepError(
                f"field path {path!r}: vehicle {vehicle.title!r} has {n} {group} "
                f"(indices 0 to {n - 1})"
            )
        rest = rest[1:]
    if not rest or not isinstance(rest[0], str):
        raise SweepError(f"field path {path!r}: name a field of {group}")
    spec = next((f for f in items if f.attr == rest[0]), None)
    if spec is None:
        names = ", ".join(f.attr for f in items)
        raise SweepError(f"unknown field path {path!r}: {group} has no field {rest[0]!r} ({names})")
    comp = rest[1:]
    if spec.is_vector:
        if len(comp) != 1 or not isinstance(comp[0], int) or comp[0] > 2:
            raise SweepError(f"field path {path!r}: {spec.attr} is a vector, add [0], [1] or [2]")
    elif comp:
        raise SweepError(f"field path {path!r}: {spec.attr} is a number, not a vector")
    return p, spec


def _check_value(path: str, spec: Any, value: Any) -> float:
    """The value as a float, refused when not finite or outside the field's range (the
    registry's ``"mass"`` check: a mass or inertia must stay > 0)."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise SweepError(f"{path} = {value!r}: not a number") from None
    if not math.isfinite(x):
        raise SweepError(f"{path} = {value!r}: not a finite number")
    if spec is not None and spec.check == "mass" and x <= 0.0:
        unit = f" {spec.unit}" if spec.unit else ""
        raise SweepError(f"{path} = {x:g}{unit}: out of range, a mass or inertia must be > 0")
    if spec is None and x < 0.0:  # the uncertainty scale
        raise SweepError(f"{path} = {x:g}: out of range, a scale on the ranges must be >= 0")
    return x


def _scaled(obj: Any, s: float) -> Any:
    """Every float of a dataset object multiplied by ``s`` (strings, ints, bools kept)."""
    if isinstance(obj, bool) or isinstance(obj, int | str) or obj is None:
        return obj
    if isinstance(obj, float):
        return obj * s
    if isinstance(obj, list):
        return [_scaled(v, s) for v in obj]
    if isinstance(obj, tuple):
        return tuple(_scaled(v, s) for v in obj)
    if dataclasses.is_dataclass(obj):
        new = copy.copy(obj)
        for f in dataclasses.fields(obj):
            if f.name not in ("title", "comments", "mode"):
                object.__setattr__(new, f.name, _scaled(getattr(obj, f.name), s))
        return new
    return obj


def _apply(text: str, targets: Sequence[str], values: Mapping[str, float], name: str) -> str:
    """``text`` with ``values`` (field path -> number) set in the vehicle datasets
    ``targets`` and the uncertainty scale applied to the set the first target references."""
    from ifl_nb.fields import assign
    from ifl_nb.inp import parse_inp, write_dataset

    inp = parse_inp(text, name, validate=False)
    scale = values.get(SCALE)
    if scale is not None:
        unc_title = inp.vehicle(targets[0]).uncertainty_title
        if unc_title is None:
            raise SweepError(f"vehicle {targets[0]!r} references no uncertainty set to scale")
        inp = inp.with_uncertainties(_scaled(inp.uncertainties(unc_title), float(scale)))
    paths = {k: parse_field_path(k) for k in values if k != SCALE}
    if not paths:
        return inp.text
    spans = []
    for title in targets:
        e = inp.entry(title, "vehicle")
        veh = copy.deepcopy(e.dataset)
        for k, p in paths.items():
            assign(veh, p, float(values[k]))
        new = write_dataset(veh)
        old = inp.text[e.start : e.end]
        if old.endswith(("\n", "\r")) and not new.endswith("\n"):
            new += "\n"
        spans.append((e.start, e.end, new.replace("\n", inp.newline)))
    out = inp.text
    for s, e_, new in sorted(spans, reverse=True):
        out = out[:s] + new + out[e_:]
    return out


def _read_text(source: str | Path) -> tuple[str, str]:
    from ifl_nb.inp import read_inp

    inp = read_inp(source)
    return inp.text, str(source)


def _targets(inp: Any, vehicle: str, controller: str) -> list[str]:
    """The vehicle datasets the values go to: the analysed one and, for a re-designed
    controller, the example's nominal dataset when the file holds it."""
    from ifl_nb.robustness import find_example

    out = [vehicle]
    if controller == "redesign":
        ex = find_example(inp.vehicle(vehicle))
        nominal = getattr(ex, "NOMINAL_TITLE", None) or getattr(ex, "VEHICLE_TITLE", None)
        if nominal and nominal != vehicle and nominal in inp.titles("vehicle"):
            out.append(nominal)
    return out


def _check_policy(controller: str) -> None:
    if controller not in ("redesign", "keep"):
        raise SweepError(f"controller policy must be 'redesign' or 'keep', got {controller!r}")


def _default_vehicle(inp: Any, vehicle: str | None) -> str:
    if vehicle is not None:
        if vehicle not in inp.titles("vehicle"):
            raise SweepError(f"{inp.path}: no vehicle dataset {vehicle!r}")
        return vehicle
    with_unc = [t for t in inp.titles("vehicle") if inp.vehicle(t).uncertainty_title]
    if len(with_unc) != 1:
        raise SweepError(f"{inp.path}: name the vehicle dataset to sweep (vehicle=...)")
    return with_unc[0]


def list_cases(
    source: str | Path,
    rows: Iterable[Mapping[str, float]],
    *,
    vehicle: str | None = None,
    controller: str = "redesign",
) -> list[Case]:
    """One case per row of values (field path -> number) applied to one vehicle dataset.

    Parameters
    ----------
    source : str or Path
        The ``.Inp`` file.
    rows : iterable of mapping
        Field path (``"cmgs[0].delta0"``; degrees, ft, slug... as the dataset stores them)
        or ``"uncertainty.scale"`` -> value.  Every row must name the same fields.
    vehicle : str, optional
        Vehicle dataset (default: the one that references an uncertainty set).
    controller : {"redesign", "keep"}
        Controller policy (module doc).

    Returns
    -------
    list of Case

    Raises
    ------
    SweepError
        Unknown field path, a value out of range, rows naming different fields.
    """
    from ifl_nb.inp import parse_inp

    _check_policy(controller)
    text, name = _read_text(source)
    inp = parse_inp(text, name, validate=False)
    vehicle = _default_vehicle(inp, vehicle)
    veh = inp.vehicle(vehicle)
    rows = [dict(r) for r in rows]
    if not rows:
        raise SweepError("a sweep needs at least one case")
    names = list(rows[0])
    specs = {k: (None if k == SCALE else _field_spec(k, veh)[1]) for k in names}
    targets = _targets(inp, vehicle, controller)
    cases = []
    for i, row in enumerate(rows):
        if list(row) != names:
            raise SweepError(f"row {i} names {list(row)}, row 0 names {names}")
        vals = {k: _check_value(k, specs[k], v) for k, v in row.items()}
        key = f"{i:05d} " + ", ".join(f"{k}={v:g}" for k, v in vals.items())
        cases.append(
            Case(
                key,
                _apply(text, targets, vals, name),
                vehicle,
                vals,
                text if controller == "keep" else None,
            )
        )
    return cases


def grid_cases(
    source: str | Path,
    grid: Mapping[str, Sequence[float]],
    *,
    vehicle: str | None = None,
    controller: str = "redesign",
) -> list[Case]:
    """One case per point of the product of value lists (first field varies slowest).

    ``grid``: field path -> values (see :func:`list_cases`).
    """
    names = list(grid)
    rows = [dict(zip(names, pt, strict=True)) for pt in itertools.product(*grid.values())]
    return list_cases(source, rows, vehicle=vehicle, controller=controller)


def dataset_cases(sources: str | Path | Sequence[str | Path], *, controller: str = "redesign"):
    """One case per vehicle dataset of one or more ``.Inp`` files, in file order.

    Each case ships its whole file text (vehicle, modal data, uncertainty sets); a vehicle
    without an uncertainty set gives a recorded error row when run.
    """
    from ifl_nb.inp import parse_inp

    _check_policy(controller)
    if isinstance(sources, str | Path):
        sources = [sources]
    cases = []
    for path in sources:
        text, name = _read_text(path)
        inp = parse_inp(text, name, validate=False)
        for title in inp.titles("vehicle"):
            key = f"{len(cases):05d} {Path(name).name}: {title}"
            cases.append(Case(key, text, title, {}, text if controller == "keep" else None))
    if not cases:
        raise SweepError("no vehicle dataset in " + ", ".join(map(str, sources)))
    return cases


# ------------------------------------------------------------------------ one case
_CONTROLLERS: dict[str, Any] = {}


def _kept_controller(text: str, vehicle: str) -> Any:
    """The example's controller designed on ``text``'s nominal model, cached per process."""
    from ifl_nb.inp import parse_inp
    from ifl_nb.robustness import example_controller, find_example

    key = _sha(vehicle + "\0" + text)
    if key not in _CONTROLLERS:
        with tempfile.TemporaryDirectory(prefix="ifl-nb-ctrl-") as tmp:
            path = Path(tmp) / "base.Inp"
            path.write_text(text, encoding="utf-8")
            inp = parse_inp(text, str(path))
            ex = find_example(inp.vehicle(vehicle))
            if ex is None:
                raise LookupError(f"no reference example matches vehicle {vehicle!r}")
            _CONTROLLERS[key] = example_controller(ex, path, inp)
    return _CONTROLLERS[key]


def _empty_row(case: Case) -> dict[str, Any]:
    row: dict[str, Any] = dict(case.values)
    row.update({c: np.nan for c in RESULT_COLUMNS})
    row.update(case=case.key, vehicle=case.vehicle, pairs=0, worst_part="", verdict="error")
    row["error"] = ""
    return row


def run_case(case: Case, options: SweepOptions) -> dict[str, Any]:
    """Analyse one case (:func:`ifl_nb.robustness.analyse`) and return its result row.

    The row holds the varied values, ``pairs``, the real μ bounds and the margin interval
    ``[margin_lower, margin_upper]`` and ``critical_frequency_rad_s`` of the worst part
    (largest μ upper bound), the ``verdict``, the wall time ``seconds`` and ``error``
    (empty, or the message of the exception that stopped the case: then ``verdict`` is
    ``"error"``).  Never raises for a failing analysis.
    """
    from ifl_nb.robustness import analyse

    row = _empty_row(case)
    t0 = time.perf_counter()
    try:
        ctrl = None
        if case.controller_text is not None:
            ctrl = _kept_controller(case.controller_text, case.vehicle)
        with tempfile.TemporaryDirectory(prefix="ifl-nb-case-") as tmp:
            path = Path(tmp) / "case.Inp"
            path.write_text(case.text, encoding="utf-8")
            omega = None if options.omega is None else np.asarray(options.omega, float)
            a = analyse(
                path,
                case.vehicle,
                controller=ctrl,
                omega=omega,
                complex_mu=options.complex_mu,
                certify=options.certify,
                mu_options=options.mu_options,
                **options.ifl_options,
            )
        parts = list(a.parts.values())
        analysed = [p for p in parts if p.real is not None]
        row.update(pairs=a.n_pairs, verdict=a.verdict)
        if analysed:
            worst = max(analysed, key=lambda p: p.real.mu_upper)
            r = worst.real
            row.update(
                mu_lower=float(r.mu_lower),
                mu_upper=float(r.mu_upper),
                margin_lower=float(r.margin_lower),
                margin_upper=float(r.margin_upper),
                critical_frequency_rad_s=float(r.critical_frequency),
                worst_part=worst.name,
            )
        unstable = [p.name for p in parts if p.real is None]
        if unstable:
            row["worst_part"] = unstable[0]
    except Exception as exc:  # recorded; the sweep goes on
        row.update(error=f"{type(exc).__name__}: {exc}", verdict="error")
    row["seconds"] = time.perf_counter() - t0
    return row


# ------------------------------------------------------------------------ results folder
def _sha(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def sweep_hash(cases: Sequence[Case], options: SweepOptions) -> str:
    """SHA-256 of the sweep definition: every case (key, text, vehicle, values, policy)
    and the options."""
    h = hashlib.sha256()
    h.update(json.dumps(options.as_json(), sort_keys=True).encode())
    for c in cases:
        ctrl = "" if c.controller_text is None else _sha(c.controller_text)
        head = [c.key, c.vehicle, sorted(c.values.items()), ctrl]
        h.update(json.dumps(head).encode())
        h.update(_sha(c.text).encode())
    return h.hexdigest()


def _need_pyarrow() -> Any:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as exc:  # pragma: no cover - dev extras bring it
        raise ImportError(
            'sweep results need pyarrow: python -m pip install pyarrow (or pip install -e ".[dev]")'
        ) from exc
    return pa, pq


def _part_name(key: str, digest: str) -> str:
    """File name of a case's part: the definition's and the case key's hash prefixes."""
    return f"{PART_PREFIX}{digest[:12]}-{_sha(key)[:16]}.parquet"


_STRINGS = ("case", "vehicle", "worst_part", "verdict", "error")


def _schema(varied: Sequence[str], digest: str) -> Any:
    """The one Arrow schema of every part of a sweep (varied values are float64)."""
    pa, _ = _need_pyarrow()
    fields = [pa.field(k, pa.float64()) for k in varied]
    for c in RESULT_COLUMNS:
        kind = pa.string() if c in _STRINGS else pa.int64() if c == "pairs" else pa.float64()
        fields.append(pa.field(c, kind))
    return pa.schema(fields, metadata={META_KEY: digest.encode()})


def _coerce(row: Mapping[str, Any], schema: Any) -> dict[str, Any]:
    """A runner's row on the schema: missing or NaN text is "", a missing number NaN;
    keys outside the schema are dropped."""
    pa, _ = _need_pyarrow()
    out: dict[str, Any] = {}
    for f in schema:
        v = row.get(f.name)
        missing = v is None or (isinstance(v, float) and math.isnan(v))
        if pa.types.is_string(f.type):
            out[f.name] = "" if missing else str(v)
        elif pa.types.is_integer(f.type):
            out[f.name] = 0 if missing else int(v)
        else:
            out[f.name] = math.nan if v is None else float(v)
    return out


def _atomic_write(path: Path, write: Callable[[Any], None]) -> None:
    """``write(binary file)`` to a hidden temporary file beside ``path``, flushed to disk,
    then renamed onto ``path``: readers see the old file or the whole new one, never a
    part of it; a crash leaves only the hidden ``.tmp`` file."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _write_part(folder: Path, row: dict[str, Any], schema: Any, digest: str) -> None:
    pa, pq = _need_pyarrow()
    table = pa.Table.from_pylist([row], schema=schema)
    _atomic_write(folder / _part_name(row["case"], digest), lambda fh: pq.write_table(table, fh))


def _write_meta(folder: Path, digest: str, keys: Sequence[str], varied: Sequence[str]) -> None:
    meta = {
        "format": FORMAT,
        "version": VERSION,
        "definition": digest,
        "varied": list(varied),
        "cases": list(keys),
    }
    text = json.dumps(meta, indent=1).encode()
    _atomic_write(folder / META_FILE, lambda fh: fh.write(text))


def _varied(cases: Sequence[Case]) -> list[str]:
    return list(dict.fromkeys(k for c in cases for k in c.values))


@dataclass
class _Folder:
    """What a results folder holds: its definition, the rows of its readable parts, and
    the parts it cannot use."""

    digest: str
    keys: list[str]
    varied: list[str]
    rows: list[dict[str, Any]]
    damaged: list[tuple[Path, str]]  # unreadable or inconsistent parts: (file, why)
    foreign: list[Path]  # parts of another definition or of no case of this one
    leftovers: list[Path]  # hidden temporary files of interrupted writes


def _read_meta(folder: Path) -> dict[str, Any]:
    meta_path = folder / META_FILE
    if not meta_path.is_file():
        raise SweepError(
            f"results folder {folder} is not a sweep results folder (no {META_FILE}): give "
            "an empty or new folder"
        )
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
        if meta.get("format") != FORMAT or not isinstance(meta.get("definition"), str):
            raise ValueError("not written by ifl_nb.sweep")
        if meta.get("version") != VERSION:
            raise ValueError(f"format version {meta.get('version')!r}, this is {VERSION}")
        keys, varied = list(meta["cases"]), list(meta["varied"])
    except (ValueError, KeyError, TypeError) as exc:
        raise SweepError(f"results folder {folder}: unusable {META_FILE} ({exc})") from exc
    return {"definition": meta["definition"], "cases": keys, "varied": varied}


def _scan(folder: Path) -> _Folder:
    """Read a results folder: the fast path reads every part as one dataset; when that
    fails or disagrees with the part names, every part is read alone to find the bad ones."""
    _, pq = _need_pyarrow()
    meta = _read_meta(folder)
    digest, keys, varied = meta["definition"], meta["cases"], meta["varied"]
    expected = {_part_name(k, digest): k for k in keys}
    files = sorted(folder.iterdir())
    parts = [f for f in files if f.name.startswith(PART_PREFIX) and f.suffix == ".parquet"]
    leftovers = [f for f in files if f.name.startswith(".") and f.suffix == ".tmp"]
    foreign = [f for f in parts if f.name not in expected]
    known = [f for f in parts if f.name in expected]
    rows: list[dict[str, Any]] = []
    damaged: list[tuple[Path, str]] = []
    try:
        import pyarrow.dataset as ds

        table = ds.dataset([str(f) for f in known], format="parquet").to_table() if known else None
        got = [] if table is None else table.column("case").to_pylist()
        if sorted(got) != sorted(expected[f.name] for f in known):
            raise ValueError("the parts' cases do not match their names")
        rows = [] if table is None else table.to_pylist()
    except Exception:  # find the bad parts one by one
        rows = []
        for f in known:
            try:
                t = pq.read_table(f)
            except Exception as exc:
                damaged.append((f, f"unreadable: {type(exc).__name__}: {exc}"))
                continue
            found = (t.schema.metadata or {}).get(META_KEY, b"").decode()
            if found != digest:
                foreign.append(f)
                continue
            cases = t.column("case").to_pylist() if "case" in t.column_names else []
            if cases != [expected[f.name]]:
                damaged.append((f, f"holds {cases!r}, not the case its name says"))
                continue
            rows += t.to_pylist()
    return _Folder(digest, keys, varied, rows, damaged, foreign, leftovers)


def _list(paths: Sequence[Path], n: int = 3) -> str:
    names = ", ".join(p.name for p in paths[:n])
    return names + (f" and {len(paths) - n} more" if len(paths) > n else "")


def _refuse_foreign(folder: Path, foreign: Sequence[Path]) -> None:
    if foreign:
        raise SweepError(
            f"results folder {folder} holds {len(foreign)} part(s) of a different sweep "
            f"definition ({_list(foreign)}): rows of two sweeps are never mixed; remove them "
            "or give another folder"
        )


def _read_file_v1(path: Path) -> tuple[pd.DataFrame, str | None]:
    """Rows and definition hash of a results file of the earlier single-file format."""
    _, pq = _need_pyarrow()
    table = pq.read_table(path)
    digest = (table.schema.metadata or {}).get(META_KEY)
    return table.to_pandas(), None if digest is None else digest.decode()


def read_results(path: str | Path) -> tuple[pd.DataFrame, str | None]:
    """The rows and the definition hash of a results folder (one row per finished case,
    in case order).

    Also reads a results *file* of the earlier single-file format (hash None when the
    file has none).

    Raises
    ------
    SweepError
        Nothing there, not a sweep results folder, or a part that cannot be used (damaged
        by a crash, or of another sweep definition): named, never left out silently.
        :func:`run_sweep` on the same folder runs a damaged part's case again.
    """
    path = Path(path)
    if path.is_file():
        try:
            return _read_file_v1(path)
        except Exception as exc:
            raise SweepError(f"{path} is not a sweep results file: {exc}") from exc
    if not path.is_dir():
        raise SweepError(f"no sweep results at {path}")
    found = _scan(path)
    _refuse_foreign(path, found.foreign)
    if found.damaged:
        bad = "; ".join(f"{p.name}: {why}" for p, why in found.damaged[:3])
        raise SweepError(
            f"results folder {path}: {len(found.damaged)} damaged part(s) ({bad}); run the "
            "same sweep again to redo those cases"
        )
    return _frame(found.rows, found.keys, found.varied), found.digest


@dataclass
class _Opened:
    kind: str  # "new", "folder" or "file" (the earlier single-file format)
    rows: list[dict[str, Any]]
    damaged: list[tuple[Path, str]] = field(default_factory=list)
    leftovers: list[Path] = field(default_factory=list)


def _probe(folder: Path, what: str) -> None:
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".ifl-nb-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise SweepError(f"results {what}: cannot write in {folder} ({exc.strerror})") from exc


def _different(path: Path, found: str | None, digest: str) -> SweepError:
    return SweepError(
        f"results {path} belong to a different sweep definition (hash "
        f"{(found or 'none')[:12]}, this sweep {digest[:12]}): give another path or delete "
        "them; rows of two sweeps are never mixed"
    )


def _open_results(path: Path, digest: str) -> _Opened:
    """Check a results path for a sweep of definition ``digest`` without changing it."""
    if path.is_file():
        _probe(path.parent, str(path))
        try:
            df, found = _read_file_v1(path)
        except Exception as exc:
            raise SweepError(f"results file {path} is not a sweep results file: {exc}") from exc
        if found != digest:
            raise _different(path, found, digest)
        return _Opened("file", df.to_dict("records"))
    if path.is_dir():
        if not any(path.iterdir()):
            _probe(path, str(path))
            return _Opened("new", [])
        found = _scan(path)
        if found.digest != digest:
            raise _different(path, found.digest, digest)
        _refuse_foreign(path, found.foreign)
        _probe(path, str(path))
        return _Opened("folder", found.rows, found.damaged, found.leftovers)
    folder = path.parent
    if not folder.is_dir():
        raise SweepError(f"results {path}: folder {folder} does not exist")
    _probe(folder, str(path))
    return _Opened("new", [])


def check_results(results: str | Path, cases: Sequence[Case], options: SweepOptions) -> int:
    """Check, without changing anything, that :func:`run_sweep` can use ``results`` for
    this sweep; return how many of its cases are finished there.

    Raises
    ------
    SweepError
        As :func:`run_sweep` would, before any case runs.
    """
    return len(_open_results(Path(results), sweep_hash(cases, options)).rows)


def _prepare(path: Path, opened: _Opened, digest: str, cases: Sequence[Case]) -> None:
    """Make ``path`` a results folder of this sweep: create it, convert a file of the
    earlier format, move damaged parts aside (their cases run again) and remove the
    temporary files of interrupted writes."""
    keys, varied = [c.key for c in cases], _varied(cases)
    if opened.kind == "new":
        path.mkdir(exist_ok=True)
        _write_meta(path, digest, keys, varied)
    elif opened.kind == "file":
        new = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".new"))
        schema = _schema(varied, digest)
        for row in opened.rows:
            _write_part(new, _coerce(row, schema), schema, digest)
        _write_meta(new, digest, keys, varied)
        old = path.with_name(f".{path.name}.{os.getpid()}.old")
        os.replace(path, old)
        os.replace(new, path)
        old.unlink()
    for f in opened.leftovers:
        f.unlink(missing_ok=True)
    if opened.damaged:
        for f, _ in opened.damaged:
            os.replace(f, f.with_name("_damaged-" + f.name))
        bad = "; ".join(f"{p.name}: {why}" for p, why in opened.damaged[:3])
        warnings.warn(
            f"results folder {path}: {len(opened.damaged)} damaged part(s) moved aside as "
            f"_damaged-* ({bad}); their cases run again",
            stacklevel=3,
        )


# ------------------------------------------------------------------------ running
def _progress(progress: Any, total: int, done: int) -> tuple[Callable[[int], None], Any]:
    """(update(done), close()) of the progress display chosen by ``progress``."""
    if progress is True:
        from tqdm.auto import tqdm

        bar = tqdm(total=total, initial=done, unit="case", desc="sweep", mininterval=0)

        def update(n: int) -> None:
            bar.update(n - bar.n)

        return update, bar.close
    if progress is None or progress is False:
        return (lambda n: None), (lambda: None)
    progress(done, total)
    return (lambda n: progress(n, total)), (lambda: None)


def run_sweep(
    cases: Sequence[Case],
    results: str | Path,
    *,
    options: SweepOptions | None = None,
    client: Any = None,
    progress: bool | Progress | None = True,
    runner: Runner = run_case,
    retries: int = 2,
) -> pd.DataFrame:
    """Run the cases not yet in ``results`` and return every row (one per case).

    Parameters
    ----------
    cases : sequence of Case
        The sweep (keys must be unique).
    results : str or Path
        Results folder (created when missing; its parent folder must exist).  Each
        finished case is one Parquet part file in it, written atomically, beside
        ``_sweep.json`` (the sweep definition, :func:`sweep_hash`, and its case keys):
        nothing is rewritten as the sweep grows.  When the folder exists it must belong to
        the same sweep definition; its finished cases are skipped.  Read it back with
        :func:`read_results` (or ``pandas.read_parquet(folder)``).  A results file of the
        earlier single-file format of the same sweep is converted to a folder.
    options : SweepOptions, optional
        Analysis options of every case.
    client : dask.distributed.Client, optional
        Run the cases on this Dask cluster (default: serially in this process).
    progress : bool or callable, default True
        True: a progress bar counting cases (``tqdm.auto``: a widget in Jupyter, text on
        the terminal's standard error), finished cases of a resumed sweep counted from the
        start; False or None: nothing; a callable: ``progress(done, total)`` in cases,
        called once at the start and after each case.
    runner : callable
        ``runner(case, options) -> row`` (default :func:`run_case`; a cheap one in tests).
        Keys of the row outside the results' columns are not kept.
    retries : int
        Dask retries of a case whose worker died; a case still lost is recorded as an
        error row.

    Returns
    -------
    pandas.DataFrame
        One row per case, in case order.

    Raises
    ------
    SweepError
        Duplicate keys, an unusable results path or one of another sweep, before any case
        runs.

    Warns
    -----
    UserWarning
        When parts damaged by a crash are found: they are moved aside (``_damaged-*``)
        and their cases run again.
    """
    options = options or SweepOptions()
    if not (progress is None or isinstance(progress, bool) or callable(progress)):
        raise TypeError(
            f"progress must be True (a bar), False or a callable progress(done, total), "
            f"got {progress!r}"
        )
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise SweepError(f"retries must be an integer >= 0, got {retries!r}")
    keys = [c.key for c in cases]
    if len(set(keys)) != len(keys):
        raise SweepError("case keys must be unique")
    path = Path(results)
    digest = sweep_hash(cases, options)
    opened = _open_results(path, digest)
    _prepare(path, opened, digest, cases)
    varied = _varied(cases)
    schema = _schema(varied, digest)
    rows = [_coerce(r, schema) for r in opened.rows]
    finished = {r["case"] for r in rows}
    todo = [c for c in cases if c.key not in finished]
    update, close = _progress(progress, len(cases), len(rows))

    def record(row: dict[str, Any]) -> None:
        row = _coerce(row, schema)
        _write_part(path, row, schema, digest)
        rows.append(row)
        update(len(rows))

    try:
        if client is None:
            for c in todo:
                record(runner(c, options))
        else:
            _run_dask(client, todo, options, runner, retries, record)
    finally:
        close()
    return _frame(rows, keys, varied)


def _run_dask(client, todo, options, runner, retries, record) -> None:
    from dask.distributed import as_completed

    by_future = {}
    for c in todo:
        fut = client.submit(runner, c, options, retries=retries, pure=False)
        by_future[fut] = c
    for fut in as_completed(list(by_future)):
        case = by_future[fut]
        try:
            row = fut.result()
        except Exception as exc:  # a worker died more than `retries` times, or the runner
            row = _empty_row(case)
            row["error"] = f"{type(exc).__name__}: {exc}"
        record(row)


def _frame(rows: list[dict[str, Any]], keys: Sequence[str], varied: Sequence[str]) -> pd.DataFrame:
    """Rows in case order (``keys``), varied values first, then :data:`RESULT_COLUMNS`."""
    order = {k: i for i, k in enumerate(keys)}
    df = pd.DataFrame(rows)
    if df.empty:
        return pd.DataFrame(columns=[*varied, *RESULT_COLUMNS])
    df = df.sort_values("case", key=lambda s: s.map(order)).reset_index(drop=True)
    cols = [*varied, *(k for k in df.columns if k not in RESULT_COLUMNS and k not in varied)]
    df["error"] = df["error"].fillna("").astype(str)
    return df[[*cols, *RESULT_COLUMNS]]


# ------------------------------------------------------------------------ plots
def plot_margin(df: pd.DataFrame, x: str, ax: Any = None) -> Any:
    """Margin interval (lower and upper bound of the real-μ stability margin) against the
    swept variable ``x``; 1 marks the uncertainty box as given.  Returns the Figure."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 3.6))
    ok = df[df["error"] == ""].sort_values(x)
    ax.fill_between(ok[x], ok["margin_lower"], np.minimum(ok["margin_upper"], 1e3), alpha=0.3)
    ax.plot(ok[x], ok["margin_lower"], "o-", label="margin lower bound")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="the uncertainty box")
    ax.set_xlabel(x)
    ax.set_ylabel("stability margin (box scale)")
    ax.legend()
    return ax.figure


def plot_margin_map(df: pd.DataFrame, x: str, y: str, ax: Any = None) -> Any:
    """Map of the margin lower bound over two swept variables (the 1 contour marked)."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(6.0, 4.8))
    table = df.pivot_table(index=y, columns=x, values="margin_lower", aggfunc="min")
    xs, ys, z = table.columns.to_numpy(float), table.index.to_numpy(float), table.to_numpy()
    mesh = ax.pcolormesh(xs, ys, z, shading="nearest", cmap="RdYlGn")
    ax.figure.colorbar(mesh, ax=ax, label="margin lower bound")
    if z.size > 3 and np.nanmin(z) < 1.0 < np.nanmax(z):
        ax.contour(xs, ys, z, levels=[1.0], colors="k")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    return ax.figure
