"""The finite-element reference beside the affine and the mechanics models.

    python scripts/fe_reference.py [--keep FOLDER]

Writes outputs/fe-reference.md (the README's table between its generated markers):

1. The paper's three basic precursors (circle 60 mm at 0.30, square 60 mm at 0.65, the
   paper-like biconcave sheet at 1.47 with 0.75 mm ribbons): the strain their grip tabs
   leave them (:func:`kiri_inverse.fabrication.sheet.held_strain_limit`), the strain the
   finite-element run reaches (the biconcave sheet's on its static path alone), and at
   the paper's strain, or where the run stops short of it at the largest multiple of 0.05
   it reaches, each model's grip force, largest rise, K at C and the sheet's lowest point
   (a run to a lower strain takes other steps and may stop short of it as well: then at
   0.05 lower again); where that run's static path stopped and a damped transient carried
   it on (its snaps); how far the affine and the mechanics models' shapes are from the fe
   shape; the ribbons still flat along the fe run, where its upper edge turns straight
   and how far from straight it is at the end. The fe runs' force against strain goes to
   outputs/fe-force-strain.csv and outputs/fe-force-strain.png, beside the mechanics
   model's (outputs/force-strain.csv, from scripts/force_curves.py).
2. The shipped targets, each designed by Eq. 4 and by the tuned method: the distance of
   each model's shape to the target (target -> shape RMS, shape -> target RMS, and the
   largest of the two ways), as a share of the target's length; and, where the fe run
   converges, how far the affine and the mechanics models' shapes are from the fe shape.
3. The mesh: the vase's and the droplet's Eq. 4 designs under the fe model at the default
   mesh and at half the element sizes, with the ribbons that left their seeded branch
   (:meth:`kiri_inverse.forward.affine.Predicted.off_branch`).

Every finite-element run is timed beside the mechanics model's solve of the same sheet.
The rows run in two processes at once, the runs at half the element sizes first (the
vase's there took an hour and a half), so that the two processes end together; it takes
over two hours on two cores (the circle's and the spheroid's each half an hour or more,
their transient bridges crawling). With ``--keep FOLDER`` each row's result is
kept there as it is done, and a row found there is not run again: a run stopped part way
resumes where it was (empty the folder after a change to the models).
"""

from __future__ import annotations

import argparse
import csv
import pickle
import re
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np
from compare_methods import publish, table  # scripts/, the Markdown table of the designs' checks

from kiri_inverse import design
from kiri_inverse.defaults import CHECK_SAMPLES, CHECK_SEED, MODELS
from kiri_inverse.errors import InfeasibleError
from kiri_inverse.fabrication.ribbons import Ribbons
from kiri_inverse.fabrication.sheet import default_tabs, held_strain_limit
from kiri_inverse.forward import fe_sheet
from kiri_inverse.forward.design import forward_design
from kiri_inverse.forward.distance import Surface, compare
from kiri_inverse.forward.models import predict
from kiri_inverse.forward.primitives import paper_biconcave, precursor_outline

ROOT = Path(__file__).resolve().parents[1]
#: The paper's basic precursors: (precursor, strain, ribbon and boundary ribbon width, the
#: stops of the fe run's static path a transient may bridge: None for the default). The
#: biconcave sheet's 1.47 lies past the strain its tabs leave it (1.31): its static path
#: stops at 1.12 in three minutes, and bridged on from there the run went on for over an
#: hour without reaching 1.47 or giving up, so it is compared on its static path alone.
BASIC = (("circle:60", 0.30, 1.5, None), ("rectangle:60x60", 0.65, 1.5, None),
         ("biconcave:40x{1:.2f}:{2:.2f}".format(*paper_biconcave()), 1.47, 0.75, 0))
TARGETS, METHODS = ("droplet", "vase", "spheroid"), ("eq4", "tuned")
#: The Eq. 4 designs simulated again at half the element sizes (the two whose fe runs reach eps_re).
MESHED = ("vase", "droplet")
#: The runs go in this many processes at once (this machine's cores).
PROCESSES = 2


