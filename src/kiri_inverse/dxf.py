"""Step 7: the laser-cut DXF.

R2010, millimetres (``$INSUNITS = 4``); layer ``OUTLINE`` holds the sheet outline as
one closed LWPOLYLINE, layer ``CUTS`` one LINE per cut. The stretch axis is DXF X and
the cuts are parallel to DXF Y. The document must pass ezdxf's audit.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from .errors import KiriError
from .files import atomic_write
from .pattern import Pattern

if TYPE_CHECKING:
    from ezdxf.document import Drawing

__all__ = ["LAYERS", "dxf_document", "write_dxf"]

#: Layer name -> ACI colour (red for the outline, blue for the cuts).
LAYERS = {"OUTLINE": 1, "CUTS": 5}


def dxf_document(pattern: Pattern) -> Drawing:
    """Build the DXF document of a pattern, audited.

    Raises
    ------
    KiriError
        When ezdxf's audit finds an error in the document.
    """
    import ezdxf
    from ezdxf import units

    doc = ezdxf.new("R2010", setup=False, units=units.MM)
    doc.header["$MEASUREMENT"] = 1
    for name, colour in LAYERS.items():
        doc.layers.add(name, color=colour)
    msp = doc.modelspace()
    msp.add_lwpolyline(pattern.outline.tolist(), close=True, dxfattribs={"layer": "OUTLINE"})
    for start, end in pattern.cuts.tolist():
        msp.add_line(start, end, dxfattribs={"layer": "CUTS"})
    low, high = pattern.outline.min(axis=0), pattern.outline.max(axis=0)
    doc.header["$EXTMIN"] = (float(low[0]), float(low[1]), 0.0)
    doc.header["$EXTMAX"] = (float(high[0]), float(high[1]), 0.0)
    auditor = doc.audit()
    if auditor.has_errors:
        raise KiriError(f"the DXF failed ezdxf's audit: {auditor.errors[0]}")
    return doc


def write_dxf(pattern: Pattern, path: str | os.PathLike[str]) -> None:
    """Write a pattern as a DXF file, atomically."""
    doc = dxf_document(pattern)
    atomic_write(path, lambda temporary: doc.saveas(temporary))
