"""The mechanics forward model: its minimization, and the paper's qualitative results."""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.optimize import approx_fprime

from kiri_inverse.errors import InfeasibleError
from kiri_inverse.fabrication.material import material
from kiri_inverse.fabrication.pattern import make_pattern
from kiri_inverse.fabrication.ribbons import Ribbons
from kiri_inverse.forward.affine import forward
from kiri_inverse.forward.design import forward_design
from kiri_inverse.forward.mechanics import (
    _chain,
    _ribbon_energy,
    critical_strain,
    energy_hessian,
    energy_terms,
    force_curve,
    lateral_stiffness,
    solve,
)
from kiri_inverse.forward.primitives import biconcave, paper_biconcave, precursor_outline

PET = material()
STIFF = (3500 * 0.127 * 1.5**3 / 12, 3500 * 1.5 * 0.127**3 / 12)  # EI_b, EI_r (N mm^2)
LATERAL = lateral_stiffness(PET, 1.5)  # pi sqrt(E I_z G J) of the boundary ribbon


@pytest.fixture(scope="module")
def circle():
    return make_pattern(precursor_outline("circle:60"), 1.5, 1.5)


def centred_chain(pattern, segments=80):
    centre = 0.5 * (pattern.boundary.min(axis=0) + pattern.boundary.max(axis=0))
    return _chain(pattern.boundary - centre, pattern.stations - centre[0], segments)


def test_gradient_matches_finite_differences(circle):
    chain = centred_chain(circle)
    rng = np.random.default_rng(1)
    phi = 0.9 * chain.phi0 + 0.02 * rng.normal(size=len(chain.phi0))
    for lateral in (np.inf, LATERAL):  # elastic at any moment; capped (some joints past it here)
        analytic = energy_terms(phi, chain, *STIFF, lateral)[1]
        numeric = approx_fprime(phi, lambda p, lateral=lateral: energy_terms(p, chain, *STIFF, lateral)[0], 1e-7)
        assert np.abs(numeric - analytic).max() < 1e-5 * np.abs(analytic).max()
    turn = np.abs(np.diff(phi) - np.diff(chain.phi0))
    assert np.any(STIFF[0] * turn / chain.joints[1:-1] > LATERAL / chain.unbraced[1:-1])


def test_hessian_matches_finite_differences_of_the_gradient(circle):
    # Catches a wrong factor of the end joints (they turn by twice their segment's change)
    # or a wrong sign of the chords' curvature term; not the ribbons' d^2U/dc^2 or J' D J,
    # a 1e-5 part of the largest entry here (the next test checks them alone).
    chain = centred_chain(circle)
    rng = np.random.default_rng(2)
    phi = 0.9 * chain.phi0 + 0.02 * rng.normal(size=len(chain.phi0))
    for lateral in (np.inf, LATERAL):
        analytic = energy_hessian(phi, chain, *STIFF, lateral)
        h = 1e-6
        numeric = np.column_stack([(energy_terms(phi + h * e, chain, *STIFF, lateral)[1]
                                    - energy_terms(phi - h * e, chain, *STIFF, lateral)[1]) / (2 * h)
                                   for e in np.eye(len(phi))])
        assert np.abs(numeric - analytic).max() < 1e-5 * np.abs(analytic).max()


