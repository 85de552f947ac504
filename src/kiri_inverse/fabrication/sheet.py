"""What goes on the sheet besides the pattern: tabs, holes, kerf, engraving.

- **Grip tabs** at both stretch ends, part of the one closed outline: a rectangle
  ``tab_length`` long (along x) and ``tab_width`` wide, centred on the sheet's
  mid-line beyond its extreme point, each with an optional clamp hole at its centre. A
  tab reaches into the sheet by :data:`TAB_OVERLAP` of the boundary ribbon's width past
  the outline's crossing of the mid-line, and never into the inside of the boundary
  ribbon, where the cuts end: it joins the sheet through the boundary ribbon and every
  discrete ribbon stays free. Where the sheet's end is dented on the mid-line (its
  extreme points off it), the tab fills the dent outside the boundary ribbon.
- **Kerf**: the outline is offset outward by half the kerf (square corners kept) and
  the holes are made smaller by the kerf, so that the parts come out at size; the cuts
  are single lines and stay where they are.
- **Stop holes** at both ends of every cut, against tearing.
- **Engraving**: the design's name, the strain and the stretch direction on one tab,
  the clamp-to-clamp distance before and after stretching on the other, running along
  the tabs; without tabs it goes below the sheet, on the offcut.

The bare precursor boundary and the cuts stay those of the :class:`Pattern`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import numpy.typing as npt

from ..core.geometry import crossings
from ..defaults import KERF, TAB_LENGTH
from ..errors import OptionError, term
from ..validate import non_negative, positive
from .engraving import glyph_paths, measure
from .pattern import Pattern

__all__ = ["TAB_GAP", "TAB_NECK", "TAB_OVERLAP", "Extras", "Sheet", "Text", "default_tab_width", "default_tabs",
           "held_by", "held_strain_limit", "make_sheet", "tab_gap", "tab_outlines"]

#: How far a tab reaches into the sheet, as a share of the boundary ribbon's width.
TAB_OVERLAP = 0.75
#: A tab's neck, which joins its grip pad to the sheet on the mid-line: its width, and the
#: gap between the pad and the sheet's end, as shares of the boundary ribbon's width. The
#: neck holds a short piece of the boundary ribbon, so the rest of it is free to turn
#: straight: a tab joined across its whole width held 30 mm of a square's end and 16 mm of
#: a circle's, and left the sheets strain limits of 0.45 and 0.32 instead of 1.0 and 0.57.
TAB_NECK, TAB_GAP = 2.0, 2.0

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Extras:
    """What is added to the pattern for the laser (lengths in mm).

    Attributes
    ----------
    tabs : bool
        Grip tabs at both stretch ends.
    tab_length, tab_width : float
        Size of a tab; ``tab_width`` None: 60 % of the sheet's height, at most 30 mm.
    clamp_hole : float or None
        Diameter of a hole in each tab.
    kerf : float
        Width of the laser's cut.
    stop_holes : float or None
        Diameter of the holes at the cut ends.
    engrave : bool
        Engrave the instructions.
    engrave_text : bool
        Write them as text entities (DXF TEXT, SVG text) instead of the glyphs' outlines,
        which every laser program engraves.
    name : str
        The design's name, for the engraving.
    """

    tabs: bool = True
    tab_length: float = TAB_LENGTH
    tab_width: float | None = None
    clamp_hole: float | None = None
    kerf: float = KERF
    stop_holes: float | None = None
    engrave: bool = True
    name: str = "kiri-inverse"
    engrave_text: bool = False

    def __post_init__(self) -> None:
        for name in ("tab_length", "tab_width", "clamp_hole", "stop_holes"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, positive(getattr(self, name), name))
        object.__setattr__(self, "kerf", non_negative(self.kerf, "kerf"))
        if self.clamp_hole is not None and not self.tabs:
            raise OptionError(f"a clamp hole goes in a grip tab; drop {term('tabs=False')}", parameter="clamp_hole")


@dataclass(frozen=True)
class Text:
    """A line of engraving: its start, height (mm), angle (degrees) and words."""

    x: float
    y: float
    height: float
    angle: float
    words: str

    @cached_property
    def paths(self) -> list[Array]:
        """The words' glyph outlines (mm): what the laser engraves (made once)."""
        return glyph_paths(self.words, self.x, self.y, self.height, self.angle)


