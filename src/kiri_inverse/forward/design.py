"""Forward design: a precursor, stretched, and the curvature of the shape it takes.

The precursor is a DXF written by kiri-inverse (its bare boundary and its cuts are
read back, so the ribbons are the cut ones), a named primitive with its size
(:func:`kiri_inverse.forward.primitives.precursor_outline`: ``circle:60``,
``biconcave:40x60:22``, ...) or a combinatorial layout (:mod:`kiri_inverse.forward.layouts`).
A primitive is cut as the inverse design cuts a precursor (parallel cuts at the ribbon
pitch inside a boundary ribbon). The forward model (:mod:`kiri_inverse.forward.models`)
gives the shape; :mod:`kiri_inverse.forward.curvature` its curvature.

>>> from kiri_inverse import forward_design
>>> shape = forward_design("circle:60", 0.3)
>>> shape.curvature.centre_gaussian > 0  # a circle pops up into a dome
True
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ..defaults import BOUNDARY_WIDTH, MODELS, PAPER, RIBBON_WIDTH
from ..errors import OptionError
from ..fabrication import material as materials
from ..fabrication.material import Material, RibbonStrain, ribbon_strain
from ..fabrication.pattern import Pattern, make_pattern
from ..validate import one_of, positive
from .affine import Predicted, pop_signs, strain_limit
from .curvature import Curvature, analyse
from .layouts import (
    check_strain,
    layout_pattern,
    read_layout,
    stretch_layout,
    unit_curvatures,
    unit_patterns,
)
from .models import predict
from .primitives import precursor_outline

if TYPE_CHECKING:
    from ..fabrication.sheet import Sheet

__all__ = ["ForwardDesign", "forward_design"]

Array = npt.NDArray[np.float64]
PathLike = str | os.PathLike[str]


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
    pattern : Pattern or None
        The pattern as cut (the print sheet's).
    ribbon_strain : RibbonStrain or None
        The ribbons' peak bending strain ``t kappa_max / 2``, each ribbon at its own
        modulus, in the material (None for a layout).
    """

    source: str
    boundary: Array
    stations: Array
    strain: float
    strain_limit: float
    predicted: Predicted
    curvature: Curvature
    units: tuple[dict[str, Any], ...] = ()
    model: str = MODELS[0]
    pattern: Pattern | None = None
    ribbon_strain: RibbonStrain | None = None

    # How the result reads and is written: kiri_inverse.io.
    def report(self) -> dict[str, Any]:
        """The forward design as JSON-ready data (:func:`kiri_inverse.io.report.forward_report`)."""
        from ..io.report import forward_report

        return forward_report(self)

    def summary(self) -> str:
        """One screen about the shape (:func:`kiri_inverse.io.report.forward_summary`)."""
        from ..io.report import forward_summary

        return forward_summary(self)

    def write_report(self, path: PathLike) -> None:
        """Write :meth:`report` as JSON."""
        from ..io.files import write_json

        write_json(self.report(), path)

    def write_predicted(self, path: PathLike) -> None:
        """The predicted shape: STL, or PLY or GLB coloured by K (blue < 0, white 0, red > 0)."""
        from ..io.writers import write_predicted

        write_predicted(self.predicted, path, self.curvature.gaussian, signed=True)

    def cut_sheet(self) -> tuple[Sheet, tuple[Array, Array]]:
        """The precursor as cut, with grip tabs (:func:`kiri_inverse.fabrication.sheet.make_sheet`),
        and its ribbons' x in the sheet's frame with the side each pops to in the predicted shape."""
        from ..fabrication.sheet import Extras, make_sheet
        from ..io.printout import predicted_pops

        sheet = make_sheet(self.pattern, self.strain, Extras(name=Path(self.source.split(":")[0]).stem))
        return sheet, predicted_pops(self.predicted, self.pattern, sheet)

    def write_print(self, path: PathLike, paper: str = PAPER) -> None:
        """Write the print sheet of the precursor as cut (:mod:`kiri_inverse.io.printout`),
        each ribbon marked with the side it pops to in the predicted shape."""
        from ..io.printout import write_print

        sheet, pops = self.cut_sheet()
        write_print(sheet, path, self.strain, paper, pops, title=f"{self.source}: the sheet at 1:1")

    def write_html(self, path: PathLike) -> None:
        """Write the HTML report (:mod:`kiri_inverse.io.html`): the predicted shape in 3D,
        coloured by its Gaussian curvature; the sheet as cut at scale with the side each
        ribbon pops to; the summary."""
        from ..io.colours import colour_scale, signed_colours
        from ..io.html import ColourBar, SceneMesh, html_text, write_html

        sheet, pops = self.cut_sheet()
        gaussian = np.nan_to_num(self.curvature.gaussian)
        top = colour_scale(self.curvature.gaussian)
        meshes = [SceneMesh("predicted", "predicted shape, by its Gaussian curvature K", self.predicted.vertices,
                            self.predicted.faces, signed_colours(gaussian, top))]
        bar = ColourBar("Gaussian curvature K (1/mm^2)", -top, top, signed_colours(np.linspace(-top, top, 11), top))
        write_html(path, html_text(f"{self.source} at strain {self.strain:.3f}: the predicted shape", meshes, bar,
                                   sheet, pops, self.summary()))

    def write_preview(self, path: PathLike) -> None:
        """Draw the precursor, the shape coloured by K, and its three views as PNG."""
        from ..io.preview import draw_forward_preview

        draw_forward_preview(self, path)


