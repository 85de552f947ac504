"""The tuned design: the isometric precursor's ribbons tuned under the mechanics model."""

from __future__ import annotations

import os

import numpy as np
import pytest

from kiri_inverse.fabrication.material import material
from kiri_inverse.fabrication.ribbons import Ribbons

PET = material()


@pytest.mark.slow
def test_tuned_design_keeps_the_boundary_and_scales_the_geodesics_smoothly():
    import kiri_inverse as ki
    from kiri_inverse.core.geometry import chords, perimeter, sample_surface
    from kiri_inverse.defaults import TUNE_SAMPLES, TUNE_SEED
    from kiri_inverse.forward.distance import Surface
    from kiri_inverse.inverse.isometric import map_isometric, measure_stations
    from kiri_inverse.inverse.tuned import map_tuned, tuned_distance

    from ..conftest import ROOT

    target = ki.design(ROOT / "targets" / "droplet.stl", check=False).target
    stations = measure_stations(target)
    tuned = map_tuned(target, Ribbons(PET, 1.5, 1.5), evaluations=8, stations=stations)
    assert tuned.evaluations <= 9 and tuned.distance <= tuned.start_distance
    # The start is the isometric precursor, and its distance the one measured for it.
    surface = Surface(target.vertices, target.faces)
    points = sample_surface(surface.triangles, TUNE_SAMPLES, TUNE_SEED)
    assert tuned.start_distance == pytest.approx(
        tuned_distance(map_isometric(target), surface, points, target.length, Ribbons(PET, 1.5, 1.5)), rel=1e-9)
    # The boundary ribbon keeps its length; each ribbon is its geodesic times the factor,
    # a product of hat functions: log-linear between the five hats' centres.
    assert perimeter(tuned.boundary) == pytest.approx(perimeter(target.boundary), rel=2e-3)
    u = np.sort(np.unique(tuned.boundary[:, 0]))[1:-1]
    low, high = chords(tuned.boundary, u)
    np.testing.assert_allclose(np.sort(high - low)[-5:], np.sort(stations.lengths * tuned.factors)[-5:], rtol=1e-6)
    centres = np.linspace(stations.x.min(), stations.x.max(), 5)
    pieces = np.searchsorted(centres, stations.x, side="right")
    for piece in np.unique(pieces):
        inside = pieces == piece
        if inside.sum() > 2:
            logs = np.log(tuned.factors[inside])
            np.testing.assert_allclose(logs, np.polyval(np.polyfit(stations.x[inside], logs, 1), stations.x[inside]),
                                       atol=1e-9)
    assert tuned.eps_re == pytest.approx(np.ptp(target.boundary[:, 0]) / np.ptp(tuned.boundary[:, 0]) - 1)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["droplet", "vase"])
def test_tuned_design_is_nearer_its_target_under_the_mechanics_model_than_eq4_and_isometric(name):
    import kiri_inverse as ki

    from ..conftest import ROOT

    checks = {method: ki.design(ROOT / "targets" / f"{name}.stl", method=method, model="mechanics")
              for method in ("eq4", "isometric")}
    tuned = ki.design(ROOT / "targets" / f"{name}.stl", method="tuned")  # checked under mechanics by default
    for other in checks.values():
        assert tuned.distances.to_predicted_rms < other.distances.to_predicted_rms
        assert tuned.distances.to_target_rms < other.distances.to_target_rms
    report = tuned.report()
    assert report["method"] == "tuned" and report["check"]["model"] == "mechanics"
    assert report["tuning"]["distance_fraction"] < report["tuning"]["start_distance_fraction"]