@dataclass(frozen=True)
class Sheet:
    """Everything the laser cuts and engraves, in the sheet (DXF) frame, mm.

    Attributes
    ----------
    pattern : Pattern
        The bare pattern (its own frame: the precursor's corner at the origin).
    offset : (2,) float
        Where the pattern's origin lies in the sheet frame, which puts the whole
        drawing's lower-left corner at the origin.
    boundary : (n, 2) float
        The bare precursor boundary Gamma^P.
    outline : (n, 2) float
        The closed outline to cut: the boundary with its tabs, offset for the kerf.
    holes : (h, 3) float
        Circles to cut, ``(x, y, diameter)``: clamp holes, then stop holes.
    clamp_holes : int
        How many of ``holes`` are clamp holes.
    texts : list of Text
        What to engrave.
    tab_width : float
        The width the tabs were made (0 without tabs).
    tabs : list of (n, 2) float
        Each tab's outline (its rectangle, and what fills a dented end), part of ``outline``.
    clamp_distance : (2,) float
        Distance between the clamps before and after stretching: between the clamp
        holes' centres if any, else between the sheet's two ends.
    extras : Extras
    """

    pattern: Pattern
    offset: Array
    boundary: Array
    outline: Array
    cuts: Array
    holes: Array
    clamp_holes: int
    texts: list[Text]
    tab_width: float
    clamp_distance: tuple[float, float]
    extras: Extras = field(default_factory=Extras)
    tabs: list[Array] = field(default_factory=list)

    @property
    def size(self) -> tuple[float, float]:
        """Width and height of the outline's bounding box (mm): the sheet as cut."""
        extent = self.outline.max(axis=0) - self.outline.min(axis=0)
        return float(extent[0]), float(extent[1])

    @property
    def extents(self) -> tuple[Array, Array]:
        """Lower-left and upper-right corners of the whole drawing, engraving included."""
        return _extents(self.outline, self.texts)

    @property
    def strain(self) -> float:
        """The strain the sheet is laid out for (eps_re): the clamps' travel over its length."""
        return (self.clamp_distance[1] - self.clamp_distance[0]) / float(np.ptp(self.boundary[:, 0]))

    @cached_property
    def held_limit(self) -> float:
        """The largest strain the sheet takes between its tabs (:func:`held_strain_limit`;
        without tabs, where its boundary ribbon's centre line turns straight)."""
        return held_strain_limit(self.boundary, self.pattern.boundary_width, self.tabs)


def default_tab_width(boundary: Array) -> float:
    """A tab's width when none is asked for: 60 % of the sheet's height, at most 30 mm."""
    return min(30.0, 0.6 * float(np.ptp(boundary[:, 1])))


def default_tabs(boundary: Array, boundary_width: float) -> list[Array]:
    """The grip tabs a cut file gets when none are asked for (:func:`tab_outlines` at the
    default width and length, on the sheet's mid-line): where the fe model clamps it."""
    middle = 0.5 * (boundary[:, 1].min() + boundary[:, 1].max())
    return tab_outlines(boundary, boundary_width, default_tab_width(boundary), TAB_LENGTH, middle)


def tab_outlines(
    boundary: Array, boundary_width: float, tab_width: float, tab_length: float, middle: float
) -> list[Array]:
    """The two grip tabs' outlines ``(n, 2)``, at the low-x end and the high-x end.

    A tab is a grip pad ``tab_width`` wide, centred on the mid-line ``y = middle``, from
    :data:`TAB_GAP` boundary widths beyond the sheet's end to ``tab_length`` beyond it,
    joined to the sheet by a neck :data:`TAB_NECK` boundary widths wide on the mid-line;
    the neck reaches into the sheet by :data:`TAB_OVERLAP` of the boundary ribbon's width
    past where the outline crosses the mid-line, never into the boundary ribbon's inner
    edge (less a clearance). Where the sheet's end is dented the neck fills the dent
    outside the boundary ribbon. The finite-element model clamps the boundary ribbon
    where these lie on it: about a neck and a boundary width of it at each end.
    """
    from shapely.geometry import Polygon, box

    x0, x1 = boundary[:, 0].min(), boundary[:, 0].max()
    b = boundary_width
    inside = Polygon(boundary).buffer(-b).buffer((1.0 - TAB_OVERLAP) * b)  # where the cuts end, and a clearance
    along = crossings(boundary[:, ::-1], middle)[0]  # the outline's x on the mid-line
    along = along if along.size else np.array([x0, x1])
    tabs = []
    for end, direction, on_axis in ((x0, -1.0, along.min()), (x1, 1.0, along.max())):
        gap = tab_gap(b, tab_length)
        # The neck runs into the pad's middle, so that the two make one polygon.
        low, high = sorted((on_axis - direction * TAB_OVERLAP * b, end + direction * 0.5 * (gap + tab_length)))
        neck = box(low, middle - TAB_NECK * b / 2, high, middle + TAB_NECK * b / 2)
        low, high = sorted((end + direction * gap, end + direction * tab_length))
        pad = box(low, middle - tab_width / 2, high, middle + tab_width / 2)
        tab = neck.union(pad).difference(inside)
        if tab.geom_type != "Polygon":  # the part that holds the grip, beyond the sheet
            tab = max(tab.geoms, key=lambda piece: piece.area)
        tabs.append(np.asarray(tab.exterior.coords)[:-1])
    return tabs