def apart(shape, reference, length: float) -> str:  # noqa: ANN001 - two Predicted
    """How far ``shape`` is from ``reference``: the RMS of the distances both ways (from
    points on each to the other surface), as a share of ``length`` (%)."""
    on_shape = Surface(shape.vertices, shape.faces, CHECK_SAMPLES, CHECK_SEED)
    on_reference = Surface(reference.vertices, reference.faces, CHECK_SAMPLES, CHECK_SEED + 1)
    both = np.concatenate([on_reference.distance(on_shape.samples), on_shape.distance(on_reference.samples)])
    return f"{100 * np.sqrt(np.mean(both**2)) / length:.2f}"


def from_fe(shapes: dict, length: float) -> str:
    """The affine and the mechanics models' shapes' distance to the fe shape (``apart``),
    as the tables print it."""
    return " / ".join(apart(shapes[model], shapes["fe"], length) for model in MODELS[:2])


def nearer(rows: list[list[str]], label) -> list[str]:  # noqa: ANN001 - row -> its name
    """Which of the affine and the mechanics models is nearer the fe shape on each row whose
    last cell holds both distances (``from_fe``), as phrases."""
    phrases = []
    for row in rows:
        if " / " in row[-1]:
            affine, mechanics = (float(v) for v in row[-1].split(" / "))
            model, near, far = ("mechanics", mechanics, affine) if mechanics < affine else ("affine", affine, mechanics)
            phrases.append(f"{label(row)}: the {model} model ({near:.2f} against {far:.2f} %)")
    return phrases


def reach(precursor: str, strain: float, width: float, bridges: int | None):  # -> (float, ForwardDesign | None)
    """The strain the fe model reaches on the way to ``strain``, and its shape there when
    it converges (``strain`` itself then)."""
    try:
        return strain, forward_design(precursor, strain, ribbon_width=width, boundary_width=width, model="fe",
                                      bridges=bridges)
    except InfeasibleError as error:
        if error.reached is None:  # not a run that stopped short
            raise
        return error.reached, None


def snapped(shape) -> str:  # noqa: ANN001 - a Predicted
    """Where the fe run's static path stopped and a transient carried it on, as the tables print it."""
    return ", ".join(f"{strain:.3f}" for strain in shape.snaps) or "none"


def buckling(path, strain: float) -> str:  # noqa: ANN001 - a Path
    """The ribbons still flat at a quarter, a half, three quarters and all of ``strain``, and
    where the upper edge turns straight, as the table prints them."""
    flat = " / ".join(str(path.flat_at(share * strain)) for share in (0.25, 0.5, 0.75, 1.0))
    try:
        straight = f"{path.critical_strain():.3f}"
    except InfeasibleError:
        straight = "-"
    return f"{flat} of {path.flat.shape[1]}; {straight}"


def held(precursor: str, width: float) -> str:
    """The strain the sheet's default grip tabs leave it (where its boundary ribbon's
    centre line turns straight between them), as the table prints it."""
    boundary = precursor_outline(precursor)
    return f"{held_strain_limit(boundary, width, default_tabs(boundary, width)):.2f}"


def sagged(path) -> str:  # noqa: ANN001 - a Path or None
    """How far the fe run's upper edge is from straight at its end (:attr:`Path.sags`: its
    middle below the line between the outermost ribbons' roots, mm; negative: still
    concave), as the table prints it."""
    return "-" if path is None else f"{path.sags[-1]:+.2f}"


