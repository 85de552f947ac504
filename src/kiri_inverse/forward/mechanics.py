"""A mechanics forward model: an inextensible boundary ribbon and elastica ribbons.

The sheet is mirror-symmetric about the xz plane, so only the upper half of its
boundary is solved for: a chain of ``N`` segments of equal flat length ``l`` (each
keeps its length: the boundary ribbon does not stretch) from the sheet's left end on
the axis to its right end on the axis, described by the segment directions ``phi``.

Energy, with ``EI_b = E t b^3 / 12`` the boundary ribbon's in-plane bending stiffness
(width ``b``) and ``EI_r = E w t^3 / 12`` a discrete ribbon's (width ``w``):

- the boundary bends: ``EI_b dtheta^2 / (2 l)`` at each joint of each half, ``dtheta`` the
  change of the joint's turning from the flat precursor's, the two ends (where the halves
  meet, turning by twice the end segment's change) included. A strip ``b`` many times its
  thickness (1.5 mm of PET 127 um: 12 times) carries an in-plane moment only up to its
  lateral-torsional buckling moment ``M_cr = (pi / L_u) sqrt(E I_z G J)`` (``I_z = b t^3 / 12``,
  ``J = b t^3 / 3 (1 - 0.63 t / b)``, ``G = E / (2 (1 + nu))``): past it the strip twists
  out of its plane instead of bending in it, and turns further at that moment. ``L_u`` is
  the strip's unbraced length at the joint: the arc between the discrete ribbons holding
  it on either side (on the end edges, where no ribbon holds it, from the end to the first
  ribbon). So each joint's moment is ``M_cr tanh(EI_b dtheta / (l M_cr))``: elastic while
  small against ``M_cr``, then held at ``M_cr`` (its energy smooth and convex);
- each discrete ribbon, attached to the boundary at the material point where it was
  cut, with flat length ``L`` and chord ``c = 2 y`` (its two ends mirror each other), is
  the pinned elastica of chord ratio ``c / L``: ``U = 8 EI_r K (E - (1 - k^2) K) / L``, whose
  derivative is the end force, ``dU/dc = -4 EI_r K^2 / L^2``; a ribbon cannot be longer
  than its chord allows (``c <= L``, a taut ribbon is flat).

The two ends are pulled apart to ``(1 + eps)`` times the precursor's length; the energy
is minimized under that, the ends staying on the axis and ``c <= L``: by Newton's method
with the exact Hessian and an active set (:mod:`kiri_inverse.core.sqp`), its steps
guarded at the capped joints' bends (:meth:`_Energy.guards`), and SLSQP (analytic
gradients) where Newton's method does not converge. The reaction force is the derivative
of the minimum energy with respect to the ends' separation: the stretch constraint's
Lagrange multiplier, found by least squares from the energy's gradient and those of the
constraints that hold at the solution (it matches central differences of the energy to
1e-4). The ribbons then take their own ``k``, rise and tilt (the tilt from the geodesic
condition of :mod:`kiri_inverse.forward.affine`, on the solved stations) and the surface
is built as there.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cache, cached_property
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

from ..core.elastica import energy_and_force, moduli_from_chord_ratios, rise
from ..core.geometry import perimeter_preserving_scale, upper_half, widths
from ..core import sqp
from ..core.numeric import bisect, one_blas_thread
from ..defaults import SOLVERS
from ..errors import InfeasibleError
from ..fabrication.material import Material
from ..fabrication.ribbons import Ribbons
from ..validate import one_of
from .affine import Predicted, close_ends, place_ribbons

__all__ = ["SOLVERS", "ForceCurve", "Mechanics", "critical_strain", "energy_hessian", "energy_terms", "force_curve",
           "lateral_stiffness", "solve"]

Array = npt.NDArray[np.float64]

#: A ribbon whose k is below this counts as taut (flat): its chord is within 5e-7 of its length.
TAUT_K = 1e-3
#: Newton's iterations before SLSQP takes over (from the affine start the paper-like
#: biconcave sheet takes 10-17, the circle and the square 8-13).
NEWTON_ITERATIONS = 60
#: A capped joint whose moment's argument ``EI turn / (step M_c)`` is beyond this either
#: way (its moment within 24 % of the cap) is past its bend; a Newton step takes it back
#: no nearer its bend than :data:`BACK_TO` (see :meth:`_Energy.guards`).
BEND = 1.0
BACK_TO = 0.2


def _ribbon_energy(chord: Array, length: Array, stiffness: float, k: Array | None = None) -> tuple[Array, Array]:
    """Energy of each ribbon and its derivative with respect to its chord (``k``: the
    ribbons' moduli at ``chord``, where the caller has them).

    Past ``c = L`` (not allowed at the solution) it is continued by its tangent, so the
    optimizer sees a smooth function.
    """
    ratio = chord / length
    k = moduli_from_chord_ratios(ratio) if k is None else k
    energy, force = energy_and_force(length, k, stiffness)
    taut = ratio >= 1.0
    euler = np.pi**2 * stiffness / length**2
    energy = np.where(taut, -euler * (chord - length), energy)
    force = np.where(taut, euler, force)
    return energy, -force


def _ribbon_stiffness(chord: Array, length: Array, stiffness: float, k: Array) -> Array:
    """``d^2 U / dc^2`` of each ribbon (:func:`_ribbon_energy`): ``-dF/dc`` with
    ``F = 4 EI K^2 / L^2`` and ``c = L (2 E / K - 1)``, so ``dF/dk / (L dr/dk)``; it tends to
    ``pi^2 EI / (2 L^3)`` at the taut limit (``k -> 0``, here held at k = 1e-3) and is 0 past
    it, where the energy is continued by its tangent; ``k`` the ribbons' moduli at ``chord``."""
    from scipy.special import ellipe, ellipk

    ratio = chord / length
    k = k.clip(1e-3, None)
    m = k * k
    big_k, big_e = ellipk(m), ellipe(m)
    dk_big = (big_e - (1.0 - m) * big_k) / (k * (1.0 - m))
    de_big = (big_e - big_k) / k
    d_ratio = 2.0 * (de_big * big_k - big_e * dk_big) / big_k**2
    d_force = 8.0 * stiffness * big_k * dk_big / length**2
    return np.where(ratio >= 1.0, 0.0, -d_force / (length * d_ratio))


class _State(NamedTuple):
    """The chain at one set of directions ``phi``: what its energy, its constraints and
    their derivatives share, each made once (:meth:`_Chain.state`)."""

    phi: Array  # (N,)
    run: Array  # (N,) each segment's steps cos phi
    rise: Array  # (N,) and its steps sin phi
    nodes: Array  # (N + 1, 2)
    chord: Array  # (q,) the ribbons' chords
    k: Array  # (q,) their moduli


@dataclass(frozen=True)
class _Chain:
    """The upper half of the boundary as a chain, and where the ribbons hold it."""

    flat: Array  # (N + 1, 2) nodes of the flat precursor, from the left end to the right
    steps: Array  # (N,) each segment's length, which it keeps
    phi0: Array  # (N,) flat directions
    node: npt.NDArray[np.intp]  # (q,) segment each ribbon is attached in
    weight: Array  # (q,) position along that segment
    lengths: Array  # (q,) flat length of each ribbon
    stations: Array  # (q,) their x in the precursor
    unbraced: Array  # (N + 1,) the boundary's unbraced length at each joint (0 and N: the ends)

    def nodes(self, phi: Array) -> Array:
        return self._nodes(self.steps * np.cos(phi), self.steps * np.sin(phi))

    @staticmethod
    def _nodes(run: Array, rise: Array) -> Array:
        """The nodes of segments that run ``run`` along x and rise ``rise``, from the origin."""
        nodes = np.zeros((len(run) + 1, 2))
        np.cumsum(run, out=nodes[1:, 0])
        np.cumsum(rise, out=nodes[1:, 1])
        return nodes

    def state(self, phi: Array) -> _State:
        run, rise = self.steps * np.cos(phi), self.steps * np.sin(phi)
        nodes = self._nodes(run, rise)
        chord = self.chords(nodes)
        return _State(phi, run, rise, nodes, chord, moduli_from_chord_ratios(chord / self.lengths))

    def chords(self, nodes: Array) -> Array:
        """The ribbons' chords where the chain's nodes are ``nodes``: twice their ends' heights."""
        return 2.0 * self.attachments(nodes[:, 1])

    @cached_property
    def joints(self) -> Array:
        """The length each joint's bending is spread over (``N + 1``, the ends included):
        half of each segment beside it, a whole one at an end (its mirror image is the other)."""
        return np.concatenate([[self.steps[0]], 0.5 * (self.steps[:-1] + self.steps[1:]), [self.steps[-1]]])

    def attachments(self, nodes: Array) -> Array:
        """Where the ribbons hold a chain whose nodes are ``nodes`` (``(N + 1, d)`` -> ``(q, d)``)."""
        w = self.weight.reshape((-1,) + (1,) * (nodes.ndim - 1))
        return (1.0 - w) * nodes[self.node] + w * nodes[self.node + 1]

    @cached_property
    def holds(self) -> Array:
        """How much of each segment's rise each attachment takes, ``(q, N)``: its height is
        ``holds @ (steps sin phi)``."""
        segments = np.arange(len(self.steps))
        below = (segments[None, :] < self.node[:, None]).astype(float)
        return below + self.weight[:, None] * (segments[None, :] == self.node[:, None])

    def held_stiffness(self, stiffness: Array, run: Array) -> Array:
        """The ribbons' ``J' D J`` (``J = holds * run``, each attachment's d height / d phi;
        ``D`` each ribbon's ``stiffness``): its upper triangle in Fortran's order, zeros below.

        From its structure, not by a product: ribbon ``i`` holds every segment before its
        own, ``node_i``, wholly and that one by ``weight_i``, so entry ``(j, l)``, ``j < l``,
        is ``run_j run_l A_l`` with ``A_l`` the stiffness of the ribbons held beyond segment
        ``l`` plus ``weight D`` of those held in it, and the diagonal's ``run_l^2 B_l`` the
        same with ``weight^2`` (measured at 160 segments and 51 ribbons: 23 against 70 us
        for BLAS's ``syrk`` of ``D^1/2 J``)."""
        segments = len(self.steps)
        own = np.bincount(self.node, stiffness, segments)
        beyond = np.cumsum(own[::-1])[::-1] - own  # held by ribbons of later segments
        along = beyond + np.bincount(self.node, stiffness * self.weight, segments)
        upper = np.multiply.outer(run * along, run).T  # Fortran's order: entry (j, l) is run_j run_l A_l
        upper *= _upper_mask(segments)
        entries = upper.reshape(-1, order="F")
        entries[:: segments + 1] = run * run * (beyond + np.bincount(self.node, stiffness * self.weight**2, segments))
        return upper

    @cached_property
    def above(self) -> Array:
        """Which segments lie below each inner node, ``(N - 1, N)``: node ``j``'s height is
        ``above[j - 1] @ (steps sin phi)``."""
        segments = np.arange(len(self.steps))
        return (segments[None, :] < segments[1:, None]).astype(float)

    @cached_property
    def slack_rows(self) -> Array:
        """The slack constraints' rows over each segment's rise, ``(q + N - 1, N)``: the
        ribbons' ``-2 holds`` and the inner nodes' ``above`` (their Jacobian is these times
        ``steps cos phi``)."""
        return np.vstack([-2.0 * self.holds, self.above])

    @cached_property
    def turning(self) -> Array:
        """Each joint's turn from the directions, ``(N + 1, N)``: ``turning @ (phi - phi0)``
        is the turn's change at the joints from the left end to the right, an inner joint's
        the difference of its segments', an end's twice its segment's (the halves meet there)."""
        n = len(self.steps)
        rows = np.zeros((n + 1, n))
        rows[0, 0] = rows[-1, -1] = 2.0
        inner = np.arange(1, n)
        rows[inner, inner - 1], rows[inner, inner] = -1.0, 1.0
        return rows

    def turn(self, phi: Array) -> Array:
        """``turning @ (phi - phi0)``, made from the differences (``N + 1``)."""
        change = phi - self.phi0
        turn = np.empty(len(phi) + 1)
        turn[1:-1] = change[1:] - change[:-1]
        turn[[0, -1]] = 2.0 * change[[0, -1]]
        return turn

    @cached_property
    def counts(self) -> Array:
        """How many times each joint counts in the whole boundary (``N + 1``): twice, once in
        each half, but an end, where the halves meet, once."""
        counts = np.full(len(self.steps) + 1, 2.0)
        counts[[0, -1]] = 1.0
        return counts


def _chain(boundary: Array, stations: Array, segments: int) -> _Chain:
    """Resample the upper half of a mirror-symmetric boundary into a chain.

    The nodes are spread evenly by arc length over the boundary and each segment keeps the
    length between its nodes, so that the flat chain is the boundary's polygon exactly
    (with even segments, a segment across a corner would be as long as the arc it cuts
    off, and the chain longer than the sheet).
    """
    centre_y = 0.5 * (boundary[:, 1].min() + boundary[:, 1].max())
    loop = boundary - [0.0, centre_y]
    upper = upper_half(loop)  # from the left end on the axis to the right, over the top
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(upper, axis=0), axis=1))])
    s = np.linspace(0.0, arc[-1], segments + 1)
    flat = np.column_stack([np.interp(s, arc, upper[:, 0]), np.interp(s, arc, upper[:, 1])])
    phi0 = np.arctan2(*np.diff(flat, axis=0)[:, ::-1].T)
    # Each ribbon holds the chain where the upper boundary crosses its station.
    dx = np.diff(flat[:, 0])
    x = np.asarray(stations, dtype=float)[:, None]
    hits = ((flat[:-1, 0] - x) * (flat[1:, 0] - x) <= 0) & (dx != 0)  # (q, N): the segments across each station
    node = np.where(hits, flat[:-1, 1], -np.inf).argmax(axis=1)  # the highest (the first of equals)
    weight = (x[:, 0] - flat[node, 0]) / dx[node]
    # The arc between the ribbons holding the boundary on either side of each joint.
    held = np.concatenate([[0.0], np.sort(node + weight), [segments]])
    around = np.clip(np.searchsorted(held, np.arange(segments + 1), side="right"), 1, len(held) - 1)
    unbraced = np.maximum(held[around] - held[around - 1], 1.0) * s[1]
    steps = np.linalg.norm(np.diff(flat, axis=0), axis=1)
    # Each ribbon is as long as its chord in the sheet, or as the flat chain's chord where the
    # chain's straight segments pass outside the curved boundary (by a few micrometres), so
    # that the flat sheet itself meets the chain's constraints.
    chain = _Chain(flat=flat - flat[0], steps=steps, phi0=phi0, node=node, weight=weight,
                   lengths=widths(loop, stations), stations=np.asarray(stations, dtype=float), unbraced=unbraced)
    return dataclasses.replace(chain, lengths=np.maximum(chain.lengths, chain.chords(flat)))