def test_the_ribbons_term_of_the_hessian_is_their_j_d_j(circle):
    """The ribbons' term is a 1e-5 part of the whole Hessian's largest entry (the joints'),
    below what the test above resolves; checked alone: ``_Chain.held_stiffness`` against
    its definition, the product ``J' D J`` with ``J = holds * run``, and the Hessian
    without the boundary's stiffness against differences of the gradient. Catches a
    ribbon's weight in its own segment taken squared off the diagonal (or not squared
    on it), or a ribbon counted as holding its own segment wholly."""
    chain = centred_chain(circle)
    rng = np.random.default_rng(4)
    stiffness, run = rng.uniform(0.1, 1.0, len(chain.lengths)), rng.uniform(0.2, 1.0, len(chain.steps))
    jacobian = chain.holds * run
    expected = jacobian.T @ (stiffness[:, None] * jacobian)
    upper = chain.held_stiffness(stiffness, run)
    assert upper.flags.f_contiguous and not np.tril(upper, -1).any()
    assert np.abs(upper - np.triu(expected)).max() < 1e-12 * np.abs(expected).max()
    phi = 0.9 * chain.phi0 + 0.02 * rng.normal(size=len(chain.phi0))
    ribbons_only = (1e-9 * STIFF[0], STIFF[1])  # the joints all but gone
    analytic = energy_hessian(phi, chain, *ribbons_only)
    h = 1e-6
    numeric = np.column_stack([(energy_terms(phi + h * e, chain, *ribbons_only)[1]
                                - energy_terms(phi - h * e, chain, *ribbons_only)[1]) / (2 * h)
                               for e in np.eye(len(phi))])
    assert np.abs(numeric - analytic).max() < 1e-5 * np.abs(analytic).max()


def test_the_newton_steps_hessian_is_the_lagrangians_at_the_points_own_state(circle):
    # Catches a Hessian made from another point's state than the one it is asked at (each
    # point carries the chain's state for it), or the constraints' curvature with the
    # segments' runs and rises swapped.
    from kiri_inverse.forward.mechanics import _Energy

    chain = centred_chain(circle)
    problem = _Energy(chain, *STIFF, LATERAL, target=1.2 * float(np.ptp(chain.flat[:, 0])))
    rng = np.random.default_rng(3)
    phi = 0.9 * chain.phi0 + 0.02 * rng.normal(size=len(chain.phi0))
    point = problem.at(phi)
    y, z = rng.normal(size=2), rng.uniform(0.0, 1.0, len(point.inequalities))

    def lagrangian_gradient(p):
        at = problem.at(p)
        return at.gradient - at.equality_jacobian.T @ y - at.inequality_jacobian.T @ z

    h = 1e-6
    numeric = np.column_stack([(lagrangian_gradient(phi + h * e) - lagrangian_gradient(phi - h * e)) / (2 * h)
                               for e in np.eye(len(phi))])
    analytic = problem.hessian(phi, point, y, z)  # its upper triangle (zeros below), in Fortran's order
    assert analytic.flags.f_contiguous
    assert np.abs(np.triu(numeric) - analytic).max() < 1e-5 * np.abs(analytic).max()
    assert not np.allclose(problem.hessian(phi, problem.at(chain.phi0), y, z), analytic, rtol=1e-3)


@pytest.mark.parametrize(("outline", "eps", "width"), [
    ("circle:60", 0.3, 1.5),
    ("rectangle:60x60", 0.5, 1.5),
    ("biconcave:40x48.33:21.04", 1.0, 0.75),  # the paper-like sheet, 7 ribbons taut
])
def test_newton_from_nearby_strains_reaches_the_minimum_slsqp_finds(outline, eps, width):
    # Newton's method from the solutions at nearby strains (a strain path, warm) against
    # SLSQP from the affine start, an independent minimizer: the same minimum. Newton must
    # have found it itself (a wrong Lagrangian Hessian does not converge within its
    # iterations, and SLSQP would take over).
    pattern = make_pattern(precursor_outline(outline), width, width)
    ribbons = Ribbons(PET, width, width)
    reference = solve(pattern.boundary, pattern.stations, eps, ribbons, solver="slsqp")
    assert reference.minimizer == "slsqp"
    for near in (eps - 0.01, eps - 0.05, eps + 0.02):
        start = solve(pattern.boundary, pattern.stations, near, ribbons).phi
        found = solve(pattern.boundary, pattern.stations, eps, ribbons, start=start)
        assert found.minimizer == "newton"
        assert found.energy == pytest.approx(reference.energy, rel=1e-6)
        assert np.abs(found.boundary - reference.boundary).max() < 1e-4
        assert found.predicted.force == pytest.approx(reference.predicted.force, rel=1e-5)
        assert found.taut == reference.taut