def basic_row(case: tuple[str, float, float, int | None]) -> tuple[list[str], object]:  # -> (row, fe Path or None)
    precursor, strain, width, bridges = case
    start = time.perf_counter()
    reached, fe_shape = reach(precursor, strain, width, bridges)
    compared = strain if reached >= strain else np.floor(reached / 0.05 + 1e-9) * 0.05
    # A run to a lower strain takes other steps, and may stop short of it too: then 0.05 lower.
    while fe_shape is None and compared > 0:
        fe_shape = reach(precursor, compared, width, bridges)[1]
        compared = compared if fe_shape is not None else compared - 0.05
    cells = [precursor.split(":")[0], f"{strain:g}", f"{reached:.3f}", f"{compared:.2f}"]
    if fe_shape is None:
        return cells + ["-"] * 7, None
    shapes = {model: fe_shape if model == "fe" else
              forward_design(precursor, compared, ribbon_width=width, boundary_width=width, model=model)
              for model in MODELS}
    forces = " / ".join(f"{shapes[m].predicted.force:.3f}" for m in MODELS[1:])
    rises = " / ".join(f"{np.max(np.abs(shapes[m].predicted.rises)):.2f}" for m in MODELS)
    gauss = " / ".join(f"{shapes[m].curvature.normalized_centre_gaussian:+.3f}" for m in MODELS)
    lowest = " / ".join(f"{shapes[m].predicted.vertices[:, 2].min():.2f}" for m in MODELS)
    fe_length = float(np.ptp(shapes["fe"].predicted.vertices[:, 0]))
    near = from_fe({m: shapes[m].predicted for m in MODELS}, fe_length)
    path = fe_shape.predicted.path
    row = cells + [snapped(fe_shape.predicted), buckling(path, compared), forces, rises, gauss, lowest, near]
    print(" | ".join(row), f"({time.perf_counter() - start:.0f} s)", flush=True)  # noqa: T201
    return row, path


def distance(made, model: str):  # noqa: ANN001, ANN201 - a Design; (str, float, Predicted)
    """The design's shape under ``model`` against its target, as the table prints it, the
    seconds the model took, and the shape."""
    target = Surface(made.target.vertices, made.target.faces, CHECK_SAMPLES, CHECK_SEED + 1)
    start = time.perf_counter()
    predicted = predict(made.pattern, made.eps_re, model, made.material)
    seconds = time.perf_counter() - start
    on_predicted = Surface(predicted.vertices, predicted.faces, CHECK_SAMPLES, CHECK_SEED)
    d = compare(on_predicted, predicted.backbone, target, made.curves.backbone, made.target.length)
    worst = max(d.to_predicted_max, d.to_target_max)
    off = sum(map(len, predicted.off_branch()))
    return (f"{100 * d.to_predicted_rms / d.length:.2f} ({100 * d.to_target_rms / d.length:.2f}; "
            f"{100 * worst / d.length:.1f})" + (f", {off} ribbons off their branch" if off else "")), seconds, predicted


def design_row(case: tuple[str, str]) -> tuple[list[str], str]:
    name, method = case
    made = design(ROOT / "targets" / f"{name}.stl", method=method, check=False)
    cells, seconds, shapes = [name, method, f"{made.eps_re:.3f}"], {}, {}
    for model in MODELS:
        start = time.perf_counter()
        try:
            text, seconds[model], shapes[model] = distance(made, model)
        except InfeasibleError as error:
            text, seconds[model] = f"no shape: {error}", time.perf_counter() - start
        cells.append(text)
    if "fe" in shapes and len(shapes["fe"].snaps):
        cells[-1] += f"; snaps at {snapped(shapes['fe'])}"
    row = cells + [from_fe(shapes, made.target.length) if "fe" in shapes else "-"]
    given_up = "" if cells[-1].startswith(tuple("0123456789")) else " (to give up)"
    times = (f"{name} {method}: fe {seconds['fe']:.0f} s{given_up}, mechanics {seconds['mechanics']:.2f} s, "
             f"{seconds['fe'] / seconds['mechanics']:.0f}x")
    print(" | ".join(cells), f"({times})", flush=True)  # noqa: T201
    return row, times


def fe_design(name: str, element: float = fe_sheet.ELEMENT, segments: int = fe_sheet.SEGMENTS,
              steps: int = fe_sheet.STEPS):  # noqa: ANN201 - (Design, Simulation or the InfeasibleError, seconds)
    """The shipped target ``name``'s Eq. 4 design and its fe run at its eps_re with this
    mesh and these load steps (the run, or the error that stopped it), and the run's time."""
    made = design(ROOT / "targets" / f"{name}.stl", method="eq4", check=False)
    pattern = made.pattern
    clamps = default_tabs(pattern.boundary, pattern.boundary_width)
    ribbons = Ribbons(made.material, pattern.ribbon_width, pattern.boundary_width)
    start = time.perf_counter()
    try:
        run = fe_sheet.simulate(pattern.boundary, pattern.stations, made.eps_re, ribbons, clamps, steps=steps,
                                element=element, segments=segments)
    except InfeasibleError as error:
        run = error
    return made, run, time.perf_counter() - start


