"""The command line: a thin layer over :func:`kiri_inverse.design`.

    kiri-inverse TARGET [-o OUT.dxf] [--report R.json] [--predicted P.stl] [options]

Every error is one line on stderr and a non-zero exit code (``errors.EXIT_CODES``);
``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from contextlib import nullcontext
from pathlib import Path
from typing import NoReturn

from . import __version__
from .defaults import BOUNDARY_WIDTH, METHODS, MODELS, RIBBON_WIDTH, UNITS
from .dxf import DXF_VERSIONS
from .material import MATERIALS

__all__ = ["main"]

PROG = "kiri-inverse"


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{PROG}: error: {message} (see {self.prog} --help)\n")


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def _positive(text: str) -> float:
    """A positive number without a unit (a factor, a strain)."""
    value = _number(text)
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number, not {text}")
    return value


def _length(text: str) -> float:
    value = _number(text)
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive length in mm, not {text}")
    return value


def _kerf(text: str) -> float:
    value = _number(text)
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a length of 0 mm or more, not {text}")
    return value


def _bed(text: str) -> tuple[float, float]:
    parts = text.lower().replace(" ", "").split("x")
    try:
        width, height = (float(part) for part in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not WIDTHxHEIGHT in mm, e.g. 600x400") from None
    if not all(math.isfinite(v) and v > 0 for v in (width, height)):
        raise argparse.ArgumentTypeError(f"{text!r}: both sizes must be positive")
    return width, height


def _finite(text: str) -> float:
    value = _number(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``kiri-inverse``."""
    parser = _Parser(
        prog=PROG,
        description=(
            "Design a kirigami sheet that, stretched uniaxially, pops up into TARGET "
            "(Hong et al., Nat. Commun. 13, 530, 2022). Writes a laser-cut DXF and "
            "prints a summary. Other commands: 'kiri-inverse forward --help', "
            "'kiri-inverse sweep --help'."
        ),
    )
    parser.add_argument("target", metavar="TARGET", help="target surface: STL, OBJ, PLY or OFF")
    parser.add_argument(
        "-o", "--output", metavar="OUT.dxf", help="DXF to write (default: TARGET's name with .dxf, here)"
    )
    parser.add_argument("--report", metavar="FILE.json", help="also write the design as JSON")
    parser.add_argument(
        "--predicted",
        metavar="FILE",
        help="also write the predicted surface: .stl, or .ply or .glb coloured by its distance "
        "to the target",
    )
    parser.add_argument(
        "--preview", metavar="FILE.png", help="also draw the pattern and the three views as PNG"
    )
    parser.add_argument(
        "--ribbon-width",
        type=_length,
        default=RIBBON_WIDTH,
        metavar="MM",
        help=f"pitch of the parallel cuts (default {RIBBON_WIDTH} mm)",
    )
    parser.add_argument(
        "--boundary-width",
        type=_length,
        default=BOUNDARY_WIDTH,
        metavar="MM",
        help=f"width of the continuous boundary ribbon (default {BOUNDARY_WIDTH} mm)",
    )
    parser.add_argument(
        "--station",
        type=_finite,
        metavar="X",
        help="x of the representative geodesic, mm from the target's centre along the "
        "stretch axis (default: where the outline is widest)",
    )
    parser.add_argument(
        "--stretch-axis",
        metavar="AXIS",
        help="stretch direction in the file's coordinates: x, y, z, -x, ... or 'X,Y,Z' "
        "(default: the principal axis of the target's boundary)",
    )
    parser.add_argument(
        "--units", choices=list(UNITS), default="mm", help="unit of the target file (default mm)"
    )
    parser.add_argument(
        "--scale", type=_positive, default=1.0, metavar="F", help="multiply the target's size by F"
    )
    parser.add_argument(
        "--length",
        type=_length,
        metavar="MM",
        help="scale the design so that the flat sheet is MM long along the stretch axis",
    )
    parser.add_argument(
        "--cut-plane",
        metavar="AXIS",
        help="for a closed target: normal of the plane through its centroid it is cut by, "
        "pointing to the half to keep (default: its thinnest axis, towards +z)",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="design even when the stretch axis is ambiguous or the target is not mirror-symmetric",
    )
    parser.add_argument(
        "--strict",
        action="store_true",
        help="refuse a mesh in several pieces (default: use the largest) and a design whose "
        "ribbons bend past the allowable strain (default: flag it)",
    )
    parser.add_argument(
        "--no-check", action="store_true", help="skip the forward check (no predicted shape)"
    )
    parser.add_argument("--method", choices=METHODS, default=METHODS[0],
                        help="eq4: the paper's Eq. 4 from one geodesic (default); isometric: every "
                        "station's geodesic, the boundary's length kept locally; tuned: those ribbons' "
                        "lengths tuned so that the mechanics model's shape comes nearest the target "
                        "(~30 s on the shipped targets)")
    parser.add_argument("--model", choices=MODELS, default=None,
                        help="forward model of the check (default: mechanics for --method tuned, "
                        "the model it is tuned under; affine otherwise)")
    cut = parser.add_argument_group("the cut file")
    cut.add_argument("--svg", metavar="FILE.svg", help="also write the drawing as SVG (mm)")
    cut.add_argument(
        "--dxf-version", choices=list(DXF_VERSIONS), default="R2010", help="DXF version (default R2010)"
    )
    cut.add_argument("--no-tabs", action="store_true", help="no grip tabs at the stretch ends")
    cut.add_argument("--tab-length", type=_length, default=15.0, metavar="MM",
                     help="length of a grip tab along the stretch (default 15 mm)")
    cut.add_argument("--tab-width", type=_length, metavar="MM",
                     help="width of a grip tab (default 60 %% of the sheet's height, at most 30 mm)")
    cut.add_argument("--clamp-hole", type=_length, metavar="D", help="a clamp hole of diameter D in each tab")
    cut.add_argument("--kerf", type=_kerf, default=0.0, metavar="MM",
                     help="laser kerf: the outline is offset outward by half of it (default 0)")
    cut.add_argument("--stop-holes", type=_length, metavar="D", help="holes of diameter D at the cut ends")
    cut.add_argument("--no-engrave", action="store_true", help="no engraved instructions")
    rules = parser.add_argument_group("design rules and material")
    rules.add_argument("--min-feature", type=_length, default=0.3, metavar="MM",
                       help="smallest ribbon or boundary width the laser makes (default 0.3 mm)")
    rules.add_argument("--min-cut", type=_length, default=1.0, metavar="MM",
                       help="shortest cut; shorter ones are not made (default 1 mm)")
    rules.add_argument("--sheet", type=_bed, default=(600.0, 400.0), metavar="WxH",
                       help="the laser bed the sheet must fit, mm (default 600x400)")
    rules.add_argument("--material", choices=list(MATERIALS), default="pet",
                       help="sheet material (default pet: PET 127 um, the paper's)")
    rules.add_argument("--thickness", type=_length, metavar="MM", help="sheet thickness (default: the material's)")
    rules.add_argument("--allowable-strain", type=_positive, metavar="F",
                       help="largest bending strain allowed, a fraction (default: the material's)")
    _add_common(parser)
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    return parser


