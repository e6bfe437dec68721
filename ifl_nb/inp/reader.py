"""Parse the text of an ``.Inp`` file into the dataclasses of :mod:`ifl_nb.inp.datasets`.

The grammar is documented in ``docs/inp_format.md``.  Every malformed input raises
:class:`~ifl_nb.inp.errors.InpError` naming the file, the line, the dataset and what
was expected; no other exception escapes :func:`parse_datasets`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

from ifl_nb.inp import layout as L
from ifl_nb.inp.datasets import (
    ACCEL_TYPES,
    ENGINE_TYPES,
    GYRO_AXES,
    GYRO_TYPES,
    Accelerometer,
    BatchDataset,
    BatchStep,
    ControlSurface,
    Dataset,
    Disturbance,
    Engine,
    FlexUncertainty,
    Gyro,
    MatlabConversion,
    ModalDataset,
    Mode,
    NodeShape,
    Options,
    ReactionWheel,
    SingleGimbalCMG,
    SloshTank,
    UncertaintyDataset,
    VehicleDataset,
)
from ifl_nb.inp.errors import InpError, InpWarning

# unambiguous (no two quantifiers compete for the same digits): linear in the token length
_NUM_RE = re.compile(r"^[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eEdD][+-]?\d+)?$", re.ASCII)
#: Longest line the reader accepts (Flixan's own lines are under 200 characters).
MAX_LINE_CHARS = 4096
_INT_RE = re.compile(r"^[+-]?\d{1,9}$", re.ASCII)
_SPLIT_RE = re.compile(r"[,\s]+")
_LINE_RE = re.compile(r"([^\r\n]*)(\r\n|\r|\n|$)")
_NUMBERED_RE = re.compile(
    r"^\s*(?P<label>.*?)\bNo\b\.?\s*[:#]?\s*(?P<n>\d{1,9})(?P<rest>.*)$", re.I
)
_CMG_HEAD_RE = re.compile(r"^\s*(?:SG)?CMG\b\s*(?:No\b\.?)?\s*[:#]?\s*(?P<n>\d{1,9})", re.I)
_NODE_RE = re.compile(r"\bnode\s*[:#]?\s*(\d{1,9})", re.I)
_MODE_RE = re.compile(r"^\s*MODE\s*#?\s*(?P<n>\d{1,9})\s*/\s*(?P<fem>\d{1,9})", re.I)
_TWD_RE = re.compile(r"^(with|no|without)?\s*twd$", re.I)


def tokens(text: str) -> list[str]:
    """Split a value field on blanks and/or commas (trailing commas allowed)."""
    return [t for t in _SPLIT_RE.split(text.strip()) if t]


def is_number(tok: str) -> bool:
    """True for a decimal number, Fortran ``D`` exponents included."""
    return bool(_NUM_RE.match(tok))


def to_float(tok: str) -> float:
    """Convert a token accepted by :func:`is_number` (``0.207D+00`` -> 0.207)."""
    return float(tok.replace("D", "E").replace("d", "e"))


@dataclass
class Line:
    """One physical line: 1-based number, text without its line ending, and the
    character offsets of the line (``end`` includes the line ending)."""

    no: int
    text: str
    start: int
    end: int


def split_lines(text: str) -> list[Line]:
    """Split on ``\\r\\n``, ``\\r`` or ``\\n`` only, keeping character offsets."""
    out: list[Line] = []
    pos = 0
    n = len(text)
    no = 0
    while pos < n:
        m = _LINE_RE.match(text, pos)
        assert m is not None
        no += 1
        out.append(Line(no, m.group(1), pos, m.end()))
        if m.end() == pos:  # pragma: no cover - defensive
            break
        pos = m.end()
    return out


def header_kind(text: str) -> str | None:
    """Dataset kind of a header line, or None."""
    s = text.lstrip("\ufeff").strip()
    for phrase, kind in L.HEADERS:
        if s.startswith(phrase):
            return kind
    return None


@dataclass
class Entry:
    """A parsed dataset with where it is in the file.

    first_line/last_line : 1-based, inclusive (header line .. last non-blank line)
    start/end : character offsets of that span in the text (``end`` after the last
        line's line ending)
    line_of : line numbers of notable lines (``"title"``, count lines, references)
    findings : the authoring findings of the dataset (:class:`InpWarning`), see
        :func:`label_findings`
    """

    dataset: Dataset
    first_line: int
    last_line: int
    start: int
    end: int
    line_of: dict[str, int] = field(default_factory=dict)
    findings: list[InpWarning] = field(default_factory=list)

    @property
    def kind(self) -> str:
        return self.dataset.kind

    @property
    def title(self) -> str:
        return self.dataset.title


# --------------------------------------------------------------------------------------
# Line cursor over one dataset
# --------------------------------------------------------------------------------------


class _Cursor:
    """The significant (non-blank, non-comment) lines of one dataset after its title."""

    def __init__(self, lines: list[Line], path: str, title: str | None, last_no: int) -> None:
        self.items = lines
        self.i = 0
        self.path = path
        self.title = title
        self.last_no = last_no
        self.findings: list[InpWarning] = []

    # -- navigation
    def peek(self) -> Line | None:
        return self.items[self.i] if self.i < len(self.items) else None

    def next(self) -> Line | None:
        ln = self.peek()
        if ln is not None:
            self.i += 1
        return ln

    def at_end(self) -> bool:
        return self.i >= len(self.items)

    # -- errors
    def error(self, expected: str, ln: Line | None = None, found: str | None = None) -> InpError:
        if ln is None:
            ln = self.peek()
        if ln is None:
            return InpError(
                expected,
                path=self.path,
                line=self.last_no,
                dataset=self.title,
                found="end of dataset" if found is None else found,
            )
        return InpError(
            expected,
            path=self.path,
            line=ln.no,
            dataset=self.title,
            found=ln.text.strip() if found is None else found,
        )

    def warn(self, text: str, ln: Line | int) -> None:
        """Record an authoring finding (an :class:`InpWarning`) at line ``ln``."""
        no = ln if isinstance(ln, int) else ln.no
        self.findings.append(InpWarning(text, path=self.path, line=no, dataset=self.title))

    def require(self, expected: str) -> Line:
        ln = self.next()
        if ln is None:
            raise self.error(expected)
        return ln

    # -- values
    def _continuation(self) -> list[str] | None:
        ln = self.peek()
        if ln is None or ":" in ln.text:
            return None
        toks = tokens(ln.text)
        if toks and all(is_number(t) for t in toks):
            return toks
        return None

    def value_tokens(self, ln: Line, n: int | None, what: str) -> list[str]:
        """The value tokens of ``label : values`` line ``ln`` plus continuation lines.

        With ``n`` given, numeric-only lines are appended while fewer than ``n`` values
        were found; with ``n=None`` all following numeric-only lines are appended.
        """
        parts = ln.text.rsplit(":", 1)
        if len(parts) != 2:
            raise self.error(f"{what} as 'label : values'", ln)
        toks = tokens(parts[1])
        while n is None or len(toks) < n:
            more = self._continuation()
            if more is None:
                break
            self.next()
            toks.extend(more)
        return toks

    def floats(self, ln: Line, n: int | None, what: str, toks: list[str] | None = None) -> list:
        if toks is None:
            toks = self.value_tokens(ln, n, what)
        if n is not None and len(toks) != n:
            raise self.error(f"{n} values for {what}, got {len(toks)}", ln)
        return [self.number(t, what, ln) for t in toks]

    def number(self, tok: str, what: str, ln: Line) -> float:
        if not is_number(tok):
            raise self.error(f"a number in {what}", ln, found=tok)
        x = to_float(tok)
        if not math.isfinite(x):
            raise self.error(f"a finite number in {what}", ln, found=tok)
        return x

    def integer(self, tok: str, what: str, ln: Line, *, minimum: int = 0) -> int:
        if not _INT_RE.match(tok):
            raise self.error(f"an integer for {what}", ln, found=tok)
        v = int(tok)
        if v < minimum:
            raise self.error(f"{what} >= {minimum}", ln, found=tok)
        return v


_BRACES_RE = re.compile(r"\{([^{}]*)\}")
_PRODUCT_RE = re.compile(r"(-?)\s*i(xy|xz|yz)\b")
#: Magnitudes beyond this are flagged (nothing physical in ft/slug/lb/s units comes near).
FLAG_MAGNITUDE = 1e30


def name_list(label: str) -> list[str] | None:
    """The ``{a, b, ...}`` name list of a label, normalised (lower case, no blanks), or
    None when the label has none."""
    m = _BRACES_RE.search(label)
    if m is None:
        return None
    return ["".join(x.split()).lower() for x in m.group(1).split(",") if x.strip()]


def label_findings(text: str, spec: L.LineSpec) -> list[str]:
    """How the label of a ``label : values`` line differs from the canonical label of
    ``spec``: a ``{...}`` name list that places a name elsewhere than the canonical one or
    has another length (values are read by position, see :func:`_misplaced`), or an
    inertia line whose products are neither all plain (``Ixy, Ixz, Iyz``) nor all negated
    (``-Ixy, -Ixz, -Iyz``)."""
    label = text.rsplit(":", 1)[0]
    out = []
    have, want = name_list(label), name_list(spec.label)
    if have is not None and want is not None and _misplaced(have, want):
        out.append(
            f"the name list {{{', '.join(have)}}} differs from the canonical "
            f"{{{', '.join(want)}}} of {spec.what}: the values are read by position, in the "
            "canonical order"
        )
    if spec is L.INERTIA:
        prods = _PRODUCT_RE.findall(L.norm_label(label))
        signs = {sign for sign, _ in prods}
        names = [p for _, p in prods]
        if names != ["xy", "xz", "yz"] or len(signs) != 1:
            how = "negated (-Ixy, -Ixz, -Iyz)" if "-ixy" in _label_key(label) else "as given"
            out.append(
                "the products of inertia in the label are neither 'Ixy, Ixz, Iyz' nor "
                f"'-Ixy, -Ixz, -Iyz' (found {', '.join(s + 'I' + p for s, p in prods) or 'none'}"
                f"): the values are read {how}, by whether '-Ixy' is in the label"
            )
    return out


def _misplaced(have: list[str], want: list[str]) -> bool:
    """A name list that would put a value in another field: a different length, or a
    canonical name at another position (a misspelt name alone, e.g. ``Cz_g`` for
    ``Cz_q`` in the seed's own files, is not a finding)."""
    if len(have) != len(want):
        return True
    return any(name in want and want.index(name) != k for k, name in enumerate(have))


def _label_key(label: str) -> str:
    return L.norm_label(label).replace(" ", "")


def _check_values(cur: _Cursor, ln: Line, spec: L.LineSpec, vals: list[float]) -> None:
    """Authoring findings of one fixed line: its label, and magnitudes beyond
    ``FLAG_MAGNITUDE``."""
    for text in label_findings(ln.text, spec):
        cur.warn(text, ln)
    for name, x in zip(_field_names(spec), vals, strict=False):
        if abs(x) > FLAG_MAGNITUDE:
            cur.warn(
                f"{name} = {x:g} is beyond {FLAG_MAGNITUDE:g} in {spec.what}: no physical "
                "quantity in these units comes near (a typo in the exponent?)",
                ln,
            )


#: Vehicle fields no file can give a negative value for (line key -> field names).
_NON_NEGATIVE = {
    "mass": ("mass",),
    "inertia": ("ixx", "iyy", "izz"),
    "mach": ("mach", "velocity"),
}


def _check_physical(cur: _Cursor, ln: Line, spec: L.LineSpec, vals: list[float]) -> None:
    """Refuse a negative mass, moment of inertia, Mach number or velocity (a vehicle
    dataset's line ``ln``): no file can mean one."""
    bad = _NON_NEGATIVE.get(spec.key, ())
    for name, x in zip(_field_names(spec), vals, strict=False):
        if name in bad and x < 0:
            raise cur.error(f"{name} >= 0 in {spec.what}", ln, found=f"{name} = {x:g}")


def _field_names(spec: L.LineSpec) -> list[str]:
    out = []
    for f in spec.fields:
        if f.endswith("*3"):
            out += [f"{f[:-2]}[{k}]" for k in range(3)]
        else:
            out.append(f)
    return out


def _label(ln: Line) -> str:
    parts = ln.text.rsplit(":", 1)
    return L.norm_label(parts[0]) if len(parts) == 2 else L.norm_label(ln.text)


def _assign(obj: Any, fields: tuple[str, ...], values: list[float]) -> None:
    k = 0
    for f in fields:
        if f.endswith("*3"):
            setattr(obj, f[:-2], tuple(values[k : k + 3]))
            k += 3
        else:
            setattr(obj, f, values[k])
            k += 1


def _classify(ln: Line, specs: tuple[L.LineSpec, ...]) -> L.LineSpec | None:
    if ":" not in ln.text:
        return None
    lab = _label(ln)
    for spec in specs:
        if spec.pattern.search(lab):
            return spec
    return None


def _read_block(
    cur: _Cursor,
    obj: Any,
    specs: tuple[L.LineSpec, ...],
    required: tuple[L.LineSpec, ...],
    what: str,
    stop: Any,
    line_of: dict[str, int] | None = None,
    prefix: str = "",
) -> None:
    """Read fixed lines identified by key words, in any order, until a line that is
    not one of ``specs`` (or ``stop(line)`` is true); then demand the required ones."""
    seen: dict[str, int] = {}
    while True:
        ln = cur.peek()
        if ln is None or stop(ln):
            break
        spec = _classify(ln, specs)
        if spec is None or spec.key in seen:
            break
        cur.next()
        vals = cur.floats(ln, L.n_values(spec), spec.what)
        _check_values(cur, ln, spec, vals)
        target = obj if spec.group is None else getattr(obj, spec.group)
        _assign(target, spec.fields, vals)
        seen[spec.key] = ln.no
        if line_of is not None:
            line_of[prefix + spec.key] = ln.no
    for spec in required:
        if spec.key not in seen:
            ln = cur.peek()
            extra = ""
            if (
                ln is not None
                and not stop(ln)
                and (s := _classify(ln, specs)) is not None
                and s.key in seen
            ):
                extra = f" (the {s.key} line was already given on line {seen[s.key]})"
            raise cur.error(f"{spec.what} of {what}{extra}")


# --------------------------------------------------------------------------------------
# Group starts
# --------------------------------------------------------------------------------------


def _count_kind(ln: Line) -> str | None:
    if ":" not in ln.text:
        return None
    lab = _label(ln)
    if not lab.startswith("number of"):
        return None
    for kind, pat in L.COUNT_PATTERNS:
        if pat.search(lab):
            return kind
    return None


def _is_group_start(ln: Line) -> bool:
    if _count_kind(ln) is not None:
        return True
    return bool(L.UNCERTAINTY_REF.search(L.norm_label(ln.text))) or _is_flex_line(ln)


def _is_flex_line(ln: Line) -> bool:
    if ":" not in ln.text:
        return False
    lab = _label(ln)
    return bool(
        L.FLEX_MODES_PATTERN.search(lab)
        or L.FLEX_FREQ_PATTERN.search(lab)
        or L.FLEX_ZETA_PATTERN.search(lab)
    )


def _count_line(cur: _Cursor, ln: Line, kind: str, *, twd: bool) -> tuple[int, bool]:
    what = f"the number of {L.GROUP_WORDS[kind]}"
    toks = cur.value_tokens(ln, 1, what)
    if not toks:
        raise cur.error(f"{what} after ':'", ln)
    n = cur.integer(toks[0], what, ln)
    rest = " ".join(toks[1:])
    flag = False
    if rest:
        m = _TWD_RE.match(rest) if twd else None
        if m is None:
            exp = "the count, optionally followed by WITH TWD or NO TWD" if twd else "the count"
            raise cur.error(f"{exp} for {L.GROUP_WORDS[kind]}", ln, found=rest)
        flag = m.group(1) is None or m.group(1).lower() == "with"  # bare "TWD" = with
    return n, flag


def _numbered(ln: Line | None, words: re.Pattern[str]) -> re.Match[str] | None:
    if ln is None:
        return None
    m = _NUMBERED_RE.match(ln.text)
    if m is None or not words.search(m.group("label").lower()):
        return None
    return m


_SURF_WORDS = re.compile(r"surface")
ENGINE_WORDS = re.compile(r"engine|jet|thruster|tvc|rcs")
_WHEEL_WORDS = re.compile(r"^rw\b|reaction wheel|\bwheel")
_SLOSH_WORDS = re.compile(r"slosh")
_GYRO_WORDS = re.compile(r"gyro")
_ACC_WORDS = re.compile(r"accelerom")
_MEMBER_WORDS = {
    "surfaces": _SURF_WORDS,
    "engines": ENGINE_WORDS,
    "wheels": _WHEEL_WORDS,
    "slosh": _SLOSH_WORDS,
    "gyros": _GYRO_WORDS,
    "accelerometers": _ACC_WORDS,
}


def _missing_member(cur: _Cursor, count_ln: Line, n: int, i: int, expected: str) -> InpError:
    """The error for a group with fewer members than its count line says.

    When the group clearly ended (the next line starts another group, or the dataset
    ends) the count line is at fault and the error points there; otherwise the line
    where member ``i`` should start is.
    """
    ln = cur.peek()
    if ln is not None and not _is_group_start(ln):
        return cur.error(expected)
    ends = "the end of the dataset" if ln is None else f"line {ln.no} ({ln.text.strip()[:60]!r})"
    return _count_line_error(
        cur,
        count_ln,
        f"{n} as this count line says, but the group ends after {i - 1}, at {ends} "
        f"(change the count to {i - 1} or add the missing ones: {expected})",
    )


def _count_line_error(cur: _Cursor, count_ln: Line, expected: str) -> InpError:
    """An ``InpError`` pointing at a group's count line (its text as what was found)."""
    return InpError(
        expected, path=cur.path, line=count_ln.no, dataset=cur.title, found=count_ln.text.strip()
    )


def _extra_member(kind: str, ln: Line) -> re.Match[str] | None:
    """The 'No: k' match when ``ln`` starts a member of group ``kind`` (one beyond the
    count of the group just read), else None."""
    if kind == "cmgs":
        return _CMG_HEAD_RE.match(ln.text)
    words = _MEMBER_WORDS.get(kind)
    return None if words is None else _numbered(ln, words)


def _check_number(cur: _Cursor, ln: Line, m: re.Match[str], i: int, what: str) -> None:
    if int(m.group("n")) != i:
        raise cur.error(f"{what} No: {i}", ln)


def _after_colon(rest: str) -> str:
    rest = rest.strip()
    if rest.startswith(":"):
        rest = rest[1:]
    return rest.strip()


# --------------------------------------------------------------------------------------
# Groups
# --------------------------------------------------------------------------------------


def _surfaces(cur: _Cursor, n: int, count_ln: Line, vehicle: bool) -> list[ControlSurface]:
    out = []
    specs = L.SURFACE_LINES
    required = L.SURFACE_REQUIRED_VEHICLE if vehicle else L.SURFACE_REQUIRED_UNC
    for i in range(1, n + 1):
        ln = cur.peek()
        m = _numbered(ln, _SURF_WORDS)
        if m is None:
            raise _missing_member(
                cur,
                count_ln,
                n,
                i,
                f"'Control Surface No: {i}' ({n} surfaces counted on line {count_ln.no})",
            )
        cur.next()
        _check_number(cur, ln, m, i, "Control Surface")
        name = _after_colon(m.group("rest"))
        if not name:
            nxt = cur.peek()
            if nxt is None or _classify(nxt, specs) is not None or _is_group_start(nxt):
                raise cur.error(f"the name of control surface {i}")
            cur.next()
            name = nxt.text.strip()
        s = ControlSurface(name=name)
        _read_block(
            cur,
            s,
            specs,
            required,
            f"control surface {i}",
            lambda x: _numbered(x, _SURF_WORDS) is not None,
        )
        out.append(s)
    return out


def _engine_head(cur: _Cursor, ln: Line, m: re.Match[str], vehicle: bool) -> Engine:
    label = m.group("label").strip()
    rest = m.group("rest").strip()
    if rest.startswith("("):
        close = rest.find(")")
        if close < 0:
            raise cur.error("')' closing the engine-type list", ln)
        rest = rest[close + 1 :]
    rest = _after_colon(rest)
    words = rest.split()
    kind = None
    if words:
        for t in ENGINE_TYPES:
            if words[-1].lower() == t.lower():
                kind = t
                break
    if kind is None:
        if vehicle:
            raise cur.error(
                "the engine name followed by its type (Gimbaling, Throttling or Single_Gimbal)",
                ln,
                found=rest,
            )
        return Engine(name=rest, label=label)
    name = rest[: rest.rstrip().rfind(words[-1])].strip()
    return Engine(name=name, kind=kind, label=label)


def _engines(cur: _Cursor, n: int, count_ln: Line, vehicle: bool) -> list[Engine]:
    out = []
    specs = L.ENGINE_LINES_VEHICLE if vehicle else L.ENGINE_LINES_UNC
    required = L.ENGINE_LINES_VEHICLE if vehicle else L.ENGINE_REQUIRED_UNC
    for i in range(1, n + 1):
        ln = cur.peek()
        m = _numbered(ln, ENGINE_WORDS)
        if m is None:
            raise _missing_member(
                cur,
                count_ln,
                n,
                i,
                f"'TVC Engine No: {i}' or 'RCS Jet No: {i}' ({n} engines counted on "
                f"line {count_ln.no})",
            )
        cur.next()
        _check_number(cur, ln, m, i, f"{m.group('label').strip()}")
        e = _engine_head(cur, ln, m, vehicle)
        _read_block(
            cur, e, specs, required, f"engine {i}", lambda x: _numbered(x, ENGINE_WORDS) is not None
        )
        out.append(e)
    return out


def _wheels(cur: _Cursor, n: int, count_ln: Line) -> list[ReactionWheel]:
    out = []
    for i in range(1, n + 1):
        ln = cur.peek()
        m = _numbered(ln, _WHEEL_WORDS)
        if m is None:
            raise _missing_member(
                cur,
                count_ln,
                n,
                i,
                f"'RW No: {i}, Spin Direct. Unit Vect, ... : x y z rpm inertia' ({n} wheels "
                f"counted on line {count_ln.no})",
            )
        cur.next()
        _check_number(cur, ln, m, i, "RW")
        v = cur.floats(ln, 5, f"reaction wheel {i} (spin axis x y z, speed rpm, inertia)")
        out.append(ReactionWheel(spin_axis=(v[0], v[1], v[2]), speed_rpm=v[3], inertia=v[4]))
    return out


def _cmgs(cur: _Cursor, n: int, count_ln: Line, vehicle: bool) -> list[SingleGimbalCMG]:
    out = []
    specs = L.CMG_LINES
    for i in range(1, n + 1):
        ln = cur.peek()
        m = _CMG_HEAD_RE.match(ln.text) if ln is not None else None
        if m is None or _classify(ln, (L.CMG_H,)) is None:
            raise _missing_member(
                cur,
                count_ln,
                n,
                i,
                f"'CMG: {i} Angular Momentum magnitude H0 ... : H0 delta0' ({n} CMGs counted "
                f"on line {count_ln.no})",
            )
        _check_number(cur, ln, m, i, "CMG")
        c = SingleGimbalCMG()
        lines: dict[str, int] = {}
        _read_block(
            cur,
            c,
            specs,
            specs,
            f"CMG {i}",
            lambda x, first=ln: x is not first and _CMG_HEAD_RE.match(x.text) is not None,
            lines,
        )
        for key, text in cmg_findings(c, i) if vehicle else ():
            cur.warn(text, lines[key])
        out.append(c)
    return out


#: Largest angle (deg) between a CMG's direction vector and the one its beta and gamma give.
CMG_ANGLE_TOL = 0.5


def cmg_directions(beta_deg: float, gamma_deg: float) -> tuple[tuple[float, ...], ...]:
    """Gimbal axis ``m = (sin b sin g, -sin b cos g, cos b)`` and momentum reference
    ``r = (cos g, sin g, 0)`` of a pyramid CMG (the formulas of the vehicle model, which
    builds the CMG from beta and gamma alone)."""
    b, g = math.radians(beta_deg), math.radians(gamma_deg)
    m = (math.sin(b) * math.sin(g), -math.sin(b) * math.cos(g), math.cos(b))
    return m, (math.cos(g), math.sin(g), 0.0)


def _angle_deg(u: tuple[float, ...], v: tuple[float, ...]) -> float | None:
    nu = math.sqrt(sum(x * x for x in u))
    nv = math.sqrt(sum(x * x for x in v))
    if not (math.isfinite(nu) and nu > 0 and nv > 0):
        return None
    c = sum(a * b for a, b in zip(u, v, strict=True)) / (nu * nv)
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def cmg_findings(c: SingleGimbalCMG, i: int) -> list[tuple[str, str]]:
    """``(line key, text)`` for a CMG whose gimbal direction (m) or momentum reference (r)
    contradicts its beta and gamma by more than ``CMG_ANGLE_TOL`` degrees."""
    out = []
    m, r = cmg_directions(c.beta, c.gamma)
    for key, vec, want, what in (
        ("gimbal_axis", c.gimbal_axis, m, "Gimbal Direction Vector (m)"),
        ("momentum_ref", c.momentum_ref, r, "Momentum Reference Direction Vector (r)"),
    ):
        ang = _angle_deg(vec, want)
        if ang is None or ang > CMG_ANGLE_TOL:
            shown = ", ".join(f"{x:.4g}" for x in want)
            off = "is a zero vector" if ang is None else f"is {ang:.3g} deg away from it"
            out.append(
                (
                    key,
                    f"the {what} of CMG {i} contradicts its beta = {c.beta:g}, gamma = "
                    f"{c.gamma:g} deg, which give ({shown}); the vector {off} and is ignored "
                    "(the model builds the CMG from beta and gamma)",
                )
            )
    return out


def _slosh(cur: _Cursor, n: int, count_ln: Line) -> list[SloshTank]:
    out = []
    for i in range(1, n + 1):
        ln = cur.peek()
        m = _numbered(ln, _SLOSH_WORDS)
        if m is None:
            raise _missing_member(
                cur,
                count_ln,
                n,
                i,
                f"'Slosh Mass No: {i} : <name>' ({n} slosh masses counted on line {count_ln.no})",
            )
        cur.next()
        _check_number(cur, ln, m, i, "Slosh Mass")
        s = SloshTank(name=_after_colon(m.group("rest")))
        _read_block(
            cur,
            s,
            L.SLOSH_LINES,
            L.SLOSH_LINES,
            f"slosh mass {i}",
            lambda x: _numbered(x, _SLOSH_WORDS) is not None,
        )
        out.append(s)
    return out


def match_word(word: str, choices: tuple[str, ...], min_len: int) -> str | None:
    w = word.lower()
    for c in choices:
        if len(w) >= min(min_len, len(c)) and c.lower().startswith(w):
            return c
    return None


def _sensor_value(cur: _Cursor, ln: Line, what: str) -> tuple[str, list[str], list[float]]:
    parts = ln.text.rsplit(":", 1)
    if len(parts) != 2:
        raise cur.error(f"{what} as 'label : <axis> <type> x y z'", ln)
    value = parts[1]
    toks = value.split()
    k = len(toks)
    while k > 0 and is_number(toks[k - 1].rstrip(",")):
        k -= 1
    nums = [t.rstrip(",") for t in toks[k:]]
    words = toks[:k]
    if len(nums) != 3:
        raise cur.error(f"3 location values (x y z, ft) for {what}, got {len(nums)}", ln)
    if len(words) < 2:
        raise cur.error(
            f"the axis and type words before the location of {what}", ln, found=value.strip()
        )
    text = " ".join(words)
    return text, words, [cur.number(t, what, ln) for t in nums]


def _node(cur: _Cursor, ln: Line, what: str) -> int:
    m = _NODE_RE.search(ln.text.rsplit(":", 1)[0])
    if m is None:
        raise cur.error(f"'Node N' in the label of {what}", ln)
    return int(m.group(1))


def _gyros(cur: _Cursor, n: int, count_ln: Line, line_of: dict[str, int]) -> list[Gyro]:
    out = []
    for i in range(1, n + 1):
        ln = cur.peek()
        m = _numbered(ln, _GYRO_WORDS)
        if m is None:
            raise _missing_member(
                cur,
                count_ln,
                n,
                i,
                f"'Gyro No {i} Axis:..., Node N : <axis> <type> x y z' ({n} gyros counted on "
                f"line {count_ln.no})",
            )
        cur.next()
        line_of[f"gyros{i}"] = ln.no
        what = f"gyro {i}"
        text, words, loc = _sensor_value(cur, ln, what)
        axis = match_word(words[0], GYRO_AXES, 1)
        kind = match_word(words[1], GYRO_TYPES, 3)
        if axis is None or kind is None:
            raise cur.error(
                f"gyro axis (Roll, Pitch, Yaw) and type (Attitude, Rate, Acceleration) for {what}",
                ln,
                found=text,
            )
        out.append(
            Gyro(
                axis=axis,
                kind=kind,
                node=_node(cur, ln, what),
                location=(loc[0], loc[1], loc[2]),
                text=text,
            )
        )
    return out


def _accelerometers(
    cur: _Cursor, n: int, count_ln: Line, line_of: dict[str, int]
) -> list[Accelerometer]:
    out = []
    for i in range(1, n + 1):
        ln = cur.peek()
        m = _numbered(ln, _ACC_WORDS)
        if m is None:
            raise _missing_member(
                cur,
                count_ln,
                n,
                i,
                f"'Acceleromet No {i} Axis:..., Node N : <axis> <type> x y z' ({n} "
                f"accelerometers counted on line {count_ln.no})",
            )
        cur.next()
        line_of[f"accelerometers{i}"] = ln.no
        what = f"accelerometer {i}"
        text, words, loc = _sensor_value(cur, ln, what)
        a = words[0][:1].upper()
        axis = a if a in ("X", "Y", "Z") and re.match(r"^[xyz](-?axis)?$", words[0], re.I) else None
        kind = match_word(words[1], ACCEL_TYPES, 3)
        if axis is None or kind is None:
            raise cur.error(
                f"accelerometer axis (X-axis, Y-axis, Z-axis) and type (Position, Velocity, "
                f"Acceleration) for {what}",
                ln,
                found=text,
            )
        out.append(
            Accelerometer(
                axis=axis,
                kind=kind,
                node=_node(cur, ln, what),
                location=(loc[0], loc[1], loc[2]),
                text=text,
            )
        )
    return out


# --------------------------------------------------------------------------------------
# Vehicle and uncertainty datasets
# --------------------------------------------------------------------------------------


def parse_options(text: str) -> Options:
    low = text.lower()
    return Options(
        stability_axes="stability" in low,
        euler_angles="quaternion" not in low,
        gaffd="gaffd" in low and "without gaffd" not in low and "no gaffd" not in low,
        turn_coordination="turn coord" in low
        and "no turn coord" not in low
        and "without turn coord" not in low,
        text=text,
    )


def _disturbance(cur: _Cursor, ln: Line) -> Disturbance:
    toks = cur.value_tokens(ln, None, "the disturbance line")
    what = "the disturbance line"
    kind = toks[0].capitalize() if toks else ""
    if kind not in ("Gust", "Force", "Torque", "None"):
        raise cur.error(
            f"Gust, Force, Torque or None as the first value of {what}",
            ln,
            found=toks[0] if toks else "",
        )
    need = {"Gust": 2, "Force": 6, "Torque": 3, "None": 0}[kind]
    vals = cur.floats(ln, need, f"{what} ({kind})", toks[1:])
    if kind == "Gust":
        return Disturbance(kind=kind, azimuth=vals[0], elevation=vals[1])
    if kind == "Force":
        return Disturbance(kind=kind, direction=tuple(vals[:3]), point=tuple(vals[3:]))
    if kind == "Torque":
        return Disturbance(kind=kind, direction=tuple(vals))
    return Disturbance()


def _is_disturbance(ln: Line) -> bool:
    if ":" not in ln.text:
        return False
    lab = _label(ln)
    if "aero" in lab or not L.DISTURBANCE_PATTERN.search(lab):
        return False
    toks = tokens(ln.text.rsplit(":", 1)[1])
    return bool(toks) and not is_number(toks[0])


def _head_block(cur: _Cursor, ds: Any, specs: tuple, vehicle: bool, line_of: dict) -> None:
    seen: dict[str, int] = {}
    while True:
        ln = cur.peek()
        if ln is None or _is_group_start(ln):
            break
        if vehicle and _is_disturbance(ln):
            if "disturbance" in seen:
                raise cur.error(
                    f"one disturbance line (already given on line {seen['disturbance']})"
                )
            cur.next()
            ds.disturbance = _disturbance(cur, ln)
            seen["disturbance"] = ln.no
            line_of["disturbance"] = ln.no
            continue
        spec = _classify(ln, specs)
        if spec is None:
            raise cur.error(
                "a vehicle data line (mass, inertia, CG, Mach, accelerations, angles, Euler "
                + (
                    "angles, disturbance, reference area, moment reference, "
                    if vehicle
                    else "angles, "
                )
                + "six aero lines) or a group line ('Number of ...')"
            )
        if spec.key in seen:
            raise cur.error(f"{spec.what} only once (already given on line {seen[spec.key]})")
        cur.next()
        vals = cur.floats(ln, L.n_values(spec), spec.what)
        _check_values(cur, ln, spec, vals)
        if vehicle:
            _check_physical(cur, ln, spec, vals)
        target = ds if spec.group is None else getattr(ds, spec.group)
        _assign(target, spec.fields, vals)
        if spec is L.INERTIA:
            ds.mass.products_negated = "-ixy" in _label(ln).replace(" ", "")
        seen[spec.key] = ln.no
        line_of[spec.key] = ln.no
    for spec in specs:
        if spec.key not in seen:
            raise cur.error(f"{spec.what} (missing)")


def _title_after(cur: _Cursor, ln: Line, what: str) -> Line:
    nxt = cur.peek()
    if nxt is None or _is_group_start(nxt) or ":" in nxt.text and _classify(nxt, L.VEHICLE_HEAD):
        raise cur.error(f"the {what} title on the line after {ln.text.strip()!r}")
    cur.next()
    return nxt


def _groups(cur: _Cursor, ds: Any, vehicle: bool, line_of: dict) -> None:
    allowed = (
        ("surfaces", "engines", "wheels", "cmgs", "slosh", "gyros", "accelerometers", "modes")
        if vehicle
        else ("surfaces", "engines", "wheels", "cmgs", "slosh")
    )
    last: tuple[str, Line, int] | None = None  # the group just read: kind, count line, n
    while not cur.at_end():
        ln = cur.peek()
        kind = _count_kind(ln)
        norm = L.norm_label(ln.text)
        if kind is None and vehicle and L.UNCERTAINTY_REF.search(norm):
            if "uncertainty_ref" in line_of:
                raise cur.error("one 'Parameter Uncertainties Data' line")
            cur.next()
            line_of["uncertainty_ref"] = ln.no
            t = _title_after(cur, ln, "uncertainty")
            ds.uncertainty_title = t.text.strip()
            line_of["uncertainty_title"] = t.no
            continue
        if kind is None and not vehicle and _is_flex_line(ln):
            _flex(cur, ds, line_of)
            continue
        if kind is None and last is not None and (extra := _extra_member(last[0], ln)):
            kind0, count_ln, n0 = last
            raise _count_line_error(
                cur,
                count_ln,
                f"{n0} {L.GROUP_WORDS[kind0]} as this count line says; line {ln.no} starts "
                f"number {extra.group('n')} (change the count or remove the extra ones)",
            )
        if kind is None or kind not in allowed:
            groups = ", ".join(f"'Number of {L.GROUP_WORDS[k]}'" for k in allowed)
            extra = "" if not vehicle else ", 'Parameter Uncertainties Data'"
            if not vehicle:
                extra = ", the flex-mode uncertainty lines"
            raise cur.error(f"a group line ({groups}{extra})")
        if kind in line_of:
            raise cur.error(
                f"one 'Number of {L.GROUP_WORDS[kind]}' line (already on line {line_of[kind]})"
            )
        cur.next()
        line_of[kind] = ln.no
        n, twd = _count_line(cur, ln, kind, twd=vehicle and kind in ("surfaces", "engines"))
        last = (kind, ln, n)
        if kind == "surfaces":
            ds.surfaces = _surfaces(cur, n, ln, vehicle)
            if vehicle:
                ds.surfaces_twd = twd
        elif kind == "engines":
            ds.engines = _engines(cur, n, ln, vehicle)
            if vehicle:
                ds.engines_twd = twd
        elif kind == "wheels":
            ds.wheels = _wheels(cur, n, ln)
        elif kind == "cmgs":
            ds.cmgs = _cmgs(cur, n, ln, vehicle)
        elif kind == "slosh":
            ds.slosh = _slosh(cur, n, ln)
        elif kind == "gyros":
            ds.gyros = _gyros(cur, n, ln, line_of)
        elif kind == "accelerometers":
            ds.accelerometers = _accelerometers(cur, n, ln, line_of)
        elif kind == "modes":
            ds.n_modes = n
            if n > 0:
                t = _title_after(cur, ln, "modal-data")
                ds.modal_title = t.text.strip()
                line_of["modal_title"] = t.no


def _flex(cur: _Cursor, ds: UncertaintyDataset, line_of: dict) -> None:
    ln = cur.peek()
    lab = _label(ln)
    if not L.FLEX_MODES_PATTERN.search(lab) or L.FLEX_FREQ_PATTERN.search(lab):
        raise cur.error(
            "'Flex Mode Uncertainties (Mode Number) : n1 n2 ...' before the "
            "flex frequency and damping variation lines"
        )
    if "flex" in line_of:
        raise cur.error(f"one set of flex-mode lines (already on line {line_of['flex']})")
    cur.next()
    line_of["flex"] = ln.no
    what = "the flex mode numbers"
    toks = cur.value_tokens(ln, None, what)
    if not toks:
        raise cur.error(f"at least one mode number in {what}", ln)
    modes = [cur.integer(t, "a flex mode number", ln, minimum=1) for t in toks]
    seen: set[int] = set()
    for m in modes:
        if m in seen:
            raise cur.error(f"distinct mode numbers in {what}", ln, found=str(m))
        seen.add(m)
    n = len(modes)
    fl = cur.peek()
    if fl is None or ":" not in fl.text or not L.FLEX_FREQ_PATTERN.search(_label(fl)):
        raise cur.error(
            f"'Flex Mode Frequency (omega) Variation (additive) (rad/sec) : ...' with {n} values "
            f"(one per mode number on line {ln.no})"
        )
    cur.next()
    freq = cur.floats(fl, n, f"the flex frequency variations ({n} mode numbers on line {ln.no})")
    line_of["flex_freq"] = fl.no
    zeta = [0.0] * n
    zl = cur.peek()
    if zl is not None and ":" in zl.text and L.FLEX_ZETA_PATTERN.search(_label(zl)):
        cur.next()
        zeta = cur.floats(zl, n, f"the flex damping variations ({n} mode numbers on line {ln.no})")
        line_of["flex_zeta"] = zl.no
    ds.flex = [
        FlexUncertainty(mode=m, freq=f, zeta=z) for m, f, z in zip(modes, freq, zeta, strict=True)
    ]


def _vehicle(cur: _Cursor, title: str, comments: list[str], line_of: dict) -> VehicleDataset:
    ds = VehicleDataset(title=title, comments=comments)
    ln = cur.peek()
    if ln is None or ":" in ln.text or not re.search(r"axes|output", ln.text, re.I):
        raise cur.error("the options line, e.g. 'Body Axes Output, Attitude=Euler Angles'")
    cur.next()
    ds.options = parse_options(ln.text.strip())
    line_of["options"] = ln.no
    _head_block(cur, ds, L.VEHICLE_HEAD, True, line_of)
    _groups(cur, ds, True, line_of)
    return ds


def _uncertainty(cur: _Cursor, title: str, comments: list[str], line_of: dict):
    ds = UncertaintyDataset(title=title, comments=comments)
    _head_block(cur, ds, L.UNCERTAINTY_HEAD, False, line_of)
    _groups(cur, ds, False, line_of)
    return ds


# --------------------------------------------------------------------------------------
# Modal data
# --------------------------------------------------------------------------------------


def _node_group(text: str) -> tuple[str | None, int | None]:
    low = L.norm_label(text)
    i = low.find("modal data at the")
    if i < 0:
        return None, None
    rest = low[i + len("modal data at the") :]
    m = re.match(r"\s*(\d{1,9})", rest)
    count = int(m.group(1)) if m else None
    for g, pat in L.NODE_GROUP_PATTERNS:
        if pat.search(rest):
            return g, count
    return "", count


def _is_group_header(ln: Line) -> bool:
    low = L.norm_label(ln.text)
    return "modal data at the" in low and "node id" in low


def _modes(cur: _Cursor, title: str, subtitle: str, comments: list[str], line_of: dict):
    ds = ModalDataset(title=title, subtitle=subtitle, comments=comments)
    if cur.at_end():
        raise cur.error("at least one 'MODE# n/ m, ... Generalized Mass= f zeta mass' block")
    while not cur.at_end():
        ln = cur.next()
        m = _MODE_RE.match(ln.text)
        k = len(ds.modes) + 1
        if m is None:
            raise cur.error(
                f"'MODE# {k}/ <FEM mode>, Frequency ..., Generalized Mass= freq zeta mass'", ln
            )
        if int(m.group("n")) != k:
            raise cur.error(f"mode number {k} (modes numbered 1, 2, ... in order)", ln)
        what = f"mode {k} (frequency, damping, generalized mass)"
        parts = ln.text.split("=", 1)
        if len(parts) != 2:
            raise cur.error(f"'Generalized Mass=' followed by 3 values for {what}", ln)
        toks = tokens(parts[1])
        while len(toks) < 3 and (more := cur._continuation()) is not None:
            cur.next()
            toks.extend(more)
        v = cur.floats(ln, 3, what, toks)
        for name, x in zip(("frequency", "damping", "generalized mass"), v, strict=True):
            if name != "damping" and x < 0:
                raise cur.error(f"{name} >= 0 for {what}", ln, found=f"{name} = {x:g}")
            if abs(x) > FLAG_MAGNITUDE:
                cur.warn(f"the {name} of mode {k} = {x:g} is beyond {FLAG_MAGNITUDE:g}", ln)
        mode = Mode(
            number=k,
            fem_number=int(m.group("fem")),
            frequency=v[0],
            damping=v[1],
            generalized_mass=v[2],
        )
        line_of[f"mode{k}"] = ln.no
        nxt = cur.peek()
        if nxt is not None and "definition of locations" in nxt.text.lower():
            cur.next()
        while (g := cur.peek()) is not None and not _MODE_RE.match(g.text):
            if not _is_group_header(g):
                raise cur.error(
                    f"a node group header 'Node ID#  Modal Data at the N <group>...' in mode {k}"
                )
            cur.next()
            group, count = _node_group(g.text)
            if not group:
                raise cur.error(
                    "a node group naming engines, surfaces, reaction wheels, CMGs, slosh, "
                    "gyros, accelerometers or the disturbance point",
                    g,
                )
            if group in mode.nodes:
                raise cur.error(f"each node group once per mode ({group} repeated in mode {k})", g)
            rows: list[NodeShape] = []
            while (
                (r := cur.peek()) is not None
                and not _MODE_RE.match(r.text)
                and not (_is_group_header(r))
            ):
                cur.next()
                rows.append(_node_row(cur, r, group, k))
            if count is not None and count != len(rows):
                raise cur.error(
                    f"{count} rows in the {group} group of mode {k} (header line {g.no}), "
                    f"got {len(rows)}",
                    cur.peek(),
                )
            if count is None and not rows:
                raise cur.error(f"at least one row in the {group} group of mode {k}")
            mode.nodes[group] = rows
        ds.modes.append(mode)
    return ds


_TOKPOS_RE = re.compile(r"[^\s]+")


def is_real(tok: str) -> bool:
    """A number written with a decimal point or an exponent (a mode-shape value)."""
    return is_number(tok) and any(c in tok for c in ".eEdD")


def _node_row(cur: _Cursor, ln: Line, group: str, k: int) -> NodeShape:
    nval = 3 if group == "accelerometers" else 6
    toks = list(_TOKPOS_RE.finditer(ln.text))
    what = (
        f"a {group} row of mode {k}: <name> <node id> and {nval} mode-shape values "
        "(numbers with a decimal point or exponent)"
    )
    n_real = 0
    while n_real < len(toks) and is_real(toks[len(toks) - 1 - n_real].group().rstrip(",")):
        n_real += 1
    if n_real != nval or len(toks) < nval + 1:
        raise cur.error(f"{what}, got {n_real} values", ln)
    vals = [
        cur.number(t.group().rstrip(","), f"the {group} row of mode {k}", ln) for t in toks[-nval:]
    ]
    node_tok = toks[-nval - 1]
    node_id = node_tok.group().rstrip(",")
    name = ln.text[: node_tok.start()].strip()
    if nval == 3:
        return NodeShape(name=name, node_id=node_id, phi=tuple(vals), has_rotation=False)
    return NodeShape(name=name, node_id=node_id, phi=tuple(vals[:3]), sigma=tuple(vals[3:]))


# --------------------------------------------------------------------------------------
# Batch and MATLAB conversion
# --------------------------------------------------------------------------------------


def _batch(cur: _Cursor, title: str, comments: list[str], line_of: dict) -> BatchDataset:
    ds = BatchDataset(title=title, comments=comments)
    while not cur.at_end():
        ln = cur.next()
        parts = ln.text.split(":", 1)
        if len(parts) != 2 or not parts[0].strip() or not parts[1].strip():
            raise cur.error("a batch step '<program> : <title>[ // <title>]'", ln)
        args = [a.strip() for a in parts[1].split(" // ")]
        if any(not a for a in args):
            raise cur.error("non-empty titles separated by ' // ' in the batch step", ln)
        ds.steps.append(BatchStep(program=" ".join(parts[0].split()), args=args))
        line_of[f"step{len(ds.steps)}"] = ln.no
    if not ds.steps:
        raise cur.error("at least one batch step '<program> : <title>'")
    return ds


def _matlab(cur: _Cursor, title: str, comments: list[str], line_of: dict) -> MatlabConversion:
    rest = []
    while not cur.at_end():
        rest.append(cur.next())
    if len(rest) == 0:
        raise cur.error("the MATLAB function name on the line after the system title")
    if len(rest) > 2:
        raise cur.error("at most: title, system title, function name", rest[2])
    if len(rest) == 1:
        sys_title, fn = title, rest[0]
    else:
        sys_title, fn = rest[0].text.strip(), rest[1]
        line_of["system_title"] = rest[0].no
    name = fn.text.strip()
    if not re.match(r"^[A-Za-z][A-Za-z0-9_]*$", name):
        raise cur.error("a MATLAB function name (letters, digits, underscores)", fn)
    line_of["function_name"] = fn.no
    return MatlabConversion(
        title=title, system_title=sys_title, function_name=name, comments=comments
    )


# --------------------------------------------------------------------------------------
# Whole file
# --------------------------------------------------------------------------------------


def _is_comment(ln: Line) -> bool:
    return ln.text.lstrip().startswith("!")


def parse_datasets(text: str, path: str = "<string>") -> list[Entry]:
    """Split ``text`` into datasets and parse each one.

    Returns the :class:`Entry` list in file order.  Raises :class:`InpError` for any
    malformed dataset (cross-dataset checks are in ``InpFile.validate``).
    """
    lines = split_lines(text)
    for ln in lines:
        if len(ln.text) > MAX_LINE_CHARS:
            raise InpError(
                f"a line of at most {MAX_LINE_CHARS} characters",
                path=path,
                line=ln.no,
                found=f"{len(ln.text)} characters",
            )
    starts = [i for i, ln in enumerate(lines) if header_kind(ln.text)]
    if not starts:
        raise InpError(
            "a dataset header line (FLIGHT VEHICLE INPUT DATA, UNCERTAIN PARAMETER VARIATIONS "
            "FROM NOMINAL, SELECTED MODAL DATA AND LOCATIONS FOR :, BATCH MODE INSTRUCTIONS or "
            "CONVERT TO MATLAB FORMAT)",
            path=path,
            line=1 if lines else None,
        )
    entries = []
    for j, s in enumerate(starts):
        e = starts[j + 1] if j + 1 < len(starts) else len(lines)
        entries.append(_parse_one(lines[s:e], path))
    return entries


def _parse_one(block: list[Line], path: str) -> Entry:
    head = block[0]
    kind = header_kind(head.text)
    body = [ln for ln in block[1:] if ln.text.strip()]
    last = body[-1] if body else head
    title_ln = body[0] if body else None
    if title_ln is None or _is_comment(title_ln) or header_kind(title_ln.text):
        raise InpError(
            f"the dataset title on the line after the {kind} header",
            path=path,
            line=(title_ln or head).no,
            dataset=None,
            found=None if title_ln is None else title_ln.text.strip(),
        )
    title = title_ln.text.strip()
    comments = [ln.text.strip() for ln in body[1:] if _is_comment(ln)]
    rest = [ln for ln in body[1:] if not _is_comment(ln)]
    cur = _Cursor(rest, path, title, last.no)
    line_of: dict[str, int] = {"header": head.no, "title": title_ln.no}
    if kind == "vehicle":
        ds: Dataset = _vehicle(cur, title, comments, line_of)
    elif kind == "uncertainty":
        ds = _uncertainty(cur, title, comments, line_of)
    elif kind == "modes":
        hd = head.text.lstrip("\ufeff").strip()
        sub = hd.split(":", 1)[1].strip() if ":" in hd else ""
        ds = _modes(cur, title, sub, comments, line_of)
    elif kind == "batch":
        ds = _batch(cur, title, comments, line_of)
    else:
        ds = _matlab(cur, title, comments, line_of)
    if not cur.at_end():  # pragma: no cover - every kind consumes its lines or raises
        raise cur.error("the end of the dataset")
    return Entry(ds, head.no, last.no, head.start, last.end, line_of, cur.findings)
