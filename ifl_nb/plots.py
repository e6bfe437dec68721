"""Matplotlib views of the analysis results: μ, Nichols, Bode and time responses.

Every function returns the :class:`matplotlib.figure.Figure` (created with
``matplotlib.figure.Figure``, not pyplot: no global state, shown once in a notebook when it
is the cell's value, savable with ``fig.savefig("x.png")``).  Pass ``ax=`` to draw into an
existing axes instead.  Artists that tests and users may look up carry a ``gid``:
``"peak:<label>"`` (μ peak marker), ``"mu=1"``, ``"gm"`` / ``"pm"`` (margin points),
``"exclusion"`` (Nichols exclusion boxes), ``"critical"`` (the -180 deg, 0 dB points).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ifl_nb.frequency import freqresp

__all__ = ["plot_mu", "plot_nichols", "plot_bode", "plot_time", "plot_robustness", "mu_curve"]


def _new_ax(ax, figsize):
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplots()


def mu_curve(obj: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(omega, bounds)`` from a result object or a tuple.

    Accepts ``(omega, bounds)`` with bounds (nw, 2) ([:, 0] upper, [:, 1] lower) or (nw,)
    (upper only), or any object with ``omega`` and ``bounds`` attributes
    (``RobustStabilityReport``, ``MussvInfo``, the μ engine's results).
    """
    if isinstance(obj, tuple | list) and len(obj) == 2:
        w, b = obj
    elif hasattr(obj, "omega") and hasattr(obj, "bounds"):
        w, b = obj.omega, obj.bounds
    else:
        raise TypeError(f"cannot read a μ curve from {type(obj).__name__}")
    w = np.asarray(w, dtype=float).ravel()
    b = np.asarray(b, dtype=float)
    if b.ndim == 1:
        b = np.column_stack([b, np.full_like(b, np.nan)])
    if b.shape != (w.size, 2):
        raise ValueError(f"bounds have shape {b.shape}, expected ({w.size}, 2)")
    return w, b


