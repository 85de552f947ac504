"""The isometric precursor, its ribbons tuned under the mechanics model (or the fe model).

The isometric precursor (:mod:`kiri_inverse.inverse.isometric`) could be held in the target's
shape, but the mechanics model (:mod:`kiri_inverse.forward.mechanics`) does not hold it there:
the boundary settles where the pull, its own bending and the ribbons' push balance, and
a buckled ribbon pushes its ends apart with at least its Euler load ``pi^2 EI / L^2``,
so a short ribbon (near a tip) stays taut and flat until the boundary pulls hard on it.
An exact isometry of the target is no equilibrium of the model, and on the shipped
targets the isometric sheet comes out farther from its target than Eq. 4's.

Here the precursor keeps the boundary as long as the target's between neighbouring
stations (as the isometric one does), and each ribbon is its station's geodesic times a
smooth factor ``exp(sum_j a_j h_j(x))``, the ``h_j`` hat functions centred at ``bumps``
points evenly across the target. The ``a_j`` start at 0 (the isometric precursor) and
are found by Nelder-Mead so that the mechanics model's shape, at the precursor's own
strain, comes nearest the target: the RMS of the distances both ways (from the target to
the shape and back), over ``TUNE_SAMPLES`` points on each. The distance has more than one
local minimum, and which one a search ends in depends on where its first simplex leans:
so two searches start from the same point, their simplices leaning each way
(``TUNE_LEANS``), each with half the solves, and the nearest precursor either found is
kept (one search of 120 solves leaning up, one leaning down: the vase 1.12 % and 0.93 %,
the droplet 2.09 % and 2.13 %, the spheroid 2.92 % and 2.40 %). The model is solved with
``segments`` chain segments, each from the solution of the nearest precursor solved
before (by Newton's method, about 7 iterations; where it does not converge, by SLSQP
with at most ``TUNE_ITERATIONS`` iterations: some tuned sheets never meet SLSQP's
``ftol`` yet are converged, their distance the same to 4 digits after 150, 300 and 1000
iterations, measured on the droplet). Each evaluation is one solve of the model and the
distances (50-70 ms on the shipped targets). Where the machine has a second CPU, the
searches after the first run alongside it, each in a forked child process
(:mod:`kiri_inverse.core.forked`), and come out as they would one after the other: a
search's budget is the solves the searches before it leave, which its child does not
know when it starts, but Nelder-Mead's calls do not depend on the budget, only where they
stop, so the child makes them until it hears its budget and this process takes in the
first ``budget`` of them.

Tuned under the fe model instead (``model="fe"``,
:func:`kiri_inverse.forward.fe_sheet.simulate` at its default mesh), each evaluation is a
simulation of the sheet as cut (one to several minutes on the shipped targets); a precursor whose
simulation does not converge counts as no sheet.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..core.forked import Forked, available
from ..core.geometry import sample_surface
from ..defaults import (
    SOLVERS,
    TUNE_BUMPS,
    TUNE_EVALUATIONS,
    TUNE_ITERATIONS,
    TUNE_LEANS,
    TUNE_MODELS,
    TUNE_SAMPLES,
    TUNE_SEED,
    TUNE_SEGMENTS,
    TUNE_STEP,
)
from ..errors import InfeasibleError
from ..fabrication.pattern import make_pattern
from ..fabrication.ribbons import Ribbons
from ..forward.affine import Predicted
from ..forward.distance import Surface
from ..mesh.orient import Target
from .eq4 import Precursor
from .isometric import Stations, measure_stations, precursor_from_lengths

__all__ = ["Tuned", "map_tuned", "tuned_distance"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Tuned(Precursor):
    """A precursor tuned under the mechanics model (see :mod:`kiri_inverse.inverse.tuned`).

    Attributes
    ----------
    stations : (n,) float
        The target's stations (design frame, mm).
    factors : (n,) float
        Each station's ribbon length over its geodesic.
    weights : (bumps,) float
        The hat functions' ``a_j``: ``factors = exp(sum_j a_j h_j)``.
    start_distance, distance : float
        The RMS distance (both ways, over the target's length) of the model's shape from
        the target, for the search's start (the isometric precursor; under the fe model the
        one tuned under the mechanics model) and for the tuned one.
    evaluations : int
        How many precursors the model was solved for.
    stopped_early : bool
        The search reached its time limit: the precursor is the best found by then.
    model : str
        The forward model it was tuned under.
    searches : tuple of (float, (bumps,) float)
        Where each search ended (its simplex leaning one way, ``TUNE_LEANS``): its nearest
        distance and weights, the nearest first (the first is ``distance`` and ``weights``).
    """

    stations: Array
    factors: Array
    weights: Array
    start_distance: float
    distance: float
    evaluations: int
    stopped_early: bool = False
    model: str = TUNE_MODELS[0]
    searches: tuple[tuple[float, Array], ...] = ()


class _OutOfTime(Exception):
    """The tuning's time limit, reached between two solves."""


