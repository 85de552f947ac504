"""Newton's method on the KKT conditions of a small, smooth, constrained minimization.

    minimize f(x)  subject to  c(x) = 0  and  g(x) >= 0

Each step solves the equality-constrained quadratic model of the problem on a working
set of the inequalities (those taken as equalities), with the exact Hessian of the
Lagrangian ``W = f'' - sum y_i c_i'' - sum z_j g_j''``: an SQP method with an active
set, for starts near a solution (a warm start), where it converges quadratically. The
working set starts as the inequalities that hold with equality at the start; a step that
would break inequalities outside it adds those, and those whose multipliers come out
negative are let go, together, not to join again in that step (one at a time, the inner
loop took three times as many factorizations on the mechanics chain). The model's
matrix is factorized once a step: ``W`` alone where it is positive definite (then every
row enters through the Schur complement and no change of the working set needs a new
factorization), else convexified on the constraints' tangent space (``W + rho A'A``,
which does not change the step, plus ``delta I`` until its Cholesky factorization
exists) for the working set the step starts with (a row that joins it within the step
enters through the Schur complement, one of those rows let go makes a new
factorization); and a step that
does not lower the l1 merit function ``f + pi (|c|_1 + |min(g, 0)|_1)`` by a share of
what the model predicts is replaced by a shorter one bent towards steepest descent (a
Levenberg term ``lambda I``, relative to the Hessian's largest entry: at least 1e-4 and
ten times larger after a rejected step, four times smaller after a step that did more
than half of what the model predicted, twice larger after one that did less than a
tenth), after a second-order correction of the rejected step has been tried (moved back
onto the constraints as they are at its end: near a solution the merit function may
reject a full Newton step for its second-order infeasibility alone).

A function with a sharp bend (a kink smoothed over a small range, like a moment that
rises steeply and then stays at a cap) fools the quadratic model: taken where the
function is nearly straight, the model does not see the bend, and its step runs past it
to where the function is steep again, and is rejected, again and again. A problem may
name, at each ``x``, linear guards ``g + G dx >= 0`` that keep a step on this side of
such bends: a step that would break one stops at it (the guard joins the working set for
that step only, let go like an inequality); the next step, taken at the bend, sees its
curvature. Guards are no constraints of the problem: a step that a guard stopped is
never the last.

A problem is an object with ``at(x) -> Point`` and ``hessian(x, point, y, z) -> (n, n)``,
and optionally ``guards(x) -> (g, G)`` and a gradient ``scale`` for the convergence test.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt
from scipy.linalg.blas import dsyrk as _syrk
from scipy.linalg.lapack import dgesv as _gesv
from scipy.linalg.lapack import dpotrf as _potrf
from scipy.linalg.lapack import dtrtrs as _trtrs

__all__ = ["Point", "Problem", "Solution", "infeasibility", "minimize"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Point:
    """What a problem is at one ``x``: ``f`` and its gradient, the equalities ``c`` and the
    inequalities ``g`` with their Jacobians (``(m, n)``)."""

    value: float
    gradient: Array
    equalities: Array
    equality_jacobian: Array
    inequalities: Array
    inequality_jacobian: Array


class Problem(Protocol):
    """A minimization :func:`minimize` can solve."""

    def at(self, x: Array) -> Point: ...

    def hessian(self, x: Array, point: Point, y: Array, z: Array) -> Array:
        """The Lagrangian's Hessian at ``x`` for the multipliers ``y`` (equalities) and
        ``z`` (every inequality; 0 off the working set); ``point`` is what ``at(x)``
        returned (a problem may carry in it what its Hessian shares with it). Only its
        upper triangle is read: a matrix in Fortran's order may hold that alone (zeros
        below it); one in C's order must be whole (it is read as its transpose)."""
        ...


def _no_guards(x: Array) -> tuple[Array, Array]:
    return np.zeros(0), np.zeros((0, len(x)))


@dataclass(frozen=True)
class Solution:
    """Where :func:`minimize` ended: ``x`` and the problem there (``point``, what ``at(x)``
    gave); the multipliers ``y`` (equalities) and ``z`` (inequalities, ``>= 0``, 0 off the
    working set); whether the KKT conditions hold to the tolerances; the iterations taken
    (each a factorization); the KKT error reached."""

    x: Array
    point: Point
    y: Array
    z: Array
    success: bool
    iterations: int
    error: float


