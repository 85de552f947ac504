"""The whole inverse design in one call: target mesh -> precursor -> pattern -> check.

Example (from the repository's root)::

    import kiri_inverse
    result = kiri_inverse.design("targets/vase.stl")
    result.eps_re, result.pattern.size
    result.write_dxf("vase.dxf")
"""

from __future__ import annotations

import dataclasses
import os
import time
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from . import __version__
from .check import Check, Surface, colour_map, compare, surface_distance
from .defaults import (
    BOUNDARY_WIDTH,
    CHECK_SAMPLES,
    CHECK_SEED,
    METHODS,
    MODELS,
    RIBBON_WIDTH,
    SMALL_TARGET,
    UNITS,
    WARM_UP_FACES,
)
from .dxf import write_dxf, write_svg
from .elastica import ElasticaFit, fit_elastica
from .extract import Curves, extract
from .files import write_json, write_mesh
from .forward import Predicted, forward
from .load import Mesh, load_mesh, mesh_from_arrays
from .isometric import map_isometric
from .mapping import Precursor, map_eq4
from .errors import DesignRuleError, InfeasibleError, OptionError
from .geometry import widths
from .orient import Target, orient
from .material import Material, RibbonStrain, material, ribbon_strain
from .pattern import Pattern, make_pattern
from .rules import Rules, check_rules
from .sheet import Sheet, SheetOptions, make_sheet
from .solid import open_surface
from .tune import Tuned, map_tuned

__all__ = ["METHODS", "Design", "design", "predict"]

