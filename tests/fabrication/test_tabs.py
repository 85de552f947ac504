"""Grip tabs leave every ribbon free: each cut ends in the boundary ribbon, none in a tab."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shapely import points
from shapely.geometry import Polygon

import kiri_inverse as ki
from kiri_inverse.cli import main
from kiri_inverse.fabrication import sheet as sheets
from kiri_inverse.fabrication.pattern import make_pattern
from kiri_inverse.fabrication.rules import Rules, check_rules
from kiri_inverse.fabrication.sheet import Extras, make_sheet

from ..conftest import ROOT


def assert_every_ribbon_is_free(sheet, tolerance=1e-6):
    """Each cut end lies in the boundary ribbon (inside the bare precursor, at most a
    boundary width from its outline) and outside every tab; the tabs are part of the outline."""
    precursor = Polygon(sheet.boundary)
    ends = points(sheet.cuts.reshape(-1, 2))
    assert precursor.buffer(tolerance).contains(ends).all()
    assert (precursor.exterior.distance(ends) <= sheet.pattern.boundary_width + tolerance).all()
    assert len(sheet.tabs) == (2 if sheet.extras.tabs else 0)
    outline = Polygon(sheet.outline)
    for corners in sheet.tabs:
        tab = Polygon(corners)
        assert not tab.intersects(ends).any()
        assert outline.buffer(1e-6).contains(tab)
        # It joins the sheet through the boundary ribbon alone: what it covers of the
        # sheet is nearer the outline than the boundary width.
        covered = tab.intersection(precursor)
        assert covered.area > 0
        assert covered.hausdorff_distance(covered.intersection(precursor.exterior.buffer(sheet.pattern.boundary_width))) < 1e-6


@pytest.mark.parametrize("name", ["droplet", "vase", "spheroid"])
def test_shipped_targets_leave_every_ribbon_free(name):
    result = ki.design(ROOT / "targets" / f"{name}.stl", check=False)
    assert_every_ribbon_is_free(result.sheet)
    assert "every cut ends on the sheet, clear of the tabs" in result.rules


def _outline(lengths, harmonics, count=240):
    """A smooth star-shaped outline mirrored about y = 0: an ellipse of half-axes
    ``lengths`` whose radius is modulated by cosine ``harmonics``."""
    theta = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)
    radius = 1.0 + sum(a * np.cos((k + 2) * theta) for k, a in enumerate(harmonics))
    return np.column_stack([lengths[0] * radius * np.cos(theta), lengths[1] * radius * np.sin(theta)])


@settings(max_examples=25, deadline=None)
@given(
    length=st.floats(30.0, 160.0),
    aspect=st.floats(0.3, 1.2),
    harmonics=st.lists(st.floats(-0.12, 0.12), min_size=0, max_size=3),
    ribbon=st.floats(0.75, 3.0),
    boundary=st.floats(0.75, 3.0),
    tab_width=st.one_of(st.none(), st.floats(5.0, 40.0)),
)
def test_random_outlines_leave_every_ribbon_free(length, aspect, harmonics, ribbon, boundary, tab_width):
    outline = _outline((length / 2, aspect * length / 2), harmonics)
    try:
        pattern = make_pattern(outline, ribbon, boundary, min_cut=1.0)
    except ki.InfeasibleError:  # an outline with no room for cuts: no sheet to test
        assume(False)
    extras = Extras(tab_width=tab_width, name="random")
    # Laid out for half the strain the sheet takes between its tabs (a rule of its own).
    sheet = make_sheet(pattern, 0.5 * make_sheet(pattern, 0.0, extras).held_limit, extras)
    assert_every_ribbon_is_free(sheet)
    check_rules(sheet, Rules())


def test_a_tab_that_reaches_into_the_sheet_is_a_design_rule_failure(monkeypatch, tmp_path, capsys):
    """The rule catches tabs that swallow the end cuts: reaching 15 mm into the droplet, as
    a tab that only had to join the sheet cleanly would, covers its cuts there."""
    monkeypatch.setattr(sheets, "TAB_OVERLAP", 10.0)  # 15 mm with the 1.5 mm boundary ribbon
    out = tmp_path / "d.dxf"
    assert main([str(ROOT / "targets" / "droplet.stl"), "-o", str(out), "--no-check"]) == 7
    err = capsys.readouterr().err
    assert "cut ends lie off the precursor or within a tab" in err and "could not buckle" in err
    assert not out.exists()


def test_a_tab_holds_a_short_piece_of_a_flat_end():
    """The square 60 mm (the paper's, to be stretched to 0.65): each tab's neck holds
    TAB_NECK + 1 boundary widths of its end's centre line (the neck, and half a width each
    side where it reaches the ribbon), so each side of the mid-line is free over its top
    edge and two corners' runs of 29.25 - 2.25 mm: straight at (2 x 27) / 60 = 0.9. A tab
    joined across its 30 mm width would leave 0.45; one holding only what it covers, 0.925."""
    from kiri_inverse.forward.primitives import rectangle

    b = 1.5
    pattern = make_pattern(rectangle(60.0, 60.0), 1.5, b)
    sheet = make_sheet(pattern, 0.65, Extras(name="square"))
    free = 29.25 - (sheets.TAB_NECK + 1.0) * b / 2.0
    assert sheet.held_limit == pytest.approx(2.0 * free / 60.0, abs=2e-3)
    assert any("the tabs leave it a strain of 0.9" in rule for rule in check_rules(sheet, Rules()))


def test_tabs_that_leave_too_little_strain_are_a_design_rule_failure():
    """The circle 60 mm between its tabs turns straight at 0.484 (its outline alone at
    pi / 2 - 1 = 0.571): laid out for 0.30 it passes, for 0.5 it breaks the rule."""
    from kiri_inverse.forward.primitives import ellipse

    pattern = make_pattern(ellipse(30.0, 30.0), 1.5, 1.5)
    check_rules(make_sheet(pattern, 0.3, Extras(name="circle")), Rules())
    sheet = make_sheet(pattern, 0.5, Extras(name="circle"))
    assert 0.47 < sheet.held_limit < 0.50
    with pytest.raises(ki.DesignRuleError, match="the tabs hold so much of the boundary ribbon"):
        check_rules(sheet, Rules())
