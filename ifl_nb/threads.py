"""BLAS threads for the toolkit's small dense problems.

The μ engine, the IFL extraction and the closed-loop eigenvalue problems work on matrices
of tens to a few hundred rows, where a multi-threaded BLAS only adds overhead and, on a busy
machine, contention: measured in an ordinary Jupyter kernel (no ``OPENBLAS_NUM_THREADS``)
on this project's 2-core machine under load, ``analyse`` took 113 s on the Shuttle file
and 145 s on the CMG file against 6.8 s and 28-35 s with one BLAS thread, and the verdict
line 51 s against 0.5 s.  :func:`one_blas_thread` runs a function with one BLAS thread
(``threadpoolctl``; nested calls are cheap and the caller's setting is restored after).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, TypeVar

from threadpoolctl import threadpool_limits

__all__ = ["one_blas_thread"]

F = TypeVar("F", bound=Callable[..., Any])


def one_blas_thread(func: F) -> F:
    """Decorator: run ``func`` with the BLAS libraries limited to one thread."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with threadpool_limits(limits=1, user_api="blas"):
            return func(*args, **kwargs)

    return wrapper  # type: ignore[return-value]