def _check_outputs(outputs: Sequence[tuple[str | None, str]], no_clobber: bool) -> None:
    """Each output path given (with its option's name) can be written, before any work."""
    from .files import check_output_path

    for path, option in outputs:
        if path is not None:
            check_output_path(path, option, no_clobber=no_clobber)


def _run(args: argparse.Namespace) -> int:
    from .pipeline import design
    from .errors import OptionError
    from .files import MESH_FORMATS
    from .orient import parse_axis
    from .material import material
    from .progress import Progress
    from .rules import Rules
    from .sheet import SheetOptions

    output = args.output or f"{Path(args.target).stem}.dxf"
    outputs = [
        (output, "--output"),
        (args.report, "--report"),
        (args.predicted, "--predicted"),
        (args.svg, "--svg"),
        (args.preview, "--preview"),
    ]
    _check_outputs(outputs, args.no_clobber)
    if args.predicted is not None:
        if Path(args.predicted).suffix.lower() not in MESH_FORMATS:
            raise OptionError(f"--predicted: {args.predicted} must end in {' or '.join(MESH_FORMATS)}")
    for path, option in ((args.predicted, "--predicted"), (args.preview, "--preview")):
        if path is not None and args.no_check:
            raise OptionError(f"{option} needs the forward check; drop --no-check")
    if args.svg is not None and Path(args.svg).suffix.lower() != ".svg":
        raise OptionError(f"--svg: {args.svg} must end in .svg")
    if args.preview is not None and Path(args.preview).suffix.lower() != ".png":
        raise OptionError(f"--preview: {args.preview} must end in .png")
    axis = None if args.stretch_axis is None else parse_axis(args.stretch_axis)
    cut = None if args.cut_plane is None else parse_axis(args.cut_plane, "--cut-plane")
    show = not args.quiet and sys.stderr.isatty()
    with Progress() if show else nullcontext() as progress:
        result = design(
            args.target,
            ribbon_width=args.ribbon_width,
            boundary_width=args.boundary_width,
            station=args.station,
            units=args.units,
            scale=args.scale,
            sheet_length=args.length,
            stretch_axis=axis,
            cut_plane=cut,
            force=args.force,
            strict=args.strict,
            check=not args.no_check,
            sheet=SheetOptions(
                tabs=not args.no_tabs,
                tab_length=args.tab_length,
                tab_width=args.tab_width,
                clamp_hole=args.clamp_hole,
                kerf=args.kerf,
                stop_holes=args.stop_holes,
                engrave=not args.no_engrave,
                name=Path(args.target).stem,
            ),
            rules=Rules(min_feature=args.min_feature, min_cut=args.min_cut, bed=args.sheet),
            sheet_material=material(args.material, args.thickness, args.allowable_strain),
            strict_strain=args.strict,
            method=args.method,
            model=args.model,
            progress=progress,
        )
    result.write_dxf(output, args.dxf_version)
    if args.svg is not None:
        result.write_svg(args.svg)
    if args.preview is not None:
        result.write_preview(args.preview)
    if args.report is not None:
        result.write_report(args.report)
    if args.predicted is not None:
        result.write_predicted(args.predicted)
    if not args.quiet:
        print(result.summary())  # noqa: T201 - the CLI's output
        written = [path for path, _ in outputs if path is not None]
        print(f"wrote       {', '.join(written)}")  # noqa: T201
    return 0