@pytest.mark.slow
def test_two_searches_leaning_each_way_find_a_nearer_spheroid_than_one(monkeypatch):
    """The distance has more than one local minimum: from the isometric spheroid a search
    of 120 solves whose first simplex leans up ends at 2.92 % of the length, one leaning
    down at 2.40 %. The tuning keeps the nearer of its two (below 2.5 %); with the
    searches leaning up only (the mutant: one search of all 160 solves) it ends at
    2.85 %, above 2.7 %."""
    import kiri_inverse as ki
    import kiri_inverse.inverse.tuned as tuned

    from ..conftest import ROOT

    spheroid = ROOT / "targets" / "spheroid.stl"
    assert ki.design(spheroid, method="tuned").precursor.distance < 0.025
    monkeypatch.setattr(tuned, "TUNE_LEANS", (1.0,))
    assert ki.design(spheroid, method="tuned").precursor.distance > 0.027


@pytest.mark.slow
def test_a_time_limit_stops_the_tuning_with_the_best_precursor_found_so_far():
    """The search stops at the first solve past the limit; the precursor is the nearest of
    those solved (never farther than the untuned start), and the results say so."""
    import kiri_inverse as ki
    from kiri_inverse.inverse.isometric import measure_stations
    from kiri_inverse.inverse.tuned import map_tuned

    from ..conftest import ROOT

    target = ki.design(ROOT / "targets" / "droplet.stl", check=False).target
    stations = measure_stations(target)
    told = []
    stopped = map_tuned(target, Ribbons(PET, 1.5, 1.5), evaluations=40, stations=stations, time_limit=1e-6,
                        progress=lambda done, most: told.append((done, most)))
    assert stopped.stopped_early and stopped.evaluations == 1 and told == [(1, 40)]
    assert stopped.distance == stopped.start_distance  # only the start was solved
    full = map_tuned(target, Ribbons(PET, 1.5, 1.5), evaluations=8, stations=stations)
    assert not full.stopped_early and full.distance <= full.start_distance
    design = ki.design(ROOT / "targets" / "droplet.stl", method="tuned", time_limit=1e-6, check=False)
    assert design.report()["tuning"]["stopped_early"] is True
    assert "(stopped at the time limit)" in design.summary()


@pytest.mark.slow
def test_tuned_under_the_fe_model_measures_the_fe_shape_from_the_first_start_it_can_solve(monkeypatch):
    # Two starts under the fe model, its static path only (no transient bridge settles;
    # with the bridges the first converges too, 4.61 % from the target):
    # the vase's isometric precursor (weights 0), whose fe simulation then does not
    # converge, and a tuned one whose simulation does (weights from a search under the
    # mechanics model). So the search starts from the second, having
    # solved both (one that took the first would have failed, one that skipped it would
    # count 1 evaluation): its start's distance is the fe shape's of that precursor, not
    # the mechanics model's (a model not passed down to the evaluations would give that).
    pytest.importorskip("openseespy.opensees")
    import kiri_inverse as ki
    from kiri_inverse.core.geometry import sample_surface
    from kiri_inverse.defaults import TUNE_SAMPLES, TUNE_SEED
    from kiri_inverse.forward import fe_sheet
    from kiri_inverse.forward.distance import Surface
    from kiri_inverse.inverse.isometric import measure_stations
    from kiri_inverse.inverse.tuned import map_tuned, tuned_distance

    from ..conftest import ROOT

    from kiri_inverse.fabrication.rules import Rules

    target = ki.design(ROOT / "targets" / "vase.stl", check=False).target
    stations = measure_stations(target)
    min_cut = Rules().min_cut  # the design's own cut pattern (with min_cut 0 the fe run stops short)
    ribbons = Ribbons(PET, 1.5, 1.5)
    converging = np.array([-0.018, 0.0872, 0.0451, 0.0142, -0.0816])
    monkeypatch.setattr(fe_sheet._SheetModel, "bridge", lambda model, travel: False)
    tuned = map_tuned(target, ribbons, min_cut, evaluations=2, stations=stations, model="fe",
                      start=[np.zeros(5), converging])
    assert tuned.model == "fe" and tuned.evaluations == 2 and tuned.distance <= tuned.start_distance
    surface = Surface(target.vertices, target.faces)
    points = sample_surface(surface.triangles, TUNE_SAMPLES, TUNE_SEED)
    chosen = map_tuned(target, ribbons, min_cut, evaluations=1, stations=stations, start=converging)
    fe = tuned_distance(chosen, surface, points, target.length, ribbons, min_cut, model="fe")
    assert tuned.start_distance == pytest.approx(fe, rel=1e-9)
    assert abs(fe - chosen.distance) > 1e-3