@cache
def _upper_mask(n: int) -> Array:
    """1 on and above the diagonal of an ``(n, n)`` matrix in Fortran's order, 0 below."""
    mask = np.asfortranarray(np.triu(np.ones((n, n))))
    mask.flags.writeable = False
    return mask


def _capped(elastic: Array, cap: Array) -> tuple[Array, Array, Array]:
    """Where the joints' moments are capped (a finite ``cap``), the caps there (1 where
    none), and the capped moment's argument ``elastic / cap`` (0 where none)."""
    finite = np.isfinite(cap)
    capped = np.where(finite, cap, 1.0)
    return finite, capped, np.where(finite, elastic / capped, 0.0)


def _joint_energy(turn: Array, stiffness: float, step: Array | float, cap: Array) -> tuple[Array, Array]:
    """Energy of joints turned by ``turn`` from their flat turning, and its derivative.

    The moment ``M_c tanh(EI turn / (step M_c))``: elastic (``EI turn / step``) while small
    against the cap ``M_c``, tending to ``M_c`` past it, where the strip twists out of its
    plane rather than bend further in it; the energy ``(M_c^2 step / EI) log cosh(...)``
    is smooth and convex. An infinite cap leaves the joint elastic.
    """
    elastic = stiffness * turn / step
    finite, capped, x = _capped(elastic, cap)
    moment = np.where(finite, capped * np.tanh(x), elastic)
    # log cosh x = logaddexp(x, -x) - log 2, without overflow
    energy = np.where(finite, capped**2 * step / stiffness * (np.logaddexp(x, -x) - np.log(2.0)), 0.5 * elastic * turn)
    return energy, moment


