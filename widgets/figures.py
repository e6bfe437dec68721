"""Charts of a dialog run (`ifl_nb.editor.RunResult`): μ, Nichols and Bode, as PNG bytes.

Kept apart from the dialog so that the charts can be made (and tested) without widgets.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ifl_nb.render import DPI, live_mu_figure, live_mu_png, png_bytes, renderer


def png_of(fig) -> bytes:
    """PNG bytes of a matplotlib figure (80 dpi, as the dialog shows its charts)."""
    return png_bytes(fig, DPI)


_png = png_of


def _figure(**kw):
    # an explicit Figure (no pyplot state machine, no GUI backend)
    from matplotlib.figure import Figure

    return Figure(layout="constrained", **kw)


def mu_figure(run: Any):
    """μ versus frequency of every analysed part, real and complex Δ, with the verdict
    (the notebooks' chart: :func:`ifl_nb.plots.plot_robustness`)."""
    from ifl_nb.plots import plot_robustness

    return plot_robustness(run.analysis)


def nichols_figure(run: Any):
    """Nichols chart of each loop-at-a-time open loop, with the ±6 dB / ±30° box."""
    fig = _figure(figsize=(7, 5))
    ax = fig.add_subplot()
    for name, resp in run.loops.items():
        r = np.asarray(resp)
        gain = 20.0 * np.log10(np.maximum(np.abs(r), 1e-300))
        phase = np.degrees(np.unwrap(np.angle(r)))
        # shift the phase into (-360, 0] around the critical point
        phase = phase - 360.0 * np.ceil(np.median(phase) / 360.0)
        ax.plot(phase, gain, label=f"{name} loop")
    ax.plot([-210, -150, -150, -210, -210], [-6, -6, 6, 6, -6], color="k", linewidth=0.8)
    ax.plot([-180], [0], "k+", markersize=10)
    ax.set_xlabel("open-loop phase (deg)")
    ax.set_ylabel("open-loop gain (dB)")
    ax.set_title("Nichols chart, loop at a time")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def bode_figure(run: Any):
    """Bode magnitude and phase of each loop-at-a-time open loop."""
    fig = _figure(figsize=(7, 5))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    w = np.asarray(run.loop_omega, dtype=float)
    for name, resp in run.loops.items():
        r = np.asarray(resp)
        ax1.semilogx(w, 20.0 * np.log10(np.maximum(np.abs(r), 1e-300)), label=f"{name} loop")
        ax2.semilogx(w, np.degrees(np.unwrap(np.angle(r))))
    ax1.set_ylabel("gain (dB)")
    ax2.set_ylabel("phase (deg)")
    ax2.set_xlabel("frequency (rad/sec)")
    ax1.set_title("Bode, loop at a time")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8)
    return fig


def run_pngs(run: Any, drawn: dict[str, bytes] | None = None) -> dict[str, bytes]:
    """PNG images of the run's charts: "mu", and "nichols" and "bode" when it has loops
    (those in ``drawn``, already drawn from the same run, are reused)."""
    drawn = drawn or {}
    out = {"mu": _png(mu_figure(run))}
    if run.loops:
        for name, figure in (("nichols", nichols_figure), ("bode", bode_figure)):
            out[name] = drawn[name] if name in drawn else _png(figure(run))
    return out