def tab_gap(boundary_width: float, tab_length: float) -> float:
    """How far beyond the sheet's end a tab's grip pad starts (mm): :data:`TAB_GAP`
    boundary widths, at most half the tab's length."""
    return min(TAB_GAP * boundary_width, 0.5 * tab_length)


def held_by(tab: Array, boundary_width: float):  # a shapely Polygon
    """Where a grip tab holds the boundary ribbon's centre line: the tab grown by half the
    ribbon's width (the tab holds every section of the ribbon it reaches; at a pointed end
    the centre line lies farther in than the tab's overlap with the outline)."""
    from shapely.geometry import Polygon

    return Polygon(tab).buffer(0.5 * boundary_width)


def held_strain_limit(boundary: Array, boundary_width: float, tabs: Sequence[Array], samples: int = 4000) -> float:
    """The largest strain the sheet takes between its grip tabs: where the boundary
    ribbon's centre line turns straight between the pieces the tabs hold (:func:`held_by`).

    Each side of the mid-line (y above and below the outline's middle) is free from where
    one tab lets go of it to where the other takes it; at the limit that free length
    ``L`` is straight, and the two ends it runs between, ``d`` apart along x in the flat
    sheet, have moved apart by the strain times the sheet's length ``l``:
    ``eps = (L - d) / l``, the smaller of the two sides (``samples`` points along the
    centre line). Held nowhere (no tabs), the centre line's limit is a little below the
    outline's, the precursor's own (:func:`kiri_inverse.forward.affine.strain_limit`).
    """
    from shapely import contains_xy, get_coordinates, line_interpolate_point
    from shapely.geometry import Polygon

    ring = Polygon(boundary).buffer(-boundary_width / 2.0).exterior
    step = ring.length / samples
    points = get_coordinates(line_interpolate_point(ring, np.arange(samples) * step))
    held = np.zeros(samples, dtype=bool)
    for tab in tabs:
        held |= contains_xy(held_by(tab, boundary_width), points[:, 0], points[:, 1])
    middle = 0.5 * (boundary[:, 1].min() + boundary[:, 1].max())
    length = float(np.ptp(boundary[:, 0]))
    limits = []
    for side in (points[:, 1] > middle, points[:, 1] < middle):
        free = side & ~held
        limits.append((free.sum() * step - float(np.ptp(points[free, 0]))) / length if free.any() else 0.0)
    return min(limits)


def make_sheet(pattern: Pattern, eps_re: float, extras: Extras | None = None) -> Sheet:
    """Lay out the sheet of a pattern to be stretched by ``eps_re``."""
    from shapely.geometry import Polygon

    extras = extras or Extras()
    boundary = pattern.boundary
    x0, x1 = boundary[:, 0].min(), boundary[:, 0].max()
    middle = pattern.centre[1]
    shape = Polygon(boundary)
    tab_width = 0.0
    holes, tabs = [], []
    if extras.tabs:
        tab_width = extras.tab_width or default_tab_width(boundary)
        tabs = tab_outlines(boundary, pattern.boundary_width, tab_width, extras.tab_length, middle)
        for tab in tabs:
            shape = shape.union(Polygon(tab))
        if extras.clamp_hole:
            for end, direction in ((x0, -1.0), (x1, 1.0)):
                holes.append((end + direction * extras.tab_length / 2, middle, extras.clamp_hole))
    if extras.kerf:
        shape = shape.buffer(extras.kerf / 2, join_style="mitre")
    clamp_holes = len(holes)
    if extras.stop_holes:
        holes += [(x, y, extras.stop_holes) for x, y in pattern.cuts.reshape(-1, 2)]
    hole_array = np.array(holes, dtype=float).reshape(-1, 3)
    hole_array[:, 2] = np.maximum(hole_array[:, 2] - extras.kerf, 0.0)
    free = x1 - x0
    before = free + (extras.tab_length if extras.tabs and extras.clamp_hole else 0.0)
    after = before + eps_re * free
    outline = np.asarray(shape.exterior.coords)[:-1]
    gap = tab_gap(pattern.boundary_width, extras.tab_length)
    texts = _engraving(extras, eps_re, (before, after), (x0, x1), middle, tab_width, gap, outline)
    low = _extents(outline, texts)[0]
    hole_array[:, :2] -= low
    return Sheet(
        pattern=pattern,
        offset=-low,
        boundary=boundary - low,
        outline=outline - low,
        cuts=pattern.cuts - low,
        holes=hole_array,
        clamp_holes=clamp_holes,
        texts=[Text(t.x - low[0], t.y - low[1], t.height, t.angle, t.words) for t in texts],
        tab_width=float(tab_width),
        clamp_distance=(float(before), float(after)),
        extras=extras,
        tabs=[corners - low for corners in tabs],
    )