def _joint_stiffness(turn: Array, stiffness: float, step: Array | float, cap: Array) -> Array:
    """``d moment / d turn`` of :func:`_joint_energy`'s joints: ``EI / step``, times
    ``sech^2`` of the moment's argument where the moment is capped."""
    elastic = stiffness / step
    finite, _, x = _capped(elastic * turn, cap)
    return np.where(finite, elastic / np.cosh(x.clip(-300.0, 300.0)) ** 2, elastic)


def energy_terms(
    phi: Array, chain: _Chain, boundary_stiffness: float, ribbon_stiffness: float, lateral: float = np.inf
) -> tuple[float, Array]:
    """Total energy of a chain state and its gradient (analytic).

    ``lateral`` is ``pi sqrt(E I_z G J)`` of the boundary ribbon (N mm^2): a joint's moment
    is capped at ``lateral / L_u``; ``inf`` keeps the boundary elastic at any moment.
    """
    return _Energy(chain, boundary_stiffness, ribbon_stiffness, lateral).terms(phi)


def energy_hessian(
    phi: Array, chain: _Chain, boundary_stiffness: float, ribbon_stiffness: float, lateral: float = np.inf
) -> Array:
    """The Hessian of :func:`energy_terms`' energy (analytic, ``(N, N)``): the joints'
    (tridiagonal) and the ribbons' through their chords."""
    problem = _Energy(chain, boundary_stiffness, ribbon_stiffness, lateral)
    state = chain.state(phi)
    upper = problem.energy_hessian(state, problem.energy(state)[2])
    return upper + np.triu(upper, 1).T


