"""kiri-inverse: from a target 3D surface to a kirigami sheet a laser can cut.

The method is that of Hong, Chi, Li, Zhu and Yin, "Boundary curvature guided
shape-programming kirigami sheets", Nature Communications 13, 530 (2022).
The pipeline, one module per step: :mod:`load` -> :mod:`orient` -> :mod:`extract`
-> :mod:`elastica` (fit) -> :mod:`mapping` (Eq. 4) -> :mod:`pattern` -> :mod:`dxf`,
with :mod:`forward` and :mod:`check` closing the loop. :func:`design` runs it all.
"""

from __future__ import annotations

__version__ = "0.1.0"

from .design import Design, design
from .errors import InfeasibleError, KiriError, MeshError, OptionError, OutputError
from .forward import Predicted, forward
from .load import load_mesh
from .pattern import Pattern

__all__ = [
    "Design",
    "InfeasibleError",
    "KiriError",
    "MeshError",
    "OptionError",
    "OutputError",
    "Pattern",
    "Predicted",
    "__version__",
    "design",
    "forward",
    "load_mesh",
]