def plot_mu(
    curves: Mapping[str, Any] | Any,
    *,
    ax=None,
    title: str | None = None,
    yscale: str = "log",
    mark_peak: bool = True,
    figsize=(7.0, 4.5),
) -> Figure:
    """μ versus frequency: upper (solid) and lower (dashed) bounds for each curve.

    Parameters
    ----------
    curves : mapping label -> curve, or one curve
        A curve is ``(omega, bounds)`` or a result with ``omega``/``bounds`` (see
        :func:`mu_curve`); e.g. ``{"real Δ": res_real, "complex Δ": res_complex}`` puts the
        real and complex analyses on one chart.
    yscale : "log" (as the seed's loglog plots) or "linear"
    mark_peak : mark the peak of each upper bound (gid ``"peak:<label>"``) with its value.

    The μ = 1 robustness limit is drawn as a horizontal line (gid ``"mu=1"``).
    """
    if not isinstance(curves, Mapping):
        curves = {"μ": curves}
    fig, ax = _new_ax(ax, figsize)
    notes = []
    for label, obj in curves.items():
        w, b = mu_curve(obj)
        # a log axis cannot show ω = 0 (robust_stability evaluates it): say it in the label
        at0 = w <= 0
        b0 = None
        short = label  # the lower bound's and the certificate's legend entries
        if np.any(at0):
            b0 = b[at0][0]
            label = f"{label} (ω = 0: {b0[1]:.4g} ≤ μ ≤ {b0[0]:.4g})"
            w, b = w[~at0], b[~at0]
        (line,) = ax.plot(w, b[:, 0], "-", lw=1.6, label=f"{label} upper")
        if np.any(np.isfinite(b[:, 1])):
            ax.plot(w, b[:, 1], "--", lw=1.2, color=line.get_color(), label=f"{short} lower")
        # the lower bound of a frequency-free search (robust_stability) is a destabilising Δ
        # at its own frequency, often between the evaluated points: marked there
        lo_v = getattr(obj, "mu_lower", None)
        lo_w = getattr(obj, "critical_frequency", None)
        if lo_v is not None and lo_w is not None and lo_v > 0 and 0 < lo_w < np.inf:
            ax.plot(
                [lo_w],
                [lo_v],
                "x",
                ms=7,
                mew=1.5,
                color=line.get_color(),
                label=f"{short}: destabilising Δ, μ ≥ {lo_v:.4g} at {lo_w:.4g} rad/s",
                gid=f"critical:{short}",
            )
        if mark_peak and np.any(np.isfinite(b[:, 0])):
            k = int(np.nanargmax(b[:, 0]))
            # the peak over the whole axis: ω = 0 (drawn at the left edge) when it is higher
            if b0 is not None and np.isfinite(b0[0]) and b0[0] >= b[k, 0]:
                wk, bk, where = float(w[0]), float(b0[0]), "ω = 0"
            else:
                wk, bk, where = float(w[k]), float(b[k, 0]), f"{w[k]:.4g} rad/s"
            ax.plot(
                [wk],
                [bk],
                "o",
                ms=7,
                mfc="none",
                mew=1.5,
                color=line.get_color(),
                gid=f"peak:{label}",
            )
            note = f"peak {bk:.4g} at {where}"
            if getattr(obj, "axis_certified", False):
                note += f"\ncertified μ ≤ {obj.mu_upper:.4g} for every ω"
                iv = np.asarray(obj.intervals, float)
                lo = np.clip(iv[:, 0], w[0], w[-1]) if w.size else iv[:, 0]
                hi = np.clip(iv[:, 1], w[0], w[-1]) if w.size else iv[:, 1]
                ax.hlines(
                    iv[:, 2],
                    lo,
                    hi,
                    colors=line.get_color(),
                    linestyles=":",
                    lw=1.0,
                    label=f"{short} certified bound (each interval)",
                    gid=f"certified:{label}",
                )
            # a peak in the right part of the axis gets its note on its left, so that the
            # text stays inside the axes (above or below the peak: decided once the limits
            # are known, below)
            right = w.size > 1 and w[0] > 0 and np.log(wk / w[0]) > 0.5 * np.log(w[-1] / w[0])
            notes.append((note, wk, bk, right, line.get_color(), label))
    ax.axhline(1.0, color="k", lw=1.0, ls=":", gid="mu=1", label="μ = 1")
    ax.set_xscale("log")
    ax.set_yscale(yscale)
    y0, y1 = ax.get_ylim()
    for note, wk, bk, right, color, label in notes:
        if yscale == "log" and y0 > 0 and bk > 0:
            frac = np.log(bk / y0) / np.log(y1 / y0)
        else:
            frac = (bk - y0) / (y1 - y0) if y1 > y0 else 0.0
        high = frac > 0.7  # a two-line note above a peak this high would leave the axes
        ax.annotate(
            note,
            (wk, bk),
            xytext=(-6 if right else 6, -8 if high else 6),
            textcoords="offset points",
            ha="right" if right else "left",
            va="top" if high else "baseline",
            fontsize=8,
            color=color,
            gid=f"note:{label}",
        )
    ax.set_xlabel("Frequency (rad/s)")
    ax.set_ylabel("μ (structured singular value)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, framealpha=0.7)
    if title:
        ax.set_title(title)
    return fig


def _siso_response(L: Any, omega) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(L, tuple | list) and len(L) == 2:
        w, g = (np.asarray(x) for x in L)
        return np.asarray(w, dtype=float).ravel(), np.asarray(g, dtype=complex).ravel()
    if omega is None:
        raise ValueError("omega is required when a system is given")
    w = np.asarray(omega, dtype=float).ravel()
    G = freqresp(L, w)
    if G.shape[1:] != (1, 1):
        raise ValueError(f"a SISO loop is required, got {G.shape[1]}x{G.shape[2]}")
    return w, G[:, 0, 0]


def _nichols_phase(g: np.ndarray) -> np.ndarray:
    """Unwrapped phase (deg), shifted by a multiple of 360 so it starts in (-360, 0]."""
    ph = np.degrees(np.unwrap(np.angle(g)))
    if ph.size:
        ph -= 360.0 * np.ceil(ph[0] / 360.0)
    return ph


def plot_robustness(analysis: Any, *, figsize=None) -> Figure:
    """The μ charts of a :class:`ifl_nb.robustness.RobustnessAnalysis`: one axes per part,
    real Δ (the verdict's) and complex Δ bounds, titled with the part's verdict.

    Display the returned figure explicitly in a notebook (``display(fig)``).
    """
    parts = list(analysis.parts.values())
    size = figsize if figsize is not None else (7.5, 3.8 * max(len(parts), 1))
    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(max(len(parts), 1), 1, squeeze=False)[:, 0]
    for ax, part in zip(axes, parts, strict=False):
        if part.real is None:
            ax.set_title(f"{part.name}: {part.verdict}")
            continue
        curves = {"real Δ": part.real}
        if part.complex is not None:
            curves["complex Δ"] = part.complex
        plot_mu(
            curves,
            ax=ax,
            title=f"{part.name} ({part.n_pairs} pairs): {part.verdict}, real μ ≤ "
            f"{part.real.mu_upper:.4g}",
        )
    return fig


def plot_nichols(
    L: Any,
    omega: np.ndarray | None = None,
    *,
    margins: Any = "auto",
    exclusion: tuple[float, float] | None = (6.0, 30.0),
    ax=None,
    title: str | None = None,
    label: str | None = None,
    figsize=(7.0, 5.5),
) -> Figure:
    """Nichols chart of a SISO loop ``L``: gain (dB) versus phase (deg).

    Parameters
    ----------
    L : SISO StateSpace / TransferFunction, or ``(omega, complex response)``
    omega : frequencies (rad/s), e.g. ``np.logspace(-2, 3, 12000)`` (the seed's grid)
    margins : "auto" (compute :func:`ifl_nb.analysis.margins` on ``omega``), a ``Margins``
        result, or None.  Gain-margin points (gid ``"gm"``) are the loop at each phase
        crossover; phase-margin points (gid ``"pm"``) at each gain crossover (0 dB).
    exclusion : (dB, deg) half-widths of the exclusion box drawn around every critical
        point (-180 + k 360 deg, 0 dB) inside the plotted phase range, or None.
    """
    w, g = _siso_response(L, omega)
    with np.errstate(divide="ignore"):
        gain = 20.0 * np.log10(np.abs(g))
    ph = _nichols_phase(g)
    fig, ax = _new_ax(ax, figsize)
    ax.plot(ph, gain, "-", lw=1.2, label=label or "L(jω)")
    lo = np.nanmin(ph) if ph.size else -360.0
    hi = np.nanmax(ph) if ph.size else 0.0
    ks = np.arange(np.floor((lo + 180.0) / 360.0), np.ceil((hi + 180.0) / 360.0) + 1)
    crit = -180.0 + 360.0 * ks
    crit = crit[(crit >= lo - 180.0) & (crit <= hi + 180.0)]
    ax.plot(crit, np.zeros_like(crit), "k+", ms=10, mew=1.5, gid="critical")
    if exclusion is not None:
        dg, dp = exclusion
        for c in crit:
            ax.add_patch(
                Rectangle(
                    (c - dp, -dg), 2 * dp, 2 * dg, fc="red", ec="red", alpha=0.15, gid="exclusion"
                )
            )
    m = None
    if isinstance(margins, str) and margins == "auto":
        if isinstance(L, tuple | list):
            m = None
        else:
            from ifl_nb.analysis import margins as _margins

            m = _margins(L, w)
    elif margins is not None:
        m = margins
    if m is not None:
        _mark_margins(ax, m, w, g, ph)
    ax.set_xlabel("Open-loop phase (deg)")
    ax.set_ylabel("Open-loop gain (dB)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return fig


def _phase_at(wq: np.ndarray, w: np.ndarray, ph: np.ndarray) -> np.ndarray:
    """Unwrapped phase of the plotted curve at the frequencies ``wq`` (log interpolation)."""
    return np.interp(np.log(wq), np.log(w), ph)


def _mark_margins(ax, m, w, g, ph) -> None:
    wpc = np.asarray(m.phase_crossover, dtype=float)
    keep = (wpc >= w[0]) & (wpc <= w[-1])
    wpc = wpc[keep]
    if wpc.size:
        gm = np.asarray(m.gain_margins_db, dtype=float)[keep]
        p = _phase_at(wpc, w, ph)
        p = -180.0 + 360.0 * np.round((p + 180.0) / 360.0)  # exactly on the critical line
        ax.plot(p, -gm, "s", ms=6, mfc="none", color="C2", gid="gm", label="gain margins")
        for x, y in zip(p, -gm, strict=True):
            ax.annotate(
                f"GM {-y:.1f} dB",
                (x, y),
                xytext=(5, -12),
                textcoords="offset points",
                fontsize=7,
                color="C2",
            )
    wgc = np.asarray(m.gain_crossover, dtype=float)
    wgc = wgc[(wgc >= w[0]) & (wgc <= w[-1])]
    if wgc.size:
        p = _phase_at(wgc, w, ph)
        ax.plot(
            p, np.zeros_like(p), "D", ms=6, mfc="none", color="C3", gid="pm", label="phase margins"
        )
        pm = np.remainder(p, 360.0) - 180.0
        for x, v in zip(p, pm, strict=True):
            ax.annotate(
                f"PM {v:.1f}°",
                (x, 0.0),
                xytext=(5, 6),
                textcoords="offset points",
                fontsize=7,
                color="C3",
            )


def plot_bode(
    sys: Any,
    omega: np.ndarray,
    *,
    output: int = 0,
    input: int = 0,  # noqa: A002 - the natural name
    fig: Figure | None = None,
    label: str | None = None,
    title: str | None = None,
    figsize=(7.0, 5.5),
) -> Figure:
    """Bode magnitude (dB) and phase (deg) of one channel (``output``, ``input``)."""
    w = np.asarray(omega, dtype=float).ravel()
    g = freqresp(sys, w)[:, output, input]
    if fig is None:
        fig = Figure(figsize=figsize, layout="constrained")
        ax_m, ax_p = fig.subplots(2, 1, sharex=True)
    else:
        ax_m, ax_p = fig.axes[:2]
    with np.errstate(divide="ignore"):
        ax_m.semilogx(w, 20 * np.log10(np.abs(g)), label=label)
    ax_p.semilogx(w, _nichols_phase(g), label=label)
    ax_m.set_ylabel("Magnitude (dB)")
    ax_p.set_ylabel("Phase (deg)")
    ax_p.set_xlabel("Frequency (rad/s)")
    for a in (ax_m, ax_p):
        a.grid(True, which="both", alpha=0.3)
    if label:
        ax_m.legend(fontsize=8)
    if title:
        ax_m.set_title(title)
    return fig


def plot_time(
    results: Any,
    outputs: Sequence[int | str] | None = None,
    *,
    ncols: int = 2,
    labels: Sequence[str] | None = None,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """Grid of time responses, one panel per named output.

    ``results``: one :class:`ifl_nb.simulation.SimulationResult` or a list of them (overlaid,
    e.g. nominal and with Δ closed; ``labels`` names them).  ``outputs``: names or indices
    (default: all outputs of the first result).
    """
    res = list(results) if isinstance(results, list | tuple) else [results]
    if not res:
        raise ValueError("no simulation results to plot")
    names = res[0].output_names
    if outputs is None:
        outputs = list(names)
    keys = [names[o] if isinstance(o, int | np.integer) else o for o in outputs]
    n = len(keys)
    nrows = max(1, int(np.ceil(n / ncols)))
    ncols = min(ncols, max(n, 1))
    fig = Figure(figsize=figsize or (4.0 * ncols, 2.4 * nrows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nrows, ncols, sharex=True, squeeze=False)).ravel()
    for i, key in enumerate(keys):
        ax = axes[i]
        for j, r in enumerate(res):
            lab = labels[j] if labels is not None else None
            ax.plot(r.t, r[key], lw=1.2, label=lab)
        ax.set_title(key, fontsize=8)
        ax.grid(True, alpha=0.3)
        if i >= n - ncols:
            ax.set_xlabel("Time (s)")
        if labels is not None and i == 0:
            ax.legend(fontsize=7)
    for ax in axes[n:]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title)
    return fig
