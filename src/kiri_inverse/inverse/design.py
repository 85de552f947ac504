"""The whole inverse design in one call: target mesh -> precursor -> pattern -> check.

>>> import kiri_inverse
>>> result = kiri_inverse.design("targets/vase.stl", check=False)
>>> round(result.eps_re, 4), len(result.pattern.cuts)
(0.0655, 60)

The steps, each a module: :mod:`kiri_inverse.mesh.load` (and :mod:`~kiri_inverse.mesh.solid`
for a closed target), :mod:`kiri_inverse.mesh.orient`, :mod:`kiri_inverse.inverse.curves`,
the elastica fit (:mod:`kiri_inverse.core.elastica`), the precursor by the method chosen
(:mod:`~kiri_inverse.inverse.eq4`, :mod:`~kiri_inverse.inverse.isometric`,
:mod:`~kiri_inverse.inverse.tuned`), the pattern, the sheet and its rules
(:mod:`kiri_inverse.fabrication`), then the forward model and the distances to the target
(:mod:`kiri_inverse.forward`). How the result reads and is written: :mod:`kiri_inverse.io`.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from contextlib import ExitStack, closing, contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ..core import forked
from ..core.elastica import ElasticaFit, fit_elastica
from ..core.geometry import bounds, widths
from ..defaults import (
    BOUNDARY_WIDTH,
    CHECK_SAMPLES,
    CHECK_SEED,
    DXF_VERSION,
    FORK_FACES,
    FORK_PIECES,
    LARGE_TARGET,
    MAX_STRAIN,
    METHODS,
    MODELS,
    PAPER,
    RIBBON_WIDTH,
    SMALL_TARGET,
    TOO_NARROW,
    TUNE_MODELS,
    UNITS,
    WARM_UP_FACES,
)
from ..errors import DesignRuleError, InfeasibleError, MeshError, OptionError, term
from ..fabrication import material as materials
from ..fabrication.material import Material, RibbonStrain, ribbon_strain
from ..fabrication.pattern import Pattern, make_pattern
from ..fabrication.ribbons import Ribbons
from ..fabrication.rules import Rules, check_rules, check_sizes, fits_bed
from ..fabrication.sheet import Extras, Sheet, make_sheet
from ..forward.affine import Predicted
from ..forward.distance import Distances, ForkedSurface, Surface, compare, surface_distance
from ..forward.models import predict
from ..mesh.load import Mesh, load_mesh, mesh_from_arrays
from ..mesh.orient import Target, orient
from ..mesh.solid import open_surface
from ..validate import one_of, positive
from .curves import Curves, extract
from .eq4 import Precursor, deepest, map_eq4
from .isometric import map_isometric
from .quality import quality_warnings
from .tuned import map_tuned

__all__ = ["Design", "design"]

TargetLike = str | os.PathLike[str] | Mesh | tuple[npt.ArrayLike, npt.ArrayLike]
PathLike = str | os.PathLike[str]


@dataclass(frozen=True)
class Design:
    """Everything the inverse design found, step by step.

    Attributes
    ----------
    target : Target
        The target in the design frame.
    curves : Curves
        Gamma, B and G.
    fit : ElasticaFit
        The elastica fitted to G.
    precursor : Precursor
        eta_x, eta_y, Gamma^P and eps_re, by Eq. 4 or the method chosen (a ``Tuned``, with
        its factors, for ``tuned``).
    pattern : Pattern
        The cut pattern (precursor boundary and cuts).
    sheet : Sheet
        What the laser cuts and engraves: the pattern with tabs, holes, kerf, text.
    material : Material
        The sheet material.
    strain : RibbonStrain
        Peak bending strain in the ribbons at eps_re: each ribbon's own under the mechanics
        or the fe model when the check runs it, else with the design's elastica (G's k) for all.
    rules : list of str
        The design rules the sheet was checked against.
    predicted : Predicted or None
        The forward model's shape of the pattern at eps_re (None without the check).
    distances : Distances or None
        How far that shape is from the target (None without the check).
    units : str
        The unit the target file was read in.
    timings : dict
        Seconds each step took, by step name; ``check_target`` (making the target ready
        for the check) runs on a second thread alongside ``extract`` to ``forward``.
    method, model : str
        How the precursor was found, and the forward model of the check.
    warnings : tuple of str
        What the quality gate found poor (:mod:`kiri_inverse.inverse.quality`).
    """

    target: Target
    curves: Curves
    fit: ElasticaFit
    precursor: Precursor
    pattern: Pattern
    sheet: Sheet
    material: Material
    strain: RibbonStrain
    rules: list[str]
    predicted: Predicted | None
    distances: Distances | None
    units: str
    timings: dict[str, float] = dataclasses.field(default_factory=dict)
    method: str = METHODS[0]
    model: str = MODELS[0]
    warnings: tuple[str, ...] = ()

    @property
    def eta_x(self) -> float:
        """Scale factor along the stretch axis, Gamma -> Gamma^P."""
        return self.precursor.eta_x

    @property
    def eta_y(self) -> float:
        """Scale factor across the stretch axis, Gamma -> Gamma^P."""
        return self.precursor.eta_y

    @property
    def eps_re(self) -> float:
        """The strain to stretch the sheet by."""
        return self.precursor.eps_re

    @property
    def pull(self) -> float | None:
        """The pull between the clamps at ``eps_re`` (N) when the check ran the mechanics
        or the fe model (its ``predicted.force``); None otherwise."""
        return None if self.predicted is None else self.predicted.force

    def deviation(self) -> npt.NDArray[np.float64]:
        """Distance (mm) from each vertex of the predicted surface to the target (computed once)."""
        if self.predicted is None:
            raise OptionError(f"this design was made without the forward check ({term('check=False')})")
        cached = self.__dict__.get("_deviation")
        if cached is None:
            cached = surface_distance(self.predicted.vertices, self.target.vertices, self.target.faces)
            object.__setattr__(self, "_deviation", cached)  # a cache on a frozen dataclass
        return cached

    # How the design reads and is written: kiri_inverse.io.
    def report(self) -> dict[str, Any]:
        """The design as plain JSON-ready data (:func:`kiri_inverse.io.report.design_report`)."""
        from ..io.report import design_report

        return design_report(self)

    def summary(self) -> str:
        """A one-screen summary (:func:`kiri_inverse.io.report.design_summary`)."""
        from ..io.report import design_summary

        return design_summary(self)

    def write_dxf(self, path: PathLike, version: str = DXF_VERSION) -> None:
        """Write the laser-cut DXF (``version`` R2010, R2000 or R12)."""
        from ..io.dxf import write_dxf

        write_dxf(self.sheet, path, version)

    def write_svg(self, path: PathLike) -> None:
        """Write the same drawing as SVG, in millimetres."""
        from ..io.svg import write_svg

        write_svg(self.sheet, path)

    def write_print(self, path: PathLike, paper: str = PAPER) -> None:
        """Write the print sheet (:mod:`kiri_inverse.io.printout`): the pattern at 1:1 on
        ``paper`` (``a4`` or ``letter``), a scale bar, the clamp marks, which way each ribbon
        pops (the check's shape says; all up without it) and the steps."""
        from ..io.printout import predicted_pops, write_print

        pops = None if self.predicted is None else predicted_pops(self.predicted, self.pattern, self.sheet)
        write_print(self.sheet, path, self.eps_re, paper, pops, title=f"{self.sheet.extras.name}: the sheet at 1:1")

    def write_report(self, path: PathLike) -> None:
        """Write :meth:`report` as JSON."""
        from ..io.files import write_json

        write_json(self.report(), path)

    def write_predicted(self, path: PathLike) -> None:
        """Write the predicted surface (design frame, mm): STL, or PLY or GLB coloured by
        :meth:`deviation` (blue 0 -> yellow -> red at the largest)."""
        from ..io.writers import write_predicted

        write_predicted(self.predicted, path, self.deviation(), target=self.target)

    def write_preview(self, path: PathLike) -> None:
        """Draw the flat pattern, the three views and the deviation map as PNG."""
        from ..io.preview import draw_preview

        draw_preview(self, path, self.deviation())

    def write_html(self, path: PathLike) -> None:
        """Write the HTML report (:mod:`kiri_inverse.io.html`): the target and the predicted
        surface in 3D, the latter coloured by its distance to the target; the flat pattern
        at scale with the side each ribbon pops to; the summary and the warnings."""
        from ..io.colours import colour_map
        from ..io.html import ColourBar, SceneMesh, html_text, write_html
        from ..io.printout import predicted_pops

        deviation = self.deviation()
        top = max(float(deviation.max()), 1e-9)
        assert self.predicted is not None  # the deviation needs it
        meshes = [SceneMesh("target", "target", self.target.vertices, self.target.faces, behind=True),
                  SceneMesh("predicted", "predicted, by its distance to the target", self.predicted.vertices,
                            self.predicted.faces, colour_map(deviation, top))]
        bar = ColourBar("predicted -> target (mm)", 0.0, top, colour_map(np.linspace(0.0, top, 11), top))
        write_html(path, html_text(f"{self.sheet.extras.name}: the designed sheet", meshes, bar, self.sheet,
                                   predicted_pops(self.predicted, self.pattern, self.sheet), self.summary(),
                                   self.warnings))


def design(
    target: TargetLike,
    *,
    ribbon_width: float = RIBBON_WIDTH,
    boundary_width: float = BOUNDARY_WIDTH,
    station: float | None = None,
    units: str = "mm",
    scale: float = 1.0,
    sheet_length: float | None = None,
    stretch_axis: npt.ArrayLike | None = None,
    cut_plane: npt.ArrayLike | None = None,
    force: bool = False,
    strict: bool = False,
    check: bool = True,
    extras: Extras | None = None,
    rules: Rules | None = None,
    material: Material | None = None,
    strict_quality: bool = False,
    method: str = METHODS[0],
    model: str | None = None,
    time_limit: float | None = None,
    tune_model: str = TUNE_MODELS[0],
    progress: Callable[..., None] | None = None,
) -> Design:
    """Design the kirigami sheet that pops up into ``target``.

    Parameters
    ----------
    target : path, Mesh, (vertices, faces) or trimesh.Trimesh
        The target surface: an open dome whose boundary is the sheet's outline, or a
        closed solid, which is cut in half first (see :mod:`kiri_inverse.mesh.solid`).
    ribbon_width : float
        Pitch of the parallel cuts (mm).
    boundary_width : float
        Width of the continuous boundary ribbon (mm).
    station : float, optional
        x (mm, from the centre of the target along the stretch axis) of the
        representative geodesic; default where the boundary is widest.
    units : {"mm", "cm", "m", "in"}
        Unit of the target's coordinates.
    scale : float
        Extra factor on the target's coordinates (after ``units``).
    sheet_length : float, optional
        Scale the whole design so that the flat sheet is this long along the
        stretch axis (mm); ``station`` is then taken at the final scale. Exact for
        ``eq4`` and ``isometric``; for ``tuned`` to about 1 % (it is tuned at the first
        scale to find the factor, then again at the final one, and lands on a slightly
        different optimum there: the vase at 100 mm came out 101.05 mm).
    stretch_axis : (3,) float, optional
        Stretch direction in the target's coordinates; default its principal axis.
    cut_plane : (3,) float, optional
        Normal of the plane a closed target is cut by, pointing to the half to keep.
    force : bool
        Design even when the stretch axis is ambiguous or the target is not
        mirror-symmetric.
    strict : bool
        Refuse a mesh in several pieces instead of using the largest.
    check : bool
        Run the forward check (the predicted shape and its distance to the target).
    extras : Extras, optional
        Tabs, holes, kerf and engraving (default: tabs, engraving, no kerf).
    rules : Rules, optional
        The design rules the sheet must pass (default: 0.3 mm features, 1 mm cuts,
        a 600 x 400 mm bed). Cuts shorter than ``rules.min_cut`` are not made.
    material : Material, optional
        The sheet's material (default PET 127 um, the paper's).
    strict_quality : bool
        Refuse a design that the quality gate warns about (:mod:`kiri_inverse.inverse.quality`:
        a shape far from the target, a large strain, ribbons bent past the material's
        allowable strain) instead of warning.
    method : {"eq4", "isometric", "tuned"}
        How the precursor is found: the paper's Eq. 4 from one geodesic
        (:mod:`kiri_inverse.inverse.eq4`), every station's geodesic
        (:mod:`kiri_inverse.inverse.isometric`), or those ribbons' lengths tuned so that
        the mechanics model's shape comes nearest the target
        (:mod:`kiri_inverse.inverse.tuned`; about ten seconds on the shipped targets, and twice
        that with ``sheet_length``).
    model : {"affine", "mechanics", "fe"}, optional
        The forward model of the check (:mod:`kiri_inverse.forward.models`); default for
        the ``tuned`` method the model it is tuned under (``tune_model``), ``affine`` for
        the others. Not with ``check=False``.
    tune_model : {"mechanics", "fe"}
        For the ``tuned`` method: the forward model it is tuned under (``fe``: a
        finite-element simulation per evaluation, one to several minutes each on the
        shipped targets, so hours for the whole search; bound it with ``time_limit``). The check's model
        defaults to it.
    time_limit : float, optional
        For the ``tuned`` method: seconds after which its search stops at the next solve
        and keeps the best precursor found (the report's ``tuning.stopped_early``).
    progress : callable, optional
        Called with each step's name (``"load"``, ``"open"``, ``"orient"``,
        ``"extract"``, ``"fit"``, ``"map"``, ``"pattern"``, ``"forward"``, ``"check"``)
        as it starts, and, where a step counts its work (the tuned method's solves),
        as ``progress(step, done, most)``; the CLI uses it for its progress display.

    Raises
    ------
    KiriError
        Its subclasses say what is wrong: ``MeshError`` (the target),
        ``OptionError`` (an argument), ``InfeasibleError`` (no sheet reaches it),
        ``DesignRuleError`` (the sheet breaks a design rule, or with ``strict_quality``
        the quality gate).
    """
    one_of(tune_model, TUNE_MODELS, "tune_model")
    model = _check_model(method, model, check, tune_model)
    if time_limit is not None:
        time_limit = positive(time_limit, "time_limit", unit="s")
    for given, name in ((time_limit is not None, "time_limit"), (tune_model != TUNE_MODELS[0], "tune_model")):
        if given and method != "tuned":
            raise OptionError(f"only the tuned method searches; not with method {method!r}", parameter=name)
    if sheet_length is not None:
        sheet_length = positive(sheet_length, "sheet_length")
    rules = rules or Rules()
    ribbons = Ribbons(material or materials.material(), ribbon_width, boundary_width)
    extras = extras or Extras(name=Path(target).stem if isinstance(target, str | os.PathLike) else "kiri-inverse")
    broken = check_sizes(ribbon_width, boundary_width, extras, rules)  # the cheap rules first
    if broken:
        raise DesignRuleError("design rules: " + "; ".join(broken))
    clock = _Clock(progress)
    # One helper thread: it imports the packages the later steps need while a large target
    # loads (numpy lets go of the GIL), then makes the target's half of the check ready
    # while the geodesic is traced (its sampling overlaps; the tree's build holds the GIL,
    # so a large target's tree is built in child processes instead: _target_surface).
    size = None  # the target's largest extent as read, once loaded
    try:
        with ThreadPoolExecutor(max_workers=1) as pool, ExitStack() as children:
            warmed = pool.submit(warm_up) if _face_count(target) > WARM_UP_FACES else None
            with clock("load"):
                mesh = _as_mesh(target, units, scale, strict)
            low, high = bounds(mesh.vertices)
            size = float((high - low).max())
            with clock("open"):
                mesh = open_surface(mesh, cut_plane, stretch_axis)
            if sheet_length is not None:
                with clock("size"):
                    mesh = _scaled_to_length(mesh, sheet_length, method, stretch_axis, force, ribbons, rules.min_cut,
                                             time_limit, tune_model)
            with clock("orient"):
                oriented = orient(mesh, stretch_axis, force=force)
            across = float(np.ptp(oriented.vertices[oriented.loop, 1]))
            if not fits_bed(0.0, across, rules):  # the sheet is at least as wide as the target (eta_y >= 1)
                raise DesignRuleError(f"design rules: the sheet will be at least {across:.1f} mm across (the target's "
                                      f"width), more than the {rules.bed[0]:g} x {rules.bed[1]:g} mm bed takes")
            on_target = _target_surface(pool, clock, oriented, method, warmed, children) if check else None
            with clock("extract"):
                curves = extract(oriented, station)
            with clock("fit"):
                fit = fit_elastica(curves.geodesic)
            with clock("map"):
                # Only the tuned design measures distances to the target here: the others do
                # not wait for its half of the check.
                surface = on_target.result() if on_target is not None and method == "tuned" else None
                counted = None if progress is None else functools.partial(progress, "map")
                precursor = _precursor(method, oriented, curves.boundary, fit, ribbons, rules.min_cut, surface,
                                       time_limit, counted, tune_model)
            with clock("pattern"):
                pattern = _pattern(precursor, ribbons, rules.min_cut, curves, fit)
            with clock("sheet"):
                laid_out = make_sheet(pattern, precursor.eps_re, extras)
                checked = check_rules(laid_out, rules)
                lengths = widths(pattern.boundary, pattern.stations)
                strain = ribbon_strain(lengths, pattern.stations + laid_out.offset[0], fit.k, ribbons.material)
            predicted = distances = None
            if on_target is not None:
                with clock("forward"):
                    predicted = predict(pattern, precursor.eps_re, model, ribbons.material)
                    if model != "affine":  # each ribbon bends by its own k there
                        strain = ribbon_strain(predicted.lengths, predicted.stations + pattern.centre[0]
                                               + laid_out.offset[0], predicted.moduli, ribbons.material)
                with clock("check"):
                    on_predicted = Surface(predicted.vertices, predicted.faces, CHECK_SAMPLES, CHECK_SEED)
                    distances = compare(on_predicted, predicted.backbone, on_target.result(), curves.backbone,
                                        oriented.length)
            warnings = quality_warnings(distances, precursor.eps_re, strain, ribbons.material.name, predicted)
            if strict_quality and warnings:
                raise DesignRuleError(f"{'; '.join(warnings)} ({term('strict_quality')})")
    except (MeshError, InfeasibleError, DesignRuleError) as error:
        hint = _unit_hint(size, units, scale)
        if hint:
            raise error.extended(hint) from None
        raise
    return Design(target=oriented, curves=curves, fit=fit, precursor=precursor, pattern=pattern, sheet=laid_out,
                  material=ribbons.material, strain=strain, rules=checked, predicted=predicted,
                  distances=distances, units=units, timings=clock.timings, method=method, model=model,
                  warnings=tuple(warnings))


def _target_surface(pool: ThreadPoolExecutor, clock: _Clock, oriented: Target, method: str,
                    warmed: Future[None] | None, children: ExitStack) -> Future[Surface | ForkedSurface]:
    """The target made ready for the check (its samples and tree, timed as ``check_target``)
    while the steps after it go on: on the ``pool``'s thread; or, for a target of more than
    ``FORK_FACES`` faces checked by a design that does not search (the tuned one measures
    its distances in this process), in forked child processes, one a CPU (at most
    ``FORK_PIECES``; closed with ``children``), where libigl's build of the tree does not
    hold this process's GIL. They are forked once the imports ``warmed`` are done (a child
    forked while a thread imports a module could wait for that module's lock forever)."""
    if method == "tuned" or len(oriented.faces) <= FORK_FACES or not forked.available():
        return clock.alongside(pool, "check_target", Surface, oriented.vertices, oriented.faces, CHECK_SAMPLES,
                               CHECK_SEED + 1)
    if warmed is not None:
        warmed.result()
    surface = ForkedSurface(oriented.vertices, oriented.faces, CHECK_SAMPLES, CHECK_SEED + 1,
                            pieces=min(forked.cpus(), FORK_PIECES))
    children.enter_context(closing(surface))
    clock.later("check_target", lambda: surface.seconds)
    made: Future[ForkedSurface] = Future()
    made.set_result(surface)
    return made


def _check_model(method: str, model: str | None, check: bool, tune_model: str = TUNE_MODELS[0]) -> str:
    """The forward model of the check: the one given, or the method's default (a tuned
    design's: the model it is tuned under)."""
    one_of(method, METHODS, "method")
    if model is None:
        return tune_model if method == "tuned" else MODELS[0]
    if not check:
        raise OptionError(f"{term('model')} needs the forward check; drop {term('check=False')}")
    return one_of(model, MODELS, "model")


def _as_mesh(target: TargetLike, units: str, scale: float, strict: bool) -> Mesh:
    if isinstance(target, Mesh):
        return target
    if isinstance(target, tuple):
        return mesh_from_arrays(*target, units=units, scale=scale, strict=strict)
    if hasattr(target, "vertices") and hasattr(target, "faces"):
        return mesh_from_arrays(
            target.vertices, target.faces, units=units, scale=scale, strict=strict, source="<mesh>"
        )
    return load_mesh(target, units=units, scale=scale, strict=strict)


def _scaled_to_length(mesh: Mesh, sheet_length: float, method: str, stretch_axis: npt.ArrayLike | None,
                      force: bool, ribbons: Ribbons, min_cut: float, time_limit: float | None = None,
                      tune_model: str = TUNE_MODELS[0]) -> Mesh:
    """``mesh`` scaled so that its flat sheet is ``sheet_length`` long. The designs are
    scale-free (Eq. 4 and the isometric one exactly, the tuned one but for its ribbons'
    fixed pitch): find eta_x at this scale, then design at the scale asked for."""
    first = orient(mesh, stretch_axis, force=force)
    fit = fit_elastica(extract(first, None).geodesic)
    eta_x = _precursor(method, first, first.boundary, fit, ribbons, min_cut, time_limit=time_limit,
                       tune_model=tune_model).eta_x
    factor = sheet_length / (eta_x * first.length)
    return dataclasses.replace(mesh, vertices=mesh.vertices * factor, scale=mesh.scale * factor)


def _precursor(method: str, target: Target, boundary: npt.NDArray[np.float64], fit: ElasticaFit,
               ribbons: Ribbons, min_cut: float, surface: Surface | None = None, time_limit: float | None = None,
               progress: Callable[[int, int], None] | None = None, tune_model: str = TUNE_MODELS[0]) -> Precursor:
    """The precursor by the chosen method: Eq. 4 from G's fit, every station's geodesic, or
    those tuned under ``tune_model`` for the sheet's ``ribbons`` and shortest cut against
    the target's ``surface`` (made if not given), within ``time_limit``, telling
    ``progress`` of each solve."""
    if method == "isometric":
        return map_isometric(target)
    if method == "tuned":
        return map_tuned(target, ribbons, min_cut, surface=surface, time_limit=time_limit, progress=progress,
                         model=tune_model)
    return map_eq4(boundary, fit.length, fit.chord)


def _pattern(precursor: Precursor, ribbons: Ribbons, min_cut: float, curves: Curves, fit: ElasticaFit) -> Pattern:
    """The cut pattern of ``precursor``; where Eq. 4's has none because the target is too
    deep for its outline, say how deep it may be."""
    try:
        return make_pattern(precursor.boundary, ribbons.ribbon_width, ribbons.boundary_width, min_cut)
    except InfeasibleError as error:
        if not isinstance(precursor, Precursor) or precursor.eta_x > TOO_NARROW:
            raise
        limit, depth = deepest(curves.boundary, fit.chord, MAX_STRAIN)
        raise error.extended(
            f": eta_x is {precursor.eta_x:.3g}, a sheet squeezed along the stretch, because the geodesic is "
            f"{precursor.eta_y:.4f} times its chord, near the most this outline allows ({limit:.4f}, where "
            f"eta_x reaches 0): the sections are deeper than an elastica over this outline reaches. At a "
            f"strain of {MAX_STRAIN:g} the section at x = {curves.station + 0.0:.1f} mm may rise {depth:.1f} mm; "
            f"the target's rises {float(np.ptp(curves.geodesic[:, 2])):.1f} mm"
        ) from None


def _unit_hint(size: float | None, units: str, scale: float) -> str:
    """For a target under ``SMALL_TARGET`` or over ``LARGE_TARGET`` as read: its size and
    the units that would put it between (most often a file in inches or metres read as
    millimetres)."""
    if size is None or SMALL_TARGET <= size <= LARGE_TARGET:
        return ""
    read = UNITS[units]  # another unit, the same scale
    likely = [f"{term('units')} {name}: {size / read * factor:.4g} mm" for name, factor in UNITS.items()
              if name != units and SMALL_TARGET <= size / read * factor <= LARGE_TARGET]
    return (f"; the target is {size:.4g} mm across as read ({term('units')} {units}, {term('scale')} {scale:g}):"
            f" is its unit right?" + (f" ({', '.join(likely)})" if likely else f" ({term('scale')} changes it)"))


def _face_count(target: TargetLike) -> int:
    """About how many faces ``target`` has, before it is read (a file: its size over a
    binary STL's 50 bytes a face; 0 if it cannot be told)."""
    if isinstance(target, str | os.PathLike):
        try:
            return os.path.getsize(target) // 50
        except OSError:
            return 0
    faces = target[1] if isinstance(target, tuple) else getattr(target, "faces", ())
    return len(faces) if hasattr(faces, "__len__") else 0


def warm_up() -> None:
    """Import the packages that the steps after the load need (scipy's special functions,
    sparse graphs and k-d trees, libigl for the check, potpourri3d, and ezdxf for the DXF).

    :func:`design` runs this on its helper thread while a target of over
    ``WARM_UP_FACES`` faces loads: the modules that need these import them where they
    are used, so that importing the package is quick and the ~0.4 s of imports overlap
    the load instead of preceding it. Below that the load is too short to hide them
    (the two threads then take turns at the GIL, which costs more than it saves: measured
    here, 10^4 to 10^5 faces 0.05-0.1 s slower with it, 10^6 faces 0.2-0.3 s faster).
    """
    # In the order the steps need them: the load's components, the check's tree, the geodesic, the fit, the DXF.
    # isort: off
    import scipy.sparse.csgraph  # noqa: F401
    import scipy.spatial  # noqa: F401
    import igl  # noqa: F401
    import potpourri3d  # noqa: F401
    import scipy.special  # noqa: F401
    import ezdxf  # noqa: F401
    # isort: on


class _Clock:
    """Times the steps of a design, and tells ``progress`` when each starts."""

    def __init__(self, progress: Callable[..., None] | None) -> None:
        self._timings: dict[str, float] = {}
        self._later: dict[str, Callable[[], float]] = {}
        self.progress = progress

    @property
    def timings(self) -> dict[str, float]:
        """Each step's seconds, by name, in the order the steps started."""
        return {**self._timings, **{step: seconds() for step, seconds in self._later.items()}}

    def later(self, step: str, seconds: Callable[[], float]) -> None:
        """Time ``step``, done elsewhere, as ``seconds()`` says when the timings are read."""
        self._timings[step] = 0.0  # its place among the steps
        self._later[step] = seconds

    def alongside(self, pool: ThreadPoolExecutor, step: str, function: Callable[..., Any], *args: Any) -> Future[Any]:
        """Run ``function(*args)`` on the ``pool``'s thread, timed as ``step``."""
        self._timings[step] = 0.0  # its place among the steps, whenever it ends

        def timed() -> Any:
            start = time.perf_counter()
            try:
                return function(*args)
            finally:
                self._timings[step] = time.perf_counter() - start

        return pool.submit(timed)

    @contextmanager
    def __call__(self, step: str) -> Iterator[None]:
        if self.progress is not None:
            self.progress(step)
        start = time.perf_counter()
        try:
            yield
        finally:
            self._timings[step] = time.perf_counter() - start
