"""Internal Feedback Loop (IFL) extraction of parameter uncertainties.

A plant ``P(p) = [A B; C D](p)`` that depends on uncertain parameters ``p_i`` with maximum
variations ``dp_i`` is rewritten as a known plant with extra input/output pairs
``(w_p, z_p)`` that connect to a normalised diagonal block ``Delta = diag(delta)``,
``|delta_j| <= 1`` (the seed's section 8.1):

.. code-block:: text

    [xdot]   [A    B    M_x] [x  ]
    [y   ] = [C    D    M_y] [u  ],      w_p = -Delta z_p
    [z_p ]   [N_x  N_u  0  ] [w_p]

so that closing the loop gives ``P - M Delta N``.  For each parameter the plant is rebuilt
with the parameter moved by its variation (all others nominal), the change
``dP_i = P(p + dp_i) - P(p)`` is decomposed by SVD into as many directions as its numerical
rank, and the factors are scaled by the square roots of the singular values.

Sign convention
---------------
``M_i N_i = -dP_i``; with the seed's ``w_p = -Delta z_p`` the closed loop is
``P - M_i delta_i N_i = P + delta_i dP_i``: **delta_i = +1 reproduces the plant at
p_i + dp_i** and delta_i = -1 the plant at p_i - dp_i (exactly for an affine dependence).

Methods
-------
``"one-sided"`` (default) is the seed's algorithm: ``dP_i = P(p + dp_i) - P(p)``.  The model
is exact at delta = +1 for any dependence, costs one rebuild per parameter and gives pair
counts comparable with Flixan's.  ``"central"`` uses ``(P(p + dp) - P(p - dp)) / 2``: it
removes the second-order term, which halves the error at delta = -1 and balances it between
+1 and -1 for quadratic dependences (omega^2, 1/J); it costs two rebuilds per parameter.
:meth:`UncertainPlant.check` shows the error at both ends for either method.

Signal names
------------
python-control does not accept '.' in input/output names, and the seed's pair labels
("Zcg locat: 0.5000 Addit. Variat.") contain dots; :func:`signal_name` replaces each '.' by
U+2024 (ONE DOT LEADER, printed like a dot).  ``UncertainPlant.pair_labels`` keep the
seed's text exactly.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import control
import numpy as np
import pandas as pd

from ifl_nb.named import signal_name, unique_names
from ifl_nb.threads import blas_one_thread

__all__ = [
    "IFLError",
    "UncertainPlant",
    "extract",
    "extract_with",
    "format_pair_label",
    "signal_name",
    "uncertainty_model",
]


#: Default absolute floor for singular values, relative to ||[A B; C D]||_F.
FLOOR_RTOL = 1e-12

METHODS = ("one-sided", "central")

#: Default relative rank tolerance: directions whose singular value is below ``RTOL`` times
#: the parameter's largest are dropped (they change the plant by less than 1 % of the
#: parameter's own effect).  With it the reference files give the seed's pair counts or
#: within one of them (lifting body 35 = 35, satellite 27 vs 28, CMG spacecraft 62 vs 61;
#: the Shuttle 48 vs 45); ``1e-9`` keeps every numerical direction.  See ``data/README.md``,
#: "Pair counts (IFL)".
RTOL = 1e-2

#: Which rows of ``dP`` decide a parameter's directions (see :func:`extract`): by default
#: the whole ``[dA dB; dC dD]`` (every output change modelled exactly).
DIRECTIONS = "all"
DIRECTION_MODES = ("states", "all")


class IFLError(ValueError):
    """An uncertainty model cannot be built (names the parameter and the reason)."""


# --------------------------------------------------------------------------------------
# Labels
# --------------------------------------------------------------------------------------


def _fortran_g4(x: float) -> str:
    """Four significant digits like Fortran ``G10.4``: 0.5000, 1.200, 12.50, 0.8727E-02."""
    if x == 0.0:
        return "0.0000"
    ax = abs(x)
    if 0.1 <= ax < 1.0e4:
        decade = math.floor(math.log10(ax)) + 1  # digits before the point (0 for 0.x)
        decimals = max(4 - max(decade, 0), 0)
        s = f"{ax:.{decimals}f}"
        if float(s) >= 10.0 ** max(decade, 1) and decade >= 1:  # rounding carried over
            decimals = max(decimals - 1, 0)
            s = f"{ax:.{decimals}f}"
        if decimals == 0:
            s += "."
    else:
        exp = math.floor(math.log10(ax)) + 1
        mant = ax / 10.0**exp
        if round(mant, 4) >= 1.0:
            mant /= 10.0
            exp += 1
        s = f"0.{round(mant * 1e4):04d}E{exp:+03d}"
    return ("-" if x < 0 else "") + s


def format_pair_label(label: str, nominal: float, variation: float) -> str:
    """The seed's pair label.

    ``"Cm_alfa : 166.667 % Variation"`` (100 * variation / nominal, signed, 3 decimals) when
    the nominal value is non-zero, ``"Zcg locat: 0.5000 Addit. Variat."`` (the variation with
    four significant digits, Fortran G style) when it is zero.  ``label`` is the short label
    as the seed writes it, including its trailing blank when it has one ("Cm_alfa ").
    """
    # the seed prints flex-mode frequency/damping variations as additive ("W_flex 1: 0.4000
    # Addit. Variat.", its CMG list) although their nominal values are not zero
    additive = label.startswith(("W_flex", "Z_flex"))
    if nominal != 0.0 and not additive:
        return f"{label}: {100.0 * variation / nominal:.3f} % Variation"
    g = _fortran_g4(variation)
    sep = "" if "E" in g else " "
    return f"{label}:{sep}{g} Addit. Variat."


# --------------------------------------------------------------------------------------
# Result
# --------------------------------------------------------------------------------------


def _matrices(sys: Any) -> np.ndarray:
    """[A B; C D] of a StateSpace (or of an (A, B, C, D) tuple) as one float array."""
    if isinstance(sys, tuple):
        a, b, c, d = (np.atleast_2d(np.asarray(m, dtype=float)) for m in sys)
    else:
        a, b, c, d = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
    n = a.shape[0]
    nu = b.shape[1] if b.size else d.shape[1]
    ny = c.shape[0] if c.size else d.shape[0]
    p = np.zeros((n + ny, n + nu))
    p[:n, :n] = a
    p[:n, n:] = b.reshape(n, nu)
    p[n:, :n] = c.reshape(ny, n)
    p[n:, n:] = d.reshape(ny, nu)
    return p


@dataclass(eq=False)
class UncertainPlant:
    """A plant with its parameter uncertainties pulled out into IFL pairs.

    Attributes
    ----------
    nominal : control.StateSpace
        The known plant P (nominal parameters).
    augmented : control.StateSpace
        ``[A B M_x; C D M_y; N_x N_u 0]``: the plant's own inputs and outputs first, then one
        ``w_p`` input and one ``z_p`` output per pair, named with :func:`signal_name` of the
        pair labels (repeated labels suffixed " (1)", " (2)", ...).
    pair_labels : list of str
        The seed's label of each pair, e.g. ``"Cm_alfa : 166.667 % Variation"``, repeated
        once per direction of a rank-k parameter.
    parameters : list of str
        The parameters that produced pairs (rank >= 1), in pair order.
    skipped : list of str
        Parameters whose variation produced no plant change (rank 0).
    blocks : dict
        Parameter -> list of its pair indices (0-based among the pairs; [] when skipped).
    table : pandas.DataFrame
        One row per parameter: parameter, label, nominal, variation, percent (NaN when the
        variation is additive), kind ("percent"/"additive"), rank, singular_values, pairs.
    M, N : numpy.ndarray
        ``M = [M_x; M_y]`` ((n + ny) x n_pairs) and ``N = [N_x N_u]`` (n_pairs x (n + nu)).
    method : str
        "one-sided" or "central".

    Notes
    -----
    ``blk`` treats every pair as an independent real scalar (the seed's
    ``blk = [-ones(n,1), zeros(n,1)]``); ``blk_repeated`` treats each rank-k parameter as ONE
    repeated real scalar ``[-k, 0]``.  The latter is valid because the k columns of M and
    rows of N of a parameter are kept together and consecutive: the true perturbation of a
    parameter is ``delta_i * I_k`` across its k pairs (one delta), which is less conservative
    than k independent deltas.
    """

    nominal: control.StateSpace
    augmented: control.StateSpace
    pair_labels: list[str]
    parameters: list[str]
    skipped: list[str]
    blocks: dict[str, list[int]]
    table: pd.DataFrame
    M: np.ndarray
    N: np.ndarray
    method: str = "one-sided"
    nominal_values: dict[str, float] = field(default_factory=dict)
    variations: dict[str, float] = field(default_factory=dict)
    title: str = ""
    uncertainty_title: str | None = None
    _perturb: Callable[[str, float], Any] | None = field(default=None, repr=False, compare=False)

    # ---- sizes and names -------------------------------------------------------------
    @property
    def n_pairs(self) -> int:
        """Number of IFL input/output pairs (size of the diagonal Delta)."""
        return len(self.pair_labels)

    @property
    def pair_names(self) -> list[str]:
        """Signal names of the pairs in ``augmented`` (same for the w_p input and z_p output)."""
        return list(self.augmented.input_labels[self.nominal.ninputs :])

    @property
    def wp_index(self) -> slice:
        """Input indices of the w_p channels in ``augmented``."""
        return slice(self.nominal.ninputs, self.nominal.ninputs + self.n_pairs)

    @property
    def zp_index(self) -> slice:
        """Output indices of the z_p channels in ``augmented``."""
        return slice(self.nominal.noutputs, self.nominal.noutputs + self.n_pairs)

    @property
    def blk(self) -> np.ndarray:
        """MATLAB ``mussv`` block structure: one real scalar ``[-1, 0]`` per pair."""
        return np.tile(np.array([[-1, 0]], dtype=int), (self.n_pairs, 1))

    @property
    def blk_repeated(self) -> np.ndarray:
        """One repeated real scalar ``[-k, 0]`` per parameter of rank k (see Notes)."""
        rows = [[-len(self.blocks[p]), 0] for p in self.parameters]
        return np.array(rows, dtype=int).reshape(-1, 2)

    def coupling(self, groups: Mapping[str, Sequence[int]], tol: float = 1e-6) -> list[str]:
        """Which state group each pair acts on, e.g. pitch vs lateral.

        ``groups`` maps a group name to state indices (e.g. ``{"pitch":
        info.rigid_pitch, "lateral": info.rigid_lateral}``).  A pair touches a group when
        the group's share of the pair's state energy (squared entries of its M_x column
        plus its N_x row) exceeds ``tol``; residues far below that come from the SVD mixing
        directions through shared inputs/outputs.  Returns, per pair, the group name, the
        names joined by "+" when it touches several, or "" when it touches no state.
        """
        n = self.nominal.nstates
        out = []
        for j in range(self.n_pairs):
            energy = self.M[:n, j] ** 2 + self.N[j, :n] ** 2
            total = energy.sum()
            hit = [
                g
                for g, idx in groups.items()
                if total > 0 and len(idx) and energy[list(idx)].sum() > tol * total
            ]
            out.append("+".join(hit))
        return out

    # ---- closing the Delta loop ------------------------------------------------------
    def delta_vector(self, delta: Any) -> np.ndarray:
        """Expand ``delta`` to one value per pair.

        ``delta`` is a mapping parameter -> delta (missing parameters 0; skipped ones
        ignored), or a sequence of length ``n_pairs`` (per pair) or ``len(parameters)``
        (per parameter, repeated over its pairs).  Every |delta| must be <= 1.
        """
        d = np.zeros(self.n_pairs)
        if isinstance(delta, Mapping):
            for name, value in delta.items():
                if name not in self.blocks:
                    raise KeyError(f"unknown parameter {name!r}; known: {list(self.blocks)}")
                d[self.blocks[name]] = float(value)
        else:
            v = np.asarray(delta, dtype=float).ravel()
            if v.size == self.n_pairs:
                d = v.copy()
            elif v.size == len(self.parameters):
                for name, value in zip(self.parameters, v, strict=True):
                    d[self.blocks[name]] = value
            else:
                raise ValueError(
                    f"delta has {v.size} values; expected {self.n_pairs} (one per pair) or "
                    f"{len(self.parameters)} (one per parameter)"
                )
        if np.any(np.abs(d) > 1.0 + 1e-12):
            raise ValueError(f"normalised deltas must satisfy |delta| <= 1; got {d}")
        return d

    def closed_matrices(self, delta: Any) -> np.ndarray:
        """``[A B; C D] - M diag(delta) N`` as one array (see :meth:`delta_vector`)."""
        d = self.delta_vector(delta)
        return _matrices(self.nominal) - (self.M * d) @ self.N

    def close(self, delta: Any) -> control.StateSpace:
        """The plant with the Delta loop closed (``w_p = -Delta z_p``), nominal names."""
        p = self.closed_matrices(delta)
        nom = self.nominal
        n = nom.nstates
        return control.ss(
            p[:n, :n],
            p[:n, n:],
            p[n:, :n],
            p[n:, n:],
            inputs=list(nom.input_labels),
            outputs=list(nom.output_labels),
            states=list(nom.state_labels),
        )

    def check(self) -> pd.DataFrame:
        """Compare the LFT with rebuilt plants at p_i +/- dp_i, one parameter at a time.

        Returns a DataFrame with, per parameter: ``rel_err_plus`` and ``rel_err_minus`` =
        ||P_closed(delta_i = +-1) - P(p_i +- dp_i)||_F / ||P(p_i +- dp_i) - P(p)||_F (the
        fraction of the true plant change the model misses; NaN for a skipped parameter),
        and ``change_plus`` = ||P(p_i + dp_i) - P(p)||_F / ||P(p)||_F.
        """
        if self._perturb is None:
            raise IFLError("this UncertainPlant has no build function to check against")
        with blas_one_thread():
            return self._check()

    def _check(self) -> pd.DataFrame:
        p0 = _matrices(self.nominal)
        n0 = np.linalg.norm(p0) or 1.0
        rows = []
        for name in self.blocks:
            row: dict[str, Any] = {"parameter": name, "rank": len(self.blocks[name])}
            for sign, tag in ((1.0, "plus"), (-1.0, "minus")):
                value = self.nominal_values[name] + sign * self.variations[name]
                truth = _matrices(_call_perturb(self._perturb, name, value))
                change = np.linalg.norm(truth - p0)
                if self.blocks[name]:
                    model = self.closed_matrices({name: sign})
                    err = np.linalg.norm(model - truth)
                    row[f"rel_err_{tag}"] = err / change if change > 0 else err / n0
                else:
                    row[f"rel_err_{tag}"] = math.nan
                if tag == "plus":
                    row["change_plus"] = change / n0
            rows.append(row)
        return pd.DataFrame(
            rows, columns=["parameter", "rank", "rel_err_plus", "rel_err_minus", "change_plus"]
        )


# --------------------------------------------------------------------------------------
# Extraction
# --------------------------------------------------------------------------------------


def _call_perturb(perturb: Callable[[str, float], Any], name: str, value: float) -> Any:
    try:
        return perturb(name, value)
    except IFLError:
        raise
    except Exception as exc:
        raise IFLError(
            f"parameter {name!r} = {value!r}: the perturbed plant cannot be built: {exc}"
        ) from exc


def _sparse_svd(dp: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Thin SVD of ``dp`` computed on its non-zero rows and columns only.

    A parameter usually changes a few rows/columns of [A B; C D]; the SVD of that block,
    padded with zeros, is the SVD of the whole matrix (and much cheaper for big models).
    """
    rows = np.flatnonzero(np.any(dp != 0.0, axis=1))
    cols = np.flatnonzero(np.any(dp != 0.0, axis=0))
    if rows.size == 0:
        return np.zeros((dp.shape[0], 0)), np.zeros(0), np.zeros((0, dp.shape[1]))
    us, s, vts = np.linalg.svd(dp[np.ix_(rows, cols)], full_matrices=False)
    u = np.zeros((dp.shape[0], s.size))
    vt = np.zeros((s.size, dp.shape[1]))
    u[rows] = us
    vt[:, cols] = vts
    return u, s, vt


