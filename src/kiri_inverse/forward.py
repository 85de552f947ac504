"""Step 8: the affine forward model of MODEL.md section 5.

Given a precursor boundary Gamma^P, the ribbon stations ``u`` and a strain ``eps``:

- the sheet maps ``x -> (1 + eps) x`` and ``y -> r y`` about its centre, with one ``r``
  for the whole sheet such that the boundary keeps its perimeter;
- every ribbon buckles into the elastica of modulus ``k(r)``; the ribbon at ``u``
  has the flat length ``L(u)``, the chord of Gamma^P there, and rises ``A = k L / K``;
- it tilts by ``a`` from the sheet plane with ``cos a = -(dA/du) / (df/du)``,
  ``f = (1 + eps) u`` (the ribbon is a geodesic: its normal at the midpoint is the
  surface normal), and lies at ``P(s) = (f + w cos a, y_c + y(s), w sin a)``.

The surface is the ribbons joined row to row, closed at the two ends of the sheet
by fans to the boundary's extreme points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .defaults import RIBBON_SAMPLES
from .elastica import modulus_from_chord_ratio, ribbon, rise
from .errors import InfeasibleError
from .geometry import chords, perimeter, perimeter_preserving_scale, rows_to_mesh, widths

__all__ = ["Predicted", "forward", "strain_limit"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Predicted:
    """The predicted 3D shape of a stretched precursor (design frame, mm).

    Attributes
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    stations : (q,) float
        The ribbons' stations ``u`` in the precursor, from its centre.
    lengths : (q,) float
        Each ribbon's flat length ``L``.
    rises : (q,) float
        Each ribbon's midpoint rise ``A``.
    tilts : (q,) float
        Each ribbon's tilt ``a`` from the sheet plane (radians).
    backbone : (q, 3) float
        The ribbons' midpoints.
    k, r, eps : float
        The common modulus, chord ratio and the strain.
    """

    vertices: Array
    faces: npt.NDArray[np.intp]
    stations: Array
    lengths: Array
    rises: Array
    tilts: Array
    backbone: Array
    k: float
    r: float
    eps: float


def strain_limit(boundary: Array) -> float:
    """The largest strain a precursor takes: where its boundary turns straight.

    ``eps_lim = (half perimeter) / (length along x) - 1``, for a boundary ``(n, 2)``
    whose extent along x is run over twice (a shape with one width per station).
    """
    run_x = float(np.abs(np.diff(boundary[:, 0], append=boundary[:1, 0])).sum())
    return perimeter(boundary) / run_x - 1.0


def forward(
    boundary: Array,
    stations: Array,
    eps: float,
    centre: Array | None = None,
    samples: int = RIBBON_SAMPLES,
) -> Predicted:
    """Predict the shape of a precursor stretched by ``eps`` along x.

    Parameters
    ----------
    boundary : (n, 2) float
        Gamma^P (mm).
    stations : (q,) float
        x of the ribbons' centre lines, in the same frame as ``boundary``.
    eps : float
        Uniaxial strain.
    centre : (2,) float, optional
        The point the stretch is measured from; default the centre of the
        boundary's bounding box.
    samples : int
        Points along each ribbon.

    Raises
    ------
    InfeasibleError
        When ``eps`` is not positive or passes the precursor's limit (boundary straight).
    """
    boundary = np.asarray(boundary, dtype=float)
    if centre is None:
        centre = 0.5 * (boundary.min(axis=0) + boundary.max(axis=0))
    loop = boundary - centre
    u = np.sort(np.asarray(stations, dtype=float) - centre[0])
    stretch = 1.0 + eps
    r = perimeter_preserving_scale(loop, stretch, fixed_axis=0)
    if not eps > 0 or not 0.0 < r < 1.0:
        raise InfeasibleError(
            f"strain {eps:.4g} is outside what this precursor takes: (0, {strain_limit(loop):.4g})"
            " (at the limit its boundary is straight)"
        )
    k = modulus_from_chord_ratio(r)
    x_low, x_high = loop[:, 0].min(), loop[:, 0].max()
    inside = (u > x_low) & (u < x_high)
    u = u[inside]
    span = x_high - x_low
    low, high = chords(loop, u)
    length = high - low
    # dL/du by central differences, one-sided where the station is near an end.
    ahead = np.minimum(u + 1e-6 * span, x_high - 1e-12 * span)
    behind = np.maximum(u - 1e-6 * span, x_low + 1e-12 * span)
    slope = (widths(loop, ahead) - widths(loop, behind)) / (ahead - behind)
    amplitude = rise(length, k)
    cos_tilt = np.clip(-rise(slope, k) / stretch, -1.0, 1.0)
    tilt = np.arccos(cos_tilt)
    _, y1, w1 = ribbon(1.0, k, samples)
    f = stretch * u
    y_mid = r * 0.5 * (low + high)
    rows = np.stack(
        [
            f[:, None] + length[:, None] * w1[None, :] * cos_tilt[:, None],
            y_mid[:, None] + length[:, None] * y1[None, :],
            length[:, None] * w1[None, :] * np.sin(tilt)[:, None],
        ],
        axis=-1,
    )
    scale = np.array([stretch, r])
    ends = [np.append(loop[np.argmin(loop[:, 0])] * scale, 0.0), np.append(loop[np.argmax(loop[:, 0])] * scale, 0.0)]
    vertices, faces = rows_to_mesh(rows, ends[0], ends[1])
    backbone = np.column_stack([f + amplitude * cos_tilt, y_mid, amplitude * np.sin(tilt)])
    return Predicted(
        vertices=vertices,
        faces=faces,
        stations=u,
        lengths=length,
        rises=amplitude,
        tilts=tilt,
        backbone=backbone,
        k=k,
        r=r,
        eps=float(eps),
    )
