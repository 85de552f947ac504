"""Combinatorial sheets (the paper's Fig. 3): precursors made of several units.

A layout is a small JSON file::

    {"name": "wave", "strain": 0.3, "ribbon_width": 1.5, "boundary_width": 1.5,
     "units": [{"shape": "rectangle:30x40", "at": [-30, 0], "pop": "+"},
               {"shape": "rectangle:30x40", "at": [0, 0], "pop": "-"},
               {"shape": "rectangle:30x40", "at": [30, 0], "pop": "+"}]}

Each unit is a primitive of :mod:`kiri_inverse.forward.design` centred at ``at`` (mm).
The sheet's outline is the union of the units (they must touch, so that it is one
piece); each unit is cut inside its own boundary ribbon, so neighbouring units are
joined by a boundary ribbon twice as wide. ``pop`` says which way the unit's ribbons
pop: ``"+"`` (up, +z) or ``"-"`` for all of them, or one sign per ribbon, repeated
along the unit (``"+-"`` alternates).

**Model (a choice).** Each unit is stretched by the affine model on its own: its
ribbons take its own ``r`` and ``k``, about its own centre, and the units are placed
where the stretch moves their centres (x times ``1 + eps``, y times the unit's ``r``).
The units are not coupled mechanically, so where they meet the predicted pieces
need not match exactly; the shapes show what the pop pattern does, not the mechanics
of the joins.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..defaults import MIN_CUT
from ..errors import InfeasibleError, OptionError, TargetFileError
from ..fabrication.pattern import Pattern, make_pattern
from ..io.files import check_input_file
from .affine import Predicted, forward, pop_signs, strain_limit
from .curvature import analyse
from .primitives import precursor_outline

__all__ = [
    "Layout",
    "Unit",
    "layout_pattern",
    "read_layout",
    "stretch_layout",
    "unit_curvatures",
    "unit_patterns",
    "write_layout_dxf",
]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Unit:
    """One unit of a combinatorial sheet: a primitive, its centre and its pop pattern."""

    shape: str
    at: tuple[float, float]
    pop: str = "+"


@dataclass(frozen=True)
class Layout:
    """A combinatorial sheet."""

    name: str
    units: tuple[Unit, ...]
    strain: float | None = None
    ribbon_width: float = 1.5
    boundary_width: float = 1.5


def read_layout(path: str | os.PathLike[str]) -> Layout:
    """Read a layout JSON file.

    Raises
    ------
    TargetFileError
        Missing, not JSON, or not a layout (its one-line message says what is wrong).
    """
    path = check_input_file(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        raise TargetFileError(f"{path}: not a JSON layout ({error})") from None
    except RecursionError:
        raise TargetFileError(f"{path}: not a JSON layout (nested too deep)") from None
    try:
        units = tuple(
            Unit(shape=str(u["shape"]), at=(float(u["at"][0]), float(u["at"][1])), pop=str(u.get("pop", "+")))
            for u in data["units"]
        )
        layout = Layout(
            name=str(data.get("name", path.stem)),
            units=units,
            strain=None if data.get("strain") is None else float(data["strain"]),
            ribbon_width=float(data.get("ribbon_width", 1.5)),
            boundary_width=float(data.get("boundary_width", 1.5)),
        )
    except (KeyError, TypeError, IndexError, ValueError) as error:
        raise TargetFileError(f"{path}: not a layout: needs 'units', each with 'shape' and 'at' ({error})") from None
    if not units:
        raise TargetFileError(f"{path}: the layout has no units")
    numbers = [("strain", layout.strain), ("ribbon_width", layout.ribbon_width),
               ("boundary_width", layout.boundary_width)] + [(f"unit {i + 1}'s 'at'", c)
                                                              for i, unit in enumerate(units) for c in unit.at]
    for name, value in numbers:
        if value is not None and not np.isfinite(value):
            raise TargetFileError(f"{path}: {name} must be a finite number, not {value}")
    seen: dict[tuple[str, tuple[float, float]], int] = {}
    for i, unit in enumerate(units):
        if not unit.pop or set(unit.pop) - {"+", "-"}:
            raise TargetFileError(f"{path}: pop {unit.pop!r} must be made of + and -")
        first = seen.setdefault((unit.shape, unit.at), i)
        if first != i:
            raise TargetFileError(f"{path}: units {first + 1} and {i + 1} are the same {unit.shape} at the same place")
    return layout


def unit_patterns(layout: Layout) -> list[tuple[Unit, Pattern, Array]]:
    """Each unit's pattern (its own frame) and the offset of that frame in the layout's.

    The other functions take these as ``pieces``, so that a caller makes them once.
    """
    out = []
    for unit in layout.units:
        outline = precursor_outline(unit.shape) + np.asarray(unit.at)
        pattern = make_pattern(outline, layout.ribbon_width, layout.boundary_width, MIN_CUT)
        out.append((unit, pattern, outline.min(axis=0)))
    return out


Pieces = list[tuple[Unit, Pattern, Array]]


def layout_pattern(layout: Layout, pieces: Pieces | None = None) -> Pattern:
    """The whole sheet: the units' union as outline, every unit's cuts.

    Raises
    ------
    InfeasibleError
        When the units do not make one piece.
    """
    from shapely.geometry import Polygon
    from shapely.ops import unary_union

    pieces = pieces if pieces is not None else unit_patterns(layout)
    union = unary_union([Polygon(pattern.boundary + offset) for _, pattern, offset in pieces])
    if union.geom_type != "Polygon":
        raise InfeasibleError(f"layout {layout.name!r}: its units do not touch, so the sheet is not one piece")
    outline = np.asarray(union.exterior.coords)[:-1]
    low = outline.min(axis=0)
    # Where units overlap, a unit's cuts stop a boundary ribbon's width short of the others.
    from shapely.geometry import LineString

    polygons = [Polygon(pattern.boundary + offset) for _, pattern, offset in pieces]
    kept = []
    for index, (_, pattern, offset) in enumerate(pieces):
        others = unary_union([p for j, p in enumerate(polygons) if j != index]).buffer(layout.boundary_width)
        for start, end in pattern.cuts + offset:
            piece = LineString([start, end]).difference(others)
            for line in getattr(piece, "geoms", [piece]):
                if line.geom_type == "LineString" and line.length >= MIN_CUT:  # as a designed sheet's
                    (x, y0), (_, y1) = line.coords[0], line.coords[-1]
                    kept.append([[x, min(y0, y1)], [x, max(y0, y1)]])
    cuts = np.asarray(kept, dtype=float) - low
    return Pattern(
        boundary=outline - low,
        cuts=cuts,
        ribbon_width=layout.ribbon_width,
        boundary_width=layout.boundary_width,
        centre=0.5 * (outline.min(axis=0) + outline.max(axis=0)) - low,
    )


def stretch_layout(
    layout: Layout, strain: float, pieces: Pieces | None = None
) -> tuple[Predicted, list[Predicted], Array]:
    """Stretch a combinatorial sheet: the whole shape, each unit's, and each vertex's unit.

    Raises
    ------
    InfeasibleError
        When the strain passes a unit's limit.
    """
    pieces = pieces if pieces is not None else unit_patterns(layout)
    sheet = layout_pattern(layout, pieces)
    centre = 0.5 * (sheet.boundary.min(axis=0) + sheet.boundary.max(axis=0))
    offset0 = np.min([offset for _, _, offset in pieces], axis=0)
    units, labels = [], []
    for index, (unit, pattern, offset) in enumerate(pieces):
        limit = strain_limit(pattern.boundary)
        if strain >= limit:
            raise InfeasibleError(
                f"strain {strain:.4g} is outside what unit {index + 1} ({unit.shape}) takes: (0, {limit:.4g})"
            )
        shape = forward(pattern.boundary, pattern.stations, strain,
                        pop=pop_signs(unit.pop, len(pattern.stations)))
        # Place the unit where the stretch moves its centre.
        own = 0.5 * (pattern.boundary.min(axis=0) + pattern.boundary.max(axis=0)) + offset - offset0 - centre
        move = np.array([(1.0 + strain) * own[0], shape.r * own[1], 0.0])
        units.append(_moved(shape, move))
        labels.append(np.full(len(shape.vertices), index))
    return _merged(units), units, np.concatenate(labels)


def _moved(shape: Predicted, move: Array) -> Predicted:
    import dataclasses

    return dataclasses.replace(
        shape,
        vertices=shape.vertices + move,
        backbone=shape.backbone + move,
        ribbons=shape.ribbons + move,
        stations=shape.stations + move[0] / (1.0 + shape.eps),
    )


def _merged(units: list[Predicted]) -> Predicted:
    """One Predicted of all the units (k and r: their means; the report gives each)."""
    offsets = np.cumsum([0] + [len(u.vertices) for u in units[:-1]])
    samples = min(u.ribbons.shape[1] for u in units)
    return Predicted(
        vertices=np.concatenate([u.vertices for u in units]),
        faces=np.concatenate([u.faces + o for u, o in zip(units, offsets)]),
        stations=np.concatenate([u.stations for u in units]),
        lengths=np.concatenate([u.lengths for u in units]),
        rises=np.concatenate([u.rises for u in units]),
        tilts=np.concatenate([u.tilts for u in units]),
        backbone=np.concatenate([u.backbone for u in units]),
        ribbons=np.concatenate([u.ribbons[:, :samples] for u in units]),
        k=float(np.mean([u.k for u in units])),
        r=float(np.mean([u.r for u in units])),
        eps=units[0].eps,
        moduli=np.concatenate([u.moduli for u in units]),
        pops=np.concatenate([np.ones(len(u.stations)) if u.pops is None else u.pops for u in units]),
    )


def unit_curvatures(units: list[Predicted], layout: Layout) -> list[dict[str, float]]:
    """K at each unit's centre, its sign and its pop."""
    out = []
    for unit, shape in zip(layout.units, units):
        middle = int(np.argmin(np.abs(shape.backbone[:, 0] - np.median(shape.backbone[:, 0]))))
        half = 0.5 * float(np.ptp(shape.vertices[:, 0])) / (1.0 + shape.eps)
        c = analyse(shape.vertices, shape.faces, shape.backbone[middle], half)
        out.append({"shape": unit.shape, "pop": unit.pop, "r": shape.r, "k": shape.k,
                    "K_centre": c.centre_gaussian, "z_centre": float(shape.backbone[middle, 2])})
    return out


def write_layout_dxf(layout_path: str | os.PathLike[str], path: str | os.PathLike[str]) -> None:
    """Write a layout's cut file (tabs and engraving as for a designed sheet)."""
    from ..fabrication.rules import Rules, check_rules
    from ..fabrication.sheet import Extras, make_sheet
    from ..io.dxf import write_dxf

    layout = read_layout(layout_path)
    sheet = make_sheet(layout_pattern(layout), layout.strain or 0.0, Extras(name=layout.name))
    check_rules(sheet, Rules(), held=False)  # its units' boundary ribbons, not its outline's, decide its strain
    write_dxf(sheet, path)


def check_strain(layout: Layout, strain: float | None) -> float:
    """The strain to use: the one given, else the layout's."""
    value = strain if strain is not None else layout.strain
    if value is None:
        raise OptionError(f"layout {layout.name!r} gives none; give one", parameter="strain")
    return float(value)
