"""The stops (SIGINT, SIGTERM, SIGHUP): raised where the work is, so that it cleans up on
the way out, and never where leaving would break something.

:func:`as_exceptions` (the command line's, in the main thread): while it is active SIGINT
raises KeyboardInterrupt, and SIGTERM and SIGHUP :class:`Signalled`, each noted in
:data:`RECEIVED` as it comes. A stop waits

- while a :func:`held` block runs (the renames of a set of outputs, a temporary file's
  making, a fork), and is raised as the last one ends. Blocking the signals in the
  calling thread alone does not hold them: the kernel gives a signal blocked there to
  another thread (a BLAS worker), and Python then runs the handler in the main thread
  all the same;
- while Python's import machinery runs its own code (importlib's frozen modules, which
  take and give back the import locks: an exception raised between the two leaves a lock
  taken, and the next import in any thread waits for it forever). The stop is tried
  again every :data:`RETRY` seconds (SIGALRM) until the import has left that code; an
  exception in the imported module's own code is safe, importlib cleans up after it.

Outside :func:`as_exceptions` (a notebook calling the library) the handlers stay the
caller's, and :func:`held` only blocks the signals in the calling thread.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["RECEIVED", "RETRY", "STOPS", "Signalled", "as_exceptions", "held"]

#: The signals that stop a run.
STOPS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))
#: Seconds between tries of a stop that came inside the import machinery.
RETRY = 0.002

#: The stops received while :func:`as_exceptions` was active, in order.
RECEIVED: list[int] = []
_waiting: list[int] = []  # a stop received and not yet raised (at most one)
_holds: list[None] = []  # one entry per held block running (appends and pops are atomic)


class Signalled(BaseException):
    """SIGTERM or SIGHUP, raised where the work is, so that it cleans up on the way out
    as on Ctrl-C."""

    def __init__(self, number: int) -> None:
        self.number = number
        super().__init__(f"signal {number}")


def _importing(frame: object) -> bool:
    """Whether ``frame`` (where a signal interrupted the main thread) is the import machinery's."""
    code = getattr(frame, "f_code", None)
    return code is not None and code.co_filename.startswith("<frozen importlib")


def _raise_waiting() -> None:
    number = _waiting.pop()
    raise KeyboardInterrupt if number == signal.SIGINT else Signalled(number)


def _retrying() -> bool:
    """Whether a stop can be tried again later: SIGALRM is :func:`_try`'s (as_exceptions took it)."""
    return signal.getsignal(signal.SIGALRM) is _try


def _stop(number: int, frame: object) -> None:
    """The handler of the stops."""
    RECEIVED.append(number)
    if not _waiting:  # a later one while one waits is noted only
        _waiting.append(number)
    _try(number, frame)


def _try(_number: int, frame: object) -> None:
    """Raise the waiting stop, unless a held block runs (it raises it as it ends) or the
    main thread is in the import machinery (then again in ``RETRY`` s)."""
    if not _waiting or _holds:
        return
    if _importing(frame) and _retrying():
        signal.setitimer(signal.ITIMER_REAL, RETRY)
        return
    _raise_waiting()


@contextmanager
def as_exceptions() -> Iterator[None]:
    """Stops become exceptions while the block runs, as the module says. Only signals
    left at their default are taken (``nohup`` keeps SIGHUP ignored), only in the main
    thread (a notebook's worker keeps its handlers), and the retries only where SIGALRM
    is left at its default too (else a stop inside the import machinery is raised there).
    Inside an active one, it leaves everything to that one."""
    if threading.current_thread() is not threading.main_thread() or _stop in map(signal.getsignal, STOPS):
        yield  # another thread's, or inside an active one: that one is in charge
        return
    defaults = {signal.SIGINT: signal.default_int_handler, signal.SIGTERM: signal.SIG_DFL,
                signal.SIGHUP: signal.SIG_DFL, signal.SIGALRM: signal.SIG_DFL}
    previous = {number: signal.getsignal(number) for number in defaults}
    RECEIVED.clear()
    _waiting.clear()
    try:
        for number, default in defaults.items():
            if previous[number] is default:
                signal.signal(number, _try if number == signal.SIGALRM else _stop)
        yield
        if _waiting:  # one came in the import machinery at the very end
            _raise_waiting()
    finally:
        if previous[signal.SIGALRM] is signal.SIG_DFL:
            signal.setitimer(signal.ITIMER_REAL, 0)
        for number, old in previous.items():
            signal.signal(number, old)
        _waiting.clear()


@contextmanager
def held() -> Iterator[set[int]]:
    """The stops wait while the block runs; one that came is raised as the last held block
    ends (in the main thread: a block held in another thread leaves it to the retries).
    Yields the thread's signal mask from before (a forked child restores it)."""
    _holds.append(None)  # first: a stop from here on waits (none is raised before the mask is set back)
    try:
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, STOPS)
        try:
            yield mask
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # one blocked meanwhile is handled now: it waits
    finally:
        _holds.pop()
        if _waiting and not _holds:
            if threading.current_thread() is threading.main_thread():
                _raise_waiting()
            elif _retrying():  # a block held in another thread: the stop is raised in the main thread
                signal.setitimer(signal.ITIMER_REAL, RETRY)