def minimize(problem: Problem, start: Array, iterations: int = 40, tolerance: float = 1e-9,
             feasibility: float = 1e-10) -> Solution:
    """Minimize ``problem`` from ``start`` (see the module's text).

    Converged when, with the multipliers of the step's model at the current point, the
    Lagrangian's gradient is within ``tolerance`` of the problem's ``scale`` (if it has
    one; else of the start's gradient's largest component, or of 1 where that is 0: a
    start nearly stationary needs a scale of its own), every constraint within
    ``feasibility`` of holding, and the working set's multipliers not negative.
    ``iterations`` bounds the factorizations (a rejected step counts).
    """
    x = np.array(start, dtype=float)
    guards = getattr(problem, "guards", _no_guards)
    point = problem.at(x)
    working = np.flatnonzero(point.inequalities <= feasibility)
    y, z = _multipliers(point, working)
    scale = getattr(problem, "scale", None) or float(np.abs(point.gradient).max(initial=0.0)) or 1.0
    penalty, levenberg, error = 0.0, 0.0, np.inf
    buffers = _Buffers()
    for iteration in range(iterations):
        dx, y_new, z_new, working, guarded = _step(problem, x, point, guards(x), y, z, working, levenberg,
                                                   feasibility, scale, buffers)
        error = _error(point, y_new, z_new, scale)
        if not guarded and error <= tolerance and infeasibility(point) <= feasibility:
            return Solution(x, point, y_new, z_new, True, iteration, error)
        penalty = max(penalty, 1.1 * float(np.abs(np.concatenate([y_new, z_new])).max(initial=0.0)))
        here = point.value + penalty * infeasibility(point, total=True)
        # The merit's fall the model predicts: the l1 merit's slope along the step, which the
        # step's model halves for the energy's part (a Newton step on a quadratic).
        predicted = penalty * infeasibility(point, total=True) - 0.5 * float(point.gradient @ dx)
        trial = problem.at(x + dx)
        fall = here - (trial.value + penalty * infeasibility(trial, total=True))
        if not _enough(fall, predicted, here):
            dx, trial, fall = _corrected(problem, x, dx, point, trial, fall, working, penalty, here)
        if not _enough(fall, predicted, here):
            levenberg = max(10.0 * levenberg, 1e-4)
            continue
        ratio = fall / predicted if predicted > 0.0 else 1.0
        if ratio > 0.5:
            levenberg = 0.25 * levenberg if levenberg > 1e-10 else 0.0
        elif ratio < 0.1:
            levenberg = 2.0 * levenberg
        x, point, y, z = x + dx, trial, y_new, z_new
        held = point.inequalities <= feasibility  # those holding with equality, and the working set
        held[working] = True
        working = np.flatnonzero(held)
    return Solution(x, point, y, z, False, iterations, error)


def _enough(fall: float, predicted: float, here: float) -> bool:
    """Whether the merit fell by enough of what the model predicted to take the step."""
    return bool(np.isfinite(fall) and fall >= 1e-4 * max(predicted, 0.0) - 1e-13 * abs(here))


def _corrected(problem: Problem, x: Array, dx: Array, point: Point, trial: Point, fall: float,
               working: npt.NDArray[np.intp], penalty: float, here: float):  # noqa: ANN202 - (dx, trial, fall)
    """A rejected step with a second-order correction: moved back onto the equalities and
    the working set as they are at its end (least norm, their Jacobian at ``x``), the
    corrected step's end and the merit's fall there; the step as it was if the correction
    does not lower the merit. Near a solution on curved constraints the merit can reject
    the full Newton step for its second-order infeasibility (the Maratos effect): the
    correction takes it back (measured on the mechanics chain: the biconcave sheet's cold
    solve 22 iterations without, 10 with; two solves that crawled past 60, 15 and 8)."""
    jacobian = np.vstack([point.equality_jacobian, point.inequality_jacobian[working]])
    off = np.concatenate([trial.equalities, trial.inequalities[working]])
    if not len(off) or not np.all(np.isfinite(off)):
        return dx, trial, fall
    step = dx - jacobian.T @ np.linalg.lstsq(jacobian @ jacobian.T, off, rcond=None)[0]
    other = problem.at(x + step)
    other_fall = here - (other.value + penalty * infeasibility(other, total=True))
    return (step, other, other_fall) if np.isfinite(other_fall) and other_fall > fall else (dx, trial, fall)


