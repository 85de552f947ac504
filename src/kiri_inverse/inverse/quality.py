"""The quality gate: what makes a design poor enough to say so before it is cut.

- the forward check's shape strays from the target by more than
  :data:`~kiri_inverse.defaults.MAX_DEVIATION` of its length, either way;
- the sheet must stretch by more than :data:`~kiri_inverse.defaults.MAX_STRAIN`;
- a ribbon bends past the material's allowable strain;
- the fe model's shape is no stable equilibrium (its tangent stiffness has an eigenvalue
  below zero: the sheet leaves that shape for another).

Each is a warning of the design (``Design.warnings``, the report's ``warnings``), and
with ``design(strict_quality=True)`` (``--strict``) a refusal.

>>> from kiri_inverse.inverse.quality import quality_warnings
>>> quality_warnings(None, 0.8, None)
['the sheet must stretch by 80.0 %, past 60 %: few sheets take that; a shallower target needs less']
"""

from __future__ import annotations

from ..defaults import MAX_DEVIATION, MAX_STRAIN
from ..fabrication.material import RibbonStrain
from ..forward.affine import Predicted
from ..forward.distance import Distances

__all__ = ["quality_warnings"]


def quality_warnings(distances: Distances | None, eps_re: float, strain: RibbonStrain | None,
                     material_name: str = "the material", shape: Predicted | None = None) -> list[str]:
    """The warnings of a design: its check's ``distances`` (None without the check), the
    strain it is stretched by, its ribbons' bending ``strain`` and the checked ``shape``
    (None without the check), which may be no stable equilibrium (``Predicted.stable``)."""
    warnings = []
    if distances is not None:
        worst = max(distances.to_target_max, distances.to_predicted_max)
        if worst > MAX_DEVIATION * distances.length:
            warnings.append(
                f"the predicted shape strays up to {worst:.2f} mm from the target, "
                f"{100 * worst / distances.length:.1f} % of its length, past {100 * MAX_DEVIATION:g} %"
            )
    if eps_re > MAX_STRAIN:
        warnings.append(f"the sheet must stretch by {100 * eps_re:.1f} %, past {100 * MAX_STRAIN:g} %: few sheets "
                        "take that; a shallower target needs less")
    if strain is not None and strain.exceeded:
        warnings.append(
            f"a ribbon {strain.worst_length:.1f} mm long (at x = {strain.worst_station:.1f} mm in the DXF) bends "
            f"to a peak strain of {100 * strain.worst:.2f} %, past the {100 * strain.allowable:.2f} % allowed for "
            f"{material_name}"
        )
    if shape is not None and shape.stable is False:
        warnings.append(f"the fe model's shape is no stable equilibrium (its stiffness' lowest eigenvalue is "
                        f"{shape.stability:.3g}): the sheet leaves it for another shape")
    return warnings
