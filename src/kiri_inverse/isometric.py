"""Step 5, the other way: an isometric design that uses every geodesic.

Eq. 4 takes one geodesic and scales the whole boundary by two factors. Here every
station of the target has its own geodesic, measured with one solver build and a
query each (:func:`kiri_inverse.extract.geodesics`):

- each ribbon keeps its length: the precursor's chord at that station is the length
  of the station's geodesic;
- the boundary ribbon keeps its length locally: between two neighbouring stations the
  precursor's boundary is as long as the target's, so the stations' spacing in the
  precursor is ``du = sqrt(ds^2 - dh^2)`` (``ds`` the target boundary's arc between them,
  ``dh`` the change of the precursor's half-width); the same from the outermost
  stations to the sheet's ends on the axis;
- ``eps_re`` is the ratio of the ends' separations, target over precursor, less one.

The target is taken as mirror-symmetric about the xz plane (as :func:`orient` checks).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .errors import InfeasibleError
from .extract import geodesics
from .geometry import polyline_length, upper_half
from .mapping import Precursor
from .orient import Target

__all__ = ["map_isometric"]

Array = npt.NDArray[np.float64]


def map_isometric(target: Target, stations: int | None = None) -> Precursor:
    """The isometric precursor of a target (design frame, centred like Gamma).

    ``stations`` geodesics are measured, evenly across the target (default 120, the
    same at any scale, so that the design scales with the target).

    Raises
    ------
    InfeasibleError
        When a geodesic is no longer than its chord (flat there).
    """
    boundary = target.boundary
    x0, x1 = boundary[:, 0].min(), boundary[:, 0].max()
    count = stations or 120
    xs = np.linspace(x0, x1, count + 2)[1:-1]
    paths = geodesics(target, xs)
    lengths = np.array([polyline_length(p) for p in paths])
    chords = np.array([np.linalg.norm(p[-1] - p[0]) for p in paths])
    if np.any(lengths <= chords * (1 + 1e-6)):
        flat = xs[lengths <= chords * (1 + 1e-6)]
        raise InfeasibleError(f"the target is flat at x = {flat[0]:.2f} mm: a geodesic no longer than its chord")
    # Arc length of the target's upper boundary up to each station and to the right end.
    upper = upper_half(boundary)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(upper, axis=0), axis=1))])
    at = np.interp(xs, upper[:, 0], arc)  # the upper half runs monotonically in x here
    ds = np.diff(np.concatenate([[0.0], at, [arc[-1]]]))
    half = np.concatenate([[0.0], lengths / 2.0, [0.0]])
    dh = np.diff(half)
    du = np.sqrt(np.maximum(ds**2 - dh**2, 0.0))
    u = np.concatenate([[0.0], np.cumsum(du)])
    top = np.column_stack([u, half])
    loop = np.vstack([top[::-1], (top * [1, -1])[1:-1]])  # counter-clockwise from the right end
    loop = loop - 0.5 * (loop.min(axis=0) + loop.max(axis=0))
    eps_re = (x1 - x0) / u[-1] - 1.0
    widest = int(np.argmax(chords))
    return Precursor(
        boundary=loop,
        eta_x=float(1.0 / (1.0 + eps_re)),
        eta_y=float(lengths[widest] / chords[widest]),
        eps_re=float(eps_re),
    )
