"""The forward models by name: the shape a cut pattern takes at a strain.

``affine`` (:func:`kiri_inverse.forward.affine.forward`: every ribbon the elastica of one
chord ratio), ``mechanics`` (:func:`kiri_inverse.forward.mechanics.solve`: an
inextensible boundary ribbon and elastica ribbons in equilibrium) or ``fe``
(:func:`kiri_inverse.forward.fe_sheet.simulate`: the sheet as cut, every strip a chain of
corotational beams, clamped at its grip tabs; the ``fe`` extra).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt

from ..defaults import MODELS
from ..errors import OptionError
from ..fabrication.material import Material
from ..fabrication.material import material as preset
from ..fabrication.ribbons import Ribbons
from ..fabrication.sheet import default_tabs
from ..validate import one_of
from .affine import Predicted, forward

__all__ = ["CutPattern", "predict"]


class CutPattern(Protocol):
    """What the models need of a pattern: its boundary, its ribbons' stations and widths
    (a :class:`~kiri_inverse.fabrication.pattern.Pattern`, or a DXF read back)."""

    boundary: npt.NDArray[np.float64]
    stations: npt.NDArray[np.float64]
    ribbon_width: float
    boundary_width: float


def predict(
    pattern: CutPattern,
    eps: float,
    model: str = MODELS[0],
    material: Material | None = None,
    pop: npt.ArrayLike | None = None,
    bridges: int | None = None,
    stability: bool = True,
) -> Predicted:
    """The shape ``pattern`` takes at strain ``eps`` under the forward ``model``.

    ``material`` matters to the mechanics and fe models (default PET 127 um); ``pop`` (+1
    or -1 per ribbon, the side it pops to) to the affine model and the fe model (which
    seeds each ribbon's buckling on that side). The fe model clamps the sheet where the
    cut file's grip tabs are (their default size); ``bridges``, how many stops of its
    static path a damped transient may carry it past (default
    :data:`~kiri_inverse.forward.fe_sheet.BRIDGES`; 0: the static path only); ``stability``,
    whether the fe model checks that its shape is a stable equilibrium
    (``Predicted.stability``, a few seconds) and settles it where it is not (minutes: see
    :func:`~kiri_inverse.forward.fe_sheet.simulate`).

    Raises
    ------
    OptionError
        An unknown model, ribbons popped down under the mechanics model, or the fe model
        without its engine.
    InfeasibleError
        A strain the precursor does not take, or an fe run that does not converge (the
        message gives the strain it reached).
    """
    one_of(model, MODELS, "model")
    if model == "affine":
        return forward(pattern.boundary, pattern.stations, eps, pop=pop)
    ribbons = Ribbons(material or preset(), pattern.ribbon_width, pattern.boundary_width)
    if model == "fe":
        from .fe_sheet import BRIDGES, simulate  # imports OpenSeesPy

        clamps = default_tabs(pattern.boundary, pattern.boundary_width)
        bridges = BRIDGES if bridges is None else bridges
        return simulate(pattern.boundary, pattern.stations, eps, ribbons, clamps, pop=pop, bridges=bridges,
                        stability=stability).predicted
    from .mechanics import solve  # imports scipy.optimize

    if pop is not None and np.any(np.asarray(pop) < 0):
        raise OptionError("the mechanics model pops every ribbon up", parameter="pop")
    return solve(pattern.boundary, pattern.stations, eps, ribbons).predicted