@pytest.mark.parametrize(("outline", "eps", "width", "unguarded"), [
    ("circle:60", 0.05, 1.5, "newton"),
    ("circle:60", 0.3, 1.5, "slsqp"),
    ("rectangle:60x60", 0.5, 1.5, "slsqp"),
    ("biconcave:40x48.33:21.04", 1.0, 0.75, "slsqp"),
])
def test_newton_from_the_affine_start_reaches_the_minimum_slsqp_finds(outline, eps, width, unguarded, monkeypatch):
    # Cold, Newton's method finds the minimum SLSQP finds from the same start, itself. Its
    # steps guarded at the capped joints' bends are what let it: unguarded it crawls on
    # three of these (measured: 68-174 iterations, past its 60) and SLSQP takes over.
    import kiri_inverse.forward.mechanics as mechanics

    pattern = make_pattern(precursor_outline(outline), width, width)
    ribbons = Ribbons(PET, width, width)
    reference = solve(pattern.boundary, pattern.stations, eps, ribbons, solver="slsqp")
    found = solve(pattern.boundary, pattern.stations, eps, ribbons)
    assert found.minimizer == "newton"
    assert found.energy == pytest.approx(reference.energy, rel=1e-6)
    assert np.abs(found.boundary - reference.boundary).max() < 1e-4
    assert found.predicted.force == pytest.approx(reference.predicted.force, rel=1e-5)
    assert found.taut == reference.taut
    monkeypatch.delattr(mechanics._Energy, "guards")
    assert solve(pattern.boundary, pattern.stations, eps, ribbons).minimizer == unguarded


def test_boundary_energy_is_the_rods_and_capped_at_the_lateral_torsional_moment():
    from kiri_inverse.forward.mechanics import _joint_energy

    # A joint of a rod of stiffness EI turned by a over a step l stores EI a^2 / (2 l).
    energy, moment = _joint_energy(np.array([0.01, -0.01]), 125.0, 0.5, np.full(2, np.inf))
    np.testing.assert_allclose(energy, 125.0 * 1e-4 / 1.0)
    np.testing.assert_allclose(moment, [2.5, -2.5])
    # Capped at M: elastic while small against it, then held at M (energy M per radian).
    energy, moment = _joint_energy(np.array([1e-5, 0.5, 0.51]), 125.0, 0.5, np.full(3, 1.0))
    np.testing.assert_allclose(moment, [2.5e-3, 1.0, 1.0], rtol=1e-5)
    assert energy[0] == pytest.approx(125.0 * 1e-10 / 1.0, rel=1e-6)
    assert energy[2] - energy[1] == pytest.approx(0.01, rel=1e-6)
    # Lateral-torsional buckling of a strip (Timoshenko): pi / L sqrt(E b t^3 / 12 * G b t^3 / 3 (1 - 0.63 t / b)).
    e, g, b, t = 3500.0, 3500.0 / 2.76, 1.5, 0.127
    assert LATERAL == pytest.approx(np.pi * np.sqrt(e * b * t**3 / 12 * g * b * t**3 / 3 * (1 - 0.63 * t / b)))
    # Unbraced lengths: between neighbouring ribbons, and from each end to its first ribbon.
    chain = centred_chain(make_pattern(precursor_outline("rectangle:60x60"), 1.5, 1.5), segments=160)
    assert chain.unbraced[0] == pytest.approx(30.0 + (chain.stations.min() + 30.0), abs=1.0)  # up the end edge, to the first ribbon
    assert chain.unbraced[80] == pytest.approx(60.0 / len(chain.stations), rel=0.2)  # mid-top: the pitch


def test_ribbon_energy_derivative_is_the_end_force():
    length = np.full(5, 40.0)
    chord = np.linspace(10.0, 39.0, 5)
    energy, derivative = _ribbon_energy(chord, length, 1.0)
    h = 1e-5
    numeric = (_ribbon_energy(chord + h, length, 1.0)[0] - _ribbon_energy(chord - h, length, 1.0)[0]) / (2 * h)
    np.testing.assert_allclose(derivative, numeric, rtol=1e-4)
    assert np.all(energy > 0) and np.all(np.diff(energy) < 0)  # more buckled, more energy
    # At the onset of buckling the end force is Euler's, pi^2 EI / L^2.
    assert -_ribbon_energy(np.array([40.0 - 1e-9]), np.array([40.0]), 1.0)[1][0] == pytest.approx(np.pi**2 / 1600, rel=1e-3)


