"""Geometric helpers against known answers."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.special import ellipe

from kiri_inverse.core.geometry import (
    boundary_loops,
    bounds,
    chords,
    edge_topology,
    perimeter,
    perimeter_preserving_scale,
    signed_area,
    widths,
)
from kiri_inverse.forward import primitives as shapes
from kiri_inverse.forward.affine import strain_limit


def ellipse_perimeter(a: float, b: float) -> float:
    a, b = max(a, b), min(a, b)
    return 4 * a * float(ellipe(1 - (b / a) ** 2))


def test_perimeter_and_area_of_a_fine_ellipse():
    loop = shapes.ellipse(30.0, 18.0, count=4000)
    assert perimeter(loop) == pytest.approx(ellipse_perimeter(30, 18), rel=1e-6)
    assert signed_area(loop) == pytest.approx(np.pi * 30 * 18, rel=1e-5)
    assert signed_area(loop[::-1]) < 0


def test_chords_and_widths_of_an_ellipse():
    loop = shapes.ellipse(30.0, 18.0, count=4000)
    x = np.array([-29.0, -10.0, 0.0, 17.0])
    low, high = chords(loop, x)
    expected = 18 * np.sqrt(1 - (x / 30) ** 2)
    np.testing.assert_allclose(high, expected, rtol=1e-4)
    np.testing.assert_allclose(low, -expected, rtol=1e-4)
    assert widths(loop, np.array([40.0]))[0] == 0.0
    assert np.isnan(chords(loop, [40.0])[0][0])


def test_chords_of_a_u_shape_take_its_lowest_and_highest_crossings():
    """A U (a 30 x 20 block with a 10 x 15 notch from the top) crossed at stations given out
    of order: four crossings at the arms, two at the notch, none outside; each station's
    own (a station matched to another's crossings, or one crossing taken for both, shows)."""
    loop = np.array([[0, 0], [30, 0], [30, 20], [20, 20], [20, 5], [10, 5], [10, 20], [0, 20]], dtype=float)
    low, high = chords(loop, [25.0, 35.0, 15.0, 5.0])
    np.testing.assert_array_equal(low, [0.0, np.nan, 0.0, 0.0])
    np.testing.assert_array_equal(high, [20.0, np.nan, 5.0, 20.0])


def test_perimeter_preserving_scale_matches_the_ellipse_formula():
    loop = shapes.ellipse(30.0, 30.0, count=4000)
    r = perimeter_preserving_scale(loop, 1.3, fixed_axis=0)
    assert ellipse_perimeter(39.0, 30.0 * r) == pytest.approx(2 * np.pi * 30, rel=1e-5)
    # Past the limit no positive scale keeps the perimeter.
    assert np.isnan(perimeter_preserving_scale(loop, 1.6, fixed_axis=0))


@pytest.mark.parametrize(("stretch", "axis"), [(1.3, 0), (0.01, 0), (0.7, 1), (1.0, 1)])
def test_perimeter_preserving_scale_of_a_rectangle_to_rounding(stretch, axis):
    """A 40 x 30 rectangle keeps its perimeter 2 (W + H) at ``s = (W + H - a W) / H``: exact,
    so a root search stopped early (bisection to 1e-6 is 1e-7 off) or a scale of the wrong
    axis shows."""
    sides = np.array([40.0, 30.0])
    loop = np.array([[0.0, 0.0], [40.0, 0.0], [40.0, 30.0], [0.0, 30.0]])
    fixed, free = sides[axis], sides[1 - axis]
    s = perimeter_preserving_scale(loop, stretch, fixed_axis=axis)
    assert s == pytest.approx((fixed + free - stretch * fixed) / free, rel=1e-14)


def test_strain_limit_of_a_circle_is_pi_over_2_minus_1():
    assert strain_limit(shapes.ellipse(30.0, 30.0, count=4000)) == pytest.approx(np.pi / 2 - 1, rel=1e-5)


def test_boundary_loop_of_a_dome(half_ellipsoid):
    vertices, faces = half_ellipsoid
    loops = boundary_loops(faces)
    assert len(loops) == 1
    ring = vertices[loops[0]]
    np.testing.assert_allclose(ring[:, 2], 0.0, atol=1e-12)
    assert perimeter(ring) == pytest.approx(ellipse_perimeter(40, 25), rel=2e-3)
    # A closed surface has none; a strip with a hole has two.
    assert boundary_loops(np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])) == []