def _extents(outline: Array, texts: list[Text]) -> tuple[Array, Array]:
    """Corners of the box around an outline and its engraving."""
    corners = [outline, *(np.vstack(text.paths) for text in texts if text.paths)]
    points = np.vstack(corners)
    return points.min(axis=0), points.max(axis=0)


#: The engraving's largest height, its margin inside a tab, and the gap between its two
#: lines there, as a share of the height (mm).
ENGRAVE_HEIGHT = 3.0
ENGRAVE_MARGIN = 1.0
LINE_GAP = 0.4


def _engraving(
    extras: Extras,
    eps_re: float,
    clamps: tuple[float, float],
    ends: tuple[float, float],
    middle: float,
    tab_width: float,
    gap: float,
    outline: Array,
) -> list[Text]:
    """The instructions: two lines on each tab, running along y, of one height on both
    tabs and inside each grip pad (``gap`` beyond the sheet's end; beyond the clamp hole
    if there is one) with a margin; without tabs, under the sheet."""
    if not extras.engrave:
        return []
    left = [extras.name, f"stretch along X by {100 * eps_re:.1f} %"]
    right = [f"clamps {clamps[0]:.1f} mm", f"-> {clamps[1]:.1f} mm"]
    if not extras.tabs:
        height = ENGRAVE_HEIGHT
        top = outline[:, 1].min() - 2.0 * height
        lines = [*left, " ".join(right)]
        x = float(outline[:, 0].min())
        return [Text(x, top - 1.6 * i * height, height, 0.0, words) for i, words in enumerate(lines)]
    hole = extras.clamp_hole or 0.0
    # Beyond the clamp hole if there is one (the pad's wider side), else the whole pad.
    start = extras.tab_length / 2 + hole / 2 if hole else gap
    strip = extras.tab_length - start - 2 * ENGRAVE_MARGIN  # across the lines, along x
    span = tab_width - 2 * ENGRAVE_MARGIN  # along the lines, along y
    boxes = {words: measure(words, 1.0) for words in (*left, *right)}
    # Each tab's two lines at height 1: across them (with the gap between) and along the longer.
    across = [sum(boxes[w][1][1] - boxes[w][0][1] for w in lines) + LINE_GAP for lines in (left, right)]
    along = [max(boxes[w][1][0] - boxes[w][0][0] for w in lines) for lines in (left, right)]
    height = min(ENGRAVE_HEIGHT, *(strip / a for a in across), *(span / a for a in along))
    texts = []
    for (end, direction), lines, size in zip(((ends[0], -1.0), (ends[1], 1.0)), (left, right), across, strict=True):
        near = end + direction * (start + ENGRAVE_MARGIN)
        edge = min(near, near + direction * strip) + 0.5 * (strip - size * height)  # centred across the strip
        for words in lines:
            low, high = boxes[words]
            # Turned by 90 degrees a line's tops point to -x: its box spans x from
            # start - high_y h to start - low_y h, and y from start + low_x h to start + high_x h.
            start_x = edge + high[1] * height
            start_y = middle - 0.5 * (low[0] + high[0]) * height
            texts.append(Text(float(start_x), float(start_y), float(height), 90.0, words))
            edge += (high[1] - low[1] + LINE_GAP) * height
    return texts
