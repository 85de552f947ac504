"""The finite-element engine of kiri-inverse: OpenSeesPy, with the sheet's strips as
3D corotational beams.

A strip of the sheet (a discrete ribbon, or the boundary ribbon) is a chain of
``elasticBeamColumn`` elements with OpenSees's ``Corotational`` transformation (large
displacements and rotations, small strains) and its real rectangular section
(:func:`section`: both bending stiffnesses and the torsion of a thin rectangle). The
material is linear elastic (E, nu, thickness of a
:class:`~kiri_inverse.fabrication.material.Material`).

What is validated, against closed forms (``tests/forward/test_fe.py``,
``scripts/fe_ribbon.py``, ``outputs/fe-ribbon.md``): one pinned ribbon
(:func:`pinned_ribbon`), its Euler load and, past it, its rise, end force and shape
against the elastica; and the stability check (:meth:`_Model.lowest_eigenvalues`) on a
straight ribbon, whose lowest stiffness eigenvalue falls as ``1 - P / P_E``. The whole
sheet as cut is :mod:`kiri_inverse.forward.fe_sheet` (the
``fe`` forward model); ``docs/DEVELOPMENT.md`` (the finite-element reference) says where
it stands.

OpenSeesPy is an optional extra: ``pip install -e ".[fe]"``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
import numpy.typing as npt

from ..defaults import FE_IMPERFECTION, FE_RIBBON_SEGMENTS
from ..errors import InfeasibleError, OptionError
from ..fabrication.material import Material

__all__ = ["RibbonState", "pinned_ribbon", "section"]

Array = npt.NDArray[np.float64]

#: Newton's convergence test: the displacement increment's norm (mm), and its iterations.
TOLERANCE, ITERATIONS = 1e-8, 40
#: Newton's variants tried in turn at a load step until one converges.
ALGORITHMS = (("Newton",), ("NewtonLineSearch", "-type", "Bisection"), ("KrylovNewton",))
#: How many times a load step may be halved before the run gives up.
HALVINGS = 8
#: The penalty that holds the stability check's constraints (N/mm: rigid beside the
#: strips' axial stiffness, a few hundred N/mm, and small enough that the largest
#: eigenvalues it makes leave the lowest to 1e-10), and the pattern of its held degrees of
#: freedom (a tag no load pattern reaches).
STABILITY_PENALTY, _HELD_PATTERN = 1e6, 10**6


def _engine():  # the module openseespy.opensees
    try:
        import openseespy.opensees as ops
    except ImportError as error:  # pragma: no cover - depends on the installation
        raise OptionError("the finite-element engine needs OpenSeesPy: pip install -e '.[fe]'") from error
    except RuntimeError as error:  # pragma: no cover - OpenSeesPy raises this when its library fails to load
        raise OptionError("OpenSeesPy is installed but did not load: it needs the system's BLAS and LAPACK"
                          " (Debian: apt install libblas3 liblapack3)") from error
    return ops


def section(width: float, material: Material) -> tuple[float, float, float, float, float, float]:
    """A strip's section for ``elasticBeamColumn``: ``A, E, G, J, Iy, Iz`` (N, mm).

    ``width`` lies in the sheet's plane, the thickness across it. With the elements'
    local x-z plane holding the sheet's normal (``vecxz`` = z), local y is in the plane:
    ``Iy = w t^3 / 12`` is the soft, out-of-plane bending, ``Iz = t w^3 / 12`` the stiff,
    in-plane one; ``J = w t^3 / 3 (1 - 0.63 t / w)`` (thin rectangle).
    """
    young = material.young_modulus * 1e3  # GPa -> N/mm^2
    t = material.thickness
    thin, wide = min(width, t), max(width, t)
    torsion = wide * thin**3 / 3.0 * (1.0 - 0.63 * thin / wide)
    shear = young / (2.0 * (1.0 + material.poisson_ratio))
    return width * t, young, shear, torsion, width * t**3 / 12.0, t * width**3 / 12.0


class _Model:
    """One OpenSees model: its nodes, its beams and the analysis' set-up."""

    def __init__(self) -> None:
        self.ops = _engine()
        self.ops.wipe()
        self.ops.logFile(os.devnull, "-noEcho")  # the engine's own messages; failures raise here
        self.ops.model("basic", "-ndm", 3, "-ndf", 6)
        self.ops.geomTransf("Corotational", 1, 0.0, 0.0, 1.0)
        self.nodes = 0
        self.elements = 0

    def node(self, point: Sequence[float]) -> int:
        self.nodes += 1
        self.ops.node(self.nodes, *map(float, point))
        return self.nodes

    def beam(self, a: int, b: int, properties: Sequence[float]) -> None:
        self.elements += 1
        self.ops.element("elasticBeamColumn", self.elements, a, b, *properties, 1)

    def chain(self, tags: Sequence[int], properties: Sequence[float]) -> None:
        for a, b in pairwise(tags):
            self.beam(a, b, properties)

    def position(self, tag: int) -> Array:
        return np.add(self.ops.nodeCoord(tag), self.ops.nodeDisp(tag)[:3])

    def analysis(self) -> None:
        ops = self.ops
        ops.system("UmfPack")
        ops.numberer("RCM")
        ops.constraints("Transformation")
        ops.test("NormDispIncr", TOLERANCE, ITERATIONS)
        ops.algorithm("Newton")

    def lowest_eigenvalues(self, count: int = 1, held: Sequence[tuple[int, int]] = ()) -> Array:
        """The ``count`` lowest eigenvalues of the tangent stiffness at the current state
        (its symmetric part; N/mm and N mm per radian mixed, so only their signs compare),
        the degrees of freedom ``held`` (``(node, dof)``) kept where they are. All are
        positive at a stable equilibrium; one falls below zero where the state is not
        stable, as a straight strip's past its Euler load (``K - P K_g``, singular at
        ``P_E``). The matrix is formed whole, by the engine's dense system (a few seconds
        at 3000 degrees of freedom): the engine's own eigenvalue solvers give those of
        the least magnitude, which miss an unstable state's (measured: a circle whose
        ribbons stay squeezed flat past their Euler loads, +9.8e-4 against -1.52).
        It takes one step of its own analysis (which corrects the state by its residual's
        step) and removes that analysis: set one up again to go on."""
        from scipy.linalg import eigh

        ops = self.ops
        ops.timeSeries("Constant", _HELD_PATTERN)
        ops.pattern("Plain", _HELD_PATTERN, _HELD_PATTERN)
        for node, dof in held:
            ops.sp(node, dof, ops.nodeDisp(node, dof))
        ops.wipeAnalysis()
        ops.numberer("RCM")
        ops.constraints("Penalty", STABILITY_PENALTY, STABILITY_PENALTY)
        ops.system("FullGeneral")
        ops.test("FixedNumIter", 1)
        ops.algorithm("Linear")
        ops.integrator("LoadControl", 0.0)
        ops.analysis("Static")
        ops.analyze(1)  # forms the tangent (and corrects the state by its residual's step)
        entries = np.asarray(ops.printA("-ret"), dtype=float)
        size = math.isqrt(entries.size)
        stiffness = entries.reshape(size, size)
        ops.remove("loadPattern", _HELD_PATTERN)
        ops.remove("timeSeries", _HELD_PATTERN)
        ops.wipeAnalysis()
        return eigh(0.5 * (stiffness + stiffness.T), eigvals_only=True, subset_by_index=[0, count - 1])

    def step(self, increment: float, control: tuple[int, int] | None = None) -> bool:
        """One load step (displacement control of ``control`` = (node, dof) if given)."""
        ops = self.ops
        if control:
            ops.integrator("DisplacementControl", *control, increment)
        else:
            ops.integrator("LoadControl", increment)
        ops.analysis("Static")
        return self._solve(lambda: ops.analyze(1))

    def _solve(self, analyze: Callable[[], int], algorithms: Sequence[Sequence] = ALGORITHMS) -> bool:
        """``analyze`` with each of ``algorithms`` in turn until one converges."""
        for algorithm in algorithms:
            self.ops.algorithm(*algorithm)
            if analyze() == 0:
                return True
        return False


