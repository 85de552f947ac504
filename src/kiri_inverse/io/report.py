"""How a result reads: its report (plain JSON-ready data, the fields the README's
reference lists) and its one-screen summary, for an inverse design and a forward one."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import __version__
from ..defaults import UNITS
from ..inverse.tuned import Tuned

if TYPE_CHECKING:
    from ..forward.affine import Predicted
    from ..forward.design import ForwardDesign
    from ..inverse.design import Design
    from ..inverse.eq4 import Precursor

__all__ = ["branch_line", "design_report", "design_summary", "forward_report", "forward_summary"]


def design_report(design: Design) -> dict[str, Any]:
    """The design as plain JSON-ready data (the fields: docs/REFERENCE.md)."""
    width, height = design.sheet.size
    target = design.target
    return {
        "kiri_inverse_version": __version__,
        "source": target.source,
        "units": design.units,
        "scale": target.scale,
        "eta_x": design.eta_x,
        "eta_y": design.eta_y,
        "eps_re": design.eps_re,
        "k": design.fit.k,
        "m": design.fit.m,
        "chord_ratio": design.fit.chord_ratio,
        "station_x": design.curves.station,
        "geodesic_length": design.fit.length,
        "chord": design.fit.chord,
        "elastica_rms": design.fit.rms,
        "fit_k": design.fit.k_fit,
        "fit_rms": design.fit.fit_rms,
        "n_ribbons": int(len(design.pattern.stations)),
        "n_cuts": int(len(design.pattern.cuts)),
        "ribbon_width": design.pattern.ribbon_width,
        "boundary_width": design.pattern.boundary_width,
        "sheet_size_mm": [width, height],
        "precursor_size_mm": list(design.pattern.size),
        "sheet": {
            "tabs": design.sheet.extras.tabs,
            "tab_length": design.sheet.extras.tab_length if design.sheet.extras.tabs else 0.0,
            "tab_width": design.sheet.tab_width,
            "clamp_holes": design.sheet.clamp_holes,
            "stop_holes": len(design.sheet.holes) - design.sheet.clamp_holes,
            "kerf": design.sheet.extras.kerf,
            "clamp_distance_mm": list(design.sheet.clamp_distance),
            "engraving": [text.words for text in design.sheet.texts],
            "design_rules": list(design.rules),
        },
        "material": dataclasses.asdict(design.material),
        "ribbon_strain": {**dataclasses.asdict(design.strain), "exceeded": design.strain.exceeded},
        "target_length": target.length,
        "boundary_flatness": design.curves.boundary_flatness,
        "asymmetry": target.asymmetry,
        "frame": {
            "stretch_axis": target.rotation[0].tolist(),
            "up": target.rotation[2].tolist(),
            "origin": target.origin.tolist(),
        },
        "repairs": dict(target.repairs),
        "precursor_boundary": design.sheet.boundary.tolist(),
        "method": design.method,
        "tuning": None if not isinstance(design.precursor, Tuned) else {
            "stations": design.precursor.stations.tolist(),
            "factors": design.precursor.factors.tolist(),
            "start_distance_fraction": design.precursor.start_distance,
            "distance_fraction": design.precursor.distance,
            "search_distance_fractions": [found for found, _ in design.precursor.searches],
            "evaluations": design.precursor.evaluations,
            "stopped_early": design.precursor.stopped_early,
            "model": design.precursor.model,
        },
        "check": None if design.distances is None else {"model": design.model, "pull_n": design.pull,
                                                  **design.distances.as_dict()},
        "warnings": list(design.warnings),
        "timings_s": dict(design.timings),
    }


def design_summary(design: Design) -> str:
    """A one-screen summary of the design."""
    width, height = design.sheet.size
    target = design.target
    axis, up = (", ".join(f"{v:.3f}" for v in np.round(row, 3) + 0.0) for row in target.rotation[[0, 2]])
    lines = [
        f"target      {target.source}  ({target.length:.2f} mm long, "
        f"{len(target.faces)} faces, read in {design.units} x {target.scale / UNITS[design.units]:g})",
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
        f"geodesic    at x = {design.curves.station:.2f} mm: length {design.fit.length:.3f} mm, "
        f"chord {design.fit.chord:.3f} mm, k = {design.fit.k:.4f} (m = {design.fit.m:.4f})",
        f"elastica    free fit k = {design.fit.k_fit:.4f}, RMS {design.fit.fit_rms:.3f} mm",
        _method_line(design.method, design.precursor) + f"eps_re = {design.eps_re:.4f}",
        f"sheet       {width:.2f} x {height:.2f} mm as cut ({design.pattern.size[0]:.2f} x "
        f"{design.pattern.size[1]:.2f} mm without tabs), {len(design.pattern.stations)} ribbons, "
        f"{len(design.pattern.cuts)} cuts (ribbon {design.pattern.ribbon_width:g} mm, "
        f"boundary {design.pattern.boundary_width:g} mm)",
        f"clamps      {design.sheet.clamp_distance[0]:.2f} mm apart, stretched to "
        f"{design.sheet.clamp_distance[1]:.2f} mm"
        + (f", pulled with {design.pull:.3f} N ({design.model} model)" if design.pull is not None else ""),
        f"material    {design.material.name}: peak bending strain {100 * design.strain.worst:.2f} % "
        f"in the {'most bent' if design.model != 'affine' and design.predicted is not None else 'shortest'} "
        f"ribbon ({design.strain.worst_length:.1f} mm), "
        f"{100 * design.strain.widest:.2f} % in the longest; allowable "
        f"{100 * design.strain.allowable:.2f} %" + ("  ** EXCEEDED **" if design.strain.exceeded else ""),
    ]
    if design.distances is not None:
        c, length = design.distances, design.distances.length
        lines.append(
            f"check       ({design.model}) predicted -> target RMS {c.to_target_rms:.3f} mm "
            f"({100 * c.to_target_rms / length:.2f} %), max {c.to_target_max:.3f} mm "
            f"({100 * c.to_target_max / length:.2f} %)"
        )
        lines.append(
            f"            target -> predicted RMS {c.to_predicted_rms:.3f} mm "
            f"({100 * c.to_predicted_rms / length:.2f} %), max {c.to_predicted_max:.3f} mm "
            f"({100 * c.to_predicted_max / length:.2f} %); backbone max "
            f"{c.backbone_max:.3f} mm"
        )
    if design.model == "fe" and design.predicted is not None:
        lines += [branch_line(design.predicted), path_line(design.predicted), stability_line(design.predicted)]
    return "\n".join(lines)


def path_line(predicted: Predicted) -> str:
    """The summary's line on the fe model's path: followed statically all the way, or
    carried on by a damped transient where the sheet snaps (where the static path stopped,
    or where the shape at the strain asked was no stable equilibrium)."""
    if predicted.snaps is None or not len(predicted.snaps):
        return f"path        followed statically to strain {predicted.eps:.4f}"
    return (f"path        the sheet snaps at strain {', '.join(f'{s:.4f}' for s in predicted.snaps)}: where the"
            " static path stopped, or the shape was no stable equilibrium, a damped transient carried it on")


def stability_line(predicted: Predicted) -> str:
    """The summary's line on whether the fe model's shape is a stable equilibrium (the
    lowest eigenvalue of its tangent stiffness, the grip held, above zero)."""
    if predicted.stable is None:
        return "stability   not checked"
    if predicted.stable:
        return f"stability   a stable equilibrium (the stiffness' lowest eigenvalue {predicted.stability:.3g})"
    return (f"stability   the stiffness' lowest eigenvalue is {predicted.stability:.3g}: no stable equilibrium, the "
            "sheet leaves this shape for another  ** UNSTABLE **")


def branch_line(predicted: Predicted) -> str:
    """The summary's line on the ribbons of a simulated shape that left their seeded
    branch (:meth:`kiri_inverse.forward.affine.Predicted.off_branch`), by their stations."""
    against, higher = predicted.off_branch()
    buckled = int(np.count_nonzero(predicted.buckled))
    if not len(against) and not len(higher):
        return (f"branch      every buckled ribbon ({buckled} of {len(predicted.stations)}) to the side it was "
                "seeded on, in its first mode")
    parts = [f"{len(picked)} {what} (at {', '.join(f'{x:+.1f}' for x in predicted.stations[picked])} mm from the middle)"
             for picked, what in ((against, "to the other side than seeded"), (higher, "not in their first mode"))
             if len(picked)]
    return f"branch      of {buckled} buckled ribbons, " + "; ".join(parts) + "  ** OFF THEIR BRANCH **"


def forward_report(result: ForwardDesign) -> dict[str, Any]:
    """The forward design as JSON-ready data."""
    return {
        "source": result.source,
        "model": result.model,
        "strain": result.strain,
        "strain_limit": result.strain_limit,
        "r": result.predicted.r,
        "k": result.predicted.k,
        "ribbon_k": result.predicted.moduli.tolist(),
        "force_n": result.predicted.force,
        "n_ribbons": len(result.predicted.stations),
        "snaps_at": None if result.predicted.snaps is None else result.predicted.snaps.tolist(),
        "lowest_stiffness_eigenvalue": result.predicted.stability,
        "path": None if (path := result.predicted.path) is None else {
            "strain": path.strains.tolist(), "force_n": path.forces.tolist(),
            "flat_ribbons": path.flat.sum(axis=1).tolist()},
        "off_branch": dict(zip(("against_seed", "higher_mode"),
                               (result.predicted.stations[picked].tolist() for picked in result.predicted.off_branch()))),
        "precursor_size_mm": np.ptp(result.boundary, axis=0).tolist(),
        "curvature": result.curvature.as_dict(),
        "ribbon_strain": None if result.ribbon_strain is None else dataclasses.asdict(result.ribbon_strain),
        "normalization": "K a^2, a = half the precursor's length along the stretch",
        "units": list(result.units),
    }


def forward_summary(result: ForwardDesign) -> str:
    """One screen about the shape."""
    c = result.curvature
    sign = "positive" if c.centre_gaussian > 1e-9 else "negative" if c.centre_gaussian < -1e-9 else "zero"
    return "\n".join([
        f"precursor   {result.source}  ({np.ptp(result.boundary[:, 0]):.2f} x {np.ptp(result.boundary[:, 1]):.2f} mm, "
        f"{len(result.predicted.stations)} ribbons)",
        f"strain      {result.strain:.4f} (the precursor takes up to {result.strain_limit:.4f}); "
        f"{result.model} model: r = {result.predicted.r:.4f}, k = {result.predicted.k:.4f}"
        + (" (means over the ribbons)" if result.model != "affine" else ""),
        *([f"force       {result.predicted.force:.4f} N between the clamps ("
           + ("the energy's derivative by their separation)" if result.model == "mechanics" else
              "the moving grip's reaction)")] if result.predicted.force is not None else []),
        f"curvature   K at C = {c.centre_gaussian:.3e} /mm^2 ({sign}), K a^2 = "
        f"{c.normalized_centre_gaussian:.4f}, H at C = {c.centre_mean:.4f} /mm",
        f"Gauss-Bonnet  int K dA {c.integral_gaussian:.4f} + int k_g ds {c.integral_geodesic:.4f} + corners "
        f"{c.corner_turning:.4f} = {c.gauss_bonnet:.4f}; 2 pi chi = {2 * np.pi * c.euler_characteristic:.4f}",
        *([f"bending     peak strain {100 * b.worst:.2f} % (a {b.worst_length:.1f} mm ribbon), {100 * b.widest:.2f} % "
           f"in the longest; allowable {100 * b.allowable:.2f} %" + ("  ** EXCEEDED **" if b.exceeded else "")]
          if (b := result.ribbon_strain) is not None else []),
        *([branch_line(result.predicted), path_line(result.predicted), stability_line(result.predicted)]
          if result.model == "fe" else []),
    ])


def _method_line(method: str, precursor: Precursor) -> str:
    """The summary's line on how the precursor was found (up to its strain)."""
    if isinstance(precursor, Tuned):
        return (f"tuned       ribbons x {precursor.factors.min():.3f}..{precursor.factors.max():.3f} of their "
                f"geodesics, {precursor.model} model's shape {100 * precursor.start_distance:.2f} % -> "
                f"{100 * precursor.distance:.2f} % from the target in {precursor.evaluations} solves"
                f"{' (stopped at the time limit)' if precursor.stopped_early else ''};   ")
    if method == "isometric":
        return "isometric   every station's geodesic;   "
    return f"Eq. 4       eta_x = {precursor.eta_x:.4f}   eta_y = {precursor.eta_y:.4f}   "


