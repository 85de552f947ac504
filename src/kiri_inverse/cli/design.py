"""``kiri-inverse TARGET``: design the sheet that pops up into a target, write its cut file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .. import __version__
from ..defaults import (
    BED,
    BOUNDARY_WIDTH,
    DXF_VERSION,
    KERF,
    MATERIAL,
    MAX_DEVIATION,
    MAX_STRAIN,
    METHODS,
    MIN_CUT,
    MIN_FEATURE,
    MODELS,
    TUNE_MODELS,
    RIBBON_WIDTH,
    TAB_LENGTH,
    UNITS,
)
from ..errors import OptionError
from ..fabrication.material import MATERIALS
from ..io.dxf import DXF_VERSIONS
from .options import (
    PROG,
    Parser,
    add_common,
    add_html,
    add_print,
    bed,
    check_outputs,
    finite_number,
    kerf,
    length,
    positive_number,
    seconds,
    require_suffix,
    say_done,
    write_asked,
)

__all__ = ["build_parser", "run"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``kiri-inverse``."""
    parser = Parser(
        prog=PROG,
        description=(
            "Design a kirigami sheet that, stretched uniaxially, pops up into TARGET "
            "(Hong et al., Nat. Commun. 13, 530, 2022). Writes a laser-cut DXF and "
            "prints a summary. Other commands: 'kiri-inverse forward --help', "
            "'kiri-inverse sweep --help', 'kiri-inverse batch --help'."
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
    add_html(parser, "the target and the predicted surface coloured by its distance")
    parser.add_argument(
        "--ribbon-width",
        type=length,
        default=RIBBON_WIDTH,
        metavar="MM",
        help=f"pitch of the parallel cuts (default {RIBBON_WIDTH} mm)",
    )
    parser.add_argument(
        "--boundary-width",
        type=length,
        default=BOUNDARY_WIDTH,
        metavar="MM",
        help=f"width of the continuous boundary ribbon (default {BOUNDARY_WIDTH} mm)",
    )
    parser.add_argument(
        "--station",
        type=finite_number,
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
        "--scale", type=positive_number, default=1.0, metavar="F", help="multiply the target's size by F"
    )
    parser.add_argument(
        "--length",
        type=length,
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
        help="refuse a mesh in several pieces (default: use the largest) and a design the quality "
        f"gate warns about: the check's shape over {100 * MAX_DEVIATION:g} %% of the length from the "
        f"target, a strain over {100 * MAX_STRAIN:g} %%, ribbons bent past the allowable strain "
        "(default: warn)",
    )
    parser.add_argument(
        "--no-check", action="store_true", help="skip the forward check (no predicted shape)"
    )
    parser.add_argument("--method", choices=METHODS, default=METHODS[0],
                        help="eq4: the paper's Eq. 4 from one geodesic (default); isometric: every "
                        "station's geodesic, the boundary's length kept locally; tuned: those ribbons' "
                        "lengths tuned so that the mechanics model's shape comes nearest the target "
                        "(about ten seconds on the shipped targets)")
    parser.add_argument("--time-limit", type=seconds, metavar="SECONDS",
                        help="with --method tuned: stop the search at the first solve past SECONDS and keep "
                        "the best precursor found (the summary and the report say so)")
    parser.add_argument("--tune-model", choices=TUNE_MODELS, default=TUNE_MODELS[0],
                        help="with --method tuned: the forward model it is tuned under (default mechanics; fe: "
                        "a finite-element simulation a solve, minutes each, so hours: give --time-limit)")
    parser.add_argument("--model", choices=MODELS, default=None,
                        help="forward model of the check (default: for --method tuned the model it is tuned "
                        "under; affine otherwise)")
    cut = parser.add_argument_group("the cut file")
    cut.add_argument("--svg", metavar="FILE.svg", help="also write the drawing as SVG (mm)")
    add_print(cut)
    cut.add_argument(
        "--dxf-version", choices=list(DXF_VERSIONS), default=DXF_VERSION, help=f"DXF version (default {DXF_VERSION})"
    )
    cut.add_argument("--no-tabs", action="store_true", help="no grip tabs at the stretch ends")
    cut.add_argument("--tab-length", type=length, default=TAB_LENGTH, metavar="MM",
                     help=f"length of a grip tab along the stretch (default {TAB_LENGTH:g} mm)")
    cut.add_argument("--tab-width", type=length, metavar="MM",
                     help="width of a grip tab (default 60 %% of the sheet's height, at most 30 mm)")
    cut.add_argument("--clamp-hole", type=length, metavar="D", help="a clamp hole of diameter D in each tab")
    cut.add_argument("--kerf", type=kerf, default=KERF, metavar="MM",
                     help=f"laser kerf: the outline is offset outward by half of it (default {KERF:g})")
    cut.add_argument("--stop-holes", type=length, metavar="D", help="holes of diameter D at the cut ends")
    cut.add_argument("--no-engrave", action="store_true", help="no engraved instructions")
    cut.add_argument("--engrave-text", action="store_true",
                     help="engrave the instructions as text entities (DXF TEXT, SVG text), not as the "
                     "glyphs' outlines that every laser program engraves")
    rules = parser.add_argument_group("design rules and material")
    rules.add_argument("--min-feature", type=length, default=MIN_FEATURE, metavar="MM",
                       help=f"smallest ribbon or boundary width the laser makes (default {MIN_FEATURE:g} mm)")
    rules.add_argument("--min-cut", type=length, default=MIN_CUT, metavar="MM",
                       help=f"shortest cut; shorter ones are not made (default {MIN_CUT:g} mm)")
    rules.add_argument("--bed", "--sheet", dest="bed", type=bed, default=BED, metavar="WxH",
                       help=f"the laser bed the sheet must fit, mm (default {BED[0]:g}x{BED[1]:g})")
    rules.add_argument("--material", choices=list(MATERIALS), default=MATERIAL,
                       help="sheet material (default pet: PET 127 um, the paper's)")
    rules.add_argument("--thickness", type=length, metavar="MM", help="sheet thickness (default: the material's)")
    rules.add_argument("--allowable-strain", type=positive_number, metavar="F",
                       help="largest bending strain allowed, a fraction (default: the material's)")
    add_common(parser)
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    parser.set_defaults(run=run)
    return parser



def run(args: argparse.Namespace) -> int:
    """Design the sheet and write what was asked for; return the exit code."""
    from ..fabrication.material import material
    from ..fabrication.rules import Rules
    from ..fabrication.sheet import Extras
    from ..inverse.design import design
    from ..io.files import MESH_FORMATS, output_set
    from ..mesh.orient import parse_axis
    from .progress import display

    output = args.output or f"{Path(args.target).stem}.dxf"
    outputs = [
        (output, "--output"),
        (args.report, "--report"),
        (args.predicted, "--predicted"),
        (args.svg, "--svg"),
        (args.preview, "--preview"),
        (args.html, "--html"),
        (args.print_sheet, "--print"),
    ]
    check_outputs(outputs, args.no_clobber, inputs=[args.target])
    require_suffix(args.predicted, "--predicted", MESH_FORMATS)
    for path, option in ((args.predicted, "--predicted"), (args.preview, "--preview"), (args.html, "--html")):
        if path is not None and args.no_check:
            raise OptionError(f"{option} needs the forward check; drop --no-check")
    for path, flag, suffix in ((args.svg, "--svg", ".svg"), (args.preview, "--preview", ".png"),
                               (args.html, "--html", ".html"), (args.print_sheet, "--print", ".pdf")):
        require_suffix(path, flag, [suffix])
    axis = None if args.stretch_axis is None else parse_axis(args.stretch_axis)
    cut = None if args.cut_plane is None else parse_axis(args.cut_plane, "cut_plane")
    with display(args.quiet) as progress:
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
            extras=Extras(
                tabs=not args.no_tabs,
                tab_length=args.tab_length,
                tab_width=args.tab_width,
                clamp_hole=args.clamp_hole,
                kerf=args.kerf,
                stop_holes=args.stop_holes,
                engrave=not args.no_engrave,
                engrave_text=args.engrave_text,
                name=Path(args.target).stem,
            ),
            rules=Rules(min_feature=args.min_feature, min_cut=args.min_cut, bed=args.bed),
            material=material(args.material, args.thickness, args.allowable_strain),
            strict_quality=args.strict,
            method=args.method,
            model=args.model,
            time_limit=args.time_limit,
            tune_model=args.tune_model,
            progress=progress,
        )
    with output_set(args.no_clobber):  # all of them, or none
        result.write_dxf(output, args.dxf_version)
        if args.svg is not None:
            result.write_svg(args.svg)
        write_asked(result, args)
        if args.predicted is not None:
            result.write_predicted(args.predicted)
    if not args.quiet:
        if getattr(result.precursor, "stopped_early", False):
            print(f"{PROG}: note: the tuning stopped at --time-limit {args.time_limit:g} s after "  # noqa: T201
                  f"{result.precursor.evaluations} solves; the sheet is the best found by then", file=sys.stderr)
        for warning in result.warnings:
            print(f"{PROG}: warning: {warning} (--strict refuses it)", file=sys.stderr)  # noqa: T201
    say_done(result.summary(), outputs, args.quiet)
    return 0


