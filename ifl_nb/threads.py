"""BLAS threads for the toolkit's small dense problems.

The μ engine, the IFL extraction and the closed-loop eigenvalue problems work on matrices
of tens to a few hundred rows, where a multi-threaded BLAS only adds overhead and, on a busy
machine, contention: measured in an ordinary Jupyter kernel (no ``OPENBLAS_NUM_THREADS``)
on this project's 2-core machine under load, ``analyse`` took 113 s on the Shuttle file
and 145 s on the CMG file against 6.8 s and 28-35 s with one BLAS thread, and the verdict
line 51 s against 0.5 s.  :func:`one_blas_thread` runs a function with one BLAS thread
(``threadpoolctl``; nested calls are cheap and the caller's setting is restored after), and
:func:`blas_one_thread` is the same as a context manager.

One ``ThreadpoolController`` is made per process, on first use: making one looks up the
loaded libraries (3-4 ms), which ``threadpool_limits`` did at every call, and the μ
engine's inner solves enter the limit hundreds of times in an analysis (0.5 s of 11.8 s
in a profile of a 3-parameter certified analysis).  BLAS libraries loaded after that first
use are not limited (numpy and scipy load theirs when ``ifl_nb`` is imported).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, TypeVar

from threadpoolctl import ThreadpoolController

__all__ = ["blas_one_thread", "one_blas_thread"]

F = TypeVar("F", bound=Callable[..., Any])


@functools.cache
def _controller() -> ThreadpoolController:
    return ThreadpoolController()


def blas_one_thread() -> Any:
    """Context manager: the BLAS libraries limited to one thread inside, restored after."""
    return _controller().limit(limits=1, user_api="blas")


def one_blas_thread(func: F) -> F:
    """Decorator: run ``func`` with the BLAS libraries limited to one thread."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with blas_one_thread():
            return func(*args, **kwargs)

    return wrapper  # type: ignore[return-value]
