"""The check's distances: the exact nearest point on a mesh."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from kiri_inverse.core.forked import available
from kiri_inverse.forward.distance import ForkedSurface, Surface, surface_distance

needs_fork = pytest.mark.skipif(not available(), reason="needs fork and a second CPU")


def _brute_force(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Distance from each point to every triangle, the least kept: the foot of the
    perpendicular on the plane where it falls inside, else the nearest of the three edges."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    normal = np.cross(b - a, c - a)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    result = np.empty(len(points))
    for index, p in enumerate(points):
        height = ((p - a) * normal).sum(1)
        foot = p - height[:, None] * normal
        inside = np.ones(len(triangles), dtype=bool)
        for u, v in ((a, b), (b, c), (c, a)):
            inside &= (np.cross(v - u, foot - u) * normal).sum(1) >= 0
        best = np.where(inside, np.abs(height), np.inf)
        for u, v in ((a, b), (b, c), (c, a)):
            t = np.clip(((p - u) * (v - u)).sum(1) / ((v - u) ** 2).sum(1), 0.0, 1.0)
            best = np.minimum(best, np.linalg.norm(p - (u + t[:, None] * (v - u)), axis=1))
        result[index] = best.min()
    return result


def test_distance_equals_brute_force_on_an_uneven_mesh():
    rng = np.random.default_rng(3)
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=20.0)
    vertices = sphere.vertices * rng.uniform(0.8, 1.2, (len(sphere.vertices), 1))
    points = rng.normal(size=(300, 3)) * 15.0
    expected = _brute_force(points, vertices[sphere.faces])
    assert np.allclose(surface_distance(points, vertices, sphere.faces), expected, rtol=0, atol=1e-9)


def test_a_large_triangle_among_small_ones_is_found():
    """The nearest triangle is a large one whose centroid is far: the small triangles'
    centroids are all nearer the point (a search among the nearest centroids misses it)."""
    big = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 100.0, 0.0]])
    grid = trimesh.creation.box(extents=(1.0, 1.0, 1.0)).subdivide().subdivide()
    small = grid.vertices * [10.0, 10.0, 0.1] + [-6.0, 5.0, 5.0]
    vertices = np.vstack([big, small])
    faces = np.vstack([[[0, 1, 2]], grid.faces + 3])
    point = np.array([[1.0, 5.0, 0.5]])
    surface = Surface(vertices, faces)
    assert surface.distance(point)[0] == np.float64(0.5)
    assert np.allclose(surface.distance(point), _brute_force(point, vertices[faces]), atol=1e-12)


def _uneven_sphere() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(3)
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=20.0)
    return sphere.vertices * rng.uniform(0.8, 1.2, (len(sphere.vertices), 1)), sphere.faces


@needs_fork
@pytest.mark.parametrize("pieces", [2, 3])
def test_a_surface_built_in_child_processes_gives_the_brute_forces_distances(pieces):
    """Each child holds a run of the triangles: a point's distance is the nearest of the
    pieces' (one piece's alone is farther for some points), and the samples are the
    whole surface's."""
    vertices, faces = _uneven_sphere()
    points = np.random.default_rng(4).normal(size=(300, 3)) * 15.0
    expected = _brute_force(points, vertices[faces])
    forked = ForkedSurface(vertices, faces, 500, 7, pieces=pieces)
    try:
        assert np.allclose(forked.distance(points), expected, rtol=0, atol=1e-9)
        again = forked.distance(points[:10])
        assert np.allclose(again, expected[:10], rtol=0, atol=1e-9)
        assert np.array_equal(forked.samples, Surface(vertices, faces, 500, 7).samples)
        assert forked.seconds > 0.0
    finally:
        forked.close()
    first = Surface(vertices, np.array_split(faces, pieces)[0]).distance(points)
    assert (first > expected + 1e-6).any()
    assert not any(child.alive for child in forked._children)


@needs_fork
def test_a_surface_whose_child_has_died_is_built_here_with_the_same_distances():
    vertices, faces = _uneven_sphere()
    points = np.random.default_rng(5).normal(size=(50, 3)) * 15.0
    forked = ForkedSurface(vertices, faces, pieces=2)
    try:
        forked._children[1].process.kill()
        forked._children[1].process.join()
        expected = _brute_force(points, vertices[faces])
        assert np.allclose(forked.distance(points), expected, rtol=0, atol=1e-9)
    finally:
        forked.close()


@needs_fork
def test_a_designs_check_is_the_same_with_the_targets_tree_built_in_children(droplet_mesh, monkeypatch):
    import multiprocessing

    import kiri_inverse as ki
    from kiri_inverse.inverse import design as designing

    on_a_thread = ki.design(droplet_mesh)
    monkeypatch.setattr(designing, "FORK_FACES", 0)
    in_children = ki.design(droplet_mesh)
    assert in_children.distances == on_a_thread.distances
    assert list(in_children.timings) == list(on_a_thread.timings)  # the steps in the same order
    assert in_children.timings["check_target"] > 0.0
    assert not multiprocessing.active_children()  # closed with the design
