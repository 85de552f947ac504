"""The active-set Newton minimizer against problems whose answers are known in closed form."""

import numpy as np
import pytest

from kiri_inverse.core import sqp


class _Disc:
    """The point of the unit disc nearest ``aim``, on the line x0 + x1 = line (or not)."""

    def __init__(self, aim, line=None):
        self.aim, self.line = np.asarray(aim, dtype=float), line

    def at(self, x):
        equalities = np.zeros(0) if self.line is None else np.array([x.sum() - self.line])
        jacobian = np.zeros((0, 2)) if self.line is None else np.ones((1, 2))
        return sqp.Point(float((x - self.aim) @ (x - self.aim)), 2.0 * (x - self.aim), equalities, jacobian,
                         np.array([1.0 - x @ x]), -2.0 * x[None, :])

    def hessian(self, x, point, y, z):
        return (2.0 + 2.0 * z[0]) * np.eye(2)  # f'' - z g'' with g = 1 - |x|^2


def test_an_inequality_that_holds_at_the_solution_and_its_multiplier():
    # Nearest (2, 1): (2, 1) / sqrt(5), where 2 (x - aim) = -2 z x gives z = sqrt(5) - 1.
    found = sqp.minimize(_Disc([2.0, 1.0]), np.array([0.9, 0.3]))
    assert found.success
    np.testing.assert_allclose(found.x, np.array([2.0, 1.0]) / np.sqrt(5.0), atol=1e-12)
    assert found.z[0] == pytest.approx(np.sqrt(5.0) - 1.0, rel=1e-9)


def test_an_inequality_that_does_not_hold_is_let_go():
    # Nearest (0.3, 0.2) is the point itself, inside the disc: started on the circle (the
    # inequality in the working set), the step lets it go and z = 0.
    found = sqp.minimize(_Disc([0.3, 0.2]), np.array([1.0, 0.0]))
    assert found.success
    np.testing.assert_allclose(found.x, [0.3, 0.2], atol=1e-12)
    assert found.z[0] == 0.0


def test_an_equality_and_an_inequality_together():
    # On x0 + x1 = 1.2 nearest (2, 1): unconstrained on the line it is (1.1, 0.1), outside
    # the disc (|x|^2 = 1.22), so the solution is where the line meets the circle:
    # x0 = 0.6 + sqrt(0.14), x1 = 0.6 - sqrt(0.14).
    found = sqp.minimize(_Disc([2.0, 1.0], line=1.2), np.array([0.5, 0.5]))
    assert found.success
    np.testing.assert_allclose(found.x, [0.6 + np.sqrt(0.14), 0.6 - np.sqrt(0.14)], atol=1e-12)
    assert found.z[0] > 0.0
    # And stationarity: grad f = y grad c + z grad g.
    point = _Disc([2.0, 1.0], line=1.2).at(found.x)
    np.testing.assert_allclose(point.gradient, found.y @ point.equality_jacobian + found.z @ point.inequality_jacobian,
                               atol=1e-9)


def test_a_start_it_cannot_solve_from_within_its_iterations_is_reported():
    found = sqp.minimize(_Disc([2.0, 1.0]), np.array([0.0, 0.0]) + 1e-3, iterations=1)
    assert not found.success and found.iterations == 1


class _CappedChain:
    """Joints turned by ``D x`` (``x_i - x_{i-1}``), each with a moment ``tanh(k turn)`` that
    rises steeply near 0 and is held at 1 past it (the mechanics model's capped joints,
    ``k`` large), soft springs ``|x|^2 / 2`` and a pull ``beta = D' tanh(k D x*) + x*``,
    whose minimum is ``x*`` (the energy is convex). Guards, when asked for, keep a step from
    taking a joint's ``k turn`` back past 0.2 on its side once it is beyond 1."""

    def __init__(self, k, minimum, guarded):
        self.turns = np.eye(len(minimum)) - np.eye(len(minimum), k=-1)
        self.k, self.beta = k, self.turns.T @ np.tanh(k * self.turns @ minimum) + minimum
        if guarded:
            self.guards = self._guards

    def at(self, x):
        kt, n = self.k * self.turns @ x, len(x)
        value = np.sum(np.logaddexp(kt, -kt) - np.log(2.0)) / self.k + 0.5 * x @ x - self.beta @ x
        return sqp.Point(float(value), self.turns.T @ np.tanh(kt) + x - self.beta, np.zeros(0), np.zeros((0, n)),
                         np.zeros(0), np.zeros((0, n)))

    def hessian(self, x, point, y, z):
        kt = np.clip(self.k * self.turns @ x, -300.0, 300.0)
        return self.turns.T @ (self.k / np.cosh(kt)[:, None] ** 2 * self.turns) + np.eye(len(x))

    def _guards(self, x):
        kt = self.k * self.turns @ x
        past = np.abs(kt) > 1.0
        side = np.sign(kt[past])
        return side * kt[past] - 0.2, (side * self.k)[:, None] * self.turns[past]


def test_guards_let_newton_past_sharp_bends_to_the_minimum():
    # Ten joints, half turned on the steep part of their moment at the minimum (k turn =
    # 0.3), half held (turn 0.5, k turn = 500). From near the flat chain the model misses
    # the bends: unguarded, its steps run past them, are rejected and shrink (46 iterations,
    # measured); guarded, a step stops at a bend and the next sees its curvature (8). A
    # guard missing or ignored fails the iteration bound; the minimum is the closed form.
    k = 1000.0
    turns = np.array([1, -1, -1, 1, 1, -1, 1, -1, 1, 1]) * np.array([0.3 / k, 0.5] * 5)
    minimum = np.cumsum(turns)
    start = np.full(10, 0.01)
    guarded = sqp.minimize(_CappedChain(k, minimum, True), start, iterations=12)
    assert guarded.success
    np.testing.assert_allclose(guarded.x, minimum, atol=1e-12)
    assert not sqp.minimize(_CappedChain(k, minimum, False), start, iterations=12).success
    assert sqp.minimize(_CappedChain(k, minimum, False), start, iterations=200).success  # it gets there, slowly