@dataclass(frozen=True)
class _Point(sqp.Point):
    """A point of the chain's minimization, with what its Hessian shares with it: the
    chain's state and the ribbons' pull on each segment's rise (:meth:`_Energy.energy`)."""

    state: _State
    pull: Array


@dataclass(frozen=True)
class _Energy:
    """The chain's minimization with its ends ``target`` apart: the energy
    (:func:`energy_terms`), the ends on the axis at that separation (the stretch), each
    ribbon no longer than its chord allows and the upper half above the axis (it cannot
    pass through its mirror image, the lower half). Both minimizers take it: SLSQP through
    its functions, :func:`kiri_inverse.core.sqp.minimize` as a problem, each of whose
    points (:meth:`at`) makes the chain's state once (its nodes, the ribbons' chords and
    moduli) for the energy, the constraints and the Hessian there."""

    chain: _Chain
    boundary_stiffness: float
    ribbon_stiffness: float
    lateral: float
    target: float = 0.0  # no part of the energy: only of the constraints

    @cached_property
    def caps(self) -> Array:
        """Each joint's cap on its moment (``N + 1``, the ends included)."""
        return self.lateral / self.chain.unbraced

    def energy(self, state: _State) -> tuple[float, Array, Array]:
        """The energy at ``state``, its gradient, and the ribbons' pull on each segment's rise
        (``dU/dchord`` of each ribbon, summed over the ribbons whose chord the rise makes)."""
        chain = self.chain
        joint, moment = _joint_energy(chain.turn(state.phi), self.boundary_stiffness, chain.joints, self.caps)
        moment *= chain.counts
        grad = np.zeros_like(state.phi)
        grad[1:] += moment[1:-1]  # an inner joint turns with the segment after it, against the one before
        grad[:-1] -= moment[1:-1]
        grad[[0, -1]] += 2.0 * moment[[0, -1]]  # an end turns twice its segment's turn
        energy, d_chord = _ribbon_energy(state.chord, chain.lengths, self.ribbon_stiffness, state.k)
        pull = 2.0 * (d_chord @ chain.holds)  # the chord is twice the height
        grad += pull * state.run
        return float(chain.counts @ joint + energy.sum()), grad, pull

    def terms(self, phi: Array) -> tuple[float, Array]:
        """The energy at ``phi`` and its gradient."""
        return self.energy(self.chain.state(phi))[:2]

    def energy_hessian(self, state: _State, pull: Array) -> Array:
        """The energy's Hessian at ``state`` (``pull`` as :meth:`energy` gives it): its upper
        triangle, in Fortran's order (zeros below), which is all the factorization reads."""
        chain = self.chain
        turning = chain.counts * _joint_stiffness(chain.turn(state.phi), self.boundary_stiffness, chain.joints,
                                                  self.caps)
        stiffness = 4.0 * _ribbon_stiffness(state.chord, chain.lengths, self.ribbon_stiffness, state.k)
        hessian = chain.held_stiffness(stiffness, state.run)
        diagonal = -pull * state.rise
        diagonal[1:] += turning[1:-1]
        diagonal[:-1] += turning[1:-1]
        diagonal[[0, -1]] += 4.0 * turning[[0, -1]]
        n = len(state.phi)
        entries = hessian.reshape(-1, order="F")  # a view: entry (i, j) at i + j n
        entries[:: n + 1] += diagonal  # the diagonal, and the joints' above it
        entries[n :: n + 1] -= turning[1:-1]
        return hessian

    def _stretch(self, nodes: Array) -> Array:
        """The right end's offset from where it is pulled to."""
        return np.array([nodes[-1, 0] - self.target, nodes[-1, 1]])

    @staticmethod
    def _stretch_jacobian(run: Array, rise: Array) -> Array:
        return np.vstack([-rise, run])

    def _slack(self, nodes: Array, chords: Array) -> Array:
        """Each ribbon's length less its chord, and the inner nodes' heights."""
        return np.concatenate([self.chain.lengths - chords, nodes[1:-1, 1]])

    def _slack_jacobian(self, run: Array) -> Array:
        return self.chain.slack_rows * run

    # SLSQP's functions of the directions, each making only what it needs.
    def stretch(self, phi: Array) -> Array:
        return self._stretch(self.chain.nodes(phi))

    def stretch_jacobian(self, phi: Array) -> Array:
        return self._stretch_jacobian(self.chain.steps * np.cos(phi), self.chain.steps * np.sin(phi))

    def slack(self, phi: Array) -> Array:
        nodes = self.chain.nodes(phi)
        return self._slack(nodes, self.chain.chords(nodes))

    def slack_jacobian(self, phi: Array) -> Array:
        return self._slack_jacobian(self.chain.steps * np.cos(phi))

    def at(self, phi: Array) -> _Point:
        state = self.chain.state(phi)
        energy, gradient, pull = self.energy(state)
        return _Point(energy, gradient, self._stretch(state.nodes), self._stretch_jacobian(state.run, state.rise),
                      self._slack(state.nodes, state.chord), self._slack_jacobian(state.run), state, pull)

    def guards(self, phi: Array) -> tuple[Array, Array]:
        """Newton's step keeps each capped joint past its bend (the moment's argument
        ``EI turn / (step M_c)`` beyond :data:`BEND` either way, the moment near its cap and
        the energy nearly straight) from turning back beyond :data:`BACK_TO` on its side:
        the quadratic model sees no bend there, and a step past it finds the joint stiff
        (:mod:`kiri_inverse.core.sqp`'s guards)."""
        chain = self.chain
        rows = chain.turning
        turn = chain.turn(phi)
        per_turn = self.boundary_stiffness / (chain.joints * self.lateral / chain.unbraced)  # 0 where uncapped
        argument = per_turn * turn
        past = np.abs(argument) > BEND
        side = np.sign(argument[past])
        return side * argument[past] - BACK_TO, (side * per_turn[past])[:, None] * rows[past]

    def hessian(self, phi: Array, point: _Point, y: Array, z: Array) -> Array:
        # The constraints are sums of the segments' steps cos phi or steps sin phi: their
        # second derivatives are diagonal.
        ribbons = len(self.chain.lengths)
        sine = y[1] - 2.0 * (z[:ribbons] @ self.chain.holds) + z[ribbons:] @ self.chain.above
        hessian = self.energy_hessian(point.state, point.pull)  # the upper triangle, in Fortran's order
        hessian.reshape(-1, order="F")[:: len(phi) + 1] += y[0] * point.state.run + sine * point.state.rise
        return hessian