def _layout_design(path: str | os.PathLike[str], strain: float | None) -> ForwardDesign:
    """A combinatorial sheet (a layout JSON), stretched."""
    layout = read_layout(path)
    strain = positive(check_strain(layout, strain), "strain", unit=None)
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
        pattern=sheet,
    )


def forward_design(
    precursor: PathLike,
    strain: float | None,
    *,
    ribbon_width: float | None = None,
    boundary_width: float | None = None,
    pop: npt.ArrayLike | str | None = None,
    model: str = MODELS[0],
    material: Material | None = None,
    bridges: int | None = None,
) -> ForwardDesign:
    """Stretch a precursor (a kiri-inverse DXF, a primitive or a layout JSON) by ``strain``.

    A layout (see :mod:`kiri_inverse.forward.layouts`) may give its own strain
    (``strain=None``); it is stretched with the affine model and sets its own pops.

    Parameters
    ----------
    ribbon_width, boundary_width : float, optional
        For a primitive, how it is cut (default 1.5 mm each); a DXF keeps its cuts.
    pop : (q,) float or str, optional
        +1 or -1 per ribbon: the side it pops to; or a string of + and -, repeated
        along the ribbons (the affine and the fe models).
    model : {"affine", "mechanics", "fe"}
        The forward model (:mod:`kiri_inverse.forward.models`).
    material : Material, optional
        For the mechanics and the fe models (default PET 127 um).
    bridges : int, optional
        For the fe model: how many stops of its static path a damped transient may carry
        the run past (see :func:`~kiri_inverse.forward.models.predict`).

    Raises
    ------
    OptionError
        An unknown precursor, or a strain that is not a positive number.
    InfeasibleError
        A strain past the precursor's limit (its boundary would be straight).
    """
    text = str(precursor)
    one_of(model, MODELS, "model")
    if text.lower().endswith(".json"):
        if model != MODELS[0]:
            raise OptionError(f"a layout is stretched with the {MODELS[0]} model", parameter="model")
        if pop is not None:
            raise OptionError("a layout sets its own pops", parameter="pop")
        return _layout_design(precursor, strain)
    strain = positive(strain, "strain", unit=None)
    if text.lower().endswith(".dxf"):
        from ..io.dxf import read_dxf

        read = read_dxf(precursor)
        pattern = Pattern(boundary=read.boundary, cuts=read.cuts,
                          ribbon_width=ribbon_width or read.ribbon_width or RIBBON_WIDTH,
                          boundary_width=boundary_width or read.boundary_width or BOUNDARY_WIDTH,
                          centre=0.5 * (read.boundary.min(axis=0) + read.boundary.max(axis=0)))
    else:
        pattern = make_pattern(precursor_outline(text), ribbon_width or RIBBON_WIDTH, boundary_width or BOUNDARY_WIDTH)
    if isinstance(pop, str):
        pop = pop_signs(pop, len(pattern.stations))
    material = material or materials.material()
    predicted = predict(pattern, strain, model, material, pop, bridges)
    middle = int(np.argmin(np.abs(predicted.stations)))
    half_length = 0.5 * float(np.ptp(pattern.boundary[:, 0]))
    curvature = analyse(predicted.vertices, predicted.faces, predicted.backbone[middle], half_length)
    return ForwardDesign(
        source=Path(text).name if text.lower().endswith(".dxf") else text,
        boundary=pattern.boundary,
        stations=pattern.stations,
        strain=strain,
        strain_limit=strain_limit(pattern.boundary),
        predicted=predicted,
        curvature=curvature,
        model=model,
        pattern=pattern,
        ribbon_strain=ribbon_strain(predicted.lengths, predicted.stations, predicted.moduli, material),
    )
