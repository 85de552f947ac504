"""What every subcommand shares: the argument parser, the option types (each a call to
:mod:`kiri_inverse.validate`), the common options, and the flag each library parameter
is given on the command line."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

from ..defaults import PAPER, PAPERS
from ..errors import (
    DesignRuleError,
    InfeasibleError,
    KiriError,
    MeshError,
    OptionError,
    OutputError,
    TargetFileError,
)
from ..validate import finite, non_negative, number, positive, processes

__all__ = ["EXIT_CODES", "PROG", "TERMS", "Parser", "add_common", "add_html", "add_print", "bed", "check_outputs", "finite_number", "kerf",
           "length", "positive_number", "require_suffix", "seconds", "say_done", "write_asked"]

PROG = "kiri-inverse"

#: Exit code for each error kind (1 is an unexpected failure). The first matching kind
#: wins, so subclasses come before their bases.
EXIT_CODES: dict[type[KiriError], int] = {
    OptionError: 2,
    TargetFileError: 3,
    InfeasibleError: 4,
    OutputError: 5,
    MeshError: 6,
    DesignRuleError: 7,
}

#: The library's parameters (and settings) -> the command line's flags, for its messages.
TERMS = {
    "ribbon_width": "--ribbon-width",
    "boundary_width": "--boundary-width",
    "station": "--station",
    "stretch_axis": "--stretch-axis",
    "cut_plane": "--cut-plane",
    "units": "--units",
    "scale": "--scale",
    "sheet_length": "--length",
    "force=True": "--force",
    "strict": "--strict",
    "strict_quality": "--strict",
    "check=False": "--no-check",
    "tabs=False": "--no-tabs",
    "method": "--method",
    "model": "--model",
    "version": "--dxf-version",
    "tab_length": "--tab-length",
    "tab_width": "--tab-width",
    "clamp_hole": "--clamp-hole",
    "stop_holes": "--stop-holes",
    "kerf": "--kerf",
    "min_feature": "--min-feature",
    "min_cut": "--min-cut",
    "bed": "--bed",
    "material": "--material",
    "thickness": "--thickness",
    "allowable_strain": "--allowable-strain",
    "no_clobber": "--no-clobber",
    "precursor": "PRECURSOR",
    "strain": "--strain",
    "strains": "--strains",
    "k_bo": "--kbo",
    "pop": "--pop",
    "jobs": "--jobs",
    "scheduler": "--scheduler",
    "time_limit": "--time-limit",
    "tune_model": "--tune-model",
}


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{PROG}: error: {message} (see {self.prog} --help)\n")


def _option_type(check: Callable[..., Any], **keywords: Any) -> Callable[[str], Any]:
    """An argparse type that runs one of the library's checks on the option's text."""

    def parse(text: str) -> Any:
        try:
            return check(text, None, **keywords)
        except OptionError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    parse.__name__ = check.__name__
    return parse


#: A length in mm above 0; a number above 0 without a unit (a factor, a strain); a length
#: of 0 or more; any finite number.
length = _option_type(positive)
positive_number = _option_type(positive, unit=None)
seconds = _option_type(positive, unit="s")
kerf = _option_type(non_negative)
finite_number = _option_type(finite)


def bed(text: str) -> tuple[float, float]:
    """A laser bed's WIDTHxHEIGHT in mm."""
    parts = text.lower().replace(" ", "").split("x")
    try:
        width, height = (number(part) for part in parts)
    except (OptionError, ValueError):
        raise argparse.ArgumentTypeError(f"{text!r} is not WIDTHxHEIGHT in mm, e.g. 600x400") from None
    try:
        return positive(width), positive(height)
    except OptionError:
        raise argparse.ArgumentTypeError(f"{text!r}: both sizes must be positive") from None


def add_common(parser: argparse.ArgumentParser) -> None:
    """The options every command has."""
    parser.add_argument("--no-clobber", action="store_true", help="refuse to overwrite an existing output file")
    parser.add_argument("-q", "--quiet", action="store_true", help="print nothing on success, and no progress")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")


def add_jobs(parser: argparse.ArgumentParser) -> None:
    """Where the commands that run many cases run them: local processes, or a cluster."""
    parser.add_argument("--jobs", type=_option_type(processes), metavar="N", help="processes (default: one per core)")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="run the cases on the Dask cluster whose scheduler "
                        "is at ADDRESS (host:port; needs the cluster extra) instead of local processes")


def check_outputs(outputs: Sequence[tuple[str | None, str]], no_clobber: bool, inputs: Sequence[str] = ()) -> None:
    """Each output path given (with its option's flag) can be written, and is none of the
    ``inputs`` nor another output, before any work."""
    from ..io.files import check_output_paths

    check_output_paths(outputs, inputs, no_clobber=no_clobber)


def add_print(parser: argparse.ArgumentParser) -> None:
    """The print sheet's options, which both commands that lay out a sheet have."""
    parser.add_argument("--print", dest="print_sheet", metavar="FILE.pdf",
                        help="also write a print sheet: the pattern at 1:1 (tiled over pages if need be), "
                        "a 50 mm scale bar, the clamp marks, which way each ribbon pops and the steps")
    parser.add_argument("--paper", choices=list(PAPERS), default=PAPER, help=f"the print sheet's paper (default {PAPER})")


def add_html(parser: argparse.ArgumentParser, shows: str) -> None:
    """The HTML report's option, which the design and forward commands have."""
    parser.add_argument("--html", metavar="FILE.html",
                        help=f"also write a self-contained HTML report that works offline: {shows} in 3D "
                        "(rotate, zoom, each shown or hidden), the pattern at scale with each ribbon's pop "
                        "direction, the summary")


def require_suffix(path: str | None, flag: str, suffixes: Sequence[str]) -> None:
    """An output path given ends in one of ``suffixes`` (checked before any work)."""
    if path is not None and Path(path).suffix.lower() not in suffixes:
        raise OptionError(f"{flag}: {path} must end in {' or '.join(suffixes)}")


def write_asked(result: Any, args: argparse.Namespace) -> None:
    """Write the outputs that both commands write when asked: the report, the preview,
    the HTML report, the print sheet."""
    if args.report is not None:
        result.write_report(args.report)
    if args.preview is not None:
        result.write_preview(args.preview)
    if args.html is not None:
        result.write_html(args.html)
    if args.print_sheet is not None:
        result.write_print(args.print_sheet, args.paper)


class StdoutError(OutputError):
    """Standard output cannot be written (a full disk): the summary is lost, the files are not."""


def say_done(summary: str, outputs: Sequence[tuple[str | None, str]], quiet: bool) -> None:
    """Print what the command found and the files it wrote (nothing with ``--quiet``)."""
    if quiet:
        return
    try:
        print(summary)  # noqa: T201 - the CLI's output
        print(f"wrote       {', '.join(path for path, _ in outputs if path is not None)}")  # noqa: T201
        sys.stdout.flush()  # a full disk shows here, not at exit
    except BrokenPipeError:
        raise  # the reader went away: cli.main ends quietly
    except OSError as error:
        raise StdoutError(f"cannot write to standard output ({error.strerror})") from None