@dataclass(frozen=True)
class Mechanics:
    """The mechanics model's solution at one strain.

    Attributes
    ----------
    predicted : Predicted
        The surface, as the affine model gives it (``moduli``: each ribbon's k, 0 where it
        is taut and flat; ``k``, ``r``: the ribbons' means; ``force``: the reaction between
        the clamps, N).
    boundary : (n, 2) float
        The deformed boundary, both halves, in z = 0 (mm, centred).
    energy : float
        The minimum energy (N mm).
    constraint_error : float
        The largest violation of the constraints at the solution (mm).
    phi : (N,) float
        The boundary chain's directions.
    sag : float
        How far the upper boundary's middle (x = 0) lies off the straight line through the
        outer ribbons' attachments (mm): negative where the edge between them is concave
        (bows towards the axis), 0 where it is straight.
    minimizer : str
        Which minimizer found it: ``"newton"`` or ``"slsqp"`` (see :func:`solve`).
    """

    predicted: Predicted
    boundary: Array
    energy: float
    constraint_error: float
    phi: Array
    sag: float
    minimizer: str = "slsqp"

    @property
    def taut(self) -> int:
        """How many ribbons are taut (flat): k below :data:`TAUT_K`."""
        return int(np.count_nonzero(self.predicted.moduli < TAUT_K))


