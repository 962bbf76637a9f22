"""SIGINT and SIGTERM as one clean :class:`Interrupted` exception, never mid-kernel.

A compiled (numba) loop cannot be interrupted while it runs, and an exception raised by a
Python signal handler while numba's dispatcher is between C calls surfaces as a chain of
``SystemError``\\ s. So inside :func:`deferred` (``Simulation.run`` enters it) the handler
only records the signal, and the loop calls :func:`check` between its compiled chunks;
outside, the handler raises at once, unless numba is compiling (an exception raised in
llvmlite's callbacks is printed and dropped): then the signal is sent again a moment
later. :class:`Interrupted` derives from
``KeyboardInterrupt``, so ``except Exception`` clauses do not swallow it, and every
``finally`` on the way out (the temporary directory of :func:`plugcal.io.atomic_directory`)
runs.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from typing import Iterator

_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_state = {"depth": 0, "pending": None}


class Interrupted(KeyboardInterrupt):
    """The run was stopped by SIGINT or SIGTERM."""


#: code in which an exception from the handler is swallowed (llvmlite's ctypes callbacks
#: while numba compiles print "Exception ignored ... Traceback") or garbled
_FOREIGN = (f"{os.sep}numba{os.sep}", f"{os.sep}llvmlite{os.sep}")
#: how soon a signal that arrived in such code is delivered again [s]
_RETRY = 0.1


def _in_foreign_code(frame) -> bool:
    while frame is not None:
        if any(part in frame.f_code.co_filename for part in _FOREIGN):
            return True
        frame = frame.f_back
    return False


def _handler(signum, frame):
    _state["pending"] = signum
    if _state["depth"] > 0:
        return                        # check() raises it between compiled chunks
    if _in_foreign_code(frame):
        # deliver it again shortly, when the process is back in plain Python
        timer = threading.Timer(_RETRY, os.kill, (os.getpid(), signum))
        timer.daemon = True
        _state["timer"] = timer
        timer.start()
        return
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
        timer = _state.pop("timer", None)
        if timer is not None:
            timer.cancel()
        for s, h in previous.items():
            signal.signal(s, h)
