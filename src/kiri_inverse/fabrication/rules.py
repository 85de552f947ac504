"""The design-rule check, run on the sheet before any file is written.

Each rule that fails is said with the number that fails it:

- the ribbon width and the boundary width are at least the smallest feature the
  laser makes (``min_feature``, default 0.3 mm) and at least twice the kerf;
- no cut is shorter than ``min_cut``;
- no two cuts are closer than the ribbon width;
- the material left between stop holes, and between a stop hole and the outline,
  is at least ``min_feature``; a clamp hole fits inside its tab;
- every cut ends inside the precursor and clear of the grip tabs (on a boundary ribbon,
  where the pattern ends it), so that every ribbon can buckle;
- the grip tabs leave the boundary ribbon free to take the strain the sheet is laid
  out for (:attr:`kiri_inverse.fabrication.sheet.Sheet.held_limit` above eps_re; not
  on a layout, whose units have boundary ribbons of their own);
- the sheet fits the laser bed ``bed`` (width x height, mm), either way round.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..defaults import BED, MIN_CUT, MIN_FEATURE
from ..errors import DesignRuleError
from ..validate import positive
from .sheet import Extras, Sheet, tab_gap

__all__ = ["Rules", "check_rules", "check_sizes", "fits_bed"]


@dataclass(frozen=True)
class Rules:
    """Limits of the laser and the material (mm)."""

    min_feature: float = MIN_FEATURE
    min_cut: float = MIN_CUT
    bed: tuple[float, float] = BED

    def __post_init__(self) -> None:
        object.__setattr__(self, "min_feature", positive(self.min_feature, "min_feature"))
        object.__setattr__(self, "min_cut", positive(self.min_cut, "min_cut"))
        object.__setattr__(self, "bed", tuple(positive(side, "bed") for side in self.bed))


def check_sizes(ribbon_width: float, boundary_width: float, extras: Extras, rules: Rules) -> list[str]:
    """The rules that the sizes given alone decide (checked again on the sheet, and before
    any work by :func:`kiri_inverse.design`): the widths and, with tabs, the tab's length
    against the smallest feature; each one broken, with its numbers."""
    smallest = max(rules.min_feature, 2.0 * extras.kerf)
    limit = "twice the kerf" if 2.0 * extras.kerf > rules.min_feature else "the smallest feature"
    sizes = [("ribbon width", ribbon_width), ("boundary width", boundary_width)]
    if extras.tabs:
        sizes.append(("tab length", extras.tab_length))
    return [f"{name} {width:g} mm is below {limit} ({smallest:g} mm)" for name, width in sizes
            if width < smallest - 1e-12]


def fits_bed(width: float, height: float, rules: Rules) -> bool:
    """Whether a sheet ``width x height`` (mm) fits the laser bed, either way round."""
    bed_w, bed_h = rules.bed
    return (width <= bed_w and height <= bed_h) or (width <= bed_h and height <= bed_w)


def check_rules(sheet: Sheet, rules: Rules, held: bool = True) -> list[str]:
    """Check a sheet; return what was checked, or raise with every rule it breaks.

    ``held``: whether to check the strain the tabs leave the boundary ribbon, which the
    outline's ribbon alone decides only where it is the one around every cut (not on a
    layout, whose units turn boundary ribbons of their own: the shipped coil takes 0.5
    where its outline alone turns straight at 0.44).

    Raises
    ------
    DesignRuleError
        One line naming each broken rule and its numbers.
    """
    pattern, extras = sheet.pattern, sheet.extras
    smallest = max(rules.min_feature, 2.0 * extras.kerf)
    broken = check_sizes(pattern.ribbon_width, pattern.boundary_width, extras, rules)
    lengths = np.linalg.norm(pattern.cuts[:, 1] - pattern.cuts[:, 0], axis=1)
    if lengths.min() < rules.min_cut - 1e-12:
        broken.append(
            f"{int((lengths < rules.min_cut).sum())} cuts are shorter than {rules.min_cut:g} mm "
            f"(the shortest {lengths.min():.3f} mm)"
        )
    x = np.sort(pattern.cuts[:, 0, 0])
    gaps = np.diff(x)
    gaps = gaps[gaps > 1e-9]  # pieces of one cut share their x
    if gaps.size and gaps.min() < pattern.ribbon_width - 1e-9:
        broken.append(f"two cuts are {gaps.min():.3f} mm apart, closer than the ribbon width {pattern.ribbon_width:g} mm")
    if extras.stop_holes:
        between = pattern.ribbon_width - extras.stop_holes
        if between < smallest - 1e-12:
            broken.append(
                f"stop holes of {extras.stop_holes:g} mm leave {between:.3f} mm between "
                f"neighbouring holes, below {smallest:g} mm"
            )
        edge = pattern.boundary_width - extras.stop_holes / 2
        if edge < smallest - 1e-12:
            broken.append(
                f"stop holes of {extras.stop_holes:g} mm leave {edge:.3f} mm of boundary ribbon, below {smallest:g} mm"
            )
    if extras.tabs and extras.clamp_hole:
        # The hole is centred tab_length / 2 beyond the sheet's end, in the grip pad that
        # starts tab_gap beyond it.
        room = min(extras.tab_length - 2.0 * tab_gap(pattern.boundary_width, extras.tab_length),
                   sheet.tab_width) - extras.clamp_hole
        if room < 2 * smallest:
            broken.append(
                f"a clamp hole of {extras.clamp_hole:g} mm does not fit a tab of "
                f"{extras.tab_length:g} x {sheet.tab_width:.1f} mm"
            )
    loose = _loose_cut_ends(sheet)
    if loose:
        broken.append(f"{len(loose)} cut ends lie off the precursor or within a tab "
                      f"(the first at x = {loose[0][0]:.2f}, y = {loose[0][1]:.2f} mm in the DXF): "
                      "those ribbons could not buckle")
    if held and extras.tabs and sheet.held_limit <= sheet.strain:
        broken.append(f"the tabs hold so much of the boundary ribbon that the sheet takes a strain of "
                      f"{sheet.held_limit:.3f} at most, not {sheet.strain:.3g}")
    width, height = sheet.size
    bed_w, bed_h = rules.bed
    if not fits_bed(width, height, rules):
        broken.append(f"the sheet, {width:.1f} x {height:.1f} mm, does not fit the {bed_w:g} x {bed_h:g} mm bed")
    if broken:
        raise DesignRuleError("design rules: " + "; ".join(broken))
    return [
        f"ribbon and boundary widths >= {smallest:g} mm",
        "every cut ends on the sheet, clear of the tabs",
        *([f"the tabs leave it a strain of {sheet.held_limit:.3f} at most"] if held and extras.tabs else []),
        f"cuts >= {rules.min_cut:g} mm (shortest {lengths.min():.2f} mm)",
        f"fits the {bed_w:g} x {bed_h:g} mm bed",
    ]


def _loose_cut_ends(sheet: Sheet, tolerance: float = 1e-6) -> list[tuple[float, float]]:
    """The cut ends (DXF frame) that lie outside the bare precursor or within a tab: the
    pattern ends every cut on a boundary ribbon inside the precursor, so such an end is
    in solid tab material or off the sheet."""
    from shapely import points
    from shapely.geometry import Polygon

    ends = sheet.cuts.reshape(-1, 2)
    where = points(ends)
    good = Polygon(sheet.boundary).buffer(-tolerance).contains(where)
    for corners in sheet.tabs:
        good &= ~Polygon(corners).buffer(tolerance).intersects(where)
    return [tuple(map(float, end)) for end in ends[~good]]
