"""Defaults and numerical tolerances, kept in one place.

Lengths are millimetres.
"""

from __future__ import annotations

__all__ = [
    "BED",
    "BOUNDARY_WIDTH",
    "CHECK_SAMPLES",
    "CHECK_SEED",
    "DXF_VERSION",
    "FE_IMPERFECTION",
    "FE_RIBBON_SEGMENTS",
    "FE_SHEET_IMPERFECTION",
    "FIT_SAMPLES",
    "FLAT_RISE",
    "FLAT_TOLERANCE",
    "FORK_FACES",
    "FORK_PIECES",
    "GEODESIC_BAND",
    "KERF",
    "LARGE_TARGET",
    "MATERIAL",
    "MAX_COORDINATE",
    "MAX_DEVIATION",
    "MAX_RIBBONS",
    "MAX_STRAIN",
    "MAX_SWEEP_POINTS",
    "MERGE_TOLERANCE",
    "METHODS",
    "MIN_CUT",
    "MIN_FEATURE",
    "MIN_STRAIN",
    "MODELS",
    "PAPER",
    "PAPERS",
    "RIBBON_SAMPLES",
    "RIBBON_WIDTH",
    "ROUNDNESS",
    "SMALL_TARGET",
    "SOLVERS",
    "SWEEP_HEIGHT",
    "SWEEP_KBO",
    "SWEEP_STRAINS",
    "SWEEP_WIDTH",
    "SYMMETRY_TOLERANCE",
    "TAB_LENGTH",
    "TOO_NARROW",
    "TUNE_BUMPS",
    "TUNE_EVALUATIONS",
    "TUNE_ITERATIONS",
    "TUNE_MODELS",
    "TUNE_SAMPLES",
    "TUNE_SEED",
    "TUNE_SEGMENTS",
    "TUNE_STEP",
    "UNITS",
    "WARM_UP_FACES",
]

