"""The sheet as cut, simulated by the finite-element engine (:mod:`kiri_inverse.forward.fe`)
and pulled at its grip tabs: the ``fe`` forward model.

The boundary ribbon is a chain of beams along its centre line (the outline offset inward
by b / 2), each discrete ribbon one along its station from the boundary ribbon's inner
edge to the other (the cut's length), joined to the centre line by an element
:data:`RIGID` times stiffer; the boundary ribbon's nodes that the grip tabs reach
(within b / 2 of :func:`kiri_inverse.fabrication.sheet.default_tabs`) are clamped: at the
low-x end held, at the other tied rigidly to one grip node that moves along x only. Each
ribbon starts from a half-sine out of the plane on the side it should pop to. The grip's
travel is followed by displacement control (Newton from the tangent's prediction, the
step doubled while it converges, halved when it does not). Where a step does not converge
however it is halved (the static path stops: a limit point or a branch the sheet leaves),
a damped transient carries it on (:meth:`_SheetModel.bridge`: the grip moved a little
farther and held, every node given a mass and damped, until the sheet is at rest) and the
static path resumes from there. At the strain asked, the shape is checked to be a stable
equilibrium (the lowest eigenvalue of the tangent stiffness, the grip held); where it is
not, every node is pushed by a small random force and the same damped transient brings
the sheet to rest, the grip held (:meth:`_SheetModel.settle`), and it is checked again:
the strains of both kinds of snap are the shape's ``snaps``. A run that does not reach
the strain asked raises, with the strain it reached, and gives no shape.

Where it stands is in ``docs/DEVELOPMENT.md`` (the finite-element reference) and the
README's table: with the cut file's necked tabs it reaches the paper's strains on the
square and the circle, not on the biconcave sheet.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..core.elastica import moduli_from_chord_ratios
from ..core.geometry import chords
from ..defaults import FE_SHEET_IMPERFECTION, FLAT_RISE, RIBBON_SAMPLES
from ..errors import InfeasibleError
from ..fabrication.ribbons import Ribbons
from ..fabrication.sheet import held_by
from .affine import Path, Predicted, close_ends
from .fe import TOLERANCE, _Model, section

Array = npt.NDArray[np.float64]

#: How many times stiffer than the ribbon the element joining it to the boundary ribbon is.
RIGID = 100.0
#: Load steps to the strain, largest element along the boundary ribbon (mm), elements per ribbon.
STEPS, ELEMENT, SEGMENTS = 40, 2.0, 8
#: Newton's iterations at a step: more let it wander to another branch of the path (at 40
#: a step of the paper's circle at strain 0.055 landed where the grip's force is 18 % lower).
SHEET_ITERATIONS = 20
#: How many times a step may be halved before the static path stops there.
HALVINGS = 10
#: The damped transient bridge where the static path stops (:meth:`_SheetModel.bridge`):
#: how many a run may take, the grip's travel in one (a share of the nominal step) and
#: over how long (s), every node's mass on each degree of freedom (N s^2 / mm), the
#: mass-proportional damping (1 / s), Newmark's gamma and beta (dissipative: the average
#: acceleration, 0.5 and 0.25, ran away), the solution algorithm, its tolerance on the
#: displacement increment (mm) and its iterations at a time step (Krylov-accelerated
#: Newton to 1e-6: plain Newton to 1e-8 failed at every other step where the square's
#: path stopped, with the tabs before the necked ones; Newton to 1e-6 first, Krylov
#: where it failed, took a third of the CPU at the circle's stop at 0.240 (134 time steps
#: and 4012 iterations against 674 and 22425, the same end within 2e-8 of the clamps'
#: force), but on the spheroid's Eq. 4 design its second bridge did not settle (the run
#: gave up at 0.2918 after 36 minutes), where Krylov alone carried it past three stops
#: to 0.30 in 23 minutes beside other runs; a tolerance of 1e-5 was no faster than 1e-6;
#: the static path after a bridge converges to
#: :data:`~kiri_inverse.forward.fe.TOLERANCE` again), the
#: first, the shortest and the longest time step (s), how much longer the step after one
#: that converges is (1.5: a doubled step failed every other time), the largest move of
#: any node (mm) in a longest step that counts as settled, the most time steps before the
#: bridge gives up, and the static path's first step after it (a share of the nominal step).
BRIDGES, BRIDGE_TRAVEL, BRIDGE_RAMP, AFTER_BRIDGE = 8, 0.25, 0.02, 1 / 16
BRIDGE_MASS, BRIDGE_DAMPING, BRIDGE_NEWMARK = 1e-6, 1e3, (0.6, 0.3025)
BRIDGE_ALGORITHMS, BRIDGE_TOLERANCE, BRIDGE_ITERATIONS = (("KrylovNewton",),), 1e-6, 30
BRIDGE_FIRST, BRIDGE_SHORTEST, BRIDGE_LONGEST, BRIDGE_GROWTH = 1e-3, 1e-9, 64.0, 1.5
BRIDGE_SETTLED, BRIDGE_STEPS = 1e-5, 800
#: Where the shape at the strain asked is no stable equilibrium (:meth:`_SheetModel.stability`
#: below zero) it is settled (:meth:`_SheetModel.settle`), up to :data:`SETTLINGS` times:
#: every node pushed by a random force (each of x, y and z normal, this spread in N, this
#: seed) over the bridge's ramp, then brought to rest by the bridge's damped transient with
#: the grip held. Measured on the vase's Eq. 4 design: pushes of 1e-4 and 1e-6 N both came
#: to rest at the same shape (2.33 mm from the unstable one), a stable one.
SETTLE_PUSH, SETTLE_SEED, SETTLINGS = 1e-4, 1, 3
_PUSH_PATTERN = 10**6 + 1  # the push's load pattern: a tag no other pattern reaches


class _SheetModel(_Model):
    """The engine's model with a grip node: the tab's clamped nodes tied rigidly to it."""

    grip = 0
    pattern = 1  # the load pattern of the grip's force (its load factor is that force, N)
    fixed: Sequence[int] = ()  # the clamped nodes at the low-x end

    def analysis(self) -> None:
        super().analysis()
        self.ops.test("NormDispIncr", TOLERANCE, SHEET_ITERATIONS)
        # The grip is a retained node with fixities of its own: OpenSees's transformation
        # of the constraints ignores them (the tied nodes then stay put), Lagrange
        # multipliers do not.
        self.ops.constraints("Lagrange")

    def pull(self, increment: float) -> bool:
        """One step of the grip's travel along x (mm) by displacement control."""
        return self.step(increment, (self.grip, 1))

    def pull_force(self, tag: int, force: float) -> None:
        """Load the grip along x in a new load pattern ``tag`` whose load factor (the
        grip's force, N) starts at ``force``: the static path's pattern."""
        ops = self.ops
        self.pattern = tag
        ops.timeSeries("Linear", tag)
        ops.pattern("Plain", tag, tag)
        ops.load(self.grip, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        ops.setTime(force)  # a static analysis' time is its load factor

    def force(self) -> float:
        """The grip's force (N): the clamped end's reaction along x."""
        self.ops.reactions()
        return -sum(self.ops.nodeReaction(tag, 1) for tag in self.fixed)

    def stability(self) -> float:
        """The lowest eigenvalue of the tangent stiffness with the grip held
        (:meth:`~kiri_inverse.forward.fe._Model.lowest_eigenvalues`); the sheet's analysis
        set up again after it."""
        (lowest,) = self.lowest_eigenvalues(1, [(self.grip, 1)])
        self.analysis()
        return float(lowest)

    def settle(self) -> bool:
        """Take the sheet from an equilibrium that is not stable to one nearby that is: every
        node pushed by a random force (:data:`SETTLE_PUSH`, :data:`SETTLE_SEED`) rising and
        falling over :data:`BRIDGE_RAMP` s, then at rest again by :meth:`bridge`, the grip
        held where it is. False when it does not come to rest."""
        ops = self.ops
        ops.timeSeries("Path", _PUSH_PATTERN, "-time", 0.0, BRIDGE_RAMP / 2, BRIDGE_RAMP, 1e6,
                       "-values", 0.0, 1.0, 0.0, 0.0)
        ops.pattern("Plain", _PUSH_PATTERN, _PUSH_PATTERN)
        random = np.random.default_rng(SETTLE_SEED)
        for node in ops.getNodeTags():
            ops.load(node, *random.normal(0.0, SETTLE_PUSH, 3), 0.0, 0.0, 0.0)
        settled = self.bridge(0.0)
        ops.remove("loadPattern", _PUSH_PATTERN)
        ops.remove("timeSeries", _PUSH_PATTERN)
        return settled

    def bridge(self, travel: float) -> bool:
        """Carry the sheet past a stop of the static path: the grip moved ``travel`` (mm)
        farther in :data:`BRIDGE_RAMP` s and held, with every node given a mass and
        damped, until a step of :data:`BRIDGE_LONGEST` s moves no node by
        :data:`BRIDGE_SETTLED`; then the grip's force pattern again, from the force the
        clamps hold. False when it does not settle within :data:`BRIDGE_STEPS` steps."""
        ops = self.ops
        start = ops.nodeDisp(self.grip, 1)
        ops.remove("loadPattern", self.pattern)
        tag = self.pattern + 1
        ops.setTime(0.0)
        ops.timeSeries("Path", tag, "-time", 0.0, BRIDGE_RAMP, 1e6, "-values", start, start + travel, start + travel)
        ops.pattern("Plain", tag, tag)
        ops.sp(self.grip, 1, 1.0)
        nodes = ops.getNodeTags()
        if self.pattern == 1:  # the first bridge of the run
            for node in nodes:
                ops.mass(node, *[BRIDGE_MASS] * 6)
        ops.rayleigh(BRIDGE_DAMPING, 0.0, 0.0, 0.0)
        ops.wipeAnalysis()
        self.analysis()
        ops.test("NormDispIncr", BRIDGE_TOLERANCE, BRIDGE_ITERATIONS)
        ops.integrator("Newmark", *BRIDGE_NEWMARK)
        ops.analysis("Transient")

        def displacements() -> Array:
            return np.array([ops.nodeDisp(node)[:3] for node in nodes])

        before, time, dt, steps, settled = displacements(), 0.0, BRIDGE_FIRST, 0, False
        while steps < BRIDGE_STEPS and dt >= BRIDGE_SHORTEST:
            if not self._solve(lambda: ops.analyze(1, dt), BRIDGE_ALGORITHMS):  # noqa: B023 - called at once
                dt /= 2.0
                continue
            time, steps = time + dt, steps + 1
            now = displacements()
            if time > BRIDGE_RAMP and dt >= BRIDGE_LONGEST and np.abs(now - before).max() < BRIDGE_SETTLED:
                settled = True
                break
            before = now
            dt = min(BRIDGE_GROWTH * dt, BRIDGE_LONGEST if time >= BRIDGE_RAMP - 1e-12 else BRIDGE_RAMP - time)
        force = self.force()
        ops.remove("loadPattern", tag)
        ops.rayleigh(0.0, 0.0, 0.0, 0.0)
        ops.wipeAnalysis()
        self.pull_force(tag + 1, force)
        self.analysis()
        return settled


@dataclass(frozen=True)
class RibbonEnds:
    """How each ribbon's free part ends at the last strain, the mean of its two ends: what
    tells a pinned end (no moment, the elastica's end angle ``2 asin k``) from a clamped one
    (the moment ``EI 8 k K / L`` of a clamped strip, no angle).

    Attributes
    ----------
    force : (q,) float
        The magnitude of the force on the end (N) (the pinned elastica's ``4 EI K^2 / L^2``;
        a clamped strip's is 4 times that).
    moment : (q,) float
        The out-of-plane bending moment there (N mm, its magnitude).
    angle : (q,) float
        The end element's angle to the ribbon's chord (rad).
    """

    force: Array
    moment: Array
    angle: Array


@dataclass(frozen=True)
class Simulation:
    """What the finite-element run gives.

    Attributes
    ----------
    predicted : Predicted
        The shape at the last strain (design frame), ``force`` the clamps' reaction (N);
        its ``path`` (:class:`~kiri_inverse.forward.affine.Path`) each converged step's
        strain, reaction between the clamps, flat ribbons and the upper edge's sag.
    nodes, elements : int
        The model's size.
    ends : RibbonEnds
        How each ribbon ends (in the order of ``predicted.stations``).

    The strains where the static path stopped and a damped transient carried the sheet on
    (:meth:`_SheetModel.bridge`), and the strain asked where its shape was no stable
    equilibrium and was settled (:meth:`_SheetModel.settle`), are ``predicted.snaps``; the
    step after each is the transient's end (a settled shape's at the same strain).
    """

    predicted: Predicted
    nodes: int
    elements: int
    ends: RibbonEnds


@dataclass(frozen=True)
class _Layout:
    """The sheet's strips as nodes of the model (precursor frame of the pattern)."""

    ring: list[int]  # the boundary ribbon's centre-line nodes, once round (closed)
    ring_points: Array  # their flat positions (m, 2)
    outer: Array  # the outline's points beside them (m, 2)
    ribbons: list[list[int]]  # each ribbon's nodes from its low-y root to its high-y one
    free: list[tuple[int, int]]  # where each ribbon's free part starts and ends in that list
    end_elements: list[tuple[int, int]]  # each ribbon's first and last free element
    lengths: Array  # each ribbon's free (cut) length
    stations: Array


def _lay_out(model: _SheetModel, boundary: Array, stations: Array, ribbons: Ribbons, clamps: Sequence[Array],
             pop: Array, element: float, segments: int, imperfection: float) -> _Layout:
    from shapely.geometry import LinearRing, Point, Polygon

    ribbon_width, boundary_width, material = ribbons.ribbon_width, ribbons.boundary_width, ribbons.material

    sheet = Polygon(boundary)
    if not sheet.exterior.is_ccw:
        sheet = Polygon(boundary[::-1])
    centre_line = sheet.buffer(-boundary_width / 2.0)
    inner = sheet.buffer(-boundary_width)
    if centre_line.geom_type != "Polygon" or inner.geom_type != "Polygon" or inner.is_empty:
        raise InfeasibleError("the boundary ribbon leaves no single piece inside the sheet")
    ring_line = LinearRing(centre_line.exterior.coords)
    ring_coords = np.asarray(ring_line.coords)
    inner_coords = np.asarray(inner.exterior.coords)[:-1]
    low_in, high_in = chords(inner_coords, stations)
    low_c, high_c = chords(ring_coords[:-1], stations)
    keep = np.isfinite(low_in) & np.isfinite(low_c) & (high_in - low_in > 0.0)
    stations, pop = stations[keep], pop[keep]
    low_in, high_in, low_c, high_c = low_in[keep], high_in[keep], low_c[keep], high_c[keep]
    # The ring's nodes: every ribbon's two roots, and between them no farther apart than ``element``.
    perimeter = ring_line.length
    roots = np.array([[ring_line.project(Point(u, y)) for y in (lo, hi)]
                      for u, lo, hi in zip(stations, low_c, high_c, strict=True)]).reshape(-1, 2)
    # And where the ring enters, crosses the middle of and leaves each grip tab's hold: a
    # round end overlaps its tab by a fraction of the ring's width, less than an element.
    held = [ring_line.intersection(held_by(tab, boundary_width)) for tab in clamps]
    pieces = [piece for part in held for piece in getattr(part, "geoms", [part]) if piece.length > 0]
    ends = [ring_line.project(Point(c)) for piece in pieces
            for c in (piece.coords[0], piece.interpolate(0.5, normalized=True).coords[0], piece.coords[-1])]
    marks = np.unique(np.concatenate([roots.ravel(), [0.0]]))
    ends = np.array(ends) % perimeter
    ends = ends[np.abs(ends[:, None] - marks[None, :]).min(axis=1) > 0.1 * element] if ends.size else ends
    marks = np.unique(np.concatenate([marks, ends]))
    spans = np.diff(np.append(marks, perimeter))
    params = np.concatenate([m + np.arange(n) * s / n for m, s, n in
                             zip(marks, spans, np.maximum(1, np.ceil(spans / element - 1e-9)).astype(int), strict=True)])
    ring_points = np.array([ring_line.interpolate(p).coords[0] for p in params])
    # The outline beside each ring node: b / 2 outward, across the ring.
    tangent = np.roll(ring_points, -1, axis=0) - np.roll(ring_points, 1, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    outward = np.column_stack([tangent[:, 1], -tangent[:, 0]])  # right of a counter-clockwise ring
    outer = ring_points + 0.5 * boundary_width * outward
    ring = [model.node((x, y, 0.0)) for x, y in ring_points]
    model.chain([*ring, ring[0]], section(boundary_width, material))
    node_of = {round(float(p), 9): tag for p, tag in zip(params, ring, strict=True)}
    ribbon_section = section(ribbon_width, material)
    link = (ribbon_section[0], ribbon_section[1] * RIGID, ribbon_section[2] * RIGID, *ribbon_section[3:])
    ribbons, free, end_elements = [], [], []
    lengths = high_in - low_in
    for (p_lo, p_hi), u, lo, side, length in zip(roots, stations, low_in, pop, lengths, strict=True):
        s = np.linspace(0.0, 1.0, segments + 1)
        bump = side * imperfection * length * np.sin(np.pi * s)
        strip = [model.node((u, lo + length * si, zi)) for si, zi in zip(s, bump, strict=True)]
        root_lo, root_hi = node_of[round(float(p_lo), 9)], node_of[round(float(p_hi), 9)]
        model.beam(root_lo, strip[0], link)
        model.chain(strip, ribbon_section)
        end_elements.append((model.elements - segments + 1, model.elements))
        model.beam(strip[-1], root_hi, link)
        ribbons.append([root_lo, *strip, root_hi])
        free.append((1, len(strip)))
    return _Layout(ring, ring_points, outer, ribbons, free, end_elements, lengths, stations)


def simulate(
    boundary: Array,
    stations: Array,
    eps: float,
    ribbons: Ribbons,
    clamps: Sequence[Array],
    pop: npt.ArrayLike | None = None,
    steps: int = STEPS,
    element: float = ELEMENT,
    segments: int = SEGMENTS,
    imperfection: float = FE_SHEET_IMPERFECTION,
    samples: int = RIBBON_SAMPLES,
    bridges: int = BRIDGES,
    planar: bool = False,
    stability: bool = True,
    settlings: int = SETTLINGS,
) -> Simulation:
    """Pull the sheet as cut to strain ``eps`` and return its shape and path.

    Parameters
    ----------
    boundary : (n, 2) float
        The precursor boundary Gamma^P (the outline as cut, mm).
    stations : (q,) float
        x of the discrete ribbons' centre lines, in the frame of ``boundary``.
    ribbons : Ribbons
        The material and the widths of the discrete and the boundary ribbons.
    clamps : two (p, 2) float
        The grip tabs' outlines at the low-x and high-x ends: the boundary ribbon's
        centre-line nodes within b / 2 of them are clamped.
    pop : (q,) float, optional
        The side each ribbon is seeded to buckle to (+1 up, -1 down); default all up.
    steps : int
        Steps of the grip's travel to ``eps`` at most (each halved, up to :data:`HALVINGS`
        times, when Newton fails).
    element : float
        Largest element along the boundary ribbon (mm).
    segments : int
        Elements along each ribbon's free part.
    imperfection : float
        The ribbons' initial half-sine, a share of their lengths.
    bridges : int
        How many times the run may bridge a stop of the static path (a step that does
        not converge when halved :data:`HALVINGS` times) by a damped transient
        (:meth:`_SheetModel.bridge`); 0: the static path only.
    planar : bool
        Hold the boundary ribbon's centre line in the sheet's plane (z = 0), free to
        twist: a boundary ribbon that cannot buckle sideways, as the mechanics model's
        without its cap (``mechanics.solve(..., cap=math.inf)``); for comparisons.
    stability : bool
        Whether to check that the shape is a stable equilibrium (``predicted.stability``,
        a few seconds; None without it) and settle it where it is not: the tuned design's
        searches leave it out.
    settlings : int
        How many times a shape that is no stable equilibrium may be settled
        (:meth:`_SheetModel.settle`, each a snap at ``eps``); 0: only checked.

    Raises
    ------
    InfeasibleError
        A strain that is not positive, a clamp that holds no node, a run that does not
        converge (the message gives the strain reached) or a shape settled that does not
        come to rest; no shape is returned then.
    """
    from shapely.geometry import Point

    boundary = np.asarray(boundary, dtype=float)
    order = np.argsort(stations)
    stations = np.asarray(stations, dtype=float)[order]
    pop = np.ones(len(stations)) if pop is None else np.sign(np.asarray(pop, dtype=float))[order]
    if not eps > 0:
        raise InfeasibleError(f"strain {eps:.4g} is not positive")
    model = _SheetModel()
    ops = model.ops
    layout = _lay_out(model, boundary, stations, ribbons, clamps, pop, element, segments, imperfection)
    x_low, x_high = boundary[:, 0].min(), boundary[:, 0].max()
    span = x_high - x_low
    held = []
    for outline in clamps:
        tab = held_by(outline, ribbons.boundary_width).buffer(1e-9 * span)
        held.append([tag for tag, p in zip(layout.ring, layout.ring_points, strict=True) if tab.contains(Point(p))])
        if not held[-1]:
            raise InfeasibleError("a grip tab holds no part of the boundary ribbon")
    fixed_end, pulled_end = sorted(held, key=lambda tags: ops.nodeCoord(tags[0], 1))
    for tag in fixed_end:
        ops.fix(tag, 1, 1, 1, 1, 1, 1)
    model.fixed = fixed_end
    model.grip = model.node(np.mean([ops.nodeCoord(tag) for tag in pulled_end], axis=0))
    ops.fix(model.grip, 0, 1, 1, 1, 1, 1)
    for tag in pulled_end:
        ops.rigidLink("beam", model.grip, tag)
    if planar:
        for tag in sorted(set(layout.ring) - set(fixed_end) - set(pulled_end)):
            ops.fix(tag, 0, 0, 1, 0, 0, 0)
    model.pull_force(1, 0.0)
    model.analysis()

    centre = 0.5 * (boundary.min(axis=0) + boundary.max(axis=0))
    strains, forces, flat, sags = [0.0], [0.0], [np.ones(len(layout.stations), bool)], [float("nan")]
    travel = eps * span
    nominal = travel / steps
    # As for one ribbon (pinned_ribbon), the first step small against the imperfection's bow.
    shortest = float(np.min(layout.lengths))
    increment = min(nominal, np.pi**2 * (imperfection * shortest) ** 2 / shortest)
    reached, bridged = 0.0, []

    def record(carried: bool) -> None:  # the path's point where the sheet stands
        strains.append(reached / span)
        # A bridge's end is read from the clamps (the new pattern's load factor is only
        # applied at its first step); a static step's is its load factor, the grip's force.
        forces.append(model.force() if carried else float(ops.getLoadFactor(model.pattern)))
        rises, _ = _rises(model, layout)
        flat.append(rises < FLAT_RISE * layout.lengths)
        sags.append(_sag(model, layout))

    while travel - reached > 1e-9 * travel:
        carried = False
        if model.pull(min(increment, travel - reached)):
            increment = min(2.0 * increment, nominal)
        elif increment > nominal / 2**HALVINGS:
            increment /= 2.0
            continue
        elif len(bridged) < bridges and model.bridge(min(BRIDGE_TRAVEL * nominal, travel - reached)):
            bridged.append(reached / span)
            increment, carried = AFTER_BRIDGE * nominal, True
        else:
            ops.wipe()
            tried = f"; carried past {len(bridged)} stops by a damped transient, not past this one" if bridges else ""
            raise InfeasibleError(f"the finite-element simulation did not converge past strain {reached / span:.4g}"
                                  f" (asked {eps:.4g}{tried})", reached=reached / span)
        reached = ops.nodeDisp(model.grip, 1)
        record(carried)

    def shape() -> tuple[Predicted, RibbonEnds]:  # read before a check, whose step moves the state a little
        path = Path(strains=np.array(strains), forces=np.array(forces), flat=np.array(flat), sags=np.array(sags))
        return _predicted(model, layout, boundary, eps, pop, samples, x_low, centre, bridged, path), \
            _ribbon_ends(model, layout)

    predicted, ends = shape()
    lowest = model.stability() if stability else None
    for _ in range(settlings if stability else 0):
        if lowest > 0.0:
            break
        if not model.settle():
            ops.wipe()
            raise InfeasibleError(f"the finite-element shape at strain {eps:.4g} is no stable equilibrium (its"
                                  f" stiffness' lowest eigenvalue {lowest:.3g}) and did not come to rest when"
                                  " pushed off it", reached=reached / span)
        bridged.append(reached / span)
        record(True)
        predicted, ends = shape()
        lowest = model.stability()
    predicted = dataclasses.replace(predicted, stability=lowest)
    ops.wipe()
    return Simulation(predicted=predicted, nodes=model.nodes, elements=model.elements, ends=ends)


def _rises(model: _Model, layout: _Layout) -> tuple[Array, Array]:
    """Each ribbon's rise (the distance of its free part's middle node from its chord) and
    that middle node's offset from the chord's midpoint ``(q, 3)``."""
    offsets = []
    for tags, (first, last) in zip(layout.ribbons, layout.free, strict=True):
        ends = model.position(tags[first]), model.position(tags[last])
        middle = model.position(tags[(first + last) // 2])
        offsets.append(middle - 0.5 * (ends[0] + ends[1]))
    offsets = np.array(offsets)
    return np.linalg.norm(offsets, axis=1), offsets


def _ribbon_ends(model: _Model, layout: _Layout) -> RibbonEnds:
    """:class:`RibbonEnds` of the sheet as it stands. ``localForce`` of a 3D beam is ``N,
    Vy, Vz, T, My, Mz`` at its first node, then at its second; ``My`` bends it out of the
    sheet (about its soft axis, :func:`~kiri_inverse.forward.fe.section`)."""
    ops = model.ops
    means = []  # each ribbon's (force, moment, angle), the mean of its two ends
    for tags, (first, last), elements in zip(layout.ribbons, layout.free, layout.end_elements, strict=True):
        chord = model.position(tags[last]) - model.position(tags[first])
        chord /= np.linalg.norm(chord)
        ends = []
        for element, at, beside in ((elements[0], 0, (first, first + 1)), (elements[1], 6, (last - 1, last))):
            local = np.asarray(ops.eleResponse(element, "localForce"), dtype=float)[at:at + 6]
            along = model.position(tags[beside[1]]) - model.position(tags[beside[0]])
            turn = np.arccos(np.clip(along @ chord / np.linalg.norm(along), -1.0, 1.0))
            ends.append((np.linalg.norm(local[:3]), abs(local[4]), turn))
        means.append(np.mean(ends, axis=0))
    force, moment, angle = np.array(means).reshape(-1, 3).T
    return RibbonEnds(force=force, moment=moment, angle=angle)


def _sag(model: _Model, layout: _Layout) -> float:
    points = np.array([model.position(tag) for tag in layout.ring])
    upper = layout.ring_points[:, 1] > np.median(layout.ring_points[:, 1])
    x, y = points[upper, 0], points[upper, 1]
    first, last = model.position(layout.ribbons[0][-1]), model.position(layout.ribbons[-1][-1])
    middle_x = 0.5 * (first[0] + last[0])
    pick = np.argsort(np.abs(x - middle_x))[:2]
    y_mid = np.interp(middle_x, np.sort(x[pick]), y[pick][np.argsort(x[pick])])
    line = first[1] + (last[1] - first[1]) * (middle_x - first[0]) / (last[0] - first[0])
    return float(y_mid - line)


def _predicted(model: _Model, layout: _Layout, boundary: Array, eps: float, pop: Array, samples: int,
               x_low: float, centre: Array, bridged: Sequence[float], path: Path) -> Predicted:
    """The deformed sheet as the models' surface: each ribbon from the outline through its
    roots and its free part to the outline again, resampled to ``samples`` points."""
    ring = np.array([model.position(tag) for tag in layout.ring])
    tangent = np.roll(ring, -1, axis=0) - np.roll(ring, 1, axis=0)
    outward = np.column_stack([tangent[:, 1], -tangent[:, 0], np.zeros(len(ring))])
    outward /= np.linalg.norm(outward, axis=1, keepdims=True)
    half = 0.5 * float(np.linalg.norm(layout.outer[0] - layout.ring_points[0]))
    outer = ring + half * outward
    shift = np.array([x_low + (1.0 + eps) * (centre[0] - x_low), centre[1], 0.0])  # where the centre went
    rows, middles, ratios = [], [], []
    first_tag = layout.ring[0]
    for tags, (first, last), length in zip(layout.ribbons, layout.free, layout.lengths, strict=True):
        points = np.array([model.position(tag) for tag in tags])
        ends = [outer[tags[0] - first_tag]], [outer[tags[-1] - first_tag]]
        line = np.vstack([ends[0], points, ends[1]])
        rows.append(_resample(line, samples))
        middles.append(points[(first + last) // 2])
        ratios.append(np.linalg.norm(points[last] - points[first]) / length)
    rows_array = np.array(rows) - shift
    middle = np.array(middles) - shift
    rises, offsets = _rises(model, layout)
    k = moduli_from_chord_ratios(np.minimum(np.array(ratios), 1.0))
    loop = layout.outer - centre
    deformed = (outer - shift)[:, :2]
    vertices, faces = close_ends(rows_array, layout.stations - centre[0], loop, deformed, samples)
    side = np.where(offsets[:, 2] < 0.0, -1.0, 1.0)  # the side each ribbon went, not its seed's
    return Predicted(
        vertices=vertices, faces=faces, stations=layout.stations - centre[0], lengths=layout.lengths,
        rises=side * rises, tilts=np.arctan2(np.abs(offsets[:, 2]), offsets[:, 0]), backbone=middle,
        ribbons=rows_array, k=float(np.mean(k)), r=float(np.mean(np.minimum(ratios, 1.0))), eps=float(eps),
        moduli=k, force=float(path.forces[-1]), pops=pop, snaps=np.array(bridged, dtype=float), path=path,
    )


def _resample(line: Array, samples: int) -> Array:
    """``samples`` points evenly along a polyline's arc length."""
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    t = np.linspace(0.0, s[-1], samples)
    return np.column_stack([np.interp(t, s, line[:, i]) for i in range(3)])