def to_target(made, shape) -> str:  # noqa: ANN001 - a Design, a Predicted
    """The target -> shape RMS, % of the target's length, as the tables print it."""
    target = Surface(made.target.vertices, made.target.faces, CHECK_SAMPLES, CHECK_SEED + 1)
    on_shape = Surface(shape.vertices, shape.faces, CHECK_SAMPLES, CHECK_SEED)
    d = compare(on_shape, shape.backbone, target, made.curves.backbone, made.target.length)
    return f"{100 * d.to_predicted_rms / d.length:.2f}"


def mesh_row(case: tuple[str, float, int]) -> list[str]:
    name, element, segments = case
    made, run, seconds = fe_design(name, element, segments)
    cells = [name, f"{element:g}", f"{segments}"]
    if isinstance(run, InfeasibleError):
        return cells + [f"no shape: {run}"] + ["-"] * 5 + [f"{seconds:.0f}"]
    shape = run.predicted
    against, higher = shape.off_branch()
    row = cells + [f"{run.nodes}", f"{shape.force:.4f}", f"{np.max(np.abs(shape.rises)):.3f}",
                   to_target(made, shape), f"{len(against)} / {len(higher)}", snapped(shape), f"{seconds:.0f}"]
    print(" | ".join(row), flush=True)  # noqa: T201
    return row