def _add_common(parser: argparse.ArgumentParser) -> None:
    """The options every command has."""
    parser.add_argument("--no-clobber", action="store_true", help="refuse to overwrite an existing output file")
    parser.add_argument("-q", "--quiet", action="store_true", help="print nothing on success, and no progress")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")


def build_forward_parser() -> argparse.ArgumentParser:
    """The argument parser of ``kiri-inverse forward``."""
    parser = _Parser(
        prog=f"{PROG} forward",
        description="Predict the shape a precursor takes when stretched by a strain (the affine "
        "model, or with --model mechanics the mechanics one), with its curvature. PRECURSOR is a "
        "DXF written by kiri-inverse, a primitive: circle:D, ellipse:WxH, rectangle:WxH, "
        "biconcave:WxH:R (mm), or a combinatorial layout (.json, see examples/).",
    )
    parser.add_argument("precursor", metavar="PRECURSOR")
    parser.add_argument("--strain", type=_positive, metavar="EPS",
                        help="the uniaxial strain (required, but for a layout that gives one)")
    parser.add_argument("--pop", metavar="SIGNS", help="for a primitive or DXF: which way each ribbon pops, "
                        "+ (up) or -, repeated along the ribbons (default: all +)")
    parser.add_argument("--dxf", metavar="FILE.dxf", help="for a layout: also write its cut file")
    parser.add_argument("--model", choices=MODELS, default=MODELS[0],
                        help="forward model (default affine; mechanics: inextensible boundary, elastica ribbons)")
    parser.add_argument("--material", choices=list(MATERIALS), default="pet", help="for the mechanics model")
    parser.add_argument("-o", "--output", metavar="SHAPE", help="the predicted shape: .stl, or .ply/.glb coloured "
                        "by Gaussian curvature (default: PRECURSOR's name with -shape.stl, here)")
    parser.add_argument("--report", metavar="FILE.json", help="also write the shape's figures as JSON")
    parser.add_argument("--preview", metavar="FILE.png", help="also draw the shape coloured by K and its views")
    parser.add_argument("--ribbon-width", type=_length, metavar="MM",
                        help=f"for a primitive: pitch of the cuts (default {RIBBON_WIDTH} mm)")
    parser.add_argument("--boundary-width", type=_length, metavar="MM",
                        help=f"for a primitive: width of the boundary ribbon (default {BOUNDARY_WIDTH} mm)")
    _add_common(parser)
    return parser


