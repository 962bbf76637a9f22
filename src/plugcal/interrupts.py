"""SIGINT and SIGTERM as one clean :class:`Interrupted` exception, never mid-kernel.

A compiled (numba) loop cannot be interrupted while it runs, and an exception raised by a
Python signal handler while numba's dispatcher is between C calls surfaces as a chain of
``SystemError``\\ s. So inside :func:`deferred` (``Simulation.run`` enters it) the handler
only records the signal, and the loop calls :func:`check` between its compiled chunks;
outside, the handler raises at once. :class:`Interrupted` derives from
``KeyboardInterrupt``, so ``except Exception`` clauses do not swallow it, and every
``finally`` on the way out (the temporary directory of :func:`plugcal.io.atomic_directory`)
runs.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from typing import Iterator

_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_state = {"depth": 0, "pending": None}


class Interrupted(KeyboardInterrupt):
    """The run was stopped by SIGINT or SIGTERM."""


def _handler(signum, frame):  # noqa: ARG001 - signal API
    _state["pending"] = signum
    if _state["depth"] == 0:
        raise Interrupted(signal.Signals(signum).name)


def requested() -> bool:
    """Whether a signal has arrived since :func:`handling` was entered."""
    return _state["pending"] is not None


def check() -> None:
    """Raise :class:`Interrupted` if a signal has arrived (call it between compiled chunks)."""
    if _state["pending"] is not None:
        raise Interrupted(signal.Signals(_state["pending"]).name)


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Within the block a signal is only recorded; :func:`check` raises it."""
    _state["depth"] += 1
    try:
        yield
    finally:
        _state["depth"] -= 1


@contextlib.contextmanager
def handling() -> Iterator[None]:
    """Turn SIGINT and SIGTERM into :class:`Interrupted` within the block (main thread only),
    restoring the previous handlers afterwards."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _handler) for s in _SIGNALS}
    _state["pending"] = None
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
