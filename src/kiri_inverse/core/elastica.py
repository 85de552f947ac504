"""The pinned first-mode elastica of one ribbon, and its fit to a geodesic.

Conventions (MODEL.md section 2): ``k`` is the elliptic *modulus*,
``k = sin(theta0 / 2)``; scipy's elliptic functions take the *parameter*
``m = k**2``. With ``K = K(m)``, ``E = E(m)``, ``lam = 2 K / L`` and the arc length
``s`` in ``[-L/2, L/2]`` from the midpoint::

    y(s) = (2 / lam) E(am(lam s | m) | m) - s      (along the chord)
    w(s) = (2 k / lam) cn(lam s | m)               (deflection)

The shape is evaluated from the nome's series of ``cn`` and of Jacobi's epsilon function
``E(am u | m) = (E / K) u + Z(u)`` (DLMF 22.11.2, 22.16.30-32; the nome
``q = exp(-pi K(1 - m) / K(m))``), which on a ribbon are sums of fixed sines and cosines of
``pi s / L``; they agree with ``scipy.special.ellipj`` and Carlson's form of the incomplete
integral to 1e-15 of the length, in a sixth of the time. ``scipy.special.ellipeinc``
itself jumps at isolated inputs (scipy bug 19498): :func:`ellipeinc` is Carlson's form.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import numpy.typing as npt

from ..defaults import FIT_SAMPLES, FLAT_TOLERANCE
from ..errors import InfeasibleError
from .numeric import bisect, golden_minimum

__all__ = [
    "ElasticaFit",
    "bending_energy",
    "check_not_flat",
    "chord_ratio",
    "ellipeinc",
    "end_angle",
    "end_force",
    "energy_and_force",
    "fit_elastica",
    "max_modulus",
    "moduli_from_chord_ratios",
    "modulus_from_chord_ratio",
    "peak_curvature",
    "ribbon",
    "rise",
]

Array = npt.NDArray[np.float64]

#: The most terms of the shape's series (:func:`ribbon`): a term is ``q^n`` of the first, and
#: ``q^17 < 1e-17`` up to ``max_modulus()``; 200 hold that up to ``q = 0.82`` (``k`` 1 - 1e-15).
SERIES_TERMS = 200


def _special():  # noqa: ANN202 - the module scipy.special
    """scipy.special, imported on first use rather than with this module (its import takes
    ~0.15 s, which :func:`kiri_inverse.design` spends on a second thread while it loads)."""
    import scipy.special

    return scipy.special


def ellipeinc(phi: npt.ArrayLike, m: npt.ArrayLike) -> Array:
    """Incomplete elliptic integral of the second kind ``E(phi | m)``, |phi| <= pi/2
    (elementwise).

    Carlson's form ``sin(phi) R_F(c, d, 1) - (m/3) sin(phi)^3 R_D(c, d, 1)`` with
    ``c = cos(phi)^2``, ``d = 1 - m sin(phi)^2``.

    >>> abs(float(ellipeinc(np.pi / 2, 0.36)) - float(_special().ellipe(0.36))) < 1e-14
    True
    """
    phi = np.asarray(phi, dtype=float)
    s = np.sin(phi)
    c = np.cos(phi) ** 2
    d = 1.0 - m * s * s
    return np.asarray(s * _special().elliprf(c, d, 1.0) - (m / 3.0) * s**3 * _special().elliprd(c, d, 1.0))


def chord_ratio(k: npt.ArrayLike) -> Array:
    """Chord over length of the elastica of modulus ``k``: ``2 E / K - 1``."""
    m = np.asarray(k, dtype=float) ** 2
    return np.asarray(2.0 * _special().ellipe(m) / _special().ellipk(m) - 1.0)


@cache
def max_modulus() -> float:
    """The modulus at which the chord vanishes (the ribbon's ends meet), ~0.9089."""
    return bisect(lambda k: float(chord_ratio(k)), 0.5, 0.99, xtol=1e-15)


def modulus_from_chord_ratio(r: float) -> float:
    """The modulus ``k`` of the elastica whose chord is ``r`` times its length.

    Raises
    ------
    InfeasibleError
        When ``r`` is not in ``(0, 1)``: an elastica is shorter than its chord
        never, and reaches a chord of zero at ``k = max_modulus()``.
    """
    if not 0.0 < r < 1.0:
        raise InfeasibleError(
            f"chord ratio {r:.6g} is outside (0, 1): no buckled elastica has it"
        )
    return bisect(lambda k: float(chord_ratio(k)) - r, 0.0, max_modulus(), xtol=1e-15)


def rise(length: npt.ArrayLike, k: npt.ArrayLike) -> Array:
    """Midpoint rise ``A = k L / K`` of ribbons of flat length ``L`` (elementwise)."""
    k = np.asarray(k, dtype=float)
    return np.asarray(k * np.asarray(length, dtype=float) / _special().ellipk(k * k))


def end_angle(k: float) -> float:
    """End angle ``theta0 = 2 asin(k)`` in radians (past 90 deg the ribbon overhangs)."""
    return float(2.0 * np.arcsin(k))


def peak_curvature(length: npt.ArrayLike, k: float) -> Array:
    """Curvature at the midpoint, ``2 k lam = 4 k K / L``."""
    return np.asarray(4.0 * k * _special().ellipk(k * k) / np.asarray(length, dtype=float))


def bending_energy(length: npt.ArrayLike, k: npt.ArrayLike, bending_stiffness: float) -> Array:
    """Bending energy ``U = 8 EI K (E - (1 - k^2) K) / L`` of ribbons (elementwise)."""
    return energy_and_force(length, k, bending_stiffness)[0]


def end_force(length: npt.ArrayLike, k: npt.ArrayLike, bending_stiffness: float) -> Array:
    """Compressive end force ``P = EI lam^2 = 4 EI K^2 / L^2`` (``-dU/dchord``; Euler's at k = 0)."""
    return energy_and_force(length, k, bending_stiffness)[1]


def energy_and_force(length: npt.ArrayLike, k: npt.ArrayLike, bending_stiffness: float) -> tuple[Array, Array]:
    """:func:`bending_energy` and :func:`end_force` of ribbons together, from one evaluation
    of the complete integrals."""
    m = np.asarray(k, dtype=float) ** 2
    length = np.asarray(length, dtype=float)
    K, E = _special().ellipk(m), _special().ellipe(m)
    return (np.asarray(8.0 * bending_stiffness * K * (E - (1.0 - m) * K) / length),
            np.asarray(4.0 * bending_stiffness * K**2 / length**2))


@cache
def _ratio_table() -> tuple[Array, Array]:
    k = np.linspace(0.0, max_modulus(), 20001)
    # The chord ratio ascending, in memory in that order: np.interp copies a table that is
    # not (a reversed view), which took 9 times as long as the look-up itself.
    return np.ascontiguousarray(chord_ratio(k)[::-1]), np.ascontiguousarray(k[::-1])


def moduli_from_chord_ratios(ratios: npt.ArrayLike) -> Array:
    """Vectorized :func:`modulus_from_chord_ratio` by a fine table (k to ~1e-8); 0 where the
    ratio is 1 or more (a taut ribbon, flat)."""
    table_r, table_k = _ratio_table()
    return np.asarray(np.interp(np.asarray(ratios, dtype=float).clip(0.0, 1.0), table_r, table_k))


def ribbon(length: npt.ArrayLike, k: npt.ArrayLike, samples: int) -> tuple[Array, Array, Array]:
    """Sample ribbons uniformly in arc length: one for a float ``length`` and ``k``, one per
    element where they are arrays (of one shape ``S``, the samples along a last axis).

    Returns
    -------
    s : (*S, samples) float
        Arc length from the midpoint, from ``-L/2`` to ``L/2``.
    y : (*S, samples) float
        Position along the chord, from ``-chord/2`` to ``chord/2``.
    w : (*S, samples) float
        Deflection from the chord (positive, zero at the ends).
    """
    length, k = np.broadcast_arrays(np.asarray(length, dtype=float), np.asarray(k, dtype=float))
    # The elastica is symmetric about its midpoint (y odd in s, w even): its functions are
    # evaluated on the half s >= 0 and mirrored onto the other.
    lower = samples // 2  # the samples below the midpoint
    s = np.linspace(-0.5 * length, 0.5 * length, samples, axis=-1)[..., lower:]
    t = np.linspace(-0.5, 0.5, samples)[lower:]  # s / L
    # On the ribbon lam s = 2 K s / L, so the series' angle pi lam s / (2 K) is pi s / L for
    # every k: the sines and cosines are one table, the moduli only their coefficients.
    m = k * k
    big_k, big_e = _special().ellipk(m), _special().ellipe(m)
    # The nome: 0 at k = 0, 0.108 at max_modulus().
    q = np.exp(-np.pi * _special().ellipkm1(m) / big_k)
    largest = float(q.max(initial=0.0))
    # Enough terms that q^n < 1e-17 (17 at max_modulus()), at most SERIES_TERMS (k = 1: q = 1).
    terms = 1
    if largest >= 1.0:
        terms = SERIES_TERMS
    elif largest > 0.0:
        terms = min(int(np.ceil(np.log(1e-17) / np.log(largest))), SERIES_TERMS)
    n = np.arange(1, terms + 1)
    power, odd = q[..., None] ** n, q[..., None] ** (n - 0.5)
    scale = 2.0 * np.pi / big_k**2 * length
    along = (power / (1.0 - power * power)) @ np.sin(2.0 * np.pi * np.outer(n, t))
    across = (odd / (1.0 + odd * odd)) @ np.cos(np.pi * np.outer(2 * n - 1, t))
    y = (2.0 * big_e / big_k - 1.0)[..., None] * s + scale[..., None] * along
    w = scale[..., None] * across

    def mirrored(upper: Array, sign: float) -> Array:
        return np.concatenate([sign * upper[..., ::-1][..., :lower], upper], axis=-1)

    s, y, w = mirrored(s, -1.0), mirrored(y, -1.0), mirrored(w, 1.0)
    w[..., [0, -1]] = 0.0
    return s, y, w


@dataclass(frozen=True)
class ElasticaFit:
    """An elastica fitted to a geodesic, in the geodesic's own plane.

    Attributes
    ----------
    k, m : float
        Modulus and parameter of the design's elastica: the one with the
        geodesic's length and chord (MODEL.md section 4, step 4).
    length, chord : float
        Length of the geodesic and distance between its end points (mm).
    chord_ratio : float
        ``chord / length``, measured from the geodesic.
    rms : float
        RMS distance (mm) of the geodesic's points from the design's elastica.
    k_fit : float
        Modulus of the free shape fit: least squares over ``k``, chord fixed.
    fit_rms : float
        RMS distance (mm) of the geodesic from the free fit's elastica; it says how
        far the geodesic is from any elastica.
    """

    k: float
    m: float
    length: float
    chord: float
    chord_ratio: float
    rms: float
    k_fit: float
    fit_rms: float


def check_not_flat(length: float, chord: float) -> None:
    """Refuse a geodesic that is no longer than its chord (within ``FLAT_TOLERANCE``).

    Raises
    ------
    InfeasibleError
        The target is flat at the geodesic: no ribbon buckles into it.
    """
    if not length > chord * (1.0 + FLAT_TOLERANCE):
        raise InfeasibleError(
            f"the geodesic ({length:.4f} mm) is no longer than its chord ({chord:.4f} mm): "
            "the target is flat there and no ribbon buckles into it"
        )


def _plane_coordinates(points: Array) -> Array:
    """Coordinates ``(along the chord from its midpoint, off the chord)`` of a curve.

    The plane contains the chord and is the one the curve spreads in most.
    """
    start, end = points[0], points[-1]
    along = (end - start) / np.linalg.norm(end - start)
    rel = points - 0.5 * (start + end)
    off = rel - np.outer(rel @ along, along)
    _, _, vt = np.linalg.svd(off, full_matrices=False)
    normal = vt[0]
    if np.mean(off @ normal) < 0:
        normal = -normal
    return np.column_stack([rel @ along, off @ normal, rel @ np.cross(along, normal)])


def _residual_rms(coords: Array, chord: float, k: float) -> float:
    """RMS distance of curve points (in plane coordinates) from an elastica of given chord."""
    from scipy.spatial import cKDTree  # imported here: see pipeline.warm_up

    _, y, w = ribbon(chord / float(chord_ratio(k)), k, FIT_SAMPLES)
    curve = np.column_stack([y, w, np.zeros_like(y)])
    _, nearest = cKDTree(curve).query(coords)
    # Distance to the two segments either side of the nearest sample.
    best = np.full(len(coords), np.inf)
    for first in (np.maximum(nearest - 1, 0), np.minimum(nearest, len(curve) - 2)):
        a, d = curve[first], curve[first + 1] - curve[first]
        t = np.clip(((coords - a) * d).sum(axis=1) / (d * d).sum(axis=1), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(coords - a - t[:, None] * d, axis=1))
    return float(np.sqrt(np.mean(best**2)))


def fit_elastica(points: Array) -> ElasticaFit:
    """Fit the elastica to a geodesic polyline ``(n, 3)`` whose ends are the ribbon's ends.

    Raises
    ------
    InfeasibleError
        When the geodesic is no longer than its chord (a flat target).
    """
    points = np.asarray(points, dtype=float)
    length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
    chord = float(np.linalg.norm(points[-1] - points[0]))
    check_not_flat(length, chord)
    ratio = chord / length
    k = modulus_from_chord_ratio(ratio)
    coords = _plane_coordinates(points)
    top = max_modulus() - 1e-6
    grid = np.linspace(0.02, top, 24)
    errors = [_residual_rms(coords, chord, kk) for kk in grid]
    best = int(np.argmin(errors))
    low, high = grid[max(best - 1, 0)], grid[min(best + 1, len(grid) - 1)]
    k_fit, fit_rms = golden_minimum(lambda kk: _residual_rms(coords, chord, kk), low, high, 1e-7)
    return ElasticaFit(
        k=k,
        m=k * k,
        length=length,
        chord=chord,
        chord_ratio=ratio,
        rms=_residual_rms(coords, chord, k),
        k_fit=k_fit,
        fit_rms=fit_rms,
    )