def curves(names: list[str], paths: list) -> None:
    """The fe runs' force against strain, beside the mechanics model's
    (``outputs/force-strain.csv``, from ``scripts/force_curves.py``): writes
    ``outputs/fe-force-strain.csv`` and ``outputs/fe-force-strain.png``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(ROOT / "outputs" / "force-strain.csv", encoding="utf-8") as handle:
        mechanics = list(csv.DictReader(handle))
    figure, axes = plt.subplots(figsize=(7, 4.5), dpi=110)
    rows = []
    for (name, path), colour in zip(zip(names, paths, strict=True), ("C0", "C1", "C2"), strict=True):
        label = name.split(":")[0]
        theirs = [(float(r["strain"]), float(r["force_N"])) for r in mechanics if r["precursor"] == name]
        if theirs:
            axes.plot(*zip(*theirs, strict=True), "--", color=colour, label=f"{label}, mechanics")
        if path is None:
            continue
        shown = path.strains >= 0.01  # as the mechanics curves, past the first steps' rise to buckling
        axes.plot(path.strains[shown], path.forces[shown], "-", color=colour, label=f"{label}, fe")
        rows += [[name, f"{e:.5f}", f"{f:.6g}", int(n), f"{g:.4f}"]
                 for e, f, n, g in zip(path.strains, path.forces, path.flat.sum(axis=1), path.sags, strict=True)]
    axes.set_xlabel("strain")
    axes.set_ylabel("reaction force between the clamps (N)")
    axes.set_yscale("log")
    axes.set_title("the paper's basic precursors: fe (solid) and mechanics (dashed), PET 127 um")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(ROOT / "outputs" / "fe-force-strain.png")
    with open(ROOT / "outputs" / "fe-force-strain.csv", "w", newline="", encoding="utf-8") as handle:
        out = csv.writer(handle)
        out.writerow(["precursor", "strain", "force_N", "flat_ribbons", "sag_mm"])
        out.writerows(rows)


def run(job: tuple[str, tuple], keep: Path | None = None):  # noqa: ANN201 - what the job's function returns
    """One row's job (for the processes' pool): ``(kind, case)``; its result kept in the
    folder ``keep``, or read from there when it is there already."""
    kind, case = job
    kept = keep / (re.sub(r"[^0-9A-Za-z.]+", "-", "-".join(map(str, (kind, *case)))) + ".pickle") if keep else None
    if kept is not None and kept.exists():
        with open(kept, "rb") as handle:
            return pickle.load(handle)  # noqa: S301 - this script's own results
    done = {"basic": basic_row, "design": design_row, "mesh": mesh_row}[kind](case)
    if kept is not None:
        with open(kept.with_suffix(".part"), "wb") as handle:
            pickle.dump(done, handle)
        kept.with_suffix(".part").replace(kept)
    return done


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", type=Path, help="keep each row's result in this folder and reuse those there")
    keep = parser.parse_args().keep
    if keep is not None:
        keep.mkdir(parents=True, exist_ok=True)
    jobs = ([("basic", case) for case in BASIC] + [("design", (name, method)) for name in TARGETS for method in METHODS]
            + [("mesh", (name, element, segments)) for name in MESHED for element, segments in
               ((fe_sheet.ELEMENT, fe_sheet.SEGMENTS), (fe_sheet.ELEMENT / 2, 2 * fe_sheet.SEGMENTS))])
    # The runs at half the element sizes first, then in the tables' order.
    order = sorted(jobs, key=lambda job: not (job[0] == "mesh" and job[1][1] < fe_sheet.ELEMENT))
    with Pool(PROCESSES) as pool:  # each job its own engine's model
        done = dict(zip(order, pool.starmap(run, [(job, keep) for job in order], chunksize=1), strict=True))
    basic, paths = zip(*(done[job] for job in jobs if job[0] == "basic"), strict=True)
    basic = [row[:2] + [held(case[0], case[2])] + row[2:6] + [sagged(path)] + row[6:]
             for row, case, path in zip(basic, BASIC, paths, strict=True)]
    curves([case[0] for case in BASIC], paths)
    designs, times = zip(*(done[job] for job in jobs if job[0] == "design"), strict=True)
    designs = list(designs)
    mesh = [done[job] for job in jobs if job[0] == "mesh"]
    lines = [
        "The paper's basic precursors. Each figure is given affine / mechanics / fe (the force: "
        "mechanics / fe, N); K at C as K a^2; the lowest point of the sheet below its clamps (mm). "
        "The tabs leave it: the strain where the boundary ribbon's centre line turns straight between the "
        "grip tabs, which no sheet cut so passes. "
        "Compared at the paper's strain, or at the largest multiple of 0.05 the fe run reaches (and a run "
        "to that strain reaches too); the biconcave sheet's run is its static path alone (no transient "
        "carries it past a stop). "
        "The last column: how far the affine / the mechanics model's shape is from the fe shape "
        "(RMS of the distances both ways, % of the fe shape's length):",
        "",
        *table(["precursor", "paper's strain", "the tabs leave it", "fe reaches", "compared at", "fe snaps at",
                "fe: flat ribbons at 1/4, 1/2, 3/4, all of it; upper edge straight at",
                "fe: upper edge's sag at the end (mm)", "force (N)",
                "largest rise (mm)", "K a^2 at C", "lowest z (mm)", "from the fe shape (%)"], basic),
        "",
        "The shipped designs: target -> shape RMS (shape -> target RMS; the largest of both ways), "
        "% of the target's length; the last column: how far the affine / the mechanics model's shape "
        "is from the fe shape (RMS both ways, % of the target's length):",
        "",
        *table(["target", "method", "eps_re", *(f"{model} model" for model in MODELS), "from the fe shape (%)"],
               designs),
        "",
        "Nearer the fe shape, where the fe run reaches the strain: "
        + "; ".join(nearer(basic, lambda row: f"{row[0]} at {row[4]}")
                    + nearer(designs, lambda row: f"{row[0]} {row[1]}")) + ".",
        "",
        "The fe model's mesh, on the vase's and the droplet's Eq. 4 designs (largest element along the "
        "boundary ribbon, elements a ribbon; distance as above, target -> shape RMS; off their branch: the "
        "buckled ribbons gone to the other side than seeded / not in their first mode):",
        "",
        *table(["design", "element (mm)", "a ribbon", "nodes", "force (N)", "largest rise (mm)", "RMS (%)",
                "off their branch", "snaps at", "seconds"], mesh),
        "",
        "Time of the fe model beside the mechanics model's on each design (as each ran beside other rows, on a shared "
        "machine): " + "; ".join(times) + ".",
        "",
    ]
    publish(lines, "fe-reference.md")


if __name__ == "__main__":
    main()
