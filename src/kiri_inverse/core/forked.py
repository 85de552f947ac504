"""Work in a forked child process that talks to its parent through a pipe.

The child is a copy of the parent at the fork (its arrays, its caches, the imports made),
so it starts at once and needs nothing sent to it. It writes nothing to the standard
streams (they point at the null device), dies of SIGINT, SIGTERM and SIGHUP as any
program does (SIGHUP stays ignored where the parent ignores it), without a traceback. A
child whose parent is gone finds its pipe closed (``EOFError`` on reading it,
``BrokenPipeError`` on writing), which ends it quietly; the parent kills it when it
closes it (:meth:`Forked.close`, also on an exception or a signal), so that no child
outlives the work it was started for.
Where the platform cannot fork, or this process is a daemon (which may have no children),
or it has one CPU only, :func:`available` says so and the caller does the work itself.
"""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Callable
from typing import Any

from . import stops

__all__ = ["Forked", "available", "cpus"]


def available() -> bool:
    """Whether a forked child can run alongside this process on a CPU of its own."""
    import multiprocessing

    if "fork" not in multiprocessing.get_all_start_methods() or multiprocessing.current_process().daemon:
        return False
    return cpus() > 1


def cpus() -> int:
    """How many CPUs this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


class Forked:
    """``work(pipe)`` run in a forked child: ``pipe`` is its end of the pipe to the parent,
    where it may send and receive picklable messages."""

    def __init__(self, work: Callable[[Any], None]) -> None:
        import multiprocessing

        context = multiprocessing.get_context("fork")
        self.pipe, child = context.Pipe()
        # The signals wait while the child is made, until it has its own handlers (the
        # parent's would raise in it where nothing catches them).
        with stops.held() as mask:
            self.process = context.Process(target=_child, args=(work, child, self.pipe, mask), daemon=True)
            self.process.start()
        child.close()

    def receive(self, timeout: float = 0.0) -> list[Any]:
        """The messages the child has sent, waiting up to ``timeout`` seconds for the first;
        an empty list once the child has ended and its messages are read."""
        messages = []
        try:
            while self.pipe.poll(timeout if not messages else 0.0):
                messages.append(self.pipe.recv())
        except (EOFError, OSError):  # the child has ended
            pass
        return messages

    @property
    def alive(self) -> bool:
        return self.process.is_alive()

    def send(self, message: Any) -> None:
        try:
            self.pipe.send(message)
        except OSError:  # the child has ended: it needs nothing more
            pass

    def close(self) -> None:
        """Kill the child, if it still runs, and wait for it to end."""
        if self.alive:
            self.process.kill()
        self.process.join()
        self.pipe.close()


def _child(work: Callable[[Any], None], pipe: Any, parents_end: Any, mask: set[int]) -> None:
    """The child's life: default signals, no output, ``work``; a failure ends it quietly
    (its parent sees it end without its answer). The parent's end of the pipe, copied by
    the fork, is closed here: else the child's own copy would keep the pipe open after
    the parent is gone."""
    sys.stdout = sys.stderr = open(os.devnull, "w")  # noqa: SIM115 - for the child's life
    for number in stops.STOPS:
        if signal.getsignal(number) is not signal.SIG_IGN:
            signal.signal(number, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # one that came meanwhile ends it now
    parents_end.close()
    try:
        work(pipe)
    except BaseException:  # noqa: BLE001, S110 - the parent does the work itself
        pass