def solve(
    boundary: Array,
    stations: Array,
    eps: float,
    ribbons: Ribbons,
    segments: int = 160,
    start: Array | None = None,
    samples: int = 33,
    iterations: int = 1000,
    solver: str = SOLVERS[0],
    cap: float = 1.0,
) -> Mechanics:
    """Solve the mechanics model of a precursor ``boundary`` with ribbons at ``stations``.

    ``boundary`` and ``stations`` are in the same frame (the sheet's, mm). ``start`` is the
    chain's directions to start from (a solution at a nearby strain, :attr:`Mechanics.phi`),
    by default the affine model's boundary. ``cap`` scales the joints' lateral-torsional
    cap on the boundary's in-plane moment (``math.inf``: none), for comparisons with
    the fe model (``scripts/fe_ribbon_ends.py``).

    The minimizer: with ``solver`` ``"newton"`` (the default), Newton's method
    (:func:`_newton`) from the start (a few iterations from a start near the solution, 8 to
    17 from the affine one); where it does not converge, SLSQP takes over as with
    ``"slsqp"``: from the start, and where a given start does not converge, turns a joint
    by more than pi or crosses itself, again from the affine start. ``iterations`` bounds
    SLSQP's; a solution that meets the constraints (to 1e-6 mm) when they run out is kept.

    Raises
    ------
    InfeasibleError
        When ``eps`` is not positive, the chain cannot reach the ends' separation, or the
        minimization fails or ends with the boundary turned past pi at a joint or crossing
        itself.
    """
    one_of(solver, SOLVERS, "solver")
    boundary = np.asarray(boundary, dtype=float)
    centre = 0.5 * (boundary.min(axis=0) + boundary.max(axis=0))
    loop = boundary - centre
    stations = np.sort(np.asarray(stations, dtype=float)) - centre[0]
    stations = stations[(stations > loop[:, 0].min()) & (stations < loop[:, 0].max())]
    chain = _chain(loop, stations, segments)
    span = float(np.ptp(loop[:, 0]))
    target = (1.0 + eps) * span
    if not eps > 0 or target >= chain.steps.sum() * (1 - 1e-9):
        raise InfeasibleError(
            f"strain {eps:.4g} is outside what this precursor takes: (0, {chain.steps.sum() / span - 1:.4g})"
            " (at the limit its boundary is straight)"
        )
    stock, ribbon_width, boundary_width = ribbons.material, ribbons.ribbon_width, ribbons.boundary_width
    young = stock.young_modulus * 1e3  # GPa -> N/mm^2
    t = stock.thickness
    boundary_stiffness = young * t * boundary_width**3 / 12.0
    ribbon_stiffness = young * ribbon_width * t**3 / 12.0
    lateral = cap * lateral_stiffness(stock, boundary_width)
    problem = _Energy(chain, boundary_stiffness, ribbon_stiffness, lateral, target)

    def affine_start() -> Array:
        """The affine model's boundary (as long as the chain), cut again into the chain's
        equal segments: the default start, and the fallback for a given start that fails."""
        r = max(1e-3, _affine_r(chain, target))
        affine = chain.flat * [target / span, r]
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(affine, axis=0), axis=1))])
        even = np.linspace(0.0, arc[-1], segments + 1)
        resampled = np.column_stack([np.interp(even, arc, affine[:, 0]), np.interp(even, arc, affine[:, 1])])
        return np.arctan2(*np.diff(resampled, axis=0)[:, ::-1].T)

    def run(guess: Array):  # noqa: ANN202 - scipy's OptimizeResult
        scale = max(abs(problem.terms(guess)[0]), 1e-9)
        with one_blas_thread():  # SLSQP's small dense calls
            return minimize(
                lambda phi: tuple(np.divide(v, scale) for v in problem.terms(phi)),
                guess,
                jac=True,
                method="SLSQP",
                constraints=[
                    {"type": "eq", "fun": problem.stretch, "jac": problem.stretch_jacobian},
                    {"type": "ineq", "fun": problem.slack, "jac": problem.slack_jacobian},
                ],
                options={"maxiter": iterations, "ftol": 1e-12},
            )

    def violation(phi: Array) -> float:
        return sqp.infeasibility(problem.at(phi))

    newton = _newton(problem, affine_start() if start is None else start) if solver == "newton" else None
    if newton is not None:
        # The reaction between the clamps, dU/d(separation), is the stretch constraint's
        # multiplier, which Newton's method has.
        phi, found, force = newton.x, newton.point, float(newton.y[0])
    else:
        result = run(affine_start() if start is None else start)
        if start is not None and (not result.success or _crossed(chain, result.x)):
            # Not converged from the given start, or looped: try the affine one, keep the better
            # outcome (one that meets the constraints and does not cross itself first, then a
            # converged one, then the lower energy).
            other = run(affine_start())
            result = min((result, other), key=lambda r: (violation(r.x) > 1e-6 or _crossed(chain, r.x),
                                                         not r.success, problem.terms(r.x)[0]))
        phi = result.x
        if not result.success and violation(phi) > 1e-6:
            raise InfeasibleError(f"the mechanics model did not converge at strain {eps:.4g}: {result.message}")
        if _crossed(chain, phi):
            raise InfeasibleError(f"the mechanics model's boundary crosses itself at strain {eps:.4g}")
        found = problem.at(phi)
        # At the minimum the energy's gradient is a combination of the gradients of the
        # constraints that hold (the stretch, the taut ribbons, nodes on the axis): the
        # stretch's share is the reaction.
        holding = np.vstack([found.equality_jacobian, found.inequality_jacobian[found.inequalities < 1e-7]])
        force = float(np.linalg.lstsq(holding.T, found.gradient, rcond=None)[0][0])
    return dataclasses.replace(_surface(chain, phi, eps, found.value, sqp.infeasibility(found), loop, samples,
                                        force=force), minimizer="slsqp" if newton is None else "newton")


