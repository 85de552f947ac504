"""``kiri-inverse forward PRECURSOR --strain EPS``: the shape a precursor takes, and its curvature."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..defaults import BOUNDARY_WIDTH, MATERIAL, MODELS, RIBBON_WIDTH
from ..errors import OptionError
from ..fabrication.material import MATERIALS
from .options import (
    PROG,
    Parser,
    add_common,
    add_html,
    add_print,
    check_outputs,
    length,
    positive_number,
    require_suffix,
    say_done,
    write_asked,
)

__all__ = ["build_parser", "run"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``kiri-inverse forward``."""
    parser = Parser(
        prog=f"{PROG} forward",
        description="Predict the shape a precursor takes when stretched by a strain (the affine "
        "model, or with --model mechanics or fe another), with its curvature. PRECURSOR is a "
        "DXF written by kiri-inverse, a primitive: circle:D, ellipse:WxH, rectangle:WxH, "
        "biconcave:WxH:R (mm), or a combinatorial layout (.json, see examples/).",
    )
    parser.add_argument("precursor", metavar="PRECURSOR")
    parser.add_argument("--strain", type=positive_number, metavar="EPS",
                        help="the uniaxial strain (required, but for a layout that gives one)")
    parser.add_argument("--pop", metavar="SIGNS", help="for a primitive or DXF: which way each ribbon pops, "
                        "+ (up) or -, repeated along the ribbons (default: all +)")
    parser.add_argument("--dxf", metavar="FILE.dxf", help="for a layout: also write its cut file")
    parser.add_argument("--model", choices=MODELS, default=MODELS[0],
                        help="forward model (default affine; mechanics: inextensible boundary, elastica ribbons; "
                        "fe: the sheet as cut, finite elements, the fe extra, minutes)")
    parser.add_argument("--material", choices=list(MATERIALS), default=MATERIAL,
                        help="for the mechanics and fe models")
    parser.add_argument("-o", "--output", metavar="SHAPE", help="the predicted shape: .stl, or .ply/.glb coloured "
                        "by Gaussian curvature (default: PRECURSOR's name with -shape.stl, here)")
    parser.add_argument("--report", metavar="FILE.json", help="also write the shape's figures as JSON")
    parser.add_argument("--preview", metavar="FILE.png", help="also draw the shape coloured by K and its views")
    add_html(parser, "the predicted shape coloured by its Gaussian curvature")
    add_print(parser)
    parser.add_argument("--ribbon-width", type=length, metavar="MM",
                        help=f"for a primitive: pitch of the cuts (default {RIBBON_WIDTH} mm)")
    parser.add_argument("--boundary-width", type=length, metavar="MM",
                        help=f"for a primitive: width of the boundary ribbon (default {BOUNDARY_WIDTH} mm)")
    add_common(parser)
    parser.set_defaults(run=run)
    return parser



def run(args: argparse.Namespace) -> int:
    """Stretch the precursor and write its shape; return the exit code."""
    from ..fabrication.material import material
    from ..forward.design import forward_design
    from ..io.files import MESH_FORMATS, output_set

    named = args.precursor.lower().endswith((".dxf", ".json"))
    stem = Path(args.precursor).stem if named else args.precursor.split(":")[0]
    output = args.output or f"{stem}-shape.stl"
    outputs = [(output, "--output"), (args.report, "--report"), (args.preview, "--preview"), (args.html, "--html"),
               (args.dxf, "--dxf"), (args.print_sheet, "--print")]
    check_outputs(outputs, args.no_clobber, inputs=[args.precursor])
    require_suffix(output, "--output", MESH_FORMATS)
    require_suffix(args.print_sheet, "--print", [".pdf"])
    require_suffix(args.html, "--html", [".html"])
    is_layout = args.precursor.lower().endswith(".json")
    if args.dxf is not None and not is_layout:
        raise OptionError("--dxf: only for a layout (.json); a primitive's cut file comes from its design")
    if args.strain is None and not is_layout:
        raise OptionError("--strain: required")
    result = forward_design(
        args.precursor, args.strain, ribbon_width=args.ribbon_width, boundary_width=args.boundary_width,
        pop=args.pop, model=args.model, material=material(args.material),
    )
    with output_set(args.no_clobber):  # all of them, or none
        result.write_predicted(output)
        if args.dxf is not None:
            from ..forward.layouts import write_layout_dxf

            write_layout_dxf(args.precursor, args.dxf)
        write_asked(result, args)
    say_done(result.summary(), outputs, args.quiet)
    return 0