#: The ways a precursor can be found (``design(method=...)``; the first is the default).
METHODS = ("eq4", "isometric", "tuned")
#: The forward models (``model=...``; the first is the default).
MODELS = ("affine", "mechanics", "fe")
#: The sheet material's preset (:data:`kiri_inverse.fabrication.material.MATERIALS`).
MATERIAL = "pet"
#: Grip tab length along the stretch, and the laser's kerf (mm).
TAB_LENGTH = 15.0
KERF = 0.0
#: The design rules: smallest feature, shortest cut and the laser bed (mm).
MIN_FEATURE = 0.3
MIN_CUT = 1.0
BED = (600.0, 400.0)
#: The DXF version written, the print sheet's paper and the papers it knows (mm, portrait).
DXF_VERSION = "R2010"
PAPER = "a4"
PAPERS = {"a4": (210.0, 297.0), "letter": (215.9, 279.4)}
#: The sweep's precursor family (mm), normalized boundary curvatures and strains.
SWEEP_WIDTH = 40.0
SWEEP_HEIGHT = 60.0
SWEEP_KBO = (-0.8, 0.8, 17)
SWEEP_STRAINS = (0.1, 0.3, 0.5)
#: Width of the continuous boundary ribbon (paper: 1.5 mm).
BOUNDARY_WIDTH = 1.5
#: Pitch of the parallel cuts, i.e. the width of one discrete ribbon (paper: 1.5 mm).
RIBBON_WIDTH = 1.5
#: The quality gate (:mod:`kiri_inverse.inverse.quality`): the largest deviation of the
#: checked shape from the target, as a share of its length, and the largest strain to
#: stretch by, before a design is warned about (and with ``--strict`` refused).
MAX_DEVIATION = 0.05
MAX_STRAIN = 0.6
#: A refusal of a target smaller than SMALL_TARGET or larger than LARGE_TARGET across
#: (mm, as read) asks whether its unit is right: most often a file in inches or metres
#: read as millimetres.
SMALL_TARGET = 20.0
LARGE_TARGET = 2000.0
#: The most discrete ribbons a pattern is laid out with, and the most points of a sweep:
#: beyond, the work is refused at once with the number (a mistyped width or grid).
MAX_RIBBONS = 10_000
MAX_SWEEP_POINTS = 10_000
#: The largest coordinate of a target (mm, as read): a kilometre; and the smallest strain
#: a precursor is stretched by (below it nothing buckles that a number can tell).
MAX_COORDINATE = 1e6
MIN_STRAIN = 1e-6
#: An Eq. 4 precursor narrower than this share of its target along the stretch, when it
#: leaves no room for a pattern, is explained as a target too deep for its outline.
TOO_NARROW = 0.2
#: Samples along each ribbon of a predicted surface.
RIBBON_SAMPLES = 33
#: Samples along the elastica when a geodesic is fitted.
FIT_SAMPLES = 801
#: Points sampled on each surface for the forward check.
CHECK_SAMPLES = 10000
#: Seed of those samples, so that a check is repeatable.
CHECK_SEED = 0
#: Targets of more faces than this are loaded while a second thread imports what the later
#: steps need (``inverse.design.warm_up``); smaller ones load too fast to hide the imports.
WARM_UP_FACES = 300_000
#: The check of a target of more faces than this builds the target's tree in forked child
#: processes (``forward.distance.ForkedSurface``), one a CPU but at most ``FORK_PIECES``,
#: not on a second thread (unless the design searches: see ``inverse.design``).
FORK_FACES = 100_000
FORK_PIECES = 4
#: The tuned design (``method="tuned"``): how many hat functions shape the ribbons' length
#: factor, how many solves of the mechanics model its Nelder-Mead searches may make
#: together, with how many chain segments and SLSQP iterations, their first step in each
#: factor's log and the way each search's first simplex leans (one search each, from the
#: same start, sharing the solves), and the points sampled on each surface (with their
#: seed, other than the check's) for the distance they minimize.
TUNE_BUMPS = 5
TUNE_EVALUATIONS = 160
TUNE_SEGMENTS = 80
TUNE_ITERATIONS = 200
#: The forward models a tuned design can be tuned under (the first is the default).
TUNE_MODELS = ("mechanics", "fe")
#: The mechanics model's minimizers (:func:`kiri_inverse.forward.mechanics.solve`; the first
#: is the default).
SOLVERS = ("newton", "slsqp")
TUNE_STEP = 0.15
TUNE_LEANS = (1.0, -1.0)
TUNE_SAMPLES = 3000
TUNE_SEED = 7
#: A geodesic less than this much longer than its chord (relative) means a flat target.
FLAT_TOLERANCE = 1e-6
#: An outline whose second principal spread is above this share of the first is round:
#: its stretch axis is ambiguous.
ROUNDNESS = 0.95
#: Largest stray of the outline's mid-line from y = 0, as a share of its length.
SYMMETRY_TOLERANCE = 0.01
#: Vertices on one point of a grid of this spacing (a share of the target's size) are one vertex.
MERGE_TOLERANCE = 1e-9
#: Half-width of the band of the target the geodesic is first solved on, over its length.
GEODESIC_BAND = 0.02
#: Millimetres per unit of the target file.
UNITS = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}

# The finite-element engine (kiri_inverse.forward.fe): elements along a ribbon, and its
# initial half-sine out of the plane (a share of its length). 80 elements and 1e-4 put a
# pinned ribbon's rise within 0.01 % and its end force within 0.05 % of the elastica's
# (outputs/fe-ribbon.md); the force falls short by about the imperfection over the rise.
FE_RIBBON_SEGMENTS = 80
FE_IMPERFECTION = 1e-4
# The fe model's (kiri_inverse.forward.fe_sheet) seed of each ribbon of the sheet: there the
# boundary ribbon's twist turns the ribbons' roots, and 1e-4 did not hold them to their
# side (the shipped vase at 16 elements a ribbon: 41 of 59 went down); with 1e-3 every one
# went up at 8 and at 16 elements a ribbon, the grip's force 0.1 % below 1e-4's.
FE_SHEET_IMPERFECTION = 1e-3
# A ribbon whose rise is below this share of its length counts as still flat (the fe
# model's path of which ribbons have buckled; the side and the mode of the others).
FLAT_RISE = 0.02
