"""Sweeps like the paper's Fig. 2C-E: K at the centre against boundary curvature and strain.

The family: a precursor ``width`` along the stretch by ``height`` across, whose two
sides across the stretch are circular arcs of signed curvature ``k_b``
(:func:`kiri_inverse.forward.primitives.arc_sided`: outwards for ``k_b > 0``, a rectangle at 0,
inwards for ``k_b < 0``). The normalized boundary curvature is ``k_bo = k_b a`` and the
normalized Gaussian curvature at the centre ``K a^2``, with ``a = width / 2``.

For each strain and each family, convex (``k_bo >= 0``) and concave (``k_bo <= 0``),
the relation of the paper's Fig. 2E is measured against the family's most curved
precursor (``k_bo_max``, its ``K_max``): for every other one,
``|Delta K / K_max| = |K - K_max| / |K_max|`` against
``|Delta k_b / k_bo| = |k_bo - k_bo_max| / |k_bo_max|``, and the slope of the line
through the origin fitted to those points (the paper: about 1, i.e. K follows k_b
in proportion).

The paper's own Fig. 2E follows **one precursor as it is stretched**: ``k_b`` is then the
deformed boundary's curvature (its top view, at the middle of the arc, normalized by the
precursor's ``a``), measured on the predicted shape by a fit to the ribbons' ends, and
for each precursor ``|Delta K / K_max| = |K| / K_max`` (the sheet is flat, K = 0, before
it is stretched; ``K_max`` its largest ``|K|`` over the strains swept) against
``|Delta k_b / k_bo| = |k_b - k_bo| / |k_bo|``, with its slope through the origin
(:attr:`Sweep.paths`). The precursors are stretched in parallel over the machine's cores.
"""

from __future__ import annotations

import csv
import functools
import os
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..core.forked import cpus
from ..defaults import MAX_SWEEP_POINTS, MIN_STRAIN
from ..errors import InfeasibleError, OptionError
from ..io.files import atomic_write
from ..validate import processes

__all__ = ["MIDDLE", "Sweep", "SweepPoint", "middle_curvature", "sweep"]

#: The part of the deformed boundary's half-length around its middle whose ribbon ends
#: give its curvature there.
MIDDLE = 0.4


@dataclass(frozen=True)
class SweepPoint:
    """One precursor of the sweep at one strain."""

    k_bo: float
    strain: float
    strain_limit: float
    K_centre_normalized: float
    K_centre: float
    k_b_normalized: float = float("nan")