def _directions(
    dP: np.ndarray, n: int, rtol: float, floor: float, directions: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """``(u, s, vt, rank)`` with ``u[:, :rank] * s[:rank] @ vt[:rank]`` the part of ``dP``
    that the IFL pairs of one parameter carry.

    ``"all"``: the SVD of the whole ``dP = [dA dB; dC dD]``.  ``"states"``: the directions
    are those of the state equations ``[dA dB]`` (the equations of motion); the output
    change is carried along them (``dP V^T V``, exact for the state rows), and what of
    ``[dC dD]`` lies outside them is not modelled (:meth:`UncertainPlant.check` shows it).
    A parameter that changes no state equation (e.g. a sensor location) falls back to
    ``"all"``.
    """
    if directions not in DIRECTION_MODES:
        raise ValueError(f"directions must be one of {DIRECTION_MODES}, got {directions!r}")
    if directions == "states":
        _, ss, vts = _sparse_svd(dP[:n])
        if ss.size and ss[0] > floor:
            rank = int(np.sum(ss > max(rtol * ss[0], floor)))
            vt = vts[:rank]
            s = ss[:rank]
            u = (dP @ vt.T) / s
            return u, s, vt, rank
    u, s, vt = _sparse_svd(dP)
    if s.size == 0 or s[0] <= floor:
        return u, s, vt, 0
    return u, s, vt, int(np.sum(s > max(rtol * s[0], floor)))


def _parameter_directions(
    name: str,
    p_nom: float,
    dp: float,
    dP: np.ndarray,
    n: int,
    rtol: float,
    floor: float,
    directions: str,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """:func:`_directions` of one parameter; an ``IFLError`` naming the parameter when its
    plant change is not finite or the SVD fails (a variation of an extreme size)."""
    why = "the plant change [dA dB; dC dD] is not finite"
    if np.all(np.isfinite(dP)):
        try:
            with np.errstate(over="ignore", invalid="ignore"):
                u, s, vt, rank = _directions(dP, n, rtol, floor, directions)
            if np.all(np.isfinite(s)) and np.all(np.isfinite(u[:, :rank])):
                return u, s, vt, rank
            why = "its singular vectors are not finite"
        except (np.linalg.LinAlgError, OverflowError, FloatingPointError) as exc:
            why = f"the SVD of its plant change fails ({exc})"
    raise IFLError(
        f"parameter {name!r} (nominal {p_nom!r}, variation {dp!r}): {why}; expected a "
        "variation of a size the model can represent"
    )


def _extract_with(
    nominal_sys: control.StateSpace,
    perturb: Callable[[str, float], Any],
    nominal: Mapping[str, float],
    variations: Mapping[str, float],
    *,
    method: str = "one-sided",
    rtol: float = RTOL,
    atol: float | None = None,
    directions: str = DIRECTIONS,
    labels: Mapping[str, str] | None = None,
) -> UncertainPlant:
    """:func:`extract_with` without the BLAS thread limit."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    p0 = _matrices(nominal_sys)
    n = nominal_sys.nstates
    nu, ny = nominal_sys.ninputs, nominal_sys.noutputs
    norm0 = float(np.linalg.norm(p0)) or 1.0
    floor = FLOOR_RTOL * norm0 if atol is None else float(atol)
    labels = dict(labels or {})

    m_cols: list[np.ndarray] = []
    n_rows: list[np.ndarray] = []
    pair_labels: list[str] = []
    blocks: dict[str, list[int]] = {}
    kept: list[str] = []
    skipped: list[str] = []
    rows = []
    nominal_values: dict[str, float] = {}
    var_values: dict[str, float] = {}

    for name, dp in variations.items():
        dp = float(dp)
        if dp == 0.0:
            continue
        if name not in nominal:
            raise IFLError(f"parameter {name!r} has a variation but no nominal value")
        p_nom = float(nominal[name])
        nominal_values[name] = p_nom
        var_values[name] = dp

        plus = _matrices(_call_perturb(perturb, name, p_nom + dp))
        if plus.shape != p0.shape:
            raise IFLError(
                f"parameter {name!r}: the perturbed plant has size {plus.shape}, "
                f"the nominal {p0.shape} ([A B; C D])"
            )
        if method == "central":
            minus = _matrices(_call_perturb(perturb, name, p_nom - dp))
            if minus.shape != p0.shape:
                raise IFLError(f"parameter {name!r}: the perturbed plant (p - dp) changed size")
            dP = 0.5 * (plus - minus)
        else:
            dP = plus - p0

        u, s, vt, rank = _parameter_directions(name, p_nom, dp, dP, n, rtol, floor, directions)
        short = labels.get(name, name)
        label = format_pair_label(short, p_nom, dp)
        idx = list(range(len(pair_labels), len(pair_labels) + rank))
        blocks[name] = idx
        if rank == 0:
            skipped.append(name)
            warnings.warn(
                f"IFL: parameter {name!r} ({short.strip()}, variation {dp!r}) produces no "
                "plant change; skipped",
                stacklevel=4,
            )
        else:
            kept.append(name)
            root = np.sqrt(s[:rank])
            for k in range(rank):
                col = -u[:, k] * root[k]
                row = vt[k] * root[k]
                j = int(np.argmax(np.abs(row)))
                if row[j] < 0:  # deterministic sign: largest N entry positive
                    col, row = -col, -row
                m_cols.append(col)
                n_rows.append(row)
                pair_labels.append(label)
        rows.append(
            {
                "parameter": name,
                "label": short.strip(),
                "nominal": p_nom,
                "variation": dp,
                "percent": _percent(dp, p_nom),
                "kind": "percent" if p_nom != 0.0 else "additive",
                "rank": rank,
                "singular_values": tuple(float(x) for x in s[: max(rank, 1)]),
                "pairs": tuple(idx),
            }
        )

    npairs = len(pair_labels)
    M = np.column_stack(m_cols) if m_cols else np.zeros((n + ny, 0))
    N = np.vstack(n_rows) if n_rows else np.zeros((0, n + nu))
    names = unique_names([signal_name(lbl) for lbl in pair_labels])

    a = p0[:n, :n]
    b = np.hstack([p0[:n, n:], M[:n]])
    c = np.vstack([p0[n:, :n], N[:, :n]])
    d = np.zeros((ny + npairs, nu + npairs))
    d[:ny, :nu] = p0[n:, n:]
    d[:ny, nu:] = M[n:]
    d[ny:, :nu] = N[:, n:]
    augmented = control.ss(
        a,
        b,
        c,
        d,
        inputs=list(nominal_sys.input_labels) + names,
        outputs=list(nominal_sys.output_labels) + names,
        states=list(nominal_sys.state_labels),
    )
    table = pd.DataFrame(
        rows,
        columns=[
            "parameter",
            "label",
            "nominal",
            "variation",
            "percent",
            "kind",
            "rank",
            "singular_values",
            "pairs",
        ],
    )
    return UncertainPlant(
        nominal=nominal_sys,
        augmented=augmented,
        pair_labels=pair_labels,
        parameters=kept,
        skipped=skipped,
        blocks=blocks,
        table=table,
        M=M,
        N=N,
        method=method,
        nominal_values=nominal_values,
        variations=var_values,
        _perturb=perturb,
    )


def _percent(dp: float, p_nom: float) -> float:
    """``100 dp / p_nom`` (NaN for a zero nominal, inf where it overflows)."""
    if p_nom == 0.0:
        return math.nan
    try:
        return 100.0 * dp / p_nom
    except (OverflowError, ZeroDivisionError):
        return math.copysign(math.inf, dp) * math.copysign(1.0, p_nom)


def extract_with(
    nominal_sys: control.StateSpace,
    perturb: Callable[[str, float], Any],
    nominal: Mapping[str, float],
    variations: Mapping[str, float],
    *,
    method: str = "one-sided",
    rtol: float = RTOL,
    atol: float | None = None,
    directions: str = DIRECTIONS,
    labels: Mapping[str, str] | None = None,
) -> UncertainPlant:
    """IFL extraction given the nominal plant and a one-parameter rebuild function.

    ``perturb(name, value)`` returns the plant (StateSpace, (A, B, C, D) tuple, or any
    object with A, B, C, D attributes) with parameter ``name`` set to ``value`` and every
    other parameter nominal.  This is the engine of :func:`extract` and
    :func:`uncertainty_model`; see :func:`extract` for the arguments.

    The many small dense solves and SVDs run with BLAS limited to one thread (scoped with
    ``threadpoolctl``): on a loaded machine a multi-threaded BLAS makes them 10-40x slower.
    """
    with blas_one_thread():
        return _extract_with(
            nominal_sys,
            perturb,
            nominal,
            variations,
            method=method,
            rtol=rtol,
            atol=atol,
            directions=directions,
            labels=labels,
        )


def extract(
    build: Callable[[dict[str, float]], Any],
    nominal: Mapping[str, float],
    variations: Mapping[str, float],
    *,
    method: str = "one-sided",
    rtol: float = RTOL,
    atol: float | None = None,
    directions: str = DIRECTIONS,
    labels: Mapping[str, str] | None = None,
) -> UncertainPlant:
    """Pull the parameter uncertainties of any model out into IFL pairs.

    Parameters
    ----------
    build : callable
        ``build(params) -> control.StateSpace`` (or an (A, B, C, D) tuple) for a dict of
        parameter values.  Called once at the nominal values and once (``"one-sided"``) or
        twice (``"central"``) per uncertain parameter.
    nominal : mapping
        Nominal value of every parameter ``build`` needs.
    variations : mapping
        Maximum variation ``dp_i`` (same units as the parameter) per parameter; 0 means known
        (not extracted).  Pairs follow this mapping's order.
    method : {"one-sided", "central"}
        Difference used for ``dP_i`` (see the module notes; one-sided is the seed's).
    rtol : float
        Directions with singular values <= ``rtol * sigma_1`` are dropped (default
        :data:`RTOL` = 1e-2; ``1e-9`` keeps every numerical direction).
    directions : {"all", "states"}
        ``"all"`` (default): the directions of the whole ``[dA dB; dC dD]`` (every output
        change modelled exactly).  ``"states"``: a parameter's pairs are the directions of
        its change of the state equations ``[dA dB]`` (the seed: an uncertainty "appears in
        2 equations"), the output change ``[dC dD]`` carried along them and the rest of it
        not modelled (:meth:`UncertainPlant.check` shows it); the CMG example uses it.
    atol : float, optional
        Absolute floor for singular values; default ``1e-12 * ||[A B; C D]||_F``.  A
        parameter whose largest singular value is below it produces no plant change: it
        is warned about (``UserWarning`` naming it), kept in ``table`` with rank 0, and
        skipped.
    labels : mapping, optional
        Short label per parameter for the pair labels (default: the parameter name).

    Returns
    -------
    UncertainPlant

    Raises
    ------
    IFLError
        When ``build`` fails for a perturbed value (the message names the parameter and
        the value), or the perturbed plant changes size.
    """
    base = {k: float(v) for k, v in nominal.items()}
    nominal_sys = build(dict(base))
    if isinstance(nominal_sys, tuple):
        nominal_sys = control.ss(*nominal_sys)

    def perturb(name: str, value: float) -> Any:
        params = dict(base)
        params[name] = value
        return build(params)

    return extract_with(
        nominal_sys,
        perturb,
        base,
        variations,
        method=method,
        rtol=rtol,
        atol=atol,
        directions=directions,
        labels=labels,
    )


def uncertainty_model(
    source: Any,
    vehicle_title: str | None = None,
    uncertainty_title: Any = None,
    *,
    modes: Any = None,
    method: str = "one-sided",
    rtol: float = RTOL,
    atol: float | None = None,
    directions: str = DIRECTIONS,
    trim: bool = False,
    vectors: str = "whole",
    wheel_model: str = "torque",
    slosh_model: str = "force",
) -> UncertainPlant:
    """The uncertain vehicle model (the seed's parameter uncertainties modeling program).

    Parameters
    ----------
    source : InpFile, str, Path or VehicleDataset
        An .Inp file (read with :func:`ifl_nb.inp.read_inp` when a path) and then
        ``vehicle_title`` names the vehicle dataset; or a vehicle dataset object (e.g. an
        unsaved set from the widget dialog), then ``modes`` is its modal dataset when it has
        flex modes.
    vehicle_title : str, optional
        Title of the vehicle dataset (required with a file).
    uncertainty_title : str or UncertaintyDataset, optional
        The uncertainty set to use (the seed's "second option").  Default: the title the
        vehicle references under "Parameter Uncertainties Data".  With neither, the result
        is the nominal model alone (``n_pairs == 0``) and a ``UserWarning`` says so.
    modes : ModalDataset, optional
        Modal data; default: the one the vehicle references (``modal_title``) in the file.
    method, rtol, atol, directions
        As in :func:`extract` (one-sided is the seed's algorithm).
    trim, vectors
        Which entries of the set are parameters, as in
        :func:`ifl_nb.parameters.uncertain_parameters`: by default the trim angles alpha
        and beta are not pulled out and a vector-valued variation (spin axis, momentum
        reference) is one parameter, as in the seed's pair lists.
    wheel_model : {"torque", "coupled"}, default "torque"
        The reaction-wheel formulation of the plant (see
        :func:`ifl_nb.vehicle.vehicle_model`).  "torque" (default): the wheel is a torque
        actuator with its rotor momentum as state, as a program like Flixan models it: the
        rotor inertia then changes only the speed output (one pair per wheel) and a
        spin-axis variation the torque direction.  "coupled": our exact rotor model, whose
        speed state makes the rotor inertia enter the body, the structure and the wheel
        equations (more pairs, see ``data/README.md``, satellite).
    slosh_model : {"force", "total"}, default "force"
        The propellant-slosh formulation (see :func:`ifl_nb.vehicle.vehicle_model`).
        "force" (default): the slosh masses act on the vehicle through their spring and
        damper forces (the vehicle's mass properties exclude them): a slosh-mass variation
        changes those forces only, one direction per slosh axis (2 pairs per tank, the
        seed's "pitch and lateral").  "total": our total-mass formulation (the vehicle's
        mass includes the slosh masses); a slosh-mass variation at fixed vehicle mass also
        moves mass out of the rigid body (4 pairs per tank; ``data/README.md``, Shuttle).
    -------
    UncertainPlant
        ``table`` has extra columns ``group`` and ``key`` (field path, see
        :mod:`ifl_nb.parameters`); ``title`` is the vehicle title and ``uncertainty_title``
        the uncertainty set's.

    Notes
    -----
    Each parameter is perturbed on a copy of the datasets (only the path to the field is
    copied) and the model rebuilt with :func:`ifl_nb.vehicle.linear_vehicle` (the plain-matrix
    path of :func:`ifl_nb.vehicle.vehicle_model`).  ``nominal.vehicle_info`` and
    ``augmented.vehicle_info`` carry the vehicle's index groups (valid for the plant's own
    signals, which come first in ``augmented``).
    """
    from pathlib import Path

    from ifl_nb.inp.datasets import ModalDataset, UncertaintyDataset, VehicleDataset
    from ifl_nb.parameters import perturbed, uncertain_parameters
    from ifl_nb.vehicle import linear_vehicle, vehicle_ss

    unc = uncertainty_title if isinstance(uncertainty_title, UncertaintyDataset) else None
    if isinstance(source, VehicleDataset):
        vehicle = source
        if isinstance(uncertainty_title, str):
            raise IFLError(
                f"uncertainty title {uncertainty_title!r} given with a vehicle dataset object: "
                "pass the UncertaintyDataset itself, or an InpFile to look the title up in"
            )
        modal = modes
    else:
        if isinstance(source, str | Path):
            from ifl_nb.inp import read_inp

            source = read_inp(source)
        if vehicle_title is None:
            raise IFLError(f"vehicle_title is required with the file {source.path}")
        vehicle = source.vehicle(vehicle_title)
        modal = modes
        if modal is None and vehicle.n_modes > 0 and vehicle.modal_title:
            modal = source.modes(vehicle.modal_title)
        if unc is None:
            title = (
                uncertainty_title if uncertainty_title is not None else (vehicle.uncertainty_title)
            )
            if title:
                unc = source.uncertainties(title)
    if modal is not None and not isinstance(modal, ModalDataset):
        raise IFLError(f"modes must be a ModalDataset, got {type(modal).__name__}")

    build = {"wheel_model": wheel_model, "slosh_model": slosh_model}
    lv = linear_vehicle(vehicle, modes=modal, **build)
    nominal_sys = vehicle_ss(lv)
    if unc is None:
        warnings.warn(
            f"IFL: vehicle {vehicle.title!r} names no uncertainty dataset and none was given: "
            "nominal model only (0 uncertainty pairs)",
            stacklevel=2,
        )
        specs = []
    else:
        specs = uncertain_parameters(vehicle, unc, modal, trim=trim, vectors=vectors)
    by_key = {s.key: s for s in specs}

    def perturb(key: str, value: float) -> Any:
        v2, m2 = perturbed(vehicle, modal, by_key[key], value)
        return linear_vehicle(v2, modes=m2, **build)

    plant = extract_with(
        nominal_sys,
        perturb,
        {s.key: s.nominal for s in specs},
        {s.key: s.variation for s in specs},
        method=method,
        rtol=rtol,
        atol=atol,
        directions=directions,
        labels={s.key: s.label for s in specs},
    )
    plant.table.insert(1, "group", [by_key[k].group for k in plant.table["parameter"]])
    plant.augmented.vehicle_info = lv.info
    plant.title = vehicle.title
    plant.uncertainty_title = unc.title if unc is not None else None
    return plant