def _multipliers(point: Point, working: npt.NDArray[np.intp]) -> tuple[Array, Array]:
    """Least-squares multipliers of the equalities and the working set at ``point``."""
    a = np.vstack([point.equality_jacobian, point.inequality_jacobian[working]])
    nu = np.linalg.lstsq(a.T, point.gradient, rcond=None)[0]
    z = np.zeros(len(point.inequalities))
    z[working] = nu[len(point.equalities):]
    return nu[: len(point.equalities)], z


class _Buffers:
    """The large arrays a minimization's steps write again and again, kept from step to
    step. New ones each step would be fresh memory each time: the C library gives the
    pages of a large array back to the system when it is freed, and the next one is
    faulted in page by page (measured: 3000 page faults and 9 ms of system time in a cold
    solve of the mechanics chain of 36-48 ms)."""

    def __init__(self) -> None:
        self._held: dict[str, Array] = {}

    def get(self, name: str, shape: tuple[int, int], order: str = "C") -> Array:
        """An array of ``shape`` (its values left as they were), in ``order``."""
        size = shape[0] * shape[1]
        held = self._held.get(name)
        if held is None or held.size < size:
            held = self._held[name] = np.empty(2 * size)  # room for a step with more rows
        return held[:size].reshape(shape, order=order)


def _step(problem: Problem, x: Array, point: Point, guards: tuple[Array, Array], y: Array, z: Array,
          working: npt.NDArray[np.intp], levenberg: float, feasibility: float, scale: float,
          buffers: _Buffers):  # noqa: ANN202
    """The step of the quadratic model on the working set, and the model's multipliers;
    the working set as the step left it, and whether a guard stopped the step:
    ``(dx, y, z, working, guarded)``.

    The guards ``g + G dx >= 0`` are taken as inequalities after the problem's own (index
    ``m`` on), for this step only. Those that the step would break join the working set;
    those whose multipliers are negative leave it, and do not join it again in this step.

    The matrix is factorized for the working set the step starts with (its rows the
    ``base``) and again only when one of those leaves it: a row that joins enters through
    the Schur complement alone (``K`` is positive definite already, so it stays so on the
    smaller tangent space, and ``rho A'A`` vanishes on the constraints, whichever rows it
    holds: the step is the same)."""
    # LAPACK takes Fortran's order and reads the upper triangle; a symmetric matrix in C's
    # order is its own transpose.
    hessian = problem.hessian(x, point, y, z)
    hessian = hessian if hessian.flags.f_contiguous else np.asfortranarray(hessian.T)
    size = max(float(np.abs(hessian).max(initial=0.0)), 1e-300)
    m_eq, m = len(point.equalities), len(point.inequalities)
    # Every row, the equalities first.
    values = np.concatenate([point.equalities, point.inequalities, guards[0]])
    jacobian = np.concatenate([point.equality_jacobian, point.inequality_jacobian, guards[1]],
                              out=buffers.get("jacobian", (len(values), len(x))))
    held = np.zeros(len(values), dtype=bool)  # the working set, the equalities always in it
    held[:m_eq] = True
    held[m_eq + working] = True
    released = np.zeros(len(values), dtype=bool)  # let go in this step
    limit = 2 * (len(values) - m_eq) + 2
    base = None  # the rows the factorization holds
    delta = 0.0
    for attempt in range(limit):
        last = attempt == limit - 1  # no more changes of the working set: its step stands
        rows = np.flatnonzero(held)
        if base is None or not held[base].all():
            matrix = buffers.get("matrix", hessian.shape, "F")
            found = None
            if base is None:  # W alone where it is convex: then no row's release makes a new factorization
                base = rows[:0]
                found = _factorized(hessian, size, point.gradient, jacobian[base], values[base], levenberg, 0.0,
                                    matrix, shift=False)
            if found is None:
                base = rows
                found = _factorized(hessian, size, point.gradient, jacobian[base], values[base], levenberg, delta,
                                    matrix)
            factor, gradient, delta = found
            # X = R'^-1 [g, A'] for each row as it first joins:
            # A K^-1 A' = X_A' X_A and A K^-1 g = X_A' X_g.
            roots = buffers.get("roots", (len(x), len(values)), "F")
            solved = np.zeros(len(values), dtype=bool)
            root_g = _trtrs(factor, gradient, lower=0, trans=1)[0]
        new = rows[~solved[rows]]
        if len(new):
            roots[:, new] = _trtrs(factor, jacobian[new].T, lower=0, trans=1)[0]
            solved[new] = True
        root_a, c = roots[:, rows], values[rows]
        schur, right = root_a.T @ root_a, root_a.T @ root_g - c
        nu = _solved(schur, right)
        pulling = nu[m_eq:] < -1e-12 * scale
        if pulling.any() and not last:  # let go of those pulling the wrong way
            held[rows[m_eq:][pulling]] = False
            released[rows[m_eq:][pulling]] = True
            continue
        # The step R^-1 (X_A nu - X_g).
        dx = _trtrs(factor, root_a @ nu - root_g, lower=0, trans=0)[0]
        broken = ~held & ~released & (values + jacobian @ dx < -feasibility)
        if broken.any() and not last:
            held |= broken
            continue
        break
    inequalities = rows[m_eq:] - m_eq
    z_new = np.zeros(m)
    own = inequalities < m
    z_new[inequalities[own]] = nu[m_eq:][own]
    return dx, nu[:m_eq], z_new, inequalities[own], bool((~own).any())