def test_solution_satisfies_the_constraints_and_does_not_depend_on_the_start(circle):
    first = solve(circle.boundary, circle.stations, 0.3, Ribbons(PET, 1.5, 1.5), segments=80)
    assert first.constraint_error < 1e-8
    # Ends 1.3 times apart; every segment kept its flat length (the chain's step) by construction.
    assert np.ptp(first.boundary[:, 0]) == pytest.approx(1.3 * 60, abs=1e-8)
    chain = centred_chain(circle)
    other = solve(circle.boundary, circle.stations, 0.3, Ribbons(PET, 1.5, 1.5), segments=80,
                  start=0.5 * chain.phi0 + 0.3 * np.sin(np.linspace(0, np.pi, 80)))
    assert other.energy == pytest.approx(first.energy, rel=1e-6)
    np.testing.assert_allclose(other.boundary, first.boundary, atol=1e-3)
    # The chords never exceed the ribbons' flat lengths.
    chord = np.linalg.norm(first.predicted.ribbons[:, -1, :2] - first.predicted.ribbons[:, 0, :2], axis=1)
    assert np.all(chord <= first.predicted.lengths + 1e-8)


@pytest.mark.parametrize(("outline", "eps", "width"), [
    ("rectangle:60x60", 0.1, 1.5),  # 7 ribbons still taut
    ("biconcave:40x60:22", 0.15, 0.75),  # 19 taut (at 80 segments)
])
def test_barely_buckled_sheets_do_not_depend_on_the_start(outline, eps, width):
    pattern = make_pattern(precursor_outline(outline), width, width)
    first = solve(pattern.boundary, pattern.stations, eps, Ribbons(PET, width, width), segments=80)
    rng = np.random.default_rng(5)
    for _ in range(2):  # smooth perturbations of up to 0.1 rad of every direction
        smooth = np.convolve(rng.normal(size=100), np.ones(21), mode="valid")[:80]
        other = solve(pattern.boundary, pattern.stations, eps, Ribbons(PET, width, width), segments=80,
                      start=first.phi + 0.1 * smooth / np.abs(smooth).max())
        assert other.energy == pytest.approx(first.energy, rel=1e-5)
        np.testing.assert_allclose(other.boundary, first.boundary, atol=1e-3)
        assert other.taut == first.taut


@pytest.mark.slow
def test_a_start_that_settles_with_a_joint_turned_past_pi_is_not_kept(circle):
    # From this far start SLSQP converges with one joint turned by 4.76 rad (18 times the
    # energy): its segments would have passed through each other; the affine start's
    # solution is kept instead.
    first = solve(circle.boundary, circle.stations, 0.05, Ribbons(PET, 1.5, 1.5), segments=120)
    far = 0.6 * first.phi + 0.2 * np.sin(np.linspace(0, np.pi, 120))
    other = solve(circle.boundary, circle.stations, 0.05, Ribbons(PET, 1.5, 1.5), segments=120, start=far)
    assert other.energy == pytest.approx(first.energy, rel=1e-6)
    assert np.abs(np.diff(other.phi)).max() < 0.1


def test_circle_turns_into_an_oval_along_x_unlike_the_affine_ellipse(circle):
    solution = solve(circle.boundary, circle.stations, 0.3, Ribbons(PET, 1.5, 1.5), segments=80)
    width, height = np.ptp(solution.boundary, axis=0)
    assert width == pytest.approx(78.0) and height < 60.0 and width / height > 1.5
    affine = forward(circle.boundary, circle.stations, 0.3)
    assert height - 60 * affine.r > 5.0  # not the affine ellipse: fuller across (46 mm against 38.7)
    # Nor any ellipse: the ring turns at the tabs, where no ribbon braces it.
    radius = np.hypot(solution.boundary[:, 0] / (width / 2), solution.boundary[:, 1] / (height / 2))
    assert radius.min() < 0.9