@dataclass(frozen=True)
class Sweep:
    """A sweep: its points; per strain and family, the slope of |dK/K_max| on |dk_b/k_bo|
    across precursors (``slopes``); per precursor (its k_bo), the slope of the same over
    its strains, k_b the deformed boundary's (``paths``, the paper's Fig. 2E)."""

    width: float
    height: float
    points: list[SweepPoint]
    slopes: dict[tuple[float, str], float]
    paths: dict[float, float]

    def write_csv(self, path: str | os.PathLike[str]) -> None:
        """The points, one row each."""
        def write(temporary: str) -> None:
            with open(temporary, "w", newline="", encoding="utf-8") as handle:
                out = csv.writer(handle)
                out.writerow(["k_bo", "strain", "strain_limit", "K_centre_normalized", "K_centre_per_mm2",
                              "k_b_normalized"])
                for p in self.points:
                    out.writerow([f"{p.k_bo:.6g}", f"{p.strain:.6g}", f"{p.strain_limit:.6g}",
                                  f"{p.K_centre_normalized:.8g}", f"{p.K_centre:.8g}", f"{p.k_b_normalized:.8g}"])

        atomic_write(path, write)

    def write_plot(self, path: str | os.PathLike[str]) -> None:
        """K a^2 at C against k_bo per strain; |dK/K_max| against |dk_b/k_bo| across
        precursors with the fit; and the same for each precursor over its strains (the
        paper's Fig. 2E), every other precursor drawn."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        figure, (left, right, own) = plt.subplots(1, 3, figsize=(17, 4.8), dpi=110)
        strains = sorted({strain for strain, _ in self.slopes})
        named = {strains[0], strains[len(strains) // 2], strains[-1]}  # a legend that fits
        for strain in strains:
            rows = sorted((p.k_bo, p.K_centre_normalized) for p in self.points if p.strain == strain)
            left.plot(*np.array(rows).T, "o-", ms=3, label=f"strain {strain:g}")
            for family, marker in (("convex", "o"), ("concave", "s")):
                x, y = _relation(self.points, strain, family)
                right.plot(x, y, marker, ms=4, mfc="none" if family == "concave" else None,
                           label=f"{strain:g}, {family}: slope {self.slopes[strain, family]:.2f}"
                           if strain in named else None)
        for k_bo in sorted(self.paths)[::2]:
            x, y = _path(self.points, k_bo)
            own.plot(x, y, "o-" if k_bo > 0 else "s--", ms=3, mfc="none" if k_bo < 0 else None,
                     label=f"k_bo {k_bo:+.2f}: slope {self.paths[k_bo]:.2f}")
        line = np.linspace(0, 1, 2)
        for axes in (right, own):
            axes.plot(line, line, "k--", lw=0.8, label="slope 1 (the paper)")
        left.axhline(0, color="0.6", lw=0.6)
        left.axvline(0, color="0.6", lw=0.6)
        left.set_xlabel("normalized boundary curvature k_bo = k_b a")
        left.set_ylabel("normalized K at the centre, K a^2")
        left.set_title(f"{self.width:g} x {self.height:g} mm precursors, arcs of curvature k_b")
        right.set_xlabel("|Delta k_b / k_bo|")
        right.set_ylabel("|Delta K / K_max|")
        right.set_title("across precursors, against the most curved")
        own.set_xlabel("|Delta k_b / k_bo|, k_b the stretched boundary's")
        own.set_ylabel("|K / K_max|")
        own.set_title("each precursor as it is stretched (the paper's Fig. 2E)")
        for axes in (left, right, own):
            axes.grid(alpha=0.3)
            axes.legend(fontsize=7)
        figure.tight_layout()
        atomic_write(path, lambda temporary: figure.savefig(temporary, format="png"))
        plt.close(figure)


def _one(job: tuple[float, float, float, float]) -> SweepPoint:
    from ..fabrication.pattern import make_pattern
    from .affine import forward, strain_limit
    from .curvature import analyse
    from .primitives import arc_sided

    width, height, k_bo, strain = job
    outline = arc_sided(width, height, k_bo / (width / 2))
    limit = strain_limit(outline)
    if strain >= limit:
        return SweepPoint(k_bo, strain, limit, float("nan"), float("nan"))
    pattern = make_pattern(outline, 1.5, 1.5)
    shape = forward(pattern.boundary, pattern.stations, strain)
    middle = int(np.argmin(np.abs(shape.stations)))
    c = analyse(shape.vertices, shape.faces, shape.backbone[middle], width / 2)
    k_b = middle_curvature(shape.ribbons[:, -1, :2], MIDDLE * (1.0 + strain) * width / 2)
    return SweepPoint(k_bo, strain, limit, c.normalized_centre_gaussian, c.centre_gaussian, k_b * width / 2)


def middle_curvature(points: npt.ArrayLike, reach: float) -> float:
    """The signed curvature at ``x = 0`` of a curve ``y(x)`` symmetric about it (positive
    when it bulges towards +y), from the points within ``reach`` of it: a fit of
    ``y = c0 + c1 x^2 + c2 x^4 + c3 x^6``, whose curvature there is ``-2 c1`` (slope 0)."""
    x, y = np.asarray(points, dtype=float).T
    near = np.abs(x) <= reach
    if near.sum() < 5:
        return float("nan")
    t = (x[near] / reach) ** 2  # scaled, for a well-conditioned fit
    return float(-2.0 * np.polyfit(t, y[near], 3)[2] / reach**2)


def _path(points: list[SweepPoint], k_bo: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """One precursor over the strains: ``|k_b - k_bo| / |k_bo|`` and ``|K| / K_max``."""
    rows = [p for p in points if p.k_bo == k_bo and np.isfinite(p.K_centre_normalized) and np.isfinite(p.k_b_normalized)]
    if k_bo == 0.0 or not rows:
        return np.empty(0), np.empty(0)
    top = max(abs(p.K_centre_normalized) for p in rows)
    if top == 0.0:
        return np.empty(0), np.empty(0)
    return (np.array([abs(p.k_b_normalized - k_bo) / abs(k_bo) for p in rows]),
            np.array([abs(p.K_centre_normalized) / top for p in rows]))


def _slope(x: npt.NDArray[np.float64], y: npt.NDArray[np.float64]) -> float:
    """The slope of the line through the origin fitted to ``(x, y)`` (NaN without points)."""
    return float((x @ y) / (x @ x)) if len(x) and x @ x > 0 else float("nan")


def _counted(results: Iterable[SweepPoint], total: int,
             progress: Callable[[int, int], None] | None) -> list[SweepPoint]:
    """The results as they come, telling ``progress`` of each."""
    out = []
    for point in results:
        out.append(point)
        if progress is not None:
            progress(len(out), total)
    return out


def _relation(
    points: list[SweepPoint], strain: float, family: str
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    sign = 1.0 if family == "convex" else -1.0
    rows = [p for p in points if p.strain == strain and np.isfinite(p.K_centre_normalized) and sign * p.k_bo >= 0]
    if len(rows) < 2:
        return np.empty(0), np.empty(0)
    reference = max(rows, key=lambda p: sign * p.k_bo)
    others = [p for p in rows if p is not reference]
    x = np.array([abs(p.k_bo - reference.k_bo) / abs(reference.k_bo) for p in others])
    y = np.array([abs(p.K_centre_normalized - reference.K_centre_normalized) / abs(reference.K_centre_normalized)
                  for p in others])
    return x, y


def sweep(
    k_bo: npt.ArrayLike,
    strains: npt.ArrayLike,
    width: float = 40.0,
    height: float = 60.0,
    jobs: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[str, int, int], None] | None = None,
) -> Sweep:
    """Stretch each precursor of the family at each strain, in parallel over ``jobs``
    processes, or with ``scheduler`` (a Dask scheduler's address) on its cluster
    (:mod:`kiri_inverse.cluster`); ``progress("sweep", done, total)`` is told of the cases
    done.

    Raises
    ------
    OptionError
        More than ``defaults.MAX_SWEEP_POINTS`` points, ``jobs`` below 1, or no
        cluster at ``scheduler``.
    """
    k_bo, strains = np.atleast_1d(np.asarray(k_bo, dtype=float)), np.atleast_1d(np.asarray(strains, dtype=float))
    if len(k_bo) * len(strains) > MAX_SWEEP_POINTS:
        raise OptionError(f"{len(k_bo)} x {len(strains)} points; at most {MAX_SWEEP_POINTS}", parameter="k_bo")
    if not np.any(k_bo != 0.0):
        raise OptionError("needs a boundary curvature other than 0 (the slope is measured against the most "
                          "curved precursor)", parameter="k_bo")
    if not np.all(strains >= MIN_STRAIN):
        raise OptionError(f"each strain must be at least {MIN_STRAIN:g}, not {strains.min():g}", parameter="strains")
    tasks = [(width, height, float(k), float(e)) for e in strains for k in k_bo]
    workers = cpus() if jobs is None else processes(jobs, "jobs")
    counted = None if progress is None else functools.partial(progress, "sweep")
    if scheduler is not None:
        from ..cluster import cluster_map

        points = cluster_map(_one, tasks, scheduler, counted)
    elif workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            points = _counted(pool.map(_one, tasks, chunksize=max(1, len(tasks) // (8 * workers))), len(tasks),
                              counted)
    else:
        points = _counted(map(_one, tasks), len(tasks), counted)
    if not any(np.isfinite(p.K_centre_normalized) for p in points):
        raise InfeasibleError(f"every strain ({', '.join(f'{e:g}' for e in strains)}) is past the limit of every "
                              f"precursor (at most {max(p.strain_limit for p in points):.4g})")
    slopes = {(strain, family): _slope(*_relation(points, strain, family))
              for strain in sorted({p.strain for p in points}) for family in ("convex", "concave")}
    paths = {float(k): _slope(*_path(points, float(k))) for k in k_bo if k != 0.0}
    return Sweep(width=width, height=height, points=points, slopes=slopes, paths=paths)