def _droplet_tuning(monkeypatch, leans):  # noqa: ANN001, ANN202 - run(parallel, **options) -> Tuned
    import kiri_inverse as ki
    import kiri_inverse.inverse.tuned as tuned
    from kiri_inverse.inverse.isometric import measure_stations

    from ..conftest import ROOT

    monkeypatch.setattr(tuned, "TUNE_LEANS", leans)
    target = ki.design(ROOT / "targets" / "droplet.stl", check=False).target
    stations = measure_stations(target)
    return lambda parallel, **options: tuned.map_tuned(target, Ribbons(PET, 1.5, 1.5), evaluations=21,
                                                       stations=stations, parallel=parallel, **options)


@pytest.mark.slow
@pytest.mark.parametrize("leans", [(1.0, -1.0), (1.0, -1.0, 0.5)])
def test_the_searches_after_the_first_made_in_child_processes_end_where_they_end_made_in_turn(leans, monkeypatch):
    """Each search after the first runs in a child process of its own, alongside the first,
    without its budget (the solves the searches before it leave): Nelder-Mead's calls do
    not depend on it, only where they stop, so each is cut where its budget would have
    stopped it. The tuning comes out as made one search after the other: the same
    searches' ends, the same evaluations, told in full. (A budget cut one call late, or
    one early, moves a search's end or the count; children each given an even share
    instead move both.)"""
    import kiri_inverse.core.forked as forked
    import kiri_inverse.inverse.tuned as tuned

    if not forked.available():
        pytest.skip("no second CPU to fork onto")
    started = []

    class Counted(forked.Forked):
        def __init__(self, work) -> None:  # noqa: ANN001
            started.append(work)
            super().__init__(work)

    monkeypatch.setattr(tuned, "Forked", Counted)
    run = _droplet_tuning(monkeypatch, leans)
    in_turn = run(False)
    assert not started
    told = []
    alongside = run(True, progress=lambda done, most: told.append((done, most)))
    assert len(started) == len(leans) - 1
    assert alongside.evaluations == in_turn.evaluations
    assert [end for end, _ in alongside.searches] == pytest.approx([end for end, _ in in_turn.searches], rel=1e-12)
    for (_, here), (_, there) in zip(alongside.searches, in_turn.searches, strict=True):
        np.testing.assert_allclose(here, there, atol=1e-12)
    np.testing.assert_allclose(alongside.weights, in_turn.weights, atol=1e-12)
    assert told[-1] == (in_turn.evaluations, 21) and told == sorted(told)


@pytest.mark.slow
@pytest.mark.parametrize("fails", ["dies", "cannot fork"])
def test_a_child_that_ends_without_its_answer_leaves_its_search_to_this_process(fails, monkeypatch):
    """A child process that dies (here at once), or one that cannot be made, is no lost
    search: this process makes it."""
    import kiri_inverse.core.forked as forked
    import kiri_inverse.inverse.tuned as tuned

    if not forked.available():
        pytest.skip("no second CPU to fork onto")

    class Dying(forked.Forked):
        def __init__(self, work) -> None:  # noqa: ANN001, ARG002
            if fails == "cannot fork":
                raise BlockingIOError(11, "Resource temporarily unavailable")
            super().__init__(lambda pipe: os._exit(3))  # noqa: ARG005

    run = _droplet_tuning(monkeypatch, (1.0, -1.0))
    in_turn = run(False)
    monkeypatch.setattr(tuned, "Forked", Dying)
    alone = run(True)
    assert alone.evaluations == in_turn.evaluations
    np.testing.assert_allclose(alone.weights, in_turn.weights, atol=1e-12)
    assert [end for end, _ in alone.searches] == pytest.approx([end for end, _ in in_turn.searches], rel=1e-12)
