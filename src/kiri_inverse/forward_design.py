"""Forward design: a precursor, stretched, and the curvature of the shape it takes.

The precursor is a DXF written by kiri-inverse (its bare boundary and its cuts are
read back, so the ribbons are the cut ones) or a named primitive with its size:

=====================  ==========================================================
``circle:D``           a circle of diameter D
``ellipse:WxH``        an ellipse W along the stretch, H across
``rectangle:WxH``      a rectangle (a square when W = H)
``biconcave:WxH:R``    a W x H rectangle whose top and bottom sides are circular
                       arcs of radius R bowing inwards
=====================  ==========================================================

A primitive is cut as the inverse design cuts a precursor (parallel cuts at the ribbon
pitch inside a boundary ribbon). The affine model of :mod:`kiri_inverse.forward`
gives the shape; :mod:`kiri_inverse.curvature` its curvature.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from . import shapes
from .curvature import Curvature, analyse, colour_scale
from .defaults import BOUNDARY_WIDTH, MODELS, RIBBON_WIDTH
from .errors import OptionError
from .files import write_json, write_mesh
from .forward import Predicted, forward, pop_signs, strain_limit
from .material import Material
from .pattern import make_pattern

__all__ = ["ForwardDesign", "forward_design", "precursor_outline"]

Array = npt.NDArray[np.float64]

_NUMBER = r"([0-9]*\.?[0-9]+)"
_PRIMITIVES = {
    "circle": re.compile(rf"circle:{_NUMBER}$"),
    "ellipse": re.compile(rf"ellipse:{_NUMBER}x{_NUMBER}$"),
    "rectangle": re.compile(rf"rectangle:{_NUMBER}x{_NUMBER}$"),
    "biconcave": re.compile(rf"biconcave:{_NUMBER}x{_NUMBER}:{_NUMBER}$"),
}


def precursor_outline(text: str) -> Array:
    """The outline of a named primitive (see the module's table).

    Raises
    ------
    OptionError
        Not one of the primitives, or sizes that do not make one.
    """
    for name, pattern in _PRIMITIVES.items():
        match = pattern.match(text.strip().lower())
        if match:
            sizes = [float(value) for value in match.groups()]
            if min(sizes) <= 0:
                raise OptionError(f"PRECURSOR: {text!r}: sizes must be positive")
            if name == "circle":
                return shapes.ellipse(sizes[0] / 2, sizes[0] / 2)
            if name == "ellipse":
                return shapes.ellipse(sizes[0] / 2, sizes[1] / 2)
            if name == "rectangle":
                return shapes.rectangle(*sizes)
            if sizes[2] <= sizes[0] / 2:
                raise OptionError(f"PRECURSOR: {text!r}: the arcs' radius must exceed half the width")
            return shapes.biconcave(*sizes)
    raise OptionError(
        f"PRECURSOR: {text!r} is neither a .dxf file nor a primitive: circle:D, ellipse:WxH, "
        "rectangle:WxH, biconcave:WxH:R"
    )


@dataclass(frozen=True)
class ForwardDesign:
    """A precursor, its predicted shape at a strain, and that shape's curvature.

    Attributes
    ----------
    source : str
    boundary : (n, 2) float
        The precursor boundary (mm).
    stations : (q,) float
        x of its ribbons.
    strain : float
    strain_limit : float
        The largest strain the precursor takes (its boundary straight).
    predicted : Predicted
    curvature : Curvature
    units : tuple of dict
        For a combinatorial sheet, each unit's shape, pop, r, k and K at its centre.
    model : str
        The forward model, ``affine`` or ``mechanics`` (whose ``predicted.force`` is the
        pull between the clamps).
    """

    source: str
    boundary: Array
    stations: Array
    strain: float
    strain_limit: float
    predicted: Predicted
    curvature: Curvature
    units: tuple[dict[str, Any], ...] = ()
    model: str = "affine"

    def report(self) -> dict[str, Any]:
        """The forward design as JSON-ready data."""
        return {
            "source": self.source,
            "model": self.model,
            "strain": self.strain,
            "strain_limit": self.strain_limit,
            "r": self.predicted.r,
            "k": self.predicted.k,
            "ribbon_k": self.predicted.moduli.tolist(),
            "force_n": self.predicted.force,
            "n_ribbons": len(self.predicted.stations),
            "precursor_size_mm": np.ptp(self.boundary, axis=0).tolist(),
            "curvature": self.curvature.as_dict(),
            "normalization": "K a^2, a = half the precursor's length along the stretch",
            "units": list(self.units),
        }

    def summary(self) -> str:
        """One screen about the shape."""
        c = self.curvature
        sign = "positive" if c.centre_gaussian > 1e-9 else "negative" if c.centre_gaussian < -1e-9 else "zero"
        return "\n".join([
            f"precursor   {self.source}  ({np.ptp(self.boundary[:, 0]):.2f} x {np.ptp(self.boundary[:, 1]):.2f} mm, "
            f"{len(self.predicted.stations)} ribbons)",
            f"strain      {self.strain:.4f} (the precursor takes up to {self.strain_limit:.4f}); "
            f"{self.model} model: r = {self.predicted.r:.4f}, k = {self.predicted.k:.4f}"
            + (" (means over the ribbons)" if self.model == "mechanics" else ""),
            *([f"force       {self.predicted.force:.4f} N between the clamps (the energy's derivative by their "
               "separation)"] if self.predicted.force is not None else []),
            f"curvature   K at C = {c.centre_gaussian:.3e} /mm^2 ({sign}), K a^2 = "
            f"{c.normalized_centre_gaussian:.4f}, H at C = {c.centre_mean:.4f} /mm",
            f"Gauss-Bonnet  int K dA {c.integral_gaussian:.4f} + int k_g ds {c.integral_geodesic:.4f} + corners "
            f"{c.corner_turning:.4f} = {c.gauss_bonnet:.4f}; 2 pi chi = {2 * np.pi * c.euler_characteristic:.4f}",
        ])

    def write_mesh(self, path: str | os.PathLike[str]) -> None:
        """The predicted shape: STL, or PLY or GLB coloured by K (blue < 0, white 0, red > 0)."""
        colours = None
        if not str(path).lower().endswith(".stl"):
            colours = signed_colours(np.nan_to_num(self.curvature.gaussian))
        write_mesh(self.predicted.vertices, self.predicted.faces, path, colours)

    def write_report(self, path: str | os.PathLike[str]) -> None:
        """Write :meth:`report` as JSON."""
        write_json(self.report(), path)

    def write_preview(self, path: str | os.PathLike[str]) -> None:
        """Draw the precursor, the shape coloured by K, and its three views as PNG."""
        from .preview import draw_forward_preview

        draw_forward_preview(self, path)


def signed_colours(values: Array) -> npt.NDArray[np.uint8]:
    """RGBA per value: blue for negative, white for zero, red for positive (symmetric scale)."""
    t = np.clip(values / colour_scale(values), -1.0, 1.0)
    red = np.where(t < 0, 255 * (1 + t), 255)
    blue = np.where(t > 0, 255 * (1 - t), 255)
    green = 255 * (1 - np.abs(t))
    return np.column_stack([red, green, blue, np.full(len(t), 255)]).astype(np.uint8)


def _layout_design(path: str | os.PathLike[str], strain: float | None) -> ForwardDesign:
    """A combinatorial sheet (a layout JSON), stretched."""
    from .combinatorial import (
        check_strain,
        layout_pattern,
        read_layout,
        stretch_layout,
        unit_curvatures,
        unit_patterns,
    )

    layout = read_layout(path)
    strain = check_strain(layout, strain)
    if not (np.isfinite(strain) and strain > 0):
        raise OptionError(f"--strain: must be a positive number, not {strain}")
    pieces = unit_patterns(layout)
    sheet = layout_pattern(layout, pieces)
    predicted, units, _ = stretch_layout(layout, strain, pieces)
    middle = int(np.argmin(np.linalg.norm(predicted.backbone[:, :2], axis=1)))
    half_length = 0.5 * float(np.ptp(sheet.boundary[:, 0]))
    return ForwardDesign(
        source=Path(path).name,
        boundary=sheet.boundary,
        stations=sheet.stations,
        strain=strain,
        strain_limit=min(strain_limit(pattern.boundary) for _, pattern, _ in pieces),
        predicted=predicted,
        curvature=analyse(predicted.vertices, predicted.faces, predicted.backbone[middle], half_length),
        units=tuple(unit_curvatures(units, layout)),
    )


def forward_design(
    precursor: str | os.PathLike[str],
    strain: float | None,
    *,
    ribbon_width: float | None = None,
    boundary_width: float | None = None,
    pop: npt.ArrayLike | str | None = None,
    model: str = "affine",
    sheet_material: Material | None = None,
) -> ForwardDesign:
    """Stretch a precursor (a kiri-inverse DXF, a primitive or a layout JSON) by ``strain``.

    A layout (see :mod:`kiri_inverse.combinatorial`) may give its own strain
    (``strain=None``).

    Parameters
    ----------
    ribbon_width, boundary_width : float, optional
        For a primitive, how it is cut (default 1.5 mm each); a DXF keeps its cuts.
    pop : (q,) float or str, optional
        +1 or -1 per ribbon: the side it pops to; or a string of + and -, repeated
        along the ribbons (affine model only).
    model : {"affine", "mechanics"}
        The forward model: :mod:`kiri_inverse.forward` or :mod:`kiri_inverse.mechanics`.
    sheet_material : Material, optional
        For the mechanics model (default PET 127 um).

    Raises
    ------
    OptionError
        An unknown precursor, or a strain that is not a positive number.
    InfeasibleError
        A strain past the precursor's limit (its boundary would be straight).
    """
    text = str(precursor)
    if text.lower().endswith(".json"):
        return _layout_design(precursor, strain)
    if strain is None or not (np.isfinite(strain) and strain > 0):
        raise OptionError(f"--strain: must be a positive number, not {strain}")
    if model not in MODELS:
        raise OptionError(f"--model: must be one of {', '.join(MODELS)}, not {model!r}")
    if text.lower().endswith(".dxf"):
        from .dxf import read_dxf

        read = read_dxf(precursor)
        boundary, stations = read.boundary, read.stations
        ribbon_width = ribbon_width or read.ribbon_width
        boundary_width = boundary_width or read.boundary_width
    else:
        outline = precursor_outline(text)
        pattern = make_pattern(outline, ribbon_width or RIBBON_WIDTH, boundary_width or BOUNDARY_WIDTH)
        boundary, stations = pattern.boundary, pattern.stations
    if isinstance(pop, str):
        pop = pop_signs(pop, len(stations))
    if model == "mechanics":
        from .material import material
        from .mechanics import solve

        if pop is not None and np.any(np.asarray(pop) < 0):
            raise OptionError("--pop: the mechanics model pops every ribbon up")
        solution = solve(boundary, stations, strain, sheet_material or material(),
                         ribbon_width or RIBBON_WIDTH, boundary_width or BOUNDARY_WIDTH)
        predicted = solution.predicted
    else:
        predicted = forward(boundary, stations, strain, pop=pop)
    middle = int(np.argmin(np.abs(predicted.stations)))
    half_length = 0.5 * float(np.ptp(boundary[:, 0]))
    curvature = analyse(predicted.vertices, predicted.faces, predicted.backbone[middle], half_length)
    return ForwardDesign(
        source=Path(text).name if text.lower().endswith(".dxf") else text,
        boundary=boundary,
        stations=stations,
        strain=float(strain),
        strain_limit=strain_limit(boundary),
        predicted=predicted,
        curvature=curvature,
        model=model,
    )