def test_group_rows_is_exact_even_when_every_hash_collides(monkeypatch):
    import kiri_inverse.core.geometry as geometry

    rows = np.array([[1, 2, 3], [4, 5, 6], [1, 2, 3], [7, 8, 9], [4, 5, 6]], dtype=np.uint64)
    monkeypatch.setattr(geometry, "hash_rows", lambda r: np.zeros(len(r), dtype=np.uint64))
    first, group = geometry.group_rows(rows)
    np.testing.assert_array_equal(rows[first[group]], rows)
    assert len(first) == 3 and group[0] == group[2] and group[1] == group[4] != group[3]


def test_group_rows_regroups_only_the_rows_a_collision_touched(monkeypatch):
    import kiri_inverse.core.geometry as geometry

    rows = np.array([[1, 2, 3], [4, 5, 6], [1, 2, 3], [7, 8, 9], [4, 5, 6], [7, 8, 9], [0, 0, 1]], dtype=np.uint64)
    # [4, 5, 6] and [0, 0, 1] share a key; the others have keys of their own.
    keys = {(1, 2, 3): 1 << 60, (4, 5, 6): 2 << 60, (7, 8, 9): 3 << 60, (0, 0, 1): 2 << 60}
    monkeypatch.setattr(geometry, "hash_rows", lambda r: np.array([keys[tuple(x)] for x in r.tolist()], dtype=np.uint64))
    first, group = geometry.group_rows(rows)
    np.testing.assert_array_equal(rows[first[group]], rows)
    assert len(first) == 4 == len(set(group.tolist())) and sorted(set(group.tolist())) == [0, 1, 2, 3]
    assert group[1] == group[4] != group[6] and group[0] == group[2] and group[3] == group[5]


def test_edge_topology_of_a_closed_and_an_opened_sphere():
    """A sphere's mesh has E = V + F - 2 edges, each held by two faces and run once each
    way; one face turned over breaks that, and a face taken out leaves its three edges
    held once. The edges are trimesh's own. An edge whose two faces both run it the same
    way, either way, is no consistent winding (each caught by one half of the rule)."""
    sphere = trimesh.creation.icosphere(subdivisions=3)
    faces = np.asarray(sphere.faces, dtype=np.intp)
    topology = edge_topology(faces)
    assert len(topology.edges) == len(sphere.vertices) + len(faces) - 2
    assert (topology.counts == 2).all() and topology.consistent
    expected = np.unique(np.sort(sphere.edges, axis=1), axis=0)
    assert np.array_equal(topology.edges, expected)
    turned = faces.copy()
    turned[5] = turned[5, ::-1]
    assert not edge_topology(turned).consistent
    opened = edge_topology(faces[1:])
    assert np.count_nonzero(opened.counts == 1) == 3 and opened.consistent
    # Two faces on the edge 1-2: run once each way, both from 1 to 2, both from 2 to 1.
    assert edge_topology(np.array([[0, 1, 2], [2, 1, 3]])).consistent
    assert not edge_topology(np.array([[0, 1, 2], [1, 2, 3]])).consistent
    assert not edge_topology(np.array([[0, 2, 1], [2, 1, 3]])).consistent


def test_bounds_are_each_columns_least_and_greatest():
    points = np.random.default_rng(0).normal(size=(1001, 3)) * [1.0, 10.0, 100.0]
    low, high = bounds(points)
    assert np.array_equal(low, points.min(axis=0)) and np.array_equal(high, points.max(axis=0))