class _Spent(Exception):
    """A search in a child process has made the calls its budget allows."""


def _key(a: Array) -> bytes:
    """The key a point of the search is solved under (each is solved once)."""
    return np.asarray(a, dtype=float).tobytes()


def _hats(x: Array, bumps: int) -> Array:
    """Hat functions ``(bumps, n)`` centred at ``bumps`` points evenly over ``x``'s range,
    each falling to 0 at its neighbours' centres (together they sum to 1)."""
    centres = np.linspace(x.min(), x.max(), bumps)
    spacing = centres[1] - centres[0]
    return np.clip(1.0 - np.abs(x[None, :] - centres[:, None]) / spacing, 0.0, None)


def tuned_distance(
    precursor: Precursor,
    target: Surface,
    target_points: Array,
    length: float,
    ribbons: Ribbons,
    min_cut: float = 0.0,
    segments: int = TUNE_SEGMENTS,
    model: str = TUNE_MODELS[0],
) -> float:
    """How far the ``model``'s shape of ``precursor`` (at its own strain) is from the
    target: the RMS of the distances from ``target_points`` (on the target) to the shape
    and from as many points on the shape to the ``target`` surface, over ``length``.

    The fe model's shape is measured as it comes out, ribbons off the branch they were
    seeded on (:meth:`kiri_inverse.forward.affine.Predicted.off_branch`) included: the
    distance is that of the sheet that would be cut.

    Raises
    ------
    InfeasibleError
        No shape: the model does not converge.
    """
    if model == "mechanics":
        shape = _solved(precursor, ribbons, min_cut, segments).predicted
    else:
        from ..forward.models import predict

        pattern = make_pattern(precursor.boundary, ribbons.ribbon_width, ribbons.boundary_width, min_cut)
        shape = predict(pattern, precursor.eps_re, model, ribbons.material, stability=False)  # distances only
    return _distance(shape, target, target_points, length)


def _solved(precursor: Precursor, ribbons: Ribbons, min_cut: float, segments: int,
            start: Array | None = None, solver: str = SOLVERS[0]):  # noqa: ANN202 - forward.mechanics.Mechanics
    """The mechanics model of ``precursor``'s sheet at its own strain, from the chain's
    directions ``start`` (another precursor's solution) or the affine start."""
    from ..forward.mechanics import solve  # with scipy.optimize: imported where it is used

    pattern = make_pattern(precursor.boundary, ribbons.ribbon_width, ribbons.boundary_width, min_cut)
    return solve(pattern.boundary, pattern.stations, precursor.eps_re, ribbons, segments=segments, start=start,
                 iterations=TUNE_ITERATIONS, solver=solver)


def _distance(shape: Predicted, target: Surface, target_points: Array, length: float) -> float:
    """:func:`tuned_distance` of a ``shape``."""
    on_shape = Surface(shape.vertices, shape.faces, len(target_points), TUNE_SEED)
    both = np.concatenate([target.distance(on_shape.samples), on_shape.distance(target_points)])
    return float(np.sqrt(np.mean(both**2)) / length)


