"""The isometric design: every station's geodesic, the boundary's length kept."""

from __future__ import annotations

import numpy as np
import pytest


def test_isometric_design_keeps_the_boundary_and_ribbon_lengths():
    import kiri_inverse as ki
    from kiri_inverse.core.geometry import perimeter, polyline_length
    from kiri_inverse.inverse.curves import geodesics
    from kiri_inverse.inverse.isometric import map_isometric

    from ..conftest import ROOT

    design = ki.design(ROOT / "targets" / "droplet.stl", method="isometric", check=False)
    target = design.target
    precursor = map_isometric(target, stations=60)
    # The boundary ribbon keeps its length (locally, so in total too).
    assert perimeter(precursor.boundary) == pytest.approx(perimeter(target.boundary), rel=2e-3)
    # Each ribbon's flat length is its station's geodesic.
    x0, x1 = target.boundary[:, 0].min(), target.boundary[:, 0].max()
    xs = np.linspace(x0, x1, 62)[1:-1]
    lengths = [polyline_length(p) for p in geodesics(target, xs)]
    u = np.sort(np.unique(precursor.boundary[:, 0]))[1:-1]
    from kiri_inverse.core.geometry import chords

    low, high = chords(precursor.boundary, u)
    np.testing.assert_allclose(np.sort(high - low)[-5:], np.sort(lengths)[-5:], rtol=1e-6)
    assert precursor.eps_re == pytest.approx(np.ptp(target.boundary[:, 0]) / np.ptp(precursor.boundary[:, 0]) - 1)
    assert design.report()["method"] == "isometric"


def test_isometric_half_widths_keep_the_boundary_length_where_geodesics_change_too_fast():
    from scipy.optimize import lsq_linear

    from kiri_inverse.inverse.isometric import _half_width_steps

    ds = np.array([1.2, 1.0, 1.0, 1.0, 1.5])
    feasible = np.array([1.0, 1.5, 2.0, 1.2])
    np.testing.assert_allclose(_half_width_steps(feasible, ds), np.diff(np.r_[0.0, feasible, 0.0]))
    wanted = np.array([1.0, 5.0, 5.5, 1.0])  # 1 -> 5 over an arc of 1: too fast
    steps = _half_width_steps(wanted, ds)
    assert np.all(np.abs(steps) <= ds + 1e-12) and abs(steps.sum()) < 1e-9
    # The least-squares optimum, found again by another solver (the ends' condition as a
    # heavily weighted row).
    below = np.tril(np.ones((4, 5)))
    other = lsq_linear(np.vstack([below, 1e6 * np.ones(5)]), np.r_[wanted, 0.0], bounds=(-ds, ds), tol=1e-14).x
    np.testing.assert_allclose(below @ steps, below @ other, atol=1e-9)


def test_isometric_half_widths_from_a_start_stationary_but_for_the_ends_condition():
    """Half-widths of a sine bow (to 1 um) across 40 stations, the last one 3 mm where the
    arc to the end is 1 mm: only the last step is clipped, so the start is the optimum
    but for the steps' sum (its gradient 1e-14, rounding), and the answer is the bow with
    its last half-width 1 mm. Catches a convergence test scaled by that gradient (it
    never converges: the tuning then took a precursor of the spheroid for no sheet)."""
    from kiri_inverse.inverse.isometric import _half_width_steps

    wanted = np.round(10.0 * np.sin(np.linspace(0.0, np.pi, 42)[1:-1]), 3)
    wanted[-1] = 3.0
    ds = np.full(41, 2.0)
    ds[-1] = 1.0
    np.testing.assert_allclose(_half_width_steps(wanted, ds), np.diff(np.r_[0.0, wanted[:-1], 1.0, 0.0]), atol=1e-9)


def test_a_precursor_whose_half_width_falls_faster_than_its_arc_ends_straight_across_x():
    """Half-widths of 20-28 mm over 30 stations 1.5 mm of boundary apart: the last ones
    fall to 0 faster than the arc, so the boundary runs straight down at the right end,
    each of those steps held at its arc. The end's points lie at one x exactly, so that
    the meshes see a straight end (:func:`kiri_inverse.forward.affine.close_ends`, within
    1e-9 of the span). Catches steps left within rounding of their arcs: ``sqrt(ds^2 -
    dh^2)`` of a 1e-16 difference put the end 1e-7 mm out of true, and the tuned droplet's
    search, seeing a straight end at one precursor and not at a neighbour, ended elsewhere
    on a change of rounding."""
    from kiri_inverse.inverse.isometric import Stations, precursor_from_lengths

    x = np.linspace(-40.0, 40.0, 30)
    half = 20.0 + 8.0 * np.sin(np.linspace(0.0, 2.5, 30))
    stations = Stations(x=x, lengths=2.0 * half, chords=1.8 * half, arcs=np.full(31, 1.5), span=80.0)
    loop = precursor_from_lengths(stations, stations.lengths).boundary
    end = np.isclose(loop[:, 0], loop[:, 0].max(), rtol=0.0, atol=1e-4)
    assert end.sum() >= 20  # the right end: a straight run of at least 10 steps each way
    assert np.ptp(loop[end, 0]) == 0.0
    assert np.ptp(loop[end, 1]) > 30.0
