"""The command line: a thin layer over :func:`kiri_inverse.design` and friends.

    kiri-inverse TARGET [-o OUT.dxf] [--report R.json] [--predicted P.stl] [options]
    kiri-inverse forward PRECURSOR --strain EPS [-o SHAPE] [options]
    kiri-inverse sweep [options]

One module per command (:mod:`.design`, :mod:`.forward`, :mod:`.sweep`), each with its
``build_parser()`` whose parsed arguments carry their ``run``. Every error is one line on
stderr, the library's parameters named by their flags (:data:`.options.TERMS`), and a
non-zero exit code (:data:`EXIT_CODES`); ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import logging
import signal
import sys
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

from ..core import stops
from ..errors import KiriError
from .options import EXIT_CODES, PROG, TERMS, StdoutError

__all__ = ["EXIT_CODES", "main", "program"]


def _commands() -> dict[str, object]:
    """Subcommand name -> its module. Without one, the command designs a sheet."""
    from . import batch, forward, sweep

    return {"forward": forward, "sweep": sweep, "batch": batch}


def _tune_memory() -> None:
    """Two settings for the command's own process (not for a notebook importing the
    package), which a 10^6-face target spends ~0.5 s on otherwise, measured here:

    - glibc maps every array over 32 MB from the system and unmaps it when freed, so the
      next is faulted in page by page again: ask it (``mallopt``, where glibc is the C
      library) to serve them from its heap and keep what is freed for reuse;
    - numpy asks for transparent huge pages for large arrays, and where the kernel then
      compacts memory on each fault (``defrag`` set to ``madvise``) that stalls:
      ``NUMPY_MADVISE_HUGEPAGE=0`` (numpy's own switch, read when numpy is imported; a
      value the user set is kept).
    """
    import ctypes
    import os

    os.environ.setdefault("NUMPY_MADVISE_HUGEPAGE", "0")
    try:
        mallopt = ctypes.CDLL(None).mallopt  # the C library the interpreter runs on
    except (OSError, AttributeError, TypeError):  # not glibc (or no such call on this system)
        return
    mmap_threshold, trim_threshold = -3, -1  # M_MMAP_THRESHOLD, M_TRIM_THRESHOLD
    mallopt(mmap_threshold, 1 << 30)
    mallopt(trim_threshold, 1 << 30)


@contextmanager
def _libraries_quiet(unless: bool) -> Iterator[None]:
    """Keep the libraries' warnings and log records (ezdxf's, trimesh's, numpy's) off
    stderr, which carries only the command's own lines; ``--debug`` lets them through."""
    if unless:
        yield
        return
    previous = logging.root.manager.disable
    logging.disable(logging.CRITICAL)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        logging.disable(previous)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    from . import design

    argv = list(sys.argv[1:] if argv is None else argv)
    command = _commands().get(argv[0]) if argv else None
    if command is not None:
        argv = argv[1:]
    try:
        args = (command or design).build_parser().parse_args(argv)  # type: ignore[attr-defined]
    except SystemExit as stop:  # --help, --version, or a usage error already printed
        return int(stop.code or 0)
    _tune_memory()
    _standard_streams()
    try:
        with _libraries_quiet(unless=args.debug), stops.as_exceptions():
            return int(args.run(args))
    except BrokenPipeError:  # the reader went away (``| head``): quietly, as Unix tools do
        _silence_stdout()
        return 128 + 13
    except stops.Signalled as stop:
        return _stopped(stop.number)
    except KiriError as error:
        if args.debug:
            raise
        if isinstance(error, StdoutError):
            _silence_stdout()  # or Python's flush at exit fails on it again
        print(f"{PROG}: error: {error.render(TERMS)}", file=sys.stderr)  # noqa: T201
        return next((code for kind, code in EXIT_CODES.items() if isinstance(error, kind)), 1)
    except KeyboardInterrupt:
        return _stopped(signal.SIGINT)
    except Exception as error:  # noqa: BLE001 - last resort: one line, not a traceback
        if stops.RECEIVED:  # a signal inside a library (an import) that turned it into its own error
            return _stopped(stops.RECEIVED[-1])
        if args.debug:
            raise
        print(
            f"{PROG}: internal error: {type(error).__name__}: {error} (run with --debug for details)",
            file=sys.stderr,
        )  # noqa: T201
        return 1


def program() -> None:
    """The ``kiri-inverse`` program: :func:`main`, then exit with its code. Once a signal
    has stopped the command (its files already cleaned up), the process ends at once,
    without the interpreter's finalization: that tears down whatever the signal left half
    done (an import, a helper thread), and could then abort the process instead."""
    import os

    code = main()
    if stops.RECEIVED:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):  # closed, or its reader gone
                pass
        os._exit(code)
    sys.exit(code)


def _stopped(number: int) -> int:
    """Say that signal ``number`` stopped the command; its exit code, 128 + the number."""
    name = {signal.SIGINT: "interrupted", signal.SIGTERM: "terminated", signal.SIGHUP: "hung up"}.get(
        number, f"signal {number}")
    print(f"{PROG}: {name}; no output was left half-written", file=sys.stderr)  # noqa: T201
    return 128 + number


def _standard_streams() -> None:
    """A closed stdout or stderr (``2>&-``) becomes the null device: messages then go
    nowhere instead of failing the run."""
    import os

    for name in ("stdout", "stderr"):
        if getattr(sys, name) is None:
            setattr(sys, name, open(os.devnull, "w"))  # noqa: SIM115 - for the process's life


def _silence_stdout() -> None:
    """Point stdout at the null device, so that Python's flush at exit does not fail again."""
    import os

    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # pragma: no cover - stdout is no file descriptor
        pass
    finally:
        os.close(devnull)
