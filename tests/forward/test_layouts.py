"""Combinatorial sheets: the shipped examples build, and pop directions do what they say."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from kiri_inverse.errors import TargetFileError
from kiri_inverse.forward.design import forward_design
from kiri_inverse.forward.layouts import layout_pattern, read_layout, stretch_layout
from kiri_inverse.forward.primitives import precursor_outline

from ..conftest import ROOT, read_dxf_checked

EXAMPLES = sorted((ROOT / "examples").glob("*.json"))
#: The paper's combinatorial designs, as its caption names them.
NAMES = {"smiley", "sad", "eyeglasses", "wave", "coil", "flytrap-open", "flytrap-closed", "droplet", "vase", "flower"}


def test_every_example_of_the_paper_is_shipped():
    assert {path.stem for path in EXAMPLES} == NAMES
    assert all(path.with_suffix(".dxf").is_file() for path in EXAMPLES)


def _shape(name: str):  # noqa: ANN202
    return forward_design(ROOT / "examples" / f"{name}.json", None)


@pytest.mark.parametrize("name, on_axis, beside", [("smiley", 1, -1), ("sad", -1, 1)])
def test_the_face_is_a_diamond_of_four_squares_its_expression_set_by_which_pop(name, on_axis, beside):
    """2 x 2 square units turned into a diamond: its outline's corners on the axes; the
    units on the stretch axis pop one way, those beside it the other."""
    layout = read_layout(ROOT / "examples" / f"{name}.json")
    outline = layout_pattern(layout).boundary
    middle = 0.5 * (outline.min(axis=0) + outline.max(axis=0))
    assert np.ptp(outline, axis=0) == pytest.approx([60.0, 60.0], abs=0.01)
    # A diamond: its area is half its bounding box's.
    x, y = (outline - middle).T
    assert 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1))) == pytest.approx(1800.0, rel=0.01)
    for unit, found in zip(layout.units, _shape(name).units, strict=True):
        side = on_axis if unit.at[1] == 0.0 else beside
        assert unit.shape == "rhombus:30x30" and np.sign(found["z_centre"]) == side


def test_the_eyeglasses_are_the_smiley_with_two_single_ribbons_flipped_in_its_upper_unit():
    smiley, glasses = (read_layout(ROOT / "examples" / f"{name}.json") for name in ("smiley", "eyeglasses"))
    assert [(u.shape, u.at) for u in glasses.units] == [(u.shape, u.at) for u in smiley.units]
    _, units, _ = stretch_layout(glasses, glasses.strain)
    upper = int(np.argmax([u.at[1] for u in glasses.units]))
    z, x = units[upper].backbone[:, 2], units[upper].stations
    assert (z > 0).sum() == 2 and (z < 0).sum() == len(z) - 2
    up = np.sort(x[z > 0])
    assert up[0] == pytest.approx(-up[1], abs=1.6) and abs(up[1]) == pytest.approx(7.5, abs=1.6)  # the lenses
    for index, unit in enumerate(units):  # the others as in the smiley
        if index != upper:
            assert np.all(np.sign(unit.backbone[:, 2]) == (1 if glasses.units[index].at[1] == 0 else -1))


@pytest.mark.parametrize("name, bridge", [("flytrap-open", 1), ("flytrap-closed", -1)])
def test_the_flytrap_is_two_domes_and_a_saddle_the_saddle_flipped_to_close_it(name, bridge):
    """Two circles bridged by a biconcave unit: K > 0 over each circle, K < 0 over the
    bridge (the boundary's curvature sets the sign), and the bridge pops the way asked."""
    units = _shape(name).units
    assert [u["shape"].split(":")[0] for u in units] == ["circle", "biconcave", "circle"]
    assert units[0]["K_centre"] > 0 and units[2]["K_centre"] > 0 and units[1]["K_centre"] < 0
    assert units[0]["z_centre"] > 0 and units[2]["z_centre"] > 0 and np.sign(units[1]["z_centre"]) == bridge


def test_the_vase_stacks_a_convex_body_and_a_concave_neck_that_share_a_boundary_ribbon():
    layout = read_layout(ROOT / "examples" / "vase.json")
    body, neck = (precursor_outline(u.shape) + np.asarray(u.at) for u in layout.units)
    assert body[:, 0].max() - neck[:, 0].min() == pytest.approx(layout.boundary_width, abs=1e-9)  # one ribbon between
    sheet = layout_pattern(layout)
    cut_x = np.unique(np.round(sheet.cuts[:, 0, 0] + sheet.boundary.min(axis=0)[0], 6))
    gap = np.diff(cut_x).max()  # across the joint: the shared ribbon, no double one
    assert gap < 2 * layout.ribbon_width + 2 * layout.boundary_width
    units = _shape("vase").units
    assert units[0]["K_centre"] > 0 > units[1]["K_centre"]  # the body a dome, the neck a saddle


@pytest.mark.parametrize("name, shape", [("droplet", "teardrop"), ("flower", "semicircle")])
def test_the_single_precursors_pop_up_as_domes(name, shape):
    """The droplet-like sheet (straight sides from a tip into an arc) and one layer of the
    flower (a half disc): one unit each, popping up."""
    layout = read_layout(ROOT / "examples" / f"{name}.json")
    assert [u.shape.split(":")[0] for u in layout.units] == [shape]
    unit = _shape(name).units[0]
    assert unit["z_centre"] > 0


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_builds_and_its_dxf_holds_its_cuts(path):
    layout = read_layout(path)
    result = forward_design(path, None)
    assert result.strain == layout.strain
    assert result.curvature.gauss_bonnet == pytest.approx(2 * np.pi * result.curvature.euler_characteristic, rel=0.01)  # mesh integrity
    assert len(result.units) == len(layout.units)
    # Every unit pops the way its layout says: the sign of z at its middle.
    for unit in result.units:
        if set(unit["pop"]) == {"+"}:
            assert unit["z_centre"] > 0
        elif set(unit["pop"]) == {"-"}:
            assert unit["z_centre"] < 0
    read_dxf_checked(path.with_suffix(".dxf"), len(layout_pattern(layout).cuts))
    from kiri_inverse.fabrication.rules import Rules, check_rules
    from kiri_inverse.fabrication.sheet import Extras, make_sheet

    check_rules(make_sheet(layout_pattern(layout), layout.strain, Extras(name=layout.name)), Rules(), held=False)


@pytest.mark.parametrize("name", ["smiley", "wave", "flytrap-open"])
def test_flipping_a_unit_flips_z_over_it(name):
    layout = read_layout(ROOT / "examples" / f"{name}.json")
    _, units, _ = stretch_layout(layout, layout.strain)
    flip = 0
    pop = "-" if layout.units[flip].pop == "+" else "+"
    flipped_layout = dataclasses.replace(
        layout, units=(dataclasses.replace(layout.units[flip], pop=pop), *layout.units[1:])
    )
    _, flipped, _ = stretch_layout(flipped_layout, layout.strain)
    np.testing.assert_allclose(flipped[flip].ribbons[..., 2], -units[flip].ribbons[..., 2])
    assert np.sign(flipped[flip].backbone[:, 2]).sum() == -np.sign(units[flip].backbone[:, 2]).sum()
    for before, after in zip(units[1:], flipped[1:]):  # the other units stay as they were
        np.testing.assert_allclose(after.vertices, before.vertices)


def test_coil_alternates_ribbon_by_ribbon():
    layout = read_layout(ROOT / "examples" / "coil.json")
    _, units, _ = stretch_layout(layout, layout.strain)
    z = units[0].backbone[:, 2]
    assert np.all(np.sign(z[::2]) == 1) and np.all(np.sign(z[1::2]) == -1)


def test_a_broken_layout_is_a_clean_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"units": [{"shape": "circle:30"}]}))
    with pytest.raises(TargetFileError, match="needs 'units', each with 'shape' and 'at'"):
        read_layout(bad)
    bad.write_text(json.dumps({"units": [{"shape": "circle:30", "at": [0, 0], "pop": "x"}]}))
    with pytest.raises(TargetFileError, match="must be made of \\+ and -"):
        read_layout(bad)
    apart = tmp_path / "apart.json"
    apart.write_text(json.dumps({"units": [{"shape": "circle:10", "at": [0, 0]}, {"shape": "circle:10", "at": [50, 0]}]}))
    from kiri_inverse.errors import InfeasibleError

    with pytest.raises(InfeasibleError, match="do not touch"):
        layout_pattern(read_layout(apart))