def test_force_grows_with_strain_for_the_circle(circle):
    curve = force_curve(circle.boundary, circle.stations, np.linspace(0.05, 0.3, 6), Ribbons(PET, 1.5, 1.5), segments=80)
    assert np.all(curve.force > 0) and np.all(np.diff(curve.force) > 0)
    assert np.all(np.diff(curve.energy) > 0)


@pytest.mark.parametrize(("outline", "eps", "width"), [
    ("circle:60", 0.3, 1.5),
    ("rectangle:60x60", 0.1, 1.5),  # with taut ribbons, whose constraints hold
    ("biconcave:40x60:22", 1.5, 0.75),
])
@pytest.mark.slow
def test_reaction_force_is_the_energys_derivative_by_the_clamps_separation(outline, eps, width):
    pattern = make_pattern(precursor_outline(outline), width, width)
    span = np.ptp(pattern.boundary[:, 0])
    solution = solve(pattern.boundary, pattern.stations, eps, Ribbons(PET, width, width), segments=80)
    h = 2e-3
    below, above = (solve(pattern.boundary, pattern.stations, e, Ribbons(PET, width, width), segments=80, start=solution.phi)
                    for e in (eps - h, eps + h))
    assert solution.predicted.force == pytest.approx((above.energy - below.energy) / (2 * h * span), rel=5e-4)


def test_forward_command_runs_the_mechanics_model():
    result = forward_design("circle:60", 0.3, model="mechanics")
    assert result.model == "mechanics" and result.report()["model"] == "mechanics"
    # The pull the clamps need, reported (its value is checked against the energy's
    # derivative by the clamps' separation in test_reaction_force_is_the_energys_derivative...).
    assert result.report()["force_n"] == result.predicted.force > 0 and "N between the clamps" in result.summary()
    assert forward_design("circle:60", 0.3).report()["force_n"] is None
    assert result.curvature.centre_gaussian > 0
    assert result.curvature.gauss_bonnet == pytest.approx(2 * np.pi, rel=0.01)  # mesh integrity only
    k = result.report()["ribbon_k"]
    assert len(set(np.round(k, 6))) > len(k) // 2  # each ribbon its own k


@pytest.mark.slow
def test_the_check_can_run_the_mechanics_model(tmp_path):
    import kiri_inverse as ki

    from ..conftest import ROOT

    result = ki.design(ROOT / "targets" / "spheroid.stl", model="mechanics")
    assert result.report()["check"]["model"] == "mechanics"
    assert result.distances.to_predicted_rms < 0.05 * result.distances.length
    # The pull the clamps need, the same from the sheet's DXF read back by the forward command.
    assert result.pull > 0 and result.report()["check"]["pull_n"] == result.pull and "pulled with" in result.summary()
    dxf = tmp_path / "spheroid.dxf"
    result.write_dxf(dxf)
    assert forward_design(str(dxf), result.eps_re, model="mechanics").predicted.force == pytest.approx(result.pull, rel=0.01)
    assert ki.design(ROOT / "targets" / "spheroid.stl", check=True).pull is None  # affine: no energy
    # A model for a check that does not run is refused, not ignored.
    from kiri_inverse.errors import OptionError

    with pytest.raises(OptionError, match="model needs the forward check"):
        ki.design(ROOT / "targets" / "spheroid.stl", model="mechanics", check=False)


