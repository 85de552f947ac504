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
