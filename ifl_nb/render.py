"""PNG drawings made in a helper process, so that drawing does not slow a computation.

Matplotlib holds the interpreter lock for most of a drawing: a chart redrawn by a thread
while the μ solver works in another thread of the same process takes its time from the
solver, and more (the two threads hand the lock back and forth at every NumPy call).
:class:`Renderer` draws in a separate process instead (one worker, started with
``spawn``, kept for the session): the calling thread only sends the data and waits for the
bytes, the interpreter lock released meanwhile.  Where no process can be started the
drawing is done in the calling thread, as before.

:func:`live_mu_figure` is the μ chart drawn while a Run works (the dialog's
``ifl_nb.widgets.figures.LiveMuChart``); it lives here so that the worker process can
import it.
"""

from __future__ import annotations

import io
import threading
from collections.abc import Callable, Mapping
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

import numpy as np

__all__ = ["Renderer", "live_mu_figure", "live_mu_png", "png_bytes", "renderer"]

#: Resolution of the dialog's charts (dots per inch).
DPI = 80

Curves = Mapping[str, Mapping[str, tuple[np.ndarray, np.ndarray]]]


def png_bytes(fig: Any, dpi: int = DPI) -> bytes:
    """PNG bytes of a matplotlib figure."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def live_mu_figure(curves: Curves) -> Any:
    """The μ chart of the points solved so far: one axes per part, log axes, the μ = 1
    line (:func:`ifl_nb.plots.plot_mu`).

    Drawn lighter than the final chart, as it is redrawn while the Run works: fixed margins
    instead of the constrained layout, no minor ticks nor minor grid lines (together they
    make a drawing two to three times quicker for seven parts).

    Parameters
    ----------
    curves : part -> {"real Δ" / "complex Δ": (omega (n,), bounds (n, 2))}, sorted by
        frequency; a lower bound of 0 is drawn from its first positive value.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    from ifl_nb.plots import plot_mu

    n = max(len(curves), 1)
    width, height = 7.5, 3.2 * n
    # margins in inches: the title above each axes, the tick and axis labels below it
    top, bottom, gap = 0.3, 0.55, 0.85
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(
        n,
        1,
        squeeze=False,
        gridspec_kw={
            "left": 0.85 / width,
            "right": 1 - 0.15 / width,
            "top": 1 - top / height,
            "bottom": bottom / height,
            "hspace": gap / ((height - top - bottom - gap * (n - 1)) / n),
        },
    )[:, 0]
    for ax, (part, cv) in zip(axes, curves.items(), strict=False):
        k = sum(len(wb[0]) for wb in cv.values())
        shown = {key: (wb[0], np.where(wb[1] > 0, wb[1], np.nan)) for key, wb in cv.items()}
        plot_mu(shown, ax=ax, title=f"{part}: mu so far ({k} frequencies solved)")
        ax.minorticks_off()
        ax.grid(False, which="minor")
    return fig


def live_mu_png(curves: Curves) -> bytes:
    """PNG of :func:`live_mu_figure` (what the worker process runs)."""
    return png_bytes(live_mu_figure(curves))


def _warm_up() -> bool:
    """Import matplotlib and the plots in the worker (its first drawing is then quick)."""
    live_mu_png({"part": {"real Δ": (np.array([1.0]), np.array([[1.0, 0.5]]))}})
    return True


class Renderer:
    """Draws PNGs in one helper process (``spawn``), started on first use in the
    background; in the calling thread until it is ready, or if it cannot be started.

    ``in_process`` is False while the drawings are made in the calling thread.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._pool: ProcessPoolExecutor | None = None
        self._ready: Future | None = None
        self._failed = False

    def start(self) -> None:
        """Start the helper process (returns at once; idempotent)."""
        with self._lock:
            if self._pool is not None or self._failed:
                return
            try:
                import multiprocessing as mp

                self._pool = ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("spawn"))
                self._ready = self._pool.submit(_warm_up)
            except Exception:  # no process here (a sandbox, a frozen interpreter)
                self._failed = True
                self._pool = None

    @property
    def in_process(self) -> bool:
        """True once the helper process has drawn its first chart."""
        r = self._ready
        return not self._failed and r is not None and r.done() and r.exception() is None

    def draw(
        self,
        func: Callable[..., bytes],
        *args: Any,
        cancelled: Callable[[], bool] = lambda: False,
    ) -> bytes | None:
        """``func(*args)`` (an importable function returning PNG bytes) in the helper
        process when it is ready, else here.  Returns None when ``cancelled()`` became
        True while waiting."""
        self.start()
        if not self.in_process:
            return func(*args)
        try:
            fut = self._pool.submit(func, *args)
        except Exception:  # the process died: draw here from now on
            self._failed = True
            return func(*args)
        while True:
            try:
                return fut.result(timeout=0.1)
            except TimeoutError:
                if cancelled():
                    fut.cancel()
                    return None
            except BrokenProcessPool:  # the process died: draw here from now on
                self._failed = True
                return func(*args)

    def shutdown(self) -> None:
        """Stop the helper process (drawings are then made in the calling thread)."""
        with self._lock:
            pool, self._pool, self._ready = self._pool, None, None
            self._failed = True
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)


_RENDERER = Renderer()


def renderer() -> Renderer:
    """The session's renderer (one helper process for every dialog)."""
    return _RENDERER
