"""PNG drawings made in a helper process, so that drawing does not slow a computation.

Matplotlib holds the interpreter lock for most of a drawing: a chart redrawn by a thread
while the μ solver works in another thread of the same process takes its time from the
solver, and more (the two threads hand the lock back and forth at every NumPy call).
:class:`Renderer` draws in a separate process instead (``python -m ifl_nb.render``, one for
the session, fed through a pipe): the calling thread only sends the data and waits for the
bytes, the interpreter lock released meanwhile.  Where no process can be started the
drawing is done in the calling thread, as before.

A plain subprocess rather than :mod:`multiprocessing`: its ``spawn`` start re-imports the
parent's main script in the child, which runs a script without a ``__main__`` guard twice.
The helper ignores Ctrl-C (an interrupted kernel keeps it), lives in its own session and
ends when its pipe closes (the parent exited).

:func:`live_mu_figure` is the μ chart drawn while a Run works (the dialog's
``ifl_nb.widgets.figures.LiveMuChart``); it lives here so that the worker process can
import it.
"""

from __future__ import annotations

import atexit
import collections
import importlib
import io
import os
import pickle
import signal
import struct
import subprocess
import sys
import threading
from collections.abc import Callable, Mapping
from concurrent.futures import Future
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

__all__ = ["Renderer", "RendererError", "live_mu_figure", "live_mu_png", "png_bytes", "renderer"]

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
    """Import matplotlib and the plots in the helper (its first drawing is then quick)."""
    live_mu_png({"part": {"real Δ": (np.array([1.0]), np.array([[1.0, 0.5]]))}})
    return True


_HEADER = struct.Struct("<Q")


def _send(pipe: BinaryIO, obj: Any) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    pipe.write(_HEADER.pack(len(data)) + data)
    pipe.flush()


def _receive(pipe: BinaryIO) -> Any:
    """The next object on the pipe; EOFError when it is closed."""
    head = pipe.read(_HEADER.size)
    if len(head) < _HEADER.size:
        raise EOFError
    (n,) = _HEADER.unpack(head)
    data = pipe.read(n)
    if len(data) < n:
        raise EOFError
    return pickle.loads(data)  # noqa: S301 - our own child process, over its own pipe


class RendererError(RuntimeError):
    """The helper process failed (died, or could not draw)."""


class Renderer:
    """Draws PNGs in one helper process (``python -m ifl_nb.render``), started on first
    use in the background; in the calling thread until it is ready, or if it cannot be
    started or dies.

    ``in_process`` is False while the drawings are made in the calling thread.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._proc: subprocess.Popen | None = None
        self._pending: collections.deque[Future] = collections.deque()
        self._ready: Future | None = None
        self._failed = False

    def start(self) -> None:
        """Start the helper process (returns at once; idempotent)."""
        with self._lock:
            if self._proc is not None or self._failed:
                return
            try:
                import ifl_nb

                tree = str(Path(ifl_nb.__file__).resolve().parent.parent)
                path = [tree, *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
                self._proc = subprocess.Popen(
                    [sys.executable, "-m", "ifl_nb.render"],
                    stdin=subprocess.PIPE,
                    stdout=subprocess.PIPE,
                    env={**os.environ, "PYTHONPATH": os.pathsep.join(path), "MPLBACKEND": "Agg"},
                    start_new_session=True,
                )
            except Exception:  # no process here (a sandbox, a frozen interpreter)
                self._failed = True
                return
            threading.Thread(target=self._read_loop, name="ifl-render", daemon=True).start()
            self._ready = self._submit_locked(_warm_up, ())

    @property
    def in_process(self) -> bool:
        """True once the helper process has drawn its first chart."""
        r = self._ready
        return not self._failed and r is not None and r.done() and r.exception() is None

    def _submit_locked(self, func: Callable[..., Any], args: tuple) -> Future:
        fut: Future = Future()
        self._pending.append(fut)
        _send(self._proc.stdin, (func.__module__, func.__qualname__, args))
        return fut

    def submit(self, func: Callable[..., Any], *args: Any) -> Future:
        """``func(*args)`` in the helper process (``func`` importable by its module and
        name); the future fails with `RendererError` if the process does."""
        self.start()
        with self._lock:
            if self._failed or self._proc is None:
                raise RendererError("no helper process")
            try:
                return self._submit_locked(func, args)
            except (OSError, ValueError) as exc:  # a closed pipe: the process ended
                self._pending.pop()
                self._failed = True
                raise RendererError(f"the helper process ended: {exc}") from None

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
            fut = self.submit(func, *args)
        except RendererError:
            return func(*args)
        while True:
            try:
                return fut.result(timeout=0.1)
            except TimeoutError:
                if cancelled():
                    return None  # its answer, when it comes, is dropped
            except RendererError:  # the process died: draw here from now on
                return func(*args)

    def _read_loop(self) -> None:
        proc = self._proc
        try:
            while True:
                ok, value = _receive(proc.stdout)
                fut = self._pending.popleft()
                if ok:
                    fut.set_result(value)
                else:
                    fut.set_exception(RendererError(value))
        except (EOFError, OSError, pickle.UnpicklingError):
            pass
        with self._lock:
            self._failed = True
            while self._pending:
                self._pending.popleft().set_exception(RendererError("the helper process ended"))

    def shutdown(self) -> None:
        """Stop the helper process (drawings are then made in the calling thread)."""
        with self._lock:
            self._failed = True
            proc, self._proc = self._proc, None
        if proc is not None:
            try:
                proc.stdin.close()  # the helper ends at the end of its input
                proc.wait(timeout=5)
            except Exception:
                proc.kill()


def _serve() -> None:
    """The helper process: answer ``(module, name, args)`` requests from stdin until it
    closes, each with ``(True, result)`` or ``(False, "error text")`` on stdout."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    requests, answers = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # a stray print must not break the answers
    while True:
        try:
            module, name, args = _receive(requests)
        except EOFError:
            return
        try:
            func = getattr(importlib.import_module(module), name)
            answer = (True, func(*args))
        except Exception as exc:  # the parent draws it itself then
            answer = (False, f"{type(exc).__name__}: {exc}")
        try:
            _send(answers, answer)
        except (OSError, ValueError):
            return


_RENDERER = Renderer()
atexit.register(_RENDERER.shutdown)


def renderer() -> Renderer:
    """The session's renderer (one helper process for every dialog)."""
    return _RENDERER


if __name__ == "__main__":
    _serve()
