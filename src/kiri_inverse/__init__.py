"""kiri-inverse: from a target 3D surface to a kirigami sheet a laser can cut.

The method is that of Hong, Chi, Li, Zhu and Yin, "Boundary curvature guided
shape-programming kirigami sheets", Nature Communications 13, 530 (2022).
The pipeline, one module per step: :mod:`load` -> :mod:`orient` -> :mod:`extract`
-> :mod:`elastica` (fit) -> :mod:`mapping` (Eq. 4) -> :mod:`pattern` -> :mod:`dxf`,
with :mod:`forward` and :mod:`check` closing the loop. :func:`design` runs it all.

The names below are imported on first use, so that ``import kiri_inverse`` (and
``kiri-inverse --help``) stay instant.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_EXPORTS = {
    "Design": "pipeline",
    "design": "pipeline",
    "KiriError": "errors",
    "DesignRuleError": "errors",
    "MeshError": "errors",
    "OptionError": "errors",
    "InfeasibleError": "errors",
    "OutputError": "errors",
    "Predicted": "forward",
    "forward": "forward",
    "load_mesh": "load",
    "Pattern": "pattern",
    "make_pattern": "pattern",
    "write_dxf": "dxf",
}

__all__ = ["__version__", *sorted(_EXPORTS)]

if TYPE_CHECKING:  # the lazily exported names, for type checkers
    from .pipeline import Design, design
    from .dxf import write_dxf
    from .errors import (
        DesignRuleError,
        InfeasibleError,
        KiriError,
        MeshError,
        OptionError,
        OutputError,
    )
    from .forward import Predicted, forward
    from .load import load_mesh
    from .pattern import Pattern, make_pattern


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