TargetLike = str | os.PathLike[str] | Mesh | tuple[npt.ArrayLike, npt.ArrayLike]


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
        model when the check runs it, else with the design's elastica (G's k) for all.
    rules : list of str
        The design rules the sheet was checked against.
    predicted : Predicted or None
        The forward model's shape of the pattern at eps_re (None without the check).
    check : Check or None
        How far that shape is from the target.
    units : str
        The unit the target file was read in.
    timings : dict
        Seconds each step took, by step name; ``check_target`` (making the target ready
        for the check) runs on a second thread alongside ``extract`` to ``forward``.
    method, model : str
        How the precursor was found, and the forward model of the check.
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
    check: Check | None
    units: str
    timings: dict[str, float] = dataclasses.field(default_factory=dict)
    method: str = "eq4"
    model: str = "affine"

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

    def report(self) -> dict[str, Any]:
        """The design as plain JSON-ready data (see the README for the fields)."""
        width, height = self.sheet.size
        target = self.target
        return {
            "kiri_inverse_version": __version__,
            "source": target.source,
            "units": self.units,
            "scale": target.scale,
            "eta_x": self.eta_x,
            "eta_y": self.eta_y,
            "eps_re": self.eps_re,
            "k": self.fit.k,
            "m": self.fit.m,
            "chord_ratio": self.fit.chord_ratio,
            "station_x": self.curves.station,
            "geodesic_length": self.fit.length,
            "chord": self.fit.chord,
            "elastica_rms": self.fit.rms,
            "fit_k": self.fit.k_fit,
            "fit_rms": self.fit.fit_rms,
            "n_ribbons": int(len(self.pattern.stations)),
            "n_cuts": int(len(self.pattern.cuts)),
            "ribbon_width": self.pattern.ribbon_width,
            "boundary_width": self.pattern.boundary_width,
            "sheet_size_mm": [width, height],
            "precursor_size_mm": list(self.pattern.size),
            "sheet": {
                "tabs": self.sheet.options.tabs,
                "tab_length": self.sheet.options.tab_length if self.sheet.options.tabs else 0.0,
                "tab_width": self.sheet.tab_width,
                "clamp_holes": self.sheet.clamp_holes,
                "stop_holes": len(self.sheet.holes) - self.sheet.clamp_holes,
                "kerf": self.sheet.options.kerf,
                "clamp_distance_mm": list(self.sheet.clamp_distance),
                "engraving": [text.words for text in self.sheet.texts],
                "design_rules": list(self.rules),
            },
            "material": dataclasses.asdict(self.material),
            "ribbon_strain": {**dataclasses.asdict(self.strain), "exceeded": self.strain.exceeded},
            "target_length": target.length,
            "boundary_flatness": self.curves.boundary_flatness,
            "asymmetry": target.asymmetry,
            "frame": {
                "stretch_axis": target.rotation[0].tolist(),
                "up": target.rotation[2].tolist(),
                "origin": target.origin.tolist(),
            },
            "repairs": dict(target.repairs),
            "precursor_boundary": self.sheet.boundary.tolist(),
            "method": self.method,
            "tuning": None if not isinstance(self.precursor, Tuned) else {
                "stations": self.precursor.stations.tolist(),
                "factors": self.precursor.factors.tolist(),
                "start_distance_fraction": self.precursor.start_distance,
                "distance_fraction": self.precursor.distance,
                "evaluations": self.precursor.evaluations,
            },
            "check": None if self.check is None else {"model": self.model, "pull_n": self.pull,
                                                      **self.check.as_dict()},
            "timings_s": dict(self.timings),
        }

    @property
    def pull(self) -> float | None:
        """The pull between the clamps at ``eps_re`` (N) when the check ran the mechanics
        model (its ``predicted.force``); None otherwise."""
        return None if self.predicted is None else self.predicted.force

    def summary(self) -> str:
        """A one-screen summary of the design."""
        width, height = self.sheet.size
        target = self.target
        axis, up = (", ".join(f"{v:.3f}" for v in np.round(row, 3) + 0.0) for row in target.rotation[[0, 2]])
        lines = [
            f"target      {target.source}  ({target.length:.2f} mm long, "
            f"{len(target.faces)} faces, read in {self.units} x {target.scale / UNITS[self.units]:g})",
            f"frame       stretch axis ({axis}), up ({up}) in the file; "
            f"mirror asymmetry {target.asymmetry:.3f} mm",
        ]
        # Merged vertices are not news: every STL stores each vertex once per face.
        repairs = [
            f"{name.replace('_', ' ')} {count}"
            for name, count in target.repairs.items()
            if count and name != "merged_vertices"
        ]
        if repairs:
            lines.append(f"repaired    {', '.join(repairs)}")
        lines += [
            f"geodesic    at x = {self.curves.station:.2f} mm: length {self.fit.length:.3f} mm, "
            f"chord {self.fit.chord:.3f} mm, k = {self.fit.k:.4f} (m = {self.fit.m:.4f})",
            f"elastica    free fit k = {self.fit.k_fit:.4f}, RMS {self.fit.fit_rms:.3f} mm",
            _method_line(self.method, self.precursor) + f"eps_re = {self.eps_re:.4f}",
            f"sheet       {width:.2f} x {height:.2f} mm as cut ({self.pattern.size[0]:.2f} x "
            f"{self.pattern.size[1]:.2f} mm without tabs), {len(self.pattern.stations)} ribbons, "
            f"{len(self.pattern.cuts)} cuts (ribbon {self.pattern.ribbon_width:g} mm, "
            f"boundary {self.pattern.boundary_width:g} mm)",
            f"clamps      {self.sheet.clamp_distance[0]:.2f} mm apart, stretched to "
            f"{self.sheet.clamp_distance[1]:.2f} mm"
            + (f", pulled with {self.pull:.3f} N (mechanics model)" if self.pull is not None else ""),
            f"material    {self.material.name}: peak bending strain {100 * self.strain.worst:.2f} % "
            f"in the {'most bent' if self.model == 'mechanics' and self.predicted is not None else 'shortest'} "
            f"ribbon ({self.strain.worst_length:.1f} mm), "
            f"{100 * self.strain.widest:.2f} % in the longest; allowable "
            f"{100 * self.strain.allowable:.2f} %" + ("  ** EXCEEDED **" if self.strain.exceeded else ""),
        ]
        if self.check is not None:
            c, length = self.check, self.check.length
            lines.append(
                f"check       ({self.model}) predicted -> target RMS {c.to_target_rms:.3f} mm "
                f"({100 * c.to_target_rms / length:.2f} %), max {c.to_target_max:.3f} mm "
                f"({100 * c.to_target_max / length:.2f} %)"
            )
            lines.append(
                f"            target -> predicted RMS {c.to_predicted_rms:.3f} mm "
                f"({100 * c.to_predicted_rms / length:.2f} %), max {c.to_predicted_max:.3f} mm "
                f"({100 * c.to_predicted_max / length:.2f} %); backbone max "
                f"{c.backbone_max:.3f} mm"
            )
        return "\n".join(lines)

    def write_dxf(self, path: str | os.PathLike[str], version: str = "R2010") -> None:
        """Write the laser-cut DXF (``version`` R2010, R2000 or R12)."""
        write_dxf(self.sheet, path, version)

    def write_svg(self, path: str | os.PathLike[str]) -> None:
        """Write the same drawing as SVG, in millimetres."""
        write_svg(self.sheet, path)

    def write_report(self, path: str | os.PathLike[str]) -> None:
        """Write :meth:`report` as JSON."""
        write_json(self.report(), path)

    def deviation(self) -> npt.NDArray[np.float64]:
        """Distance (mm) from each vertex of the predicted surface to the target (computed once)."""
        if self.predicted is None:
            raise OptionError("this design was made without the forward check")
        cached = self.__dict__.get("_deviation")
        if cached is None:
            cached = surface_distance(self.predicted.vertices, self.target.vertices, self.target.faces)
            object.__setattr__(self, "_deviation", cached)  # a cache on a frozen dataclass
        return cached

    def write_predicted(self, path: str | os.PathLike[str]) -> None:
        """Write the predicted surface (design frame, mm): STL, or PLY or GLB coloured by
        :meth:`deviation` (blue 0 -> yellow -> red at the largest)."""
        if self.predicted is None:
            raise OptionError("this design was made without the forward check")
        colours = None if str(path).lower().endswith(".stl") else colour_map(self.deviation())
        write_mesh(self.predicted.vertices, self.predicted.faces, path, colours)

    def write_preview(self, path: str | os.PathLike[str]) -> None:
        """Draw the flat pattern, the three views and the deviation map as PNG."""
        from .preview import draw_preview

        draw_preview(self, path, self.deviation())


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
    sheet: SheetOptions | None = None,
    rules: Rules | None = None,
    sheet_material: Material | None = None,
    strict_strain: bool = False,
    method: str = "eq4",
    model: str | None = None,
    progress: Callable[[str], None] | None = None,
) -> Design:
    """Design the kirigami sheet that pops up into ``target``.

    Parameters
    ----------
    target : path, Mesh, (vertices, faces) or trimesh.Trimesh
        The target surface: an open dome whose boundary is the sheet's outline, or a
        closed solid, which is cut in half first (see :mod:`kiri_inverse.solid`).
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
    sheet : SheetOptions, optional
        Tabs, holes, kerf and engraving (default: tabs, engraving, no kerf).
    rules : Rules, optional
        The design rules the sheet must pass (default: 0.3 mm features, 1 mm cuts,
        a 600 x 400 mm bed). Cuts shorter than ``rules.min_cut`` are not made.
    sheet_material : Material, optional
        The sheet's material (default PET 127 um, the paper's).
    strict_strain : bool
        Refuse a design whose ribbons bend past the material's allowable strain.
    method : {"eq4", "isometric", "tuned"}
        How the precursor is found: the paper's Eq. 4 from one geodesic
        (:mod:`kiri_inverse.mapping`), every station's geodesic
        (:mod:`kiri_inverse.isometric`), or those ribbons' lengths tuned so that the
        mechanics model's shape comes nearest the target (:mod:`kiri_inverse.tune`; ~30 s
        on the shipped targets, and twice that with ``sheet_length``).
    model : {"affine", "mechanics"}, optional
        The forward model of the check (:mod:`kiri_inverse.forward`,
        :mod:`kiri_inverse.mechanics`); default ``mechanics`` for the ``tuned`` method (the
        model it was tuned under), ``affine`` for the others. Not with ``check=False``.
    progress : callable, optional
        Called with each step's name (``"load"``, ``"open"``, ``"orient"``,
        ``"extract"``, ``"fit"``, ``"map"``, ``"pattern"``, ``"forward"``, ``"check"``)
        as it starts; the CLI uses it for its progress display.

    Raises
    ------
    KiriError
        Its subclasses say what is wrong: ``MeshError`` (the target),
        ``OptionError`` (an argument), ``InfeasibleError`` (no sheet reaches it),
        ``DesignRuleError`` (the sheet breaks a design rule, or with ``strict_strain``
        bends too far).
    """
    if model is not None and not check:
        raise OptionError("--model needs the forward check; drop --no-check")
    if model is None:
        model = "mechanics" if method == "tuned" else "affine"
    if method not in METHODS or model not in MODELS:
        raise OptionError(f"--method must be one of {', '.join(METHODS)} and --model one of {', '.join(MODELS)}, "
                          f"not {method!r}, {model!r}")
    rules = rules or Rules()
    sheet_material = sheet_material or material()
    name = Path(target).stem if isinstance(target, str | os.PathLike) else "kiri-inverse"
    sheet_options = sheet or SheetOptions(name=name)
    cut = (sheet_material, ribbon_width, boundary_width, rules.min_cut)
    clock = _Clock(progress)
    # One helper thread: it imports the packages the later steps need while a large target
    # loads (numpy lets go of the GIL), then makes the target's half of the check ready
    # while the geodesic is traced (so does the k-d tree).
    with ThreadPoolExecutor(max_workers=1) as pool:
        if _face_count(target) > WARM_UP_FACES:
            pool.submit(warm_up)
        with clock("load"):
            mesh = _as_mesh(target, units, scale, strict)
        with clock("open"):
            mesh = open_surface(mesh, cut_plane, stretch_axis)
        if sheet_length is not None:
            if not (np.isfinite(sheet_length) and sheet_length > 0):
                raise OptionError(f"--length: must be a positive length in mm, not {sheet_length}")
            with clock("size"):
                # The designs are scale-free (Eq. 4 and the isometric one exactly, the tuned one
                # but for its ribbons' fixed pitch): find eta_x at this scale, then design at
                # the scale asked for.
                first = orient(mesh, stretch_axis, force=force)
                fit = fit_elastica(extract(first, None).geodesic)
                eta_x = _precursor(method, first, first.boundary, fit, cut).eta_x
                factor = sheet_length / (eta_x * first.length)
                mesh = dataclasses.replace(mesh, vertices=mesh.vertices * factor, scale=mesh.scale * factor)
        with clock("orient"):
            oriented = orient(mesh, stretch_axis, force=force)
        if check:
            on_target = clock.alongside(
                pool, "check_target", Surface, oriented.vertices, oriented.faces, CHECK_SAMPLES, CHECK_SEED + 1
            )
        with clock("extract"):
            curves = extract(oriented, station)
        with clock("fit"):
            fit = fit_elastica(curves.geodesic)
        with clock("map"):
            # Only the tuned design measures distances to the target here: the others do
            # not wait for its half of the check.
            precursor = _precursor(method, oriented, curves.boundary, fit, cut,
                                   on_target.result() if check and method == "tuned" else None)
        with clock("pattern"):
            try:
                pattern = make_pattern(precursor.boundary, ribbon_width, boundary_width, rules.min_cut)
            except InfeasibleError as error:
                if oriented.length >= SMALL_TARGET:
                    raise
                # Most often a file in inches or metres read as millimetres.
                raise InfeasibleError(f"{error}; the target is {oriented.length:.3g} mm long as read "
                                      f"(--units {units}, --scale {scale:g}): is its unit right?") from None
        with clock("sheet"):
            laid_out = make_sheet(pattern, precursor.eps_re, sheet_options)
            checked = check_rules(laid_out, rules)
            lengths = widths(pattern.boundary, pattern.stations)
            strain = ribbon_strain(lengths, pattern.stations + laid_out.offset[0], fit.k, sheet_material)
        predicted = result = None
        if check:
            with clock("forward"):
                predicted = predict(pattern, precursor.eps_re, model, sheet_material)
                if model == "mechanics":  # each ribbon bends by its own k there
                    strain = ribbon_strain(predicted.lengths, predicted.stations + pattern.centre[0] + laid_out.offset[0],
                                           predicted.moduli, sheet_material)
            with clock("check"):
                on_predicted = Surface(predicted.vertices, predicted.faces, CHECK_SAMPLES, CHECK_SEED)
                result = compare(on_predicted, predicted.backbone, on_target.result(), curves.backbone, oriented.length)
        if strict_strain and strain.exceeded:
            raise DesignRuleError(
                f"a ribbon {strain.worst_length:.1f} mm long (at x = {strain.worst_station:.1f} mm in the DXF) bends "
                f"to a peak strain of {100 * strain.worst:.2f} %, past the {100 * strain.allowable:.2f} % allowed for "
                f"{sheet_material.name} (--strict)"
            )
    return Design(
        target=oriented,
        curves=curves,
        fit=fit,
        precursor=precursor,
        pattern=pattern,
        sheet=laid_out,
        material=sheet_material,
        strain=strain,
        rules=checked,
        predicted=predicted,
        check=result,
        units=units,
        timings=clock.timings,
        method=method,
        model=model,
    )


