"""The cut pattern of the flat sheet.

The sheet outline is Gamma^P. A boundary ribbon of width ``boundary_width`` runs
all around inside it; parallel cuts along y at the pitch ``ribbon_width`` fill the
inside, each clipped to the inner edge of the boundary ribbon, so every discrete
ribbon (the strip between two neighbouring cuts) ends on the boundary ribbon.
The cuts are placed symmetrically about the sheet's centre, with a ribbon centred
on it.

The pattern lives in the *sheet frame* of the DXF: x^P along DXF X (the stretch
axis), the lower-left corner of the outline's bounding box at the origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..core.geometry import ribbon_stations
from ..defaults import MAX_RIBBONS
from ..errors import InfeasibleError
from ..validate import positive

__all__ = ["Pattern", "make_pattern"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Pattern:
    """A kirigami sheet to cut.

    Attributes
    ----------
    boundary : (n, 2) float
        Gamma^P, the bare precursor boundary, in the sheet frame (mm); the outline
        cut is this with tabs and kerf (see :mod:`kiri_inverse.fabrication.sheet`).
    cuts : (c, 2, 2) float
        Each cut's two end points; all parallel to y.
    ribbon_width, boundary_width : float
        Cut pitch and boundary ribbon width (mm).
    centre : (2,) float
        Centre of the boundary's bounding box: the point the stretch is measured from.
    """

    boundary: Array
    cuts: Array
    ribbon_width: float
    boundary_width: float
    centre: Array

    @property
    def size(self) -> tuple[float, float]:
        """Width and height of the precursor (mm), without tabs."""
        extent = self.boundary.max(axis=0) - self.boundary.min(axis=0)
        return float(extent[0]), float(extent[1])

    @property
    def stations(self) -> Array:
        """x of the discrete ribbons' centre lines: midway between neighbouring cuts."""
        return ribbon_stations(self.cuts)


def make_pattern(
    precursor_boundary: Array, ribbon_width: float, boundary_width: float, min_cut: float = 0.0
) -> Pattern:
    """Lay out the sheet for a precursor boundary ``(n, 2)`` in the design frame.

    A cut is made only where the inside of the boundary ribbon is at least ``min_cut``
    long: nearer the sheet's ends the boundary ribbon is left whole.

    Raises
    ------
    OptionError
        A width that is not a positive number.
    InfeasibleError
        The outline crosses itself, the boundary ribbon leaves no room inside it,
        or no cut fits.
    """
    import shapely
    from shapely.geometry import Polygon

    ribbon_width, boundary_width = positive(ribbon_width, "ribbon_width"), positive(boundary_width, "boundary_width")
    count = float(np.ptp(precursor_boundary[:, 0])) / ribbon_width
    if count > MAX_RIBBONS:
        raise InfeasibleError(f"ribbons {ribbon_width:g} mm wide across {np.ptp(precursor_boundary[:, 0]):.4g} mm "
                              f"would be {count:.3g}: more than the {MAX_RIBBONS} a sheet is laid out with",
                              parameter="ribbon_width")
    low = precursor_boundary.min(axis=0)
    boundary = precursor_boundary - low
    sheet = Polygon(boundary)
    if not sheet.is_valid:
        raise InfeasibleError("the precursor outline crosses itself; the target's boundary is not simple")
    inside = sheet.buffer(-boundary_width)
    if inside.is_empty or inside.geom_type != "Polygon":
        raise InfeasibleError(
            f"a boundary ribbon {boundary_width:g} mm wide leaves "
            f"{'no room' if inside.is_empty else 'separate pieces'} inside a sheet of "
            f"{np.ptp(boundary[:, 0]):.1f} x {np.ptp(boundary[:, 1]):.1f} mm"
        )
    centre = 0.5 * (boundary.min(axis=0) + boundary.max(axis=0))
    x0, y0, x1, y1 = inside.bounds
    first = int(np.ceil((x0 - centre[0]) / ribbon_width - 0.5))
    last = int(np.floor((x1 - centre[0]) / ribbon_width - 0.5))
    xs = [centre[0] + (j + 0.5) * ribbon_width for j in range(first, last + 1)]
    across = shapely.linestrings([[(x, y0 - 1.0), (x, y1 + 1.0)] for x in xs]) if xs else []
    cuts = []
    for x, piece in zip(xs, shapely.intersection(across, inside), strict=True):  # all the lines at once
        for line in getattr(piece, "geoms", [piece]):
            if line.geom_type == "LineString" and line.length > max(min_cut, 1e-9):
                (_, ya), (_, yb) = line.coords[0], line.coords[-1]
                cuts.append([[x, min(ya, yb)], [x, max(ya, yb)]])
    if len(cuts) < 2:
        raise InfeasibleError(
            f"at a ribbon width of {ribbon_width:g} mm no discrete ribbon fits inside the "
            f"boundary ribbon of a sheet of {np.ptp(boundary[:, 0]):.2f} x "
            f"{np.ptp(boundary[:, 1]):.2f} mm"
        )
    return Pattern(
        boundary=boundary,
        cuts=np.asarray(cuts, dtype=float),
        ribbon_width=float(ribbon_width),
        boundary_width=float(boundary_width),
        centre=centre,
    )