class _Maratos:
    """``2 (|x|^2 - 1) - x0`` on the unit circle ``|x|^2 = 1`` (Powell's example of the
    Maratos effect): the minimum is (1, 0), with multiplier 3/2."""

    def at(self, x):
        return sqp.Point(float(2.0 * (x @ x - 1.0) - x[0]), 4.0 * x - np.array([1.0, 0.0]), np.array([x @ x - 1.0]),
                         2.0 * x[None, :], np.zeros(0), np.zeros((0, 2)))

    def hessian(self, x, point, y, z):
        return (4.0 - 2.0 * y[0]) * np.eye(2)


def test_a_second_order_correction_takes_the_newton_step_the_merit_rejects(monkeypatch):
    # On the circle near the minimum the full Newton step leaves the circle by its
    # curvature and the l1 merit rejects it although it halves the distance to the
    # minimum; corrected back onto the circle it is taken, and Newton converges
    # quadratically. Without the correction (the mutant) the steps are damped.
    start = np.array([np.cos(0.3), np.sin(0.3)])
    found = sqp.minimize(_Maratos(), start, iterations=8)
    assert found.success
    np.testing.assert_allclose(found.x, [1.0, 0.0], atol=1e-10)
    assert found.y[0] == pytest.approx(1.5, rel=1e-9)
    monkeypatch.setattr(sqp, "_corrected", lambda problem, x, dx, point, trial, fall, *rest: (dx, trial, fall))
    assert not sqp.minimize(_Maratos(), start, iterations=8).success


class _Simplex:
    """The point of the simplex x >= 0, sum(x) = 1 nearest ``aim`` in the metric
    ``Q = I - bend 11' / n``: a quadratic with linear constraints, so that one step's model
    is the problem itself. On the plane sum(x) = 1 the metric's second term is constant, so
    the nearest point is the Euclidean one whatever ``bend``; past 1, ``Q`` is not positive
    definite (along 1), only on the plane."""

    def __init__(self, aim, bend=0.0):
        self.aim, self.bend = np.asarray(aim, dtype=float), bend

    def metric(self, n):
        return np.eye(n) - self.bend * np.ones((n, n)) / n

    def at(self, x):
        n = len(x)
        gradient = self.metric(n) @ (x - self.aim)
        value = 0.5 * float((x - self.aim) @ gradient)
        equality = np.array([x.sum() - 1.0])
        return sqp.Point(value, gradient, equality, np.ones((1, n)), x.copy(), np.eye(n))

    def hessian(self, x, point, y, z):
        return self.metric(len(x))


@pytest.mark.parametrize(("bend", "factorized"), [(0.0, [0]), (2.0, [0, 3, 1])])
def test_a_step_whose_working_set_changes_is_the_exact_step_of_the_working_set_it_ends_with(
        bend, factorized, monkeypatch):
    # From (0, 0.5, 0.5, 0), x0 = 0 and x3 = 0 held: on them the step goes to (0, 0.85,
    # 0.15, 0), where both pull the wrong way and are let go; the step on the equality
    # alone goes to the aim, where x2 < 0 joins (through the Schur complement, the matrix
    # kept). Whatever the working set it ends with, the step must be the exact solution of
    # the quadratic model on it: the KKT system solved whole. With the metric positive
    # definite (bend 0) the matrix factorized is the Hessian alone, no row in it, and no
    # row's release changes it; with it not (bend 2) the Hessian alone fails (0 rows), the
    # matrix holds the three rows the step starts with (W + rho A'A), and the two rows let
    # go take it out for a new one: kept in the matrix after they left, their rho a a'
    # bend the step (by 0.3); a row that joins solved with R instead of R' ends it elsewhere.
    problem, x = _Simplex([0.8, 0.5, -0.2, -0.1], bend), np.array([0.0, 0.5, 0.5, 0.0])
    point = problem.at(x)
    working = np.flatnonzero(point.inequalities <= 1e-10)
    assert list(working) == [0, 3]
    no_guards = (np.zeros(0), np.zeros((0, 4)))
    rows = []  # the rows each factorization holds
    factorize = sqp._factorized

    def counted(hessian, size, gradient, a, *rest, **named):
        rows.append(len(a))
        return factorize(hessian, size, gradient, a, *rest, **named)

    monkeypatch.setattr(sqp, "_factorized", counted)
    dx, y, z, ended, guarded = sqp._step(problem, x, point, no_guards, np.zeros(1), np.zeros(4),
                                         working, 0.0, 1e-10, 1.0, sqp._Buffers())
    assert list(ended) == [2] and not guarded
    assert rows == factorized
    a = np.vstack([point.equality_jacobian, point.inequality_jacobian[ended]])
    c = np.concatenate([point.equalities, point.inequalities[ended]])
    kkt = np.block([[problem.metric(4), -a.T], [a, np.zeros((len(a), len(a)))]])
    exact = np.linalg.solve(kkt, np.concatenate([-point.gradient, -c]))
    np.testing.assert_allclose(dx, exact[:4], atol=1e-14)
    # y = -1/15: x0 + x1 + x3 = 1.2 + 3 y = 1.
    np.testing.assert_allclose(x + dx, [0.8 - 1 / 15, 0.5 - 1 / 15, 0.0, -0.1 - 1 / 15], atol=1e-14)
    np.testing.assert_allclose(np.concatenate([y, z[ended]]), exact[4:], atol=1e-14)