@dataclass(frozen=True)
class RibbonState:
    """One pinned ribbon at an end shortening: its chord ratio, midpoint rise (mm), the
    force between its ends (N) and its nodes' positions ``(n, 3)`` (along x, rising in z)."""

    chord_ratio: float
    rise: float
    force: float
    shape: Array


def pinned_ribbon(
    length: float,
    width: float,
    material: Material,
    chord_ratios: Sequence[float],
    segments: int = FE_RIBBON_SEGMENTS,
    imperfection: float = FE_IMPERFECTION,
) -> list[RibbonState]:
    """One ribbon, pinned at both ends, its ends pushed together to each of ``chord_ratios``
    (descending) by displacement control, ``segments`` elements long, starting from a
    half-sine of ``imperfection`` times its length out of the plane (towards +z).

    One end is held in x, y and z, the other in y and z; both are free to turn about the
    ribbon's soft axis (out of the plane) and held about the other two.
    """
    model = _Model()
    ops = model.ops
    xs = np.linspace(0.0, length, segments + 1)
    tags = [model.node((x, 0.0, imperfection * length * np.sin(np.pi * x / length))) for x in xs]
    model.chain(tags, section(width, material))
    ops.fix(tags[0], 1, 1, 1, 1, 0, 0)
    ops.fix(tags[-1], 0, 1, 1, 1, 0, 0)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(tags[-1], -1.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    model.analysis()
    most = length / (4 * segments)
    # The first step no more than a few times the shortening the imperfection's own bow
    # takes up (pi^2 w0^2 / 4L): a longer one lands Newton on the straight, squeezed branch.
    step = min(most, np.pi**2 * (imperfection * length) ** 2 / length)
    states, shortening = [], 0.0
    for ratio in chord_ratios:
        target = (1.0 - ratio) * length
        while target - shortening > 1e-12 * length:
            if model.step(-min(target - shortening, step), (tags[-1], 1)):
                shortening, step = -ops.nodeDisp(tags[-1], 1), min(2.0 * step, most)
            elif step > most / 2 ** (2 * HALVINGS):
                step /= 2.0
            else:
                raise InfeasibleError(f"the pinned ribbon did not converge at chord ratio {1 - shortening / length:.4g}")
        ops.reactions()
        shape = np.array([model.position(tag) for tag in tags])
        states.append(RibbonState(1.0 - shortening / length, float(shape[:, 2].max()),
                                  abs(ops.nodeReaction(tags[0], 1)), shape))
    ops.wipe()
    return states