def _crossed(chain: _Chain, phi: Array) -> bool:
    """Whether the chain turns a joint by more than pi or crosses itself. A capped joint
    costs only M_cr per radian, so a start far from the solution can settle so (a circle at
    0.05 did, by 4.76 rad at 18 times the energy: its segments would have passed through
    each other); no sheet takes either."""
    from shapely.geometry import LineString

    return bool(np.abs(chain.turn(phi)).max() > np.pi) or not LineString(chain.nodes(phi)).is_simple


def _newton(problem: _Energy, start: Array) -> sqp.Solution | None:
    """Newton's method's minimum of ``problem`` from ``start`` (the chain's directions,
    :func:`kiri_inverse.core.sqp.minimize`), or None where it does not converge within
    :data:`NEWTON_ITERATIONS` or ends turned past pi at a joint or crossing itself."""
    with one_blas_thread():  # small dense factorizations
        found = sqp.minimize(problem, np.asarray(start, dtype=float), NEWTON_ITERATIONS)
    return found if found.success and not _crossed(problem.chain, found.x) else None


def lateral_stiffness(stock: Material, width: float) -> float:
    """``pi sqrt(E I_z G J)`` of a strip ``width`` wide (N mm^2): over its unbraced length
    ``L_u``, its lateral-torsional buckling moment (the largest in-plane moment it carries)."""
    young = stock.young_modulus * 1e3
    t = stock.thickness
    shear = young / (2.0 * (1.0 + stock.poisson_ratio))
    torsion = width * t**3 / 3.0 * max(1.0 - 0.63 * t / width, 0.0)
    return float(np.pi * np.sqrt(young * width * t**3 / 12.0 * shear * torsion))


def _affine_r(chain: _Chain, target: float) -> float:
    """The across scale that keeps the chain's length when its span becomes ``target``."""
    half = np.vstack([chain.flat, chain.flat[::-1][1:-1] * [1, -1]])
    return perimeter_preserving_scale(half, target / float(np.ptp(chain.flat[:, 0])), fixed_axis=0)