def predict(pattern: Pattern, eps: float, model: str = "affine", sheet_material: Material | None = None) -> Predicted:
    """The shape ``pattern`` takes at strain ``eps`` under the forward ``model``: ``affine``
    (:func:`kiri_inverse.forward.forward`) or ``mechanics`` (:func:`kiri_inverse.mechanics.solve`,
    for ``sheet_material``, default PET 127 um)."""
    if model == "mechanics":
        from .mechanics import solve

        return solve(pattern.boundary, pattern.stations, eps, sheet_material or material(), pattern.ribbon_width,
                     pattern.boundary_width).predicted
    return forward(pattern.boundary, pattern.stations, eps, centre=pattern.centre)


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
    sparse graphs and k-d trees, potpourri3d, and ezdxf for the DXF).

    :func:`design` runs this on its helper thread while a target of over
    ``WARM_UP_FACES`` faces loads: the modules that need these import them where they
    are used, so that importing the package is quick and the ~0.4 s of imports overlap
    the load instead of preceding it. Below that the load is too short to hide them
    (the two threads then take turns at the GIL, which costs more than it saves: measured
    here, 10^4 to 10^5 faces 0.05-0.1 s slower with it, 10^6 faces 0.2-0.3 s faster).
    """
    # In the order the steps need them: the load's components, the geodesic, the fit, the DXF.
    import scipy.sparse.csgraph
    import scipy.spatial
    import potpourri3d
    import scipy.special
    import ezdxf


def _precursor(method: str, target: Target, boundary: npt.NDArray[np.float64], fit: ElasticaFit,
               cut: tuple[Material, float, float, float], surface: Surface | None = None) -> Precursor:
    """The precursor by the chosen method: Eq. 4 from G's fit, every station's geodesic, or
    those tuned under the mechanics model for the sheet ``cut`` (material, ribbon and
    boundary widths, shortest cut) against the target's ``surface`` (made if not given)."""
    if method == "isometric":
        return map_isometric(target)
    if method == "tuned":
        return map_tuned(target, *cut, surface=surface)
    return map_eq4(boundary, fit.length, fit.chord)