def _solved(schur: Array, right: Array) -> Array:
    """``schur^-1 right`` (LAPACK's LU, as numpy's ``solve``, without its wrapping: a step's
    Schur complements are small), by least squares where the working set's constraints
    are dependent."""
    if not len(right):
        return right
    nu, info = _gesv(schur, right)[2:]
    return nu if info == 0 else np.linalg.lstsq(schur, right, rcond=1e-12)[0]


def _factorized(hessian: Array, size: float, gradient: Array, a: Array, c: Array, levenberg: float,
                delta: float, out: Array, shift: bool = True) -> tuple[Array, Array, float] | None:
    """The Cholesky factor ``R`` (upper, in ``out``: Fortran's order, the Hessian's shape)
    of ``W + rho A'A + (delta + levenberg size) I``, the model's gradient with its
    ``rho A'c``, and the ``delta`` that made it positive definite (raised from the one
    given ten times a try, from 1e-4 of the Hessian's largest entry: IPOPT's first trial
    shift; from 1e-10, a cold solve of the mechanics chain tried nine shifts that failed
    before one of 1e-3 or 1e-2 held). Without ``shift``, the matrix as given (``delta``
    0 for ``W`` alone, ``a`` empty), or None where it is not positive definite or its
    factor's least pivot squared is below 1e-8 of the Hessian's largest entry (so nearly
    singular that ``rho A'A`` should steady it)."""
    rho = size / max(float(np.abs(a).max(initial=0.0)) ** 2, 1e-300)
    diagonal = out.reshape(-1, order="F")[:: len(gradient) + 1]  # a view of its diagonal
    while True:
        # The upper triangle of W + rho A'A, which is all the factorization reads, made in place.
        np.copyto(out, hessian)
        if len(a):
            _syrk(rho, a, beta=1.0, c=out, trans=1, lower=0, overwrite_c=1)
        diagonal += delta + levenberg * size
        factor, info = _potrf(out, lower=False, overwrite_a=True, clean=False)
        if info == 0 and (shift or diagonal.min() ** 2 >= 1e-8 * size):
            return factor, gradient + rho * (c @ a), delta
        if not shift:
            return None
        delta = max(1e-4 * size, 10.0 * delta)


def _error(point: Point, y: Array, z: Array, scale: float) -> float:
    """The Lagrangian's gradient's largest component over ``scale``."""
    residual = point.gradient - point.equality_jacobian.T @ y - point.inequality_jacobian.T @ z
    return float(np.abs(residual).max(initial=0.0)) / scale


def infeasibility(point: Point, total: bool = False) -> float:
    """How far the constraints are from holding: the largest violation, or their sum."""
    violations = np.concatenate([np.abs(point.equalities), np.maximum(-point.inequalities, 0.0)])
    return float(violations.sum() if total else violations.max(initial=0.0))