def _run_forward(args: argparse.Namespace) -> int:
    from .errors import OptionError
    from .files import MESH_FORMATS
    from .forward_design import forward_design

    named = args.precursor.lower().endswith((".dxf", ".json"))
    stem = Path(args.precursor).stem if named else args.precursor.split(":")[0]
    output = args.output or f"{stem}-shape.stl"
    outputs = [(output, "--output"), (args.report, "--report"), (args.preview, "--preview"), (args.dxf, "--dxf")]
    _check_outputs(outputs, args.no_clobber)
    if Path(output).suffix.lower() not in MESH_FORMATS:
        raise OptionError(f"--output: {output} must end in {' or '.join(MESH_FORMATS)}")
    is_layout = args.precursor.lower().endswith(".json")
    if args.dxf is not None and not is_layout:
        raise OptionError("--dxf: only for a layout (.json); a primitive's cut file comes from its design")
    if args.pop is not None and (is_layout or set(args.pop) - {"+", "-"} or not args.pop):
        raise OptionError(f"--pop: {args.pop!r} must be + and - signs, and a layout sets its own")
    if args.strain is None and not is_layout:
        raise OptionError("--strain: required")
    if is_layout and args.model != "affine":
        raise OptionError("--model: a layout is stretched with the affine model")
    from .material import material

    result = forward_design(
        args.precursor, args.strain, ribbon_width=args.ribbon_width, boundary_width=args.boundary_width,
        pop=args.pop, model=args.model, sheet_material=material(args.material),
    )
    result.write_mesh(output)
    if args.dxf is not None:
        from .combinatorial import write_layout_dxf

        write_layout_dxf(args.precursor, args.dxf)
    if args.report is not None:
        result.write_report(args.report)
    if args.preview is not None:
        result.write_preview(args.preview)
    if not args.quiet:
        print(result.summary())  # noqa: T201 - the CLI's output
        print(f"wrote       {', '.join(path for path, _ in outputs if path is not None)}")  # noqa: T201
    return 0


def _range(text: str) -> list[float]:
    try:
        low, high, count = (float(part) for part in text.split(":"))
        values = [low + i * (high - low) / (int(count) - 1) for i in range(int(count))]
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"{text!r} is not MIN:MAX:COUNT, e.g. -0.8:0.8:17") from None
    if not (all(abs(v) < 1 for v in values) and len(values) >= 2):
        raise argparse.ArgumentTypeError(f"{text!r}: needs at least 2 values, each in (-1, 1)")
    return values