def test_ribbon_strain_follows_the_mechanics_model_of_the_check():
    from scipy.special import ellipk

    import kiri_inverse as ki
    from kiri_inverse.core.geometry import widths

    from ..conftest import ROOT

    result = ki.design(ROOT / "targets" / "droplet.stl", model="mechanics")
    shape = result.predicted
    # Each ribbon's own k under the model: t/2 times its peak curvature 4 k K(k^2) / L.
    strains = 0.5 * PET.thickness * 4.0 * shape.moduli * ellipk(shape.moduli**2) / shape.lengths
    worst = int(np.argmax(strains))
    assert result.strain.worst == pytest.approx(strains[worst], rel=1e-12)
    assert result.strain.worst_length == pytest.approx(shape.lengths[worst], rel=1e-12)
    dxf_stations = result.pattern.stations + result.sheet.offset[0]
    assert np.min(np.abs(dxf_stations - result.strain.worst_station)) < 1e-9
    # The design's own estimate (G's k for every ribbon, its worst in the shortest) differs.
    affine = ki.design(ROOT / "targets" / "droplet.stl", check=False).strain
    assert affine.worst_length == pytest.approx(widths(result.pattern.boundary, result.pattern.stations).min())
    assert abs(affine.worst - result.strain.worst) > 1e-3


def test_the_chain_starts_on_the_axis_at_straight_end_edges():
    # A square's and a biconcave sheet's end edges are straight and upright: the chain must
    # start at their middles, on the axis, where the tabs pull (not at a corner).
    for spec in ("rectangle:60x60", "biconcave:40x100:60"):
        chain = centred_chain(make_pattern(precursor_outline(spec), 1.5, 1.5), segments=160)
        nodes = chain.nodes(chain.phi0)
        assert nodes[0] == pytest.approx([0.0, 0.0]) and nodes[-1, 1] == pytest.approx(0.0, abs=1e-9)
        assert nodes[-1, 0] == pytest.approx(np.ptp(precursor_outline(spec)[:, 0]), rel=3e-3)  # corners cut
        assert np.degrees(chain.phi0[0]) == pytest.approx(90.0) and nodes[1:-1, 1].min() > 0