class LiveMuChart:
    """The μ chart of a Run while it works: the points of every part and kind (real,
    complex Δ; upper and lower bounds) as the frequencies are solved, on the notebooks'
    log axes with the μ = 1 line (:func:`ifl_nb.plots.plot_mu`, one axes per part).

    `add` only records a point (any thread; the Run's worker calls it, so it must not
    slow the solver).  `start` runs a drawing thread that hands ``on_png(png)`` a new
    chart whenever points came in, at most every ``min_interval`` seconds and leaving
    at least ``GAP x`` the last drawing's time between two drawings (a drawing in this
    process holds the interpreter lock most of the time: it takes at most a tenth of the
    time from the solver).  The drawings are made in the session's helper process once it
    is ready (:class:`ifl_nb.render.Renderer`: no interpreter lock taken from the solver;
    ``GAP_PROCESS`` there), in the drawing thread until then.  `stop` ends it: no
    ``on_png`` after it returns.

    Parameters
    ----------
    min_interval : shortest time between two drawings, seconds.
    """

    #: pause between two drawings, in units of the last drawing's time (measured with the
    #: dialog's bench: 4 gave the CMG Run 14 drawings and 9.7 s of drawing in a 60 s Run)
    GAP = 9.0
    #: the same for a drawing in the helper process (it only shares the machine's cores)
    GAP_PROCESS = 6.0

    def __init__(self, min_interval: float = 0.5) -> None:
        self.min_interval = float(min_interval)
        self._lock = threading.Lock()
        self._points: dict[str, dict[str, list[tuple[float, float, float]]]] = {}
        self._dirty = threading.Event()
        self._stopped = threading.Event()
        self._emit = threading.Lock()
        self._thread: threading.Thread | None = None
        self.drawings = 0  # number of charts handed to on_png
        self.draw_seconds = 0.0  # time spent drawing them
        self.process_drawings = 0  # of them, drawn in the helper process
        self.in_process = False  # the last drawing was made in the helper process

    @property
    def n_points(self) -> int:
        """Number of (part, kind, frequency) points received."""
        with self._lock:
            return sum(len(v) for kinds in self._points.values() for v in kinds.values())

    def curves(self) -> dict[str, dict[str, tuple[np.ndarray, np.ndarray]]]:
        """part -> {"real Δ" / "complex Δ": (omega, bounds (n, 2))}, sorted by frequency."""
        with self._lock:
            snap = {p: {k: list(v) for k, v in kinds.items()} for p, kinds in self._points.items()}
        out: dict[str, dict[str, tuple[np.ndarray, np.ndarray]]] = {}
        for part, kinds in snap.items():
            out[part] = {}
            for kind, pts in kinds.items():
                arr = np.array(sorted(pts), dtype=float).reshape(-1, 3)
                out[part][f"{kind} Δ"] = (arr[:, 0], arr[:, 1:])
        return out

    def add(self, part: str, kind: str, omega: float, upper: float, lower: float) -> None:
        """Record one solved frequency (the drawing thread draws it soon)."""
        with self._lock:
            self._points.setdefault(part, {}).setdefault(kind, []).append(
                (float(omega), float(upper), float(lower))
            )
        self._dirty.set()

    def start(self, on_png: Callable[[bytes], None]) -> LiveMuChart:
        """Start the drawing thread; ``on_png(png)`` receives each new chart."""
        self._thread = threading.Thread(
            target=self._draw_loop, args=(on_png,), name="ifl-live-mu", daemon=True
        )
        self._thread.start()
        return self

    def stop(self, timeout: float = 5.0) -> None:
        """Stop drawing: once this returns, ``on_png`` is not called again."""
        self._stopped.set()
        self._dirty.set()
        with self._emit:  # waits for a chart being handed over
            pass
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def _draw_loop(self, on_png: Callable[[bytes], None]) -> None:
        while not self._stopped.is_set():
            self._dirty.wait()
            if self._stopped.is_set():
                return
            self._dirty.clear()
            t0 = time.perf_counter()
            try:
                png = self.png()
            except Exception:  # noqa: S112 - a failing drawing must not end the live chart
                continue
            spent = time.perf_counter() - t0
            with self._emit:
                if self._stopped.is_set() or png is None:
                    return
                try:
                    on_png(png)
                except Exception:  # noqa: S110 - the view's problem, not the Run's
                    pass
                self.drawings += 1
                self.draw_seconds += spent
                self.process_drawings += self.in_process
            gap = self.GAP_PROCESS if self.in_process else self.GAP
            self._stopped.wait(max(self.min_interval, gap * spent))

    def figure(self):
        """The chart of the points so far (a matplotlib Figure,
        :func:`ifl_nb.render.live_mu_figure`)."""
        return live_mu_figure(self.curves())

    def png(self) -> bytes | None:
        """PNG of `figure`, drawn in the session's helper process once it is ready
        (:class:`ifl_nb.render.Renderer`; None when stopped while it was drawn)."""
        r = renderer()
        self.in_process = r.in_process
        return r.draw(live_mu_png, self.curves(), cancelled=self._stopped.is_set)