def map_tuned(
    target: Target,
    ribbons: Ribbons,
    min_cut: float = 0.0,
    surface: Surface | None = None,
    bumps: int = TUNE_BUMPS,
    evaluations: int = TUNE_EVALUATIONS,
    segments: int = TUNE_SEGMENTS,
    stations: Stations | None = None,
    time_limit: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    model: str = TUNE_MODELS[0],
    start: Array | None = None,
    solver: str = SOLVERS[0],
    parallel: bool = True,
) -> Tuned:
    """The isometric precursor of ``target`` with its ribbons' lengths tuned so that the
    ``model``'s shape comes nearest the target (see the module's text): ``mechanics``, or
    ``fe`` (the finite-element sheet, each evaluation a simulation of about a minute: use
    ``time_limit``).

    The searches start from the weights ``start`` (``(bumps,)``, or ``(k, bumps)``: the
    first of them that the model can be solved for; default: the isometric precursor's, 0;
    under the fe model, whose simulation of the isometric precursors of the shipped
    targets does not converge, where the searches under the mechanics model ended, run
    first and bounded by ``time_limit`` too, the nearest first).

    ``surface`` is the target made ready for distances (:class:`kiri_inverse.forward.distance.Surface`;
    made here if not given); ``stations`` its measured geodesics (measured here if not
    given). ``ribbons`` and ``min_cut`` are those of the sheet to be cut. Under the
    mechanics model ``solver`` is its minimizer (:data:`kiri_inverse.defaults.SOLVERS`):
    Newton's method from the nearest precursor's solution, or SLSQP from the affine start
    (the tuning as it was before Newton's method, for comparisons). With
    ``time_limit`` (seconds, counted once the start is solved) the search stops at the
    first solve past it and keeps the best precursor found (``stopped_early``);
    ``progress(done, most)`` is told of each solve. With ``parallel`` (and a second CPU,
    under the mechanics model) the searches after the first run alongside it in child
    processes, with the same outcome; ``parallel=False`` makes them one after the other
    in this process.

    Raises
    ------
    InfeasibleError
        When a geodesic is no longer than its chord, or no tuned precursor can be solved.
    """
    from scipy.optimize import minimize

    if bumps < 2 or evaluations < 1:
        raise ValueError(f"map_tuned needs at least 2 bumps and 1 evaluation, not {bumps} and {evaluations}")
    measured = stations or measure_stations(target)
    surface = surface or Surface(target.vertices, target.faces)
    points = sample_surface(surface.triangles, TUNE_SAMPLES, TUNE_SEED)
    hats = _hats(measured.x, bumps)

    def precursor(a: Array) -> Precursor:
        return precursor_from_lengths(measured, measured.lengths * np.exp(a @ hats))

    origin = "given" if start is not None else f"tuned under the {TUNE_MODELS[0]} model"
    if start is not None:
        starts = list(np.atleast_2d(np.asarray(start, dtype=float)))
    elif model != TUNE_MODELS[0]:  # each search's nearest under the mechanics model, the nearest first
        starts = [where for _, where in map_tuned(target, ribbons, min_cut, surface, bumps, evaluations, segments,
                                                  measured, time_limit, progress).searches]
    else:
        starts = [np.zeros(bumps)]

    solved: dict[bytes, float] = {}  # Nelder-Mead asks for its start again: each point is solved once
    best: list[tuple[float, Array]] = []  # the nearest so far, and where
    reached: list[tuple[float, Array]] = []  # the nearest in the search under way
    chains: list[tuple[Array, Array]] = []  # the mechanics model's solutions: weights, chain directions
    deadline = None  # set once the start is found

    def distance(a: Array) -> float:
        key = _key(a)
        if key not in solved:
            if deadline is not None and time.monotonic() > deadline:
                raise _OutOfTime
            try:
                if model == TUNE_MODELS[0]:  # from the solution of the nearest precursor solved so far
                    warm = bool(chains) and solver == SOLVERS[0]
                    near = min(chains, key=lambda b: float(np.abs(b[0] - a).max()))[1] if warm else None
                    solution = _solved(precursor(a), ribbons, min_cut, segments, near, solver)
                    chains.append((np.array(a, dtype=float), solution.phi))
                    solved[key] = _distance(solution.predicted, surface, points, target.length)
                else:
                    solved[key] = tuned_distance(precursor(a), surface, points, target.length, ribbons, min_cut,
                                                 segments, model)
            except InfeasibleError:  # no sheet there (an outline crossing itself, no convergence)
                solved[key] = np.inf
            tell[0]()
        note(solved[key], a)
        return solved[key]

    def note(value: float, a: Array) -> None:
        for nearest in (best, reached):
            if not nearest or value < nearest[0][0]:
                nearest[:] = [(value, np.array(a, dtype=float))]

    children: dict[int, Forked] = {}  # the searches after the first, each in a child process
    answers: dict[int, tuple[list[tuple[Array, float]], bool]] = {}  # each child's calls, and whether time ran out
    counts: dict[int, int] = {}  # how many precursors each child has solved so far

    def hear(n: int, timeout: float = 0.0) -> None:
        for message in children[n].receive(timeout):
            if message[0] == "solved":
                counts[n] = message[1]
            else:
                answers[n] = message[1:]

    shown = [0]  # the count ``progress`` was last told

    def told() -> None:
        """In this process: the children heard, ``progress`` told of the solves made, once
        more than it was told before. A child may solve past the budget it learns later:
        its solves are counted up to the most that the searches can make together (each
        search's first call is the start, solved already)."""
        for n in children:
            hear(n)
        total = len(solved) + sum(counts.values())
        if counts:
            total = max(len(solved), min(total, evaluations - 1))
        if progress is not None and total > shown[0]:
            shown[0] = total
            progress(total, evaluations)

    tell = [told]

    for start in starts:  # the first the model can be solved for
        start_distance = distance(start)
        if np.isfinite(start_distance):
            break
    else:
        which = ("the precursor the search starts from" if len(starts) == 1 else
                 f"any of the {len(starts)} precursors the search could start from (those {origin})")
        raise InfeasibleError(f"the {model} model cannot be solved for {which}, so it cannot be tuned")
    deadline = None if time_limit is None else time.monotonic() + time_limit

    def search(n: int, budget: int, function: Callable[[Array], float] = distance) -> bool:
        """Search ``n`` from the start, its simplex leaning ``TUNE_LEANS[n]``, with at most
        ``budget`` calls of ``function``; whether the time ran out."""
        simplex = np.vstack([start, start + TUNE_LEANS[n] * TUNE_STEP * np.eye(bumps)])
        reached.clear()
        try:
            minimize(function, start, method="Nelder-Mead",
                     options={"maxfev": budget, "initial_simplex": simplex, "xatol": 1e-3, "fatol": 1e-6})
        except _OutOfTime:
            return True
        return False

    def in_child(n: int) -> Forked:
        """Search ``n`` in a child process, from this one's state (the start solved), its
        budget not yet known: it makes Nelder-Mead's calls in order until it hears its
        budget and has made that many (the calls do not depend on the budget, only where
        they stop), telling this process of its solves, then sends its calls."""

        def work(pipe: Any) -> None:
            own, budget, calls = len(solved), [], []
            tell[0] = lambda: pipe.send(("solved", len(solved) - own))

            def call(a: Array) -> float:
                while not budget and pipe.poll():
                    budget.append(pipe.recv())
                if budget and len(calls) >= budget[0]:
                    raise _Spent
                calls.append((np.array(a, dtype=float), distance(a)))
                return calls[-1][1]

            try:
                out_of_time = search(n, evaluations, call)
            except _Spent:
                out_of_time = False
            pipe.send(("done", calls, out_of_time))

        return Forked(work)

    def replayed(n: int, budget: int) -> bool | None:
        """Search ``n`` as its child made it, cut at ``budget`` calls, taken into this
        process's state as if made here (a precursor solved here keeps its distance);
        whether the time ran out; None where the child ended without its answer."""
        children[n].send(budget)
        while n not in answers and children[n].alive:
            hear(n, 0.1)
            told()
        hear(n)
        if n not in answers:
            return None
        calls, out_of_time = answers[n]
        reached.clear()
        for a, value in calls[:budget]:
            note(solved.setdefault(_key(a), value), a)
        counts.pop(n, None)
        told()
        return out_of_time and len(calls) < budget

    stopped_early = False
    searches = []
    try:
        for n in range(1, len(TUNE_LEANS)) if parallel and model == TUNE_MODELS[0] and available() else ():
            try:
                children[n] = in_child(n)
            except OSError:  # no process to be had (memory, a process limit): the searches left are made here
                break
        for n in range(len(TUNE_LEANS)):  # each search from the start, its simplex leaning its way
            budget = max(round((n + 1) * evaluations / len(TUNE_LEANS)) - len(solved), 1)
            out_of_time = replayed(n, budget) if n in children else None
            stopped_early = search(n, budget) if out_of_time is None else out_of_time
            searches.append(reached[0])
            if stopped_early:
                break
    finally:
        for child in children.values():
            child.close()
    nearest, where = best[0]
    found = precursor(where)
    return Tuned(
        boundary=found.boundary,
        eta_x=found.eta_x,
        eta_y=found.eta_y,
        eps_re=found.eps_re,
        stations=measured.x,
        factors=np.exp(where @ hats),
        weights=where,
        start_distance=start_distance,
        distance=float(nearest),
        evaluations=len(solved),
        stopped_early=stopped_early,
        model=model,
        searches=tuple(sorted(searches, key=lambda found: found[0])),
    )
