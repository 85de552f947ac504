"""Defaults and numerical tolerances, kept in one place.

Lengths are millimetres.
"""

from __future__ import annotations

__all__ = [
    "BOUNDARY_WIDTH",
    "CHECK_SAMPLES",
    "CHECK_SEED",
    "FLAT_TOLERANCE",
    "GEODESIC_BAND",
    "MERGE_TOLERANCE",
    "FIT_SAMPLES",
    "RIBBON_SAMPLES",
    "RIBBON_WIDTH",
    "ROUNDNESS",
    "SYMMETRY_TOLERANCE",
    "UNITS",
]

#: Width of the continuous boundary ribbon (paper: 1.5 mm).
BOUNDARY_WIDTH = 1.5
#: Pitch of the parallel cuts, i.e. the width of one discrete ribbon (paper: 1.5 mm).
RIBBON_WIDTH = 1.5
#: Samples along each ribbon of a predicted surface.
RIBBON_SAMPLES = 33
#: Samples along the elastica when a geodesic is fitted.
FIT_SAMPLES = 801
#: Points sampled on each surface for the forward check.
CHECK_SAMPLES = 10000
#: Seed of those samples, so that a check is repeatable.
CHECK_SEED = 0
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