@pytest.mark.slow
def test_the_upper_half_never_passes_through_its_mirror_image():
    pattern = make_pattern(precursor_outline("biconcave:40x100:60"), 0.75, 0.75)
    for eps in (0.3, 1.4):
        solution = solve(pattern.boundary, pattern.stations, eps, Ribbons(PET, 0.75, 0.75))
        upper = solution.boundary[: len(solution.boundary) // 2 + 1]
        assert upper[:, 1].min() > -1e-8 and solution.constraint_error < 1e-8
        assert np.ptp(solution.boundary[:, 0]) == pytest.approx((1 + eps) * 40.0, abs=1e-8)


def top_and_end_edges(pattern, solution):
    """The deformed upper half's top edge (between the outer ribbons) and its left end edge
    (from the tab to the corner, where the flat chain turns most)."""
    chain = centred_chain(pattern, segments=len(solution.phi))
    upper = solution.boundary[: len(solution.phi) + 1]
    corner = int(np.argmax(np.abs(np.diff(chain.phi0)[: len(solution.phi) // 2]))) + 1
    return upper[chain.node.min(): chain.node.max() + 2], upper[: corner + 1]


def off_chord(points):
    chord = points[-1] - points[0]
    return np.abs(chord[0] * (points[:, 1] - points[0, 1]) - chord[1] * (points[:, 0] - points[0, 0])).max() / np.hypot(*chord)


def test_square_folds_its_end_edges_and_keeps_its_top_edge_nearly_straight():
    pattern = make_pattern(precursor_outline("rectangle:60x60"), 1.5, 1.5)
    solution = solve(pattern.boundary, pattern.stations, 0.65, Ribbons(PET, 1.5, 1.5))
    top, end = top_and_end_edges(pattern, solution)
    # Each half of an end edge turns as a whole about the tab and the corner (the strip
    # twists there, past its lateral-torsional moment): a straight link, at the angle
    # that lets a straight top edge of 60 mm span 1.65 x 60: cos = (99 - 60) / 60.
    assert off_chord(end) < 0.05
    angle = np.arctan2(end[-1, 1] - end[0, 1], end[-1, 0] - end[0, 0])
    assert np.cos(angle) == pytest.approx(0.65, abs=0.02)
    # The top edge bows outwards only by the ribbons' push against its in-plane stiffness:
    # 1.6 mm over the 55 mm between the outer ribbons (the elastic ring: 5.5 mm, inwards).
    assert off_chord(top) < 0.03 * np.ptp(top[:, 0])
    k = solution.predicted.moduli
    assert np.ptp(k) < 0.15 * np.mean(k)


@pytest.mark.slow
def test_square_turns_cylindrical_as_its_boundary_ribbon_stiffens():
    # K at C comes from the top edges' outward bow under the ribbons' push: not 0 with the
    # paper's 1.5 mm boundary ribbon, and towards 0 as the ribbon widens (EI_b ~ b^3).
    from kiri_inverse.forward.curvature import analyse

    normalized = []
    for width in (1.5, 3.0):
        pattern = make_pattern(precursor_outline("rectangle:60x60"), 1.5, width)
        shape = solve(pattern.boundary, pattern.stations, 0.65, Ribbons(PET, 1.5, width)).predicted
        middle = len(shape.backbone) // 2
        normalized.append(analyse(shape.vertices, shape.faces, shape.backbone[middle],
                                  0.5 * np.ptp(shape.vertices[:, 0])).normalized_centre_gaussian)
    # Not a golden value: with the paper's 1.5 mm boundary a clear saddle (the circle's K a^2
    # is +0.73 for scale); twice as wide, nearly the paper's cylinder (the bow ~ 1 / b^3).
    assert normalized[0] < -0.15
    assert -0.04 < normalized[1] < 0.0


@pytest.mark.slow
def test_biconcave_sheet_buckles_from_its_end_ribbons_inwards():
    pattern = make_pattern(precursor_outline("biconcave:40x100:60"), 0.75, 0.75)
    half = len(pattern.stations) // 2
    at_half = solve(pattern.boundary, pattern.stations, 0.5, Ribbons(PET, 0.75, 0.75)).predicted.moduli
    # End ribbons buckled, the buckling fading towards the centre, whose ribbons are taut.
    assert at_half[0] > 0.1 and at_half[half] < 1e-3
    assert np.all(np.diff(at_half[: half + 1]) < 1e-9)
    # By 0.8 the sequence has reached the centre; the end ribbons stay the most buckled.
    later = solve(pattern.boundary, pattern.stations, 0.8, Ribbons(PET, 0.75, 0.75)).predicted.moduli
    assert later[half] > 0.1 and later[0] > later[half]


@pytest.mark.slow
def test_the_papers_biconcave_sample_turns_its_edges_straight_at_the_papers_critical_strain():
    # The sample from the paper's own figures (40 x 48.33 mm, arcs of 21.04 mm dipping
    # 14.5 mm), ribbons and boundary 0.75 mm: the concave edges straighten while the centre
    # ribbons stay taut, then every ribbon buckles. The paper's FEM and experiment: ~1.42;
    # this model 1.415 with 80 segments, 1.420 at the default 160, 1.422 at 240 and 320
    # (scripts/critical_strain.py). The figure is geometric (twice as wide a boundary
    # ribbon, or ribbons, move it by less than 0.015): it catches a boundary that does not
    # keep its length locally (the affine model's turns straight only at the strain
    # limit, 1.528), not a wrong stiffness.
    pattern = make_pattern(biconcave(*paper_biconcave()), 0.75, 0.75)
    found = critical_strain(pattern.boundary, pattern.stations, (1.3, 1.5), Ribbons(PET, 0.75, 0.75), segments=80,
                            tolerance=1e-3)
    assert found == pytest.approx(1.42, abs=0.02)
    from ..conftest import ROOT

    shipped = re.search(r"\| 80 \| ([0-9.]+) \|", (ROOT / "outputs" / "critical-strain.md").read_text())
    assert float(shipped[1]) == pytest.approx(found, abs=1.5e-3)  # the docs' table: today's figure (to the bisection's 1e-3)
    half = len(pattern.stations) // 2
    below = solve(pattern.boundary, pattern.stations, found - 0.05, Ribbons(PET, 0.75, 0.75), segments=80)
    above = solve(pattern.boundary, pattern.stations, found + 0.05, Ribbons(PET, 0.75, 0.75), segments=80)
    assert below.sag < 0.0 <= above.sag
    k = below.predicted.moduli
    assert k[half] < 1e-3 and k[0] > 0.5 and np.all(np.diff(k[: half + 1]) < 1e-9)  # ends in, centre taut
    assert above.taut == 0  # the centre ribbon is the last to buckle, just past the critical strain
    with pytest.raises(InfeasibleError):
        critical_strain(pattern.boundary, pattern.stations, (0.5, 0.8), Ribbons(PET, 0.75, 0.75), segments=80)


@pytest.mark.slow
def test_the_benchmarks_mechanics_table_has_a_row_a_case_and_fewer_ribbons_as_they_widen(monkeypatch):
    # A sanity check of benchmarks/run.py's table, not of the model: one row for the
    # biconcave sheet, six for the circle's ribbon widths, whose ribbon count falls as they widen.
    from ..conftest import load_script

    lines = load_script("benchmarks/run.py", monkeypatch).mechanics_lines(1)
    first = lines[: lines.index("", 3)]  # the one-solve table, before the strain paths'
    rows = [line.split(" | ") for line in first if line.startswith("| circle") or line.startswith("| biconcave")]
    assert [row[0] for row in rows] == ["| biconcave:40x48.33:21.04"] + ["| circle:60"] * 6
    ribbons = [int(row[3]) for row in rows[1:]]
    assert ribbons == sorted(ribbons, reverse=True) and ribbons[3] == len(make_pattern(precursor_outline("circle:60"), 1.5, 1.5).stations)
    assert all(float(row[column]) > 0 for row in rows for column in (7, 8, 9, 10))  # the solves' seconds


def test_the_benchmark_against_the_code_before_solves_what_this_code_solves(monkeypatch, tmp_path):
    # A sanity check of benchmarks/before.py, not of the model: its fresh process, run on
    # this code alone, finds the circle's and the biconcave sheet's energies that solve
    # finds here, with their ribbon counts; and the commit it compares with is in the checkout.
    import subprocess

    from ..conftest import ROOT, load_script

    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))  # before.py imports run.py's in_turn
    script = load_script("benchmarks/before.py", monkeypatch)
    monkeypatch.setattr(script, "VERSIONS", script.VERSIONS[:1])
    rows = [[cell.strip() for cell in line.strip("|").split("|")]
            for line in script.solve_lines({"now": ROOT / "src"}, 1, tmp_path) if line.startswith(("| circle", "| biconcave"))]
    spec = paper_biconcave()
    for row, (outline, eps, width) in zip(rows, [(precursor_outline("circle:60"), 0.30, 1.5),
                                                     (biconcave(*spec), 1.0, 0.75)], strict=True):
        pattern = make_pattern(outline, width, width)
        energy = solve(pattern.boundary, pattern.stations, eps, Ribbons(PET, width, width)).energy
        assert int(row[2]) == len(pattern.stations) and row[3].endswith(f"({energy:.4f})")
    if (ROOT / ".git").exists():  # a checkout (not an unpacked archive) holds the commit the script takes out
        assert subprocess.run(["git", "-C", str(ROOT), "cat-file", "-e", f"{script.BEFORE}^{{commit}}"]).returncode == 0


def test_the_cap_tables_critical_strains_are_shipped_and_cap_one_is_the_model_as_it_is(monkeypatch):
    # A sanity check, not a validation: outputs/fe-ribbon-ends.md's row of the biconcave
    # sheet's critical strain at each scaled cap is what scripts/fe_ribbon_ends.py makes
    # now, and a cap of 1 is the model as it is (the same strain as without ``cap``).
    from ..conftest import ROOT, load_script

    script = load_script("scripts/fe_ribbon_ends.py", monkeypatch)
    row = script.critical_row()
    assert row in (ROOT / "outputs" / "fe-ribbon-ends.md").read_text().splitlines()
    pattern = make_pattern(precursor_outline(script.SHEETS[2][0]), 0.75, 0.75)
    as_it_is = critical_strain(pattern.boundary, pattern.stations, script.CRITICAL_BRACKET, Ribbons(PET, 0.75, 0.75))
    assert row.split(" | ")[1] == f"{as_it_is:.3f}"  # the cap x 1 column
