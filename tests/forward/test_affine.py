"""The affine forward model (MODEL.md section 5)."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.special import ellipk

import kiri_inverse
from kiri_inverse.core.geometry import boundary_loops, perimeter, polyline_length
from kiri_inverse.errors import InfeasibleError
from kiri_inverse.forward import primitives as shapes
from kiri_inverse.forward.affine import forward

from ..conftest import ROOT


def test_circle_at_030_keeps_ribbon_lengths_and_boundary_perimeter():
    circle = shapes.ellipse(30.0, 30.0, count=2000)
    stations = np.linspace(-29.25, 29.25, 40)
    samples = 201
    shape = forward(circle, stations, 0.30, samples=samples)
    rows = shape.vertices[: len(stations) * samples].reshape(len(stations), samples, 3)
    lengths = np.array([polyline_length(row) for row in rows])
    np.testing.assert_allclose(lengths, 2 * np.sqrt(30**2 - stations**2), rtol=2e-4)
    # The ribbons' ends lie on diag(1.3, r) Gamma^P, in z = 0.
    ends = rows[:, [0, -1], :]
    np.testing.assert_allclose(ends[..., 2], 0.0, atol=1e-12)
    np.testing.assert_allclose(ends[..., 0], np.repeat(1.3 * stations[:, None], 2, axis=1), atol=1e-9)
    half_chords = np.repeat(shape.r * shape.lengths[:, None] / 2, 2, axis=1)
    np.testing.assert_allclose(np.abs(ends[..., 1]), half_chords, rtol=1e-9)
    # One r for the sheet, from the boundary's perimeter.
    scaled = circle * [1.3, shape.r]
    assert perimeter(scaled) == pytest.approx(perimeter(circle), rel=1e-9)
    # Rise A = k L / K at the midpoint, the ribbon at the centre upright.
    centre = np.argmin(np.abs(stations))
    assert shape.rises[centre] == pytest.approx(shape.k * shape.lengths[centre] / ellipk(shape.k**2))
    assert shape.tilts[centre] == pytest.approx(np.pi / 2, abs=0.05)
    # Pops up towards +z, the end ribbons too (tilted up to stay within the outline).
    assert shape.backbone[:, 2].min() > 0
    assert np.all(shape.backbone[np.abs(stations) < 25, 2] > 0)
    # One open boundary.
    assert len(boundary_loops(shape.faces)) == 1


def test_tilt_leans_outwards_at_the_ends():
    shape = forward(shapes.ellipse(30.0, 30.0), np.linspace(-25, 25, 21), 0.3)
    assert np.all(np.cos(shape.tilts[shape.stations > 1]) > 0)
    assert np.all(np.cos(shape.tilts[shape.stations < -1]) < 0)


def test_tilt_bounds_are_the_room_to_the_outline_along_x_over_each_ribbons_reach():
    """A ribbon at x = 10 in a circle of radius 30 with its points at heights 0 and 18 and
    reaches 40 and 35: along y = 0 the outline is 20 away towards +x and 40 towards -x,
    along y = 18 it is 24 - 10 = 14 and 34 away (a polygon, taken at 1024 of its points:
    its chords cut inside by 1.5e-4). So the largest |cos a| is min(20/40, 14/35) = 0.4
    towards +x and min(40/40, 34/35) = 34/35 towards -x. A ribbon whose reach stops short
    of the outline is free (1), and so is one with w = 0 (its ends). Catches the sides
    swapped, a missed edge (edges taken only within a reach too short, or only on one
    side) and a bound over 1."""
    from kiri_inverse.forward.affine import tilt_bounds

    outline = shapes.ellipse(30.0, 30.0, count=4000)
    f = np.array([10.0, 0.0, -5.0])
    y = np.array([[0.0, 18.0], [0.0, 5.0], [-10.0, 10.0]])
    w = np.array([[40.0, 35.0], [5.0, 20.0], [0.0, 0.0]])
    towards_high, towards_low = tilt_bounds(f, y, w, outline)
    np.testing.assert_allclose(towards_high, [0.4, 1.0, 1.0], atol=1e-5)
    np.testing.assert_allclose(towards_low, [34.0 / 35.0, 1.0, 1.0], atol=1e-5)


@pytest.mark.parametrize("model", ["affine", "mechanics"])
@pytest.mark.parametrize("precursor, eps", [("circle:60", 0.3), ("ellipse:40x70", 0.2), ("biconcave:40x100:60", 1.0)])
def test_the_surface_stays_within_the_stretched_outline(model, precursor, eps):
    """Every vertex lies inside the deformed boundary in the top view (the mesh's own
    boundary, whose straight edges between ribbon ends cut inside the curved outline by
    up to 0.04 mm at this pitch). The geodesic tilt alone lays a round end's short
    ribbons flat, leaning out past the outline (their rise changes faster than the
    stretch moves them: |dA/du| > df/du): a 60 mm circle at 0.3 came out 87.7 mm long,
    where its outline is 1.3 x 60 = 78 mm. (Below k = 1/sqrt 2 here: past it an elastica
    overhangs its own ends, as a square's ribbons do at 0.65.)"""
    from shapely import Polygon, points

    shape = kiri_inverse.forward_design(precursor, eps, model=model).predicted
    boundary = Polygon(shape.vertices[boundary_loops(shape.faces)[0], :2])
    assert boundary.is_valid  # the two ends' fans do not cross the sheet
    assert boundary.buffer(0.05).contains(points(shape.vertices[:, :2])).all()
    assert shape.moduli.max() < 1.0 / np.sqrt(2.0)
    if precursor == "circle:60":
        assert np.ptp(shape.vertices[:, 0]) == pytest.approx(1.3 * 60.0, rel=1e-6)
        tilted_up = shape.tilts[np.abs(shape.stations) > 20]
        assert np.all(np.abs(np.cos(tilted_up)) < 1.0)  # none lies flat


def test_the_shipped_spheroid_is_as_long_as_its_target():
    """The spheroid is the forward shape of a 60 mm circle at 0.30: its outline, and so its
    target and predicted shape, 78 mm long."""
    result = kiri_inverse.design(ROOT / "targets" / "spheroid.stl")
    target_length = np.ptp(trimesh.load(ROOT / "targets" / "spheroid.stl").vertices[:, 0])
    assert target_length == pytest.approx(78.0, rel=1e-3)
    assert np.ptp(result.predicted.vertices[:, 0]) == pytest.approx(target_length, rel=0.01)


def test_each_ribbon_is_normal_to_the_backbone_at_its_midpoint():
    """The geodesic condition, measured on the output: the backbone's tangent (finite
    differences along the stations) is orthogonal to each ribbon's tilt direction
    (cos a, 0, sin a), away from the ends where the outline holds the ribbons up.
    Catches no tilt, a tilt of the wrong sign and one without the stretch (df/du = 1)."""
    stations = np.linspace(-9.0, 9.0, 37)
    shape = forward(shapes.ellipse(30.0, 30.0, count=4000), stations, 0.3)
    tangent = np.gradient(shape.backbone, shape.stations, axis=0)
    direction = np.column_stack([np.cos(shape.tilts), np.zeros(len(stations)), np.sin(shape.tilts)])
    cosine = np.sum(tangent * direction, axis=1) / np.linalg.norm(tangent, axis=1)
    assert np.abs(cosine[1:-1]).max() < 2e-3  # the end differences are one-sided
    assert np.abs(np.cos(shape.tilts)).max() > 0.1  # and the tilt is no right angle there


def test_strain_past_the_limit_is_refused():
    with pytest.raises(InfeasibleError, match=r"\[1e-06, 0.5708\)"):
        forward(shapes.ellipse(30.0, 30.0, count=4000), np.linspace(-20, 20, 5), 0.6)
    with pytest.raises(InfeasibleError):
        forward(shapes.ellipse(30.0, 30.0), np.linspace(-20, 20, 5), -0.1)


def test_off_branch_finds_a_ribbon_against_its_seed_and_one_in_its_second_mode():
    # The affine model lays every ribbon on its branch (tilted, popped as asked): none is
    # off. Made off by hand: a ribbon seeded down that rose, and one bent into an S (its
    # middle on its chord, its largest bow a quarter along).
    import dataclasses

    shape = kiri_inverse.forward_design("circle:60", 0.3).predicted
    against, higher = shape.off_branch()
    assert not len(against) and not len(higher)
    pops = np.ones(len(shape.rises))
    pops[4] = -1.0
    rows = shape.ribbons.copy()
    s = np.linspace(0.0, 1.0, rows.shape[1])
    rows[9, :, 2] = 0.3 * shape.lengths[9] * np.sin(2 * np.pi * s)  # the second mode's S
    rows[9, :, 0] = rows[9, 0, 0]
    off = dataclasses.replace(shape, pops=pops, ribbons=rows)
    against, higher = off.off_branch()
    assert against.tolist() == [4] and higher.tolist() == [9]


def test_a_path_finds_where_the_upper_edge_turns_straight_and_what_is_still_flat():
    """A sanity check of the path's reading (what the fe model's steps give): a sag of
    -1 mm at 0.1 and +1 mm at 0.3 crosses 0 half-way, at 0.2; three ribbons flat at the
    start, one left at 0.1 and none from 0.3. A crossing read from the wrong end of the
    step, or the flat ribbons of the step after, would be off."""
    from kiri_inverse.forward.affine import Path

    flat = np.array([[1, 1, 1], [0, 1, 0], [0, 0, 0]], dtype=bool)
    path = Path(strains=np.array([0.0, 0.1, 0.3]), forces=np.zeros(3), flat=flat, sags=np.array([np.nan, -1.0, 1.0]))
    assert path.critical_strain() == pytest.approx(0.2)
    assert [path.flat_at(e) for e in (0.0, 0.05, 0.1, 0.29, 0.3)] == [3, 3, 1, 1, 0]
    with pytest.raises(InfeasibleError, match="does not turn straight"):
        Path(strains=path.strains, forces=path.forces, flat=flat, sags=np.array([np.nan, -1.0, -0.5])).critical_strain()
