"""Step 8: the laser-cut files, DXF and SVG.

DXF: R2010 by default (or R2000, R12 for older software), millimetres
(``$INSUNITS = 4`` where the version has it). Layers, coloured the way laser software
maps colours to operations (MeerK40t's defaults: red cuts, blue engraves):

- ``OUTLINE`` (red): the sheet outline as one closed LWPOLYLINE (a closed POLYLINE in R12);
- ``CUTS`` (red): one LINE per cut, parallel to DXF Y; the stretch axis is DXF X;
- ``HOLES`` (red): a CIRCLE per clamp or stop hole;
- ``ENGRAVE`` (blue): the instructions, as TEXT.

The document must pass ezdxf's audit. The SVG holds the same drawing, its width and
height in mm, one user unit a millimetre, y up as in the DXF.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from html import escape
from pathlib import Path
from typing import TYPE_CHECKING

from .errors import KiriError, MeshError, OptionError, TargetFileError
from .files import atomic_write

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt
    from ezdxf.document import Drawing

    from .sheet import Sheet

__all__ = [
    "DXF_VERSIONS",
    "LAYERS",
    "ReadBack",
    "dxf_document",
    "read_dxf",
    "svg_text",
    "write_dxf",
    "write_svg",
]

#: Layer name -> ACI colour: 1 red for what is cut, 5 blue for what is engraved.
LAYERS = {"OUTLINE": 1, "CUTS": 1, "HOLES": 1, "ENGRAVE": 5}
#: ACI colour -> SVG stroke.
_RGB = {1: "#ff0000", 5: "#0000ff"}
#: ``--dxf-version`` -> ezdxf's name of it.
DXF_VERSIONS = {"R12": "R12", "R2000": "R2000", "R2010": "R2010"}


def dxf_document(sheet: Sheet, version: str = "R2010") -> Drawing:
    """Build the DXF document of a sheet, audited.

    Raises
    ------
    OptionError
        An unknown version.
    KiriError
        When ezdxf's audit finds an error in the document.
    """
    import ezdxf
    from ezdxf import units

    if version not in DXF_VERSIONS:
        raise OptionError(f"--dxf-version: must be one of {', '.join(DXF_VERSIONS)}, not {version!r}")
    doc = ezdxf.new(DXF_VERSIONS[version], setup=False, units=units.MM)
    doc.header["$MEASUREMENT"] = 1
    for name, colour in LAYERS.items():
        doc.layers.add(name, color=colour)
    msp = doc.modelspace()
    outline = sheet.outline.tolist()
    if version == "R12":
        msp.add_polyline2d(outline, close=True, dxfattribs={"layer": "OUTLINE"})
    else:
        msp.add_lwpolyline(outline, close=True, dxfattribs={"layer": "OUTLINE"})
    for start, end in sheet.cuts.tolist():
        msp.add_line(start, end, dxfattribs={"layer": "CUTS"})
    for x, y, diameter in sheet.holes.tolist():
        msp.add_circle((x, y), diameter / 2, dxfattribs={"layer": "HOLES"})
    for text in sheet.texts:
        msp.add_text(
            text.words,
            dxfattribs={"layer": "ENGRAVE", "height": text.height, "rotation": text.angle,
                        "insert": (text.x, text.y)},
        )
    if version != "R12":  # R12 has no OBJECTS section: its files are read back by their outline
        _store_precursor(doc, sheet)
    low, high = sheet.extents
    # ezdxf copies the model space's extents into $EXTMIN and $EXTMAX when it saves, but
    # only when they are not the origin (a zero vector is false), so set both.
    extents = {"$EXTMIN": (float(low[0]), float(low[1]), 0.0), "$EXTMAX": (float(high[0]), float(high[1]), 0.0)}
    msp.dxf.extmin, msp.dxf.extmax = extents["$EXTMIN"], extents["$EXTMAX"]
    for name, corner in extents.items():
        doc.header[name] = corner
    auditor = doc.audit()
    if auditor.has_errors:
        raise KiriError(f"the DXF failed ezdxf's audit: {auditor.errors[0]}")
    return doc


#: Name of the XRECORD that holds the bare precursor, invisible to laser software.
XRECORD = "KIRI_INVERSE_PRECURSOR"


def _store_precursor(doc: Drawing, sheet: Sheet) -> None:
    """Keep the bare precursor boundary and the widths in the DXF, for ``forward``."""
    record = doc.rootdict.add_xrecord(XRECORD)
    pattern = sheet.pattern
    tags = [(1, "kiri-inverse precursor"), (40, pattern.ribbon_width), (41, pattern.boundary_width)]
    tags += [(10, (float(x), float(y), 0.0)) for x, y in sheet.boundary]
    record.reset(tags)


@dataclass(frozen=True)
class ReadBack:
    """What :func:`read_dxf` finds in a DXF (sheet frame, mm).

    Attributes
    ----------
    boundary : (n, 2) float
        The bare precursor boundary: kiri-inverse's record of it, or else the outline.
    cuts : (c, 2, 2) float
        The LINEs on layer CUTS (or, without such a layer, every LINE).
    ribbon_width, boundary_width : float or None
        As designed, when the file says.
    recorded : bool
        Whether the boundary came from kiri-inverse's record.
    """

    boundary: npt.NDArray[np.float64]
    cuts: npt.NDArray[np.float64]
    ribbon_width: float | None
    boundary_width: float | None
    recorded: bool

    @property
    def stations(self) -> npt.NDArray[np.float64]:
        """x of the discrete ribbons: midway between neighbouring cuts."""
        from .geometry import ribbon_stations

        return ribbon_stations(self.cuts)


def read_dxf(path: str | os.PathLike[str]) -> ReadBack:
    """Read a precursor back from a DXF written by kiri-inverse (or one like it).

    Raises
    ------
    TargetFileError
        The file is missing or not a DXF.
    MeshError
        It holds no closed outline, or fewer than two parallel cuts.
    """
    import ezdxf
    import numpy as np

    path = Path(path)
    if not path.is_file():
        raise TargetFileError(f"{path}: no such file")
    try:
        doc = ezdxf.readfile(path)
    except (OSError, ezdxf.DXFError) as error:
        raise TargetFileError(f"{path}: cannot be read as DXF ({error})") from None
    record = doc.rootdict.get(XRECORD) if doc.dxfversion > "AC1009" else None
    msp = doc.modelspace()
    widths: list[float | None] = [None, None]
    if record is not None:
        tags = list(record.tags)
        widths = [float(value) for code, value in tags if code in (40, 41)][:2]
        boundary = np.array([tuple(value)[:2] for code, value in tags if code == 10], dtype=float)
    else:
        outlines = [e for e in msp.query("LWPOLYLINE POLYLINE") if e.is_closed]
        preferred = [e for e in outlines if e.dxf.layer == "OUTLINE"] or outlines
        if not preferred:
            raise MeshError(f"{path}: no closed outline (LWPOLYLINE or POLYLINE) in the file")
        boundary = np.array([tuple(p)[:2] for p in preferred[0].points()] if preferred[0].dxftype() == "POLYLINE"
                            else [p[:2] for p in preferred[0].get_points("xy")], dtype=float)
    lines = msp.query("LINE[layer=='CUTS']") or msp.query("LINE")
    cuts = np.array([[tuple(line.dxf.start)[:2], tuple(line.dxf.end)[:2]] for line in lines], dtype=float).reshape(-1, 2, 2)
    if len(cuts) < 2 or not np.allclose(cuts[:, 0, 0], cuts[:, 1, 0], atol=1e-6):
        raise MeshError(f"{path}: needs at least two cuts parallel to DXF Y (found {len(cuts)} lines)")
    return ReadBack(boundary=boundary, cuts=cuts, ribbon_width=widths[0], boundary_width=widths[1],
                    recorded=record is not None)


def write_dxf(sheet: Sheet, path: str | os.PathLike[str], version: str = "R2010") -> None:
    """Write a sheet as a DXF file, atomically."""
    doc = dxf_document(sheet, version)
    atomic_write(path, lambda temporary: doc.saveas(temporary))


def svg_text(sheet: Sheet) -> str:
    """The sheet as an SVG document in millimetres (the same drawing as the DXF)."""
    low, high = sheet.extents
    width, height = high[0] - low[0], high[1] - low[1]
    cut, engrave = _RGB[LAYERS["CUTS"]], _RGB[LAYERS["ENGRAVE"]]
    points = " ".join(f"{x:.4f},{y:.4f}" for x, y in sheet.outline)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.4f}mm" height="{height:.4f}mm" '
        f'viewBox="0 0 {width:.4f} {height:.4f}">',
        f'<g transform="translate({-low[0]:.4f} {high[1]:.4f}) scale(1 -1)" fill="none" '
        f'stroke-width="0.1">',
        f'<polygon id="outline" points="{points}" stroke="{cut}"/>',
        f'<g id="cuts" stroke="{cut}">',
        *(f'<line x1="{a[0]:.4f}" y1="{a[1]:.4f}" x2="{b[0]:.4f}" y2="{b[1]:.4f}"/>' for a, b in sheet.cuts),
        "</g>",
        f'<g id="holes" stroke="{cut}">',
        *(f'<circle cx="{x:.4f}" cy="{y:.4f}" r="{d / 2:.4f}"/>' for x, y, d in sheet.holes),
        "</g>",
        f'<g id="engrave" fill="{engrave}" stroke="none" font-family="sans-serif">',
        *(
            f'<text transform="translate({t.x:.4f} {t.y:.4f}) rotate({t.angle:g}) scale(1 -1)" '
            f'font-size="{t.height:.4f}">{escape(t.words, quote=False)}</text>'
            for t in sheet.texts
        ),
        "</g>",
        "</g>",
        "</svg>",
    ]
    return "\n".join(lines) + "\n"


def write_svg(sheet: Sheet, path: str | os.PathLike[str]) -> None:
    """Write :func:`svg_text` to a file, atomically."""
    text = svg_text(sheet)
    atomic_write(path, lambda temporary: Path(temporary).write_text(text, encoding="utf-8"))