def _surface(chain: _Chain, phi: Array, eps: float, energy: float, error: float, loop: Array,
             samples: int, force: float) -> Mechanics:
    nodes = chain.nodes(phi)
    nodes[:, 0] -= 0.5 * nodes[-1, 0]  # centred on the ends' middle
    held = chain.attachments(nodes)  # the ribbons' upper ends
    x_attach, chord = held[:, 0], 2.0 * held[:, 1]
    ratio = np.minimum(chord / chain.lengths, 1.0)
    k = moduli_from_chord_ratios(ratio)
    u = chain.stations
    slope_a = np.gradient(rise(chain.lengths, k), u) if len(u) > 1 else np.zeros_like(u)
    slope_f = np.gradient(x_attach, u) if len(u) > 1 else np.ones_like(u)
    cos_tilt = np.clip(-slope_a / np.where(slope_f > 1e-9, slope_f, 1e-9), -1.0, 1.0)
    deformed = np.vstack([nodes, nodes[::-1][1:-1] * [1, -1]])
    rows, backbone, amplitude, cos_tilt = place_ribbons(x_attach, np.zeros_like(u), chain.lengths, k, cos_tilt,
                                                        np.ones_like(u), samples, deformed)
    precursor = np.vstack([chain.flat, chain.flat[::-1][1:-1] * [1, -1]])
    precursor = precursor + [loop[:, 0].min(), 0.0]
    vertices, faces = close_ends(rows, u, precursor, deformed, samples)
    predicted = Predicted(
        vertices=vertices, faces=faces, stations=u, lengths=chain.lengths, rises=amplitude,
        tilts=np.arccos(cos_tilt), backbone=backbone, ribbons=rows, k=float(np.mean(k)),
        r=float(np.mean(ratio)), eps=float(eps), moduli=k, force=force,
    )
    outer = held[[np.argmin(u), np.argmax(u)]]
    x, y = nodes[:, 0], nodes[:, 1]
    cross = np.flatnonzero((x[:-1] <= 0.0) & (x[1:] > 0.0))  # where the upper boundary passes x = 0
    j = cross[np.argmax(y[cross])]
    middle = y[j] + (y[j + 1] - y[j]) * (0.0 - x[j]) / (x[j + 1] - x[j])
    sag = middle - np.interp(0.0, outer[:, 0], outer[:, 1])
    return Mechanics(predicted=predicted, boundary=deformed, energy=energy, constraint_error=error, phi=phi,
                     sag=float(sag))


@dataclass(frozen=True)
class ForceCurve:
    """Reaction force against strain: the derivative of the minimum energy with respect to
    the ends' separation (N, the solutions' ``predicted.force``); how many ribbons are
    still taut (flat) at each strain, which shows the order they buckle in; and the upper
    edge's sag (:attr:`Mechanics.sag`, mm)."""

    strain: Array
    energy: Array
    force: Array
    taut: npt.NDArray[np.intp]
    sag: Array


def force_curve(
    boundary: Array,
    stations: Array,
    strains: npt.ArrayLike,
    ribbons: Ribbons,
    segments: int = 120,
    solver: str = SOLVERS[0],
) -> ForceCurve:
    """Solve the mechanics model along ``strains`` (ascending), each (with ``solver``, see
    :func:`solve`) from the line through the last two solutions (from the last one at the
    second strain, from the affine start at the first)."""
    strains = np.asarray(strains, dtype=float)
    solutions: list[Mechanics] = []
    for i, eps in enumerate(strains):
        start = None if i == 0 else solutions[-1].phi
        if i > 1:  # the solution's trend with strain, carried on
            start = start + (solutions[-1].phi - solutions[-2].phi) * (eps - strains[i - 1]) / (strains[i - 1] - strains[i - 2])
        solutions.append(solve(boundary, stations, eps, ribbons, segments, start=start, solver=solver))
    return ForceCurve(strain=strains, energy=np.array([m.energy for m in solutions]),
                      force=np.array([m.predicted.force for m in solutions]),
                      taut=np.array([m.taut for m in solutions]), sag=np.array([m.sag for m in solutions]))


def critical_strain(
    boundary: Array,
    stations: Array,
    bracket: tuple[float, float],
    ribbons: Ribbons,
    segments: int = 120,
    tolerance: float = 2e-3,
    cap: float = 1.0,
) -> float:
    """The strain past which a concave upper edge is straight: where its sag reaches 0.

    Bisects ``bracket`` (strains at which the edge is still concave and no longer is) to
    ``tolerance`` (:func:`kiri_inverse.core.numeric.bisect`), each strain solved once: the
    bracket's ends from the affine start, every other from the solution at the nearest
    strain solved before it; ``cap`` as for :func:`solve`.

    Raises
    ------
    InfeasibleError
        When ``bracket`` does not bracket the sag's change of sign.
    """
    solved: dict[float, Mechanics] = {}

    def sag(eps: float) -> float:
        if eps not in solved:
            near = min(solved, key=lambda done: abs(done - eps), default=None)
            solved[eps] = solve(boundary, stations, eps, ribbons, segments,
                                start=None if len(solved) < 2 else solved[near].phi, cap=cap)
        return solved[eps].sag

    low, high = bracket
    if not (sag(low) < 0.0 <= sag(high)):
        raise InfeasibleError(f"the upper edge does not turn straight between strains {low:.4g} and {high:.4g}")
    return bisect(sag, low, high, tolerance)