def _method_line(method: str, precursor: Precursor) -> str:
    """The summary's line on how the precursor was found (up to its strain)."""
    if isinstance(precursor, Tuned):
        return (f"tuned       ribbons x {precursor.factors.min():.3f}..{precursor.factors.max():.3f} of their "
                f"geodesics, model's shape {100 * precursor.start_distance:.2f} % -> "
                f"{100 * precursor.distance:.2f} % from the target in {precursor.evaluations} solves;   ")
    if method == "isometric":
        return "isometric   every station's geodesic;   "
    return f"Eq. 4       eta_x = {precursor.eta_x:.4f}   eta_y = {precursor.eta_y:.4f}   "


class _Clock:
    """Times the steps of a design, and tells ``progress`` when each starts."""

    def __init__(self, progress: Callable[[str], None] | None) -> None:
        self.timings: dict[str, float] = {}
        self.progress = progress

    def alongside(self, pool: ThreadPoolExecutor, step: str, function: Callable[..., Any], *args: Any) -> Future[Any]:
        """Run ``function(*args)`` on the ``pool``'s thread, timed as ``step``."""
        self.timings[step] = 0.0  # its place among the steps, whenever it ends

        def timed() -> Any:
            start = time.perf_counter()
            try:
                return function(*args)
            finally:
                self.timings[step] = time.perf_counter() - start

        return pool.submit(timed)

    @contextmanager
    def __call__(self, step: str) -> Iterator[None]:
        if self.progress is not None:
            self.progress(step)
        start = time.perf_counter()
        try:
            yield
        finally:
            self.timings[step] = time.perf_counter() - start