def _strains(text: str) -> list[float]:
    values = [_positive(part) for part in text.split(",") if part.strip()]
    if not values:
        raise argparse.ArgumentTypeError("give at least one strain, e.g. 0.1,0.3,0.5")
    return values


def build_sweep_parser() -> argparse.ArgumentParser:
    """The argument parser of ``kiri-inverse sweep``."""
    parser = _Parser(
        prog=f"{PROG} sweep",
        description="Sweep K at the centre over the normalized boundary curvature k_bo and the strain "
        "for WIDTH x HEIGHT precursors whose sides across the stretch are arcs of curvature k_b "
        "(the paper's Fig. 2C-E); write a CSV table and a plot, in parallel over the cores.",
    )
    parser.add_argument("--width", type=_length, default=40.0, metavar="MM", help="along the stretch (default 40)")
    parser.add_argument("--height", type=_length, default=60.0, metavar="MM", help="across (default 60)")
    parser.add_argument("--kbo", type=_range, default=_range("-0.8:0.8:17"), metavar="MIN:MAX:N",
                        help="normalized boundary curvatures k_b * width / 2, written --kbo=MIN:MAX:N "
                        "when MIN is negative (default -0.8:0.8:17)")
    parser.add_argument("--strains", type=_strains, default=[0.1, 0.3, 0.5], metavar="E1,E2,...",
                        help="strains (default 0.1,0.3,0.5)")
    parser.add_argument("-o", "--output", default="sweep.csv", metavar="FILE.csv", help="the table (default sweep.csv)")
    parser.add_argument("--plot", metavar="FILE.png", help="also plot it")
    parser.add_argument("--jobs", type=int, metavar="N", help="processes (default: one per core)")
    _add_common(parser)
    return parser


def _run_sweep(args: argparse.Namespace) -> int:
    from .errors import OptionError
    from .sweep import sweep

    _check_outputs(((args.output, "--output"), (args.plot, "--plot")), args.no_clobber)
    if args.jobs is not None and args.jobs < 1:
        raise OptionError(f"--jobs: must be 1 or more, not {args.jobs}")
    result = sweep(args.kbo, args.strains, args.width, args.height, jobs=args.jobs)
    result.write_csv(args.output)
    if args.plot is not None:
        result.write_plot(args.plot)
    if not args.quiet:
        for (strain, family), slope in sorted(result.slopes.items()):
            print(f"strain {strain:g}, {family:7s}: |dK/K_max| = {slope:.3f} |dk_b/k_bo|")  # noqa: T201
        print(f"wrote       {args.output}" + (f", {args.plot}" if args.plot else ""))  # noqa: T201
    return 0


#: Subcommands: name -> (parser, handler). Without one, the command designs a sheet.
_COMMANDS = {"forward": (build_forward_parser, _run_forward), "sweep": (build_sweep_parser, _run_sweep)}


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


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    build, run = _COMMANDS.get(argv[0], (None, None)) if argv else (None, None)
    if build is not None:
        argv = argv[1:]
    else:
        build, run = build_parser, _run
    try:
        args = build().parse_args(argv)
    except SystemExit as stop:  # --help, --version, or a usage error already printed
        return int(stop.code or 0)
    from .errors import EXIT_CODES, KiriError

    _tune_memory()
    try:
        return run(args)
    except KiriError as error:
        if args.debug:
            raise
        print(f"{PROG}: error: {error}", file=sys.stderr)  # noqa: T201
        return next((code for kind, code in EXIT_CODES.items() if isinstance(error, kind)), 1)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted; no output was left half-written", file=sys.stderr)  # noqa: T201
        return 130
    except Exception as error:  # noqa: BLE001 - last resort: one line, not a traceback
        if args.debug:
            raise
        print(
            f"{PROG}: internal error: {type(error).__name__}: {error} (run with --debug for details)",
            file=sys.stderr,
        )  # noqa: T201
        return 1


if __name__ == "__main__":
    sys.exit(main())
