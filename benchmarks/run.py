"""Benchmark: kiri-inverse end to end on half ellipsoids of 10^4, 5 x 10^4, 10^5 and 10^6 faces,
and the mechanics model's solve.

    python benchmarks/run.py [--sizes 1e4 5e4 1e5 1e6] [--runs 3] [--naive-runs 3] [--mechanics-runs 3]
                             [--tuned-runs 2] [--fe-runs 1] [--fe-targets vase droplet spheroid]
                             [--out outputs/benchmark.md]

Each target is the half ellipsoid (40, 25, 20) mm as an open dome; its representative
geodesic (at its widest station, x = 0) is the half ellipse of semi-axes 25 and 20,
exactly 2 * 25 * E(m = 0.36) = 70.904170 mm long. For each size the script

- times the whole command ``kiri-inverse TARGET -o OUT.dxf --report R.json`` in a fresh
  process, several runs (median), and measures the peak memory (max RSS) of each;
- reads the time of every pipeline step from the report (median over the runs);
- times the naive baseline in the same run, between the command's first runs (median of
  ``--naive-runs``, so that both see the machine alike): potpourri3d's heat-method
  distance solver built on the whole mesh, and the distance it gives between the
  geodesic's end points;
- at the largest size, measures the floor in the same run: the fixed costs (the whole
  command on the smallest target) plus reading the STL and one sort of a key of each
  corner, each in a fresh process between the command's runs (medians; the end-to-end
  time over the floor is the median of each run's ratio to the floor measured beside it,
  so that the machine's speed, which drifts over a run, is the same in both);
- prints a table with the ratios and the geodesic errors and writes it as Markdown.

Then it times the mechanics model's solve (:func:`kiri_inverse.forward.mechanics.solve`,
its default 160 chain segments; median of ``--mechanics-runs``) on the paper's 60 mm
circle at strain 0.30 and the paper-like biconcave sheet at 1.0 (0.75 mm ribbons and
boundary), and on the circle at 0.30 with ribbons 0.5 to 3 mm wide (the boundary ribbon
1.5 mm): how the solve's time grows with the number of ribbons. Each from the affine
start and from the solution at the strain 0.01 lower, by Newton's method and by SLSQP,
in turn; then two strain paths (``force_curve``) by either.

Then the tuned design's search on the shipped vase and droplet, its mechanics solves by
Newton's method and by SLSQP (as before Newton's method), and by Newton's method with its
searches one after the other in one process (``parallel=False``; else those after the
first run in child processes alongside it), in turn ``--tuned-runs`` times.

Last, the check of the shipped designs under the fe model beside the mechanics model: each
of ``--fe-targets``' Eq. 4 design at its eps_re (the shipped vase, droplet and
spheroid), the fe model's prediction (:func:`kiri_inverse.forward.models.predict`) as a
design's check runs it (checked for stability, and settled where it is no stable
equilibrium), the fe model's static path alone (``stability=False``; timed to where it
stops, where it stops short) and the mechanics model's, run in turn ``--fe-runs`` times a
target (needs the ``fe`` extra): each one's median seconds, the median of the fe check's
and the mechanics model's pairs' ratios, and how many times each fe check settled its
shape.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

EXACT = 70.904170
ROOT = Path(__file__).resolve().parents[1]

# Runs a command and prints its own wall time and its child's peak memory (KiB).
_MEASURE = textwrap.dedent(
    """
    import resource, subprocess, sys, time
    start = time.perf_counter()
    code = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL).returncode
    print(time.perf_counter() - start, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, code)
    """
)

_NAIVE = textwrap.dedent(
    """
    import resource, sys, time
    import numpy as np
    import potpourri3d as pp3d
    from kiri_inverse.mesh.load import load_mesh
    mesh = load_mesh(sys.argv[1])
    v = mesh.vertices
    ends = [int(np.argmin(np.linalg.norm(v - p, axis=1))) for p in ([0, -25, 0], [0, 25, 0])]
    start = time.perf_counter()
    solver = pp3d.MeshHeatMethodDistanceSolver(v, mesh.faces)
    built = time.perf_counter()
    distance = solver.compute_distance(ends[0])[ends[1]]
    done = time.perf_counter()
    print(built - start, done - built, distance, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    """
)

# The least any command must do with a binary STL beyond its fixed costs: read the file
# and sort one key of each corner (joining the corners needs at least that); prints the
# seconds of that alone, the interpreter's start and numpy's import left out.
_FLOOR = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    imported = time.perf_counter()
    data = np.fromfile(sys.argv[1], dtype=np.uint8)
    count = int(data[80:84].view("<u4")[0])
    record = np.dtype([("normal", "<f4", 3), ("corners", "<u4", (3, 3)), ("attribute", "<u2")])
    corners = data[84:].view(record)["corners"].reshape(-1, 3).astype(np.uint64)
    keys = (corners[:, 0] << np.uint64(32)) ^ (corners[:, 1] << np.uint64(16)) ^ corners[:, 2]
    np.sort(keys)
    print(time.perf_counter() - imported, len(keys), count)
    """
)


def make_target(faces: float, folder: Path) -> tuple[Path, int]:
    from kiri_inverse.forward import primitives as shapes
    from kiri_inverse.io.files import write_mesh

    stations = int(round(np.sqrt(faces))) | 1  # odd: a row of vertices at x = 0
    half_width = lambda x: 25.0 * np.sqrt(np.clip(1.0 - (np.asarray(x) / 40.0) ** 2, 0.0, None))  # noqa: E731
    vertices, triangles = shapes.dome(half_width, -40.0, 40.0, 0.8, stations=stations, around=stations // 2)
    path = folder / f"ellipsoid-{len(triangles)}.stl"
    write_mesh(vertices, triangles, path)
    return path, len(triangles)


def measure(command: list[str]) -> tuple[float, float, int]:
    out = subprocess.run([sys.executable, "-c", _MEASURE, *command], capture_output=True, text=True, check=True)
    seconds, rss, code = out.stdout.split()
    return float(seconds), int(rss) / 1024.0, int(code)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=float, nargs="+", default=[1e4, 5e4, 1e5, 1e6])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "benchmark.md")
    parser.add_argument("--no-naive", action="store_true", help="skip the heat-method baseline")
    parser.add_argument("--mechanics-runs", type=int, default=3,
                        help="times each mechanics solve is run (median; 0 skips them; default 3)")
    parser.add_argument("--tuned-runs", type=int, default=2,
                        help="times the tuning of the vase and the droplet is run each way in turn (0 skips; "
                             "default 2)")
    parser.add_argument("--fe-runs", type=int, default=1,
                        help="times the fe and the mechanics checks of each target are run in turn (0 skips; "
                             "default 1)")
    parser.add_argument("--fe-targets", nargs="+", default=["vase", "droplet", "spheroid"],
                        help="the shipped targets whose Eq. 4 designs the fe check runs on (default all three)")
    parser.add_argument("--naive-runs", type=int, default=3,
                        help="times the baseline is built per size, between the command's runs (median; default 3)")
    args = parser.parse_args()
    cli = str(Path(sys.executable).with_name("kiri-inverse"))
    rows, steps_table = [], []
    help_times = [measure([cli, "--help"])[0] for _ in range(5)]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        small_target, _ = make_target(min(args.sizes), folder)  # the floor's fixed costs
        for size in args.sizes:
            target, n_faces = make_target(size, folder)
            walls, peaks, timings, lengths, naive, floor, fixed = [], [], [], [], [], [], []
            for run in range(args.runs):
                report = folder / f"r{run}.json"
                wall, peak, code = measure([cli, str(target), "-o", str(folder / "o.dxf"), "--report", str(report), "-q"])
                if code != 0:
                    raise SystemExit(f"kiri-inverse failed on {target} (exit {code})")
                data = json.loads(report.read_text())
                walls.append(wall)
                peaks.append(peak)
                timings.append(data["timings_s"])
                lengths.append(data["geodesic_length"])
                if not args.no_naive and run < args.naive_runs:  # interleaved: both see the machine alike
                    out = subprocess.run([sys.executable, "-c", _NAIVE, str(target)], capture_output=True, text=True,
                                         check=True)
                    naive.append([float(value) for value in out.stdout.split()])
                if size == max(args.sizes):  # the floor, interleaved too
                    out = subprocess.run([sys.executable, "-c", _FLOOR, str(target)], capture_output=True, text=True,
                                         check=True)
                    seconds, keys, count = out.stdout.split()
                    if int(keys) != 3 * int(count):
                        raise SystemExit(f"the floor read {keys} corners of {count} triangles in {target}")
                    floor.append(float(seconds))
                    # The fixed costs: the whole command on the smallest target, between these runs.
                    fixed.append(measure([cli, str(small_target), "-o", str(folder / "o.dxf"), "-q"])[0])
            steps = {name: statistics.median(t[name] for t in timings) for name in timings[0]}
            row = {
                "faces": n_faces,
                "wall": statistics.median(walls),
                "peak": max(peaks),
                "steps": steps,
                "error": lengths[0] / EXACT - 1.0,
            }
            if floor:
                row["read_and_sort"] = statistics.median(floor)
                row["fixed"] = statistics.median(fixed)
                row["over_floor"] = statistics.median(w / (f + r) for w, f, r in zip(walls, fixed, floor))
            if naive:
                build, solve, distance, _ = (statistics.median(column) for column in zip(*naive))
                row.update(naive_build=build, naive_solve=solve, naive_error=distance / EXACT - 1.0,
                           naive_peak=max(r[3] for r in naive) / 1024.0)
            rows.append(row)
            print(f"{n_faces:>9} faces: {row['wall']:.2f} s, {row['peak']:.0f} MiB", file=sys.stderr)
            steps_table.append((n_faces, steps))
    lines = [
        "# Benchmark",
        "",
        f"Made by `python benchmarks/run.py` on {time.strftime('%Y-%m-%d')}, {args.runs} runs per size "
        f"(median; the baseline {min(args.naive_runs, args.runs)} times, between them), on a machine "
        f"({_machine()}). Targets: the half ellipsoid (40, 25, 20) mm; "
        f"exact geodesic {EXACT} mm.",
        "",
        "| faces | end to end (s) | peak memory (MiB) | geodesic error | heat-method build, whole mesh (s) | "
        "its memory (MiB) | its error | speed-up over the heat build | s per 10^6 faces |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in rows:
        naive = row.get("naive_build")
        lines.append(
            f"| {row['faces']} | {row['wall']:.2f} | {row['peak']:.0f} | {100 * row['error']:+.4f} % | "
            + (f"{naive:.2f} | {row['naive_peak']:.0f} | {100 * row['naive_error']:+.2f} % | "
               f"{naive / row['wall']:.1f}x | " if naive is not None else "- | - | - | - | ")
            + f"{row['wall'] / row['faces'] * 1e6:.2f} |"
        )
    largest, smallest = max(rows, key=lambda row: row["faces"]), min(rows, key=lambda row: row["faces"])
    if "read_and_sort" in largest and len(rows) > 1:
        fixed, floor_time = largest["fixed"], largest["fixed"] + largest["read_and_sort"]
        lines += [
            "",
            f"The floor at {largest['faces']} faces: the fixed costs (the whole command on the {smallest['faces']}-face "
            f"target: Python's start-up, the imports, the fit, the pattern, the files) {fixed:.2f} s, plus reading the "
            f"STL and one sort of a key of each of its {3 * largest['faces']} corners {largest['read_and_sort']:.3f} s "
            f"(medians of {args.runs}, both between the command's runs): "
            f"{floor_time:.2f} s. End to end is {largest['over_floor']:.1f} times that (the median of each run's "
            f"ratio to the floor measured beside it).",
        ]
        if "naive_build" in largest:
            goal = largest["naive_build"] / 20.0
            lines.append(f"20 times as fast as the heat build would be {goal:.2f} s end to end: "
                         + (f"less than the fixed costs alone ({fixed:.2f} s)." if goal < fixed else
                            f"{goal / floor_time:.1f} times the floor."))
    lines += [
        "",
        f"`kiri-inverse --help`: {statistics.median(help_times):.3f} s (median of 5).",
        "",
        "Seconds per step (median), from the report's `timings_s`; the rest of the end-to-end "
        "time is Python's start-up, imports and writing the files:",
        "",
        "| faces | " + " | ".join(steps_table[0][1]) + " |",
        "| --- |" + " --- |" * len(steps_table[0][1]),
    ]
    for n_faces, steps in steps_table:
        lines.append(f"| {n_faces} | " + " | ".join(f"{v:.3f}" for v in steps.values()) + " |")
    if len(rows) > 1:
        lines += ["", "Growth between sizes (time ratio over face ratio; 1 is linear):", ""]
        for a, b in zip(rows, rows[1:]):
            face_ratio = b["faces"] / a["faces"]
            lines.append(
                f"- {a['faces']} -> {b['faces']} faces (x{face_ratio:.1f}): time x{b['wall'] / a['wall']:.2f}, "
                f"memory x{b['peak'] / a['peak']:.2f}"
            )
    if args.mechanics_runs > 0:
        lines += ["", *mechanics_lines(args.mechanics_runs)]
    if args.tuned_runs > 0:
        lines += ["", *tuned_lines(args.tuned_runs)]
    if args.fe_runs > 0:
        lines += ["", *fe_lines(args.fe_runs, args.fe_targets)]
    text = "\n".join(lines) + "\n"
    print(text)
    args.out.write_text(text)


def in_turn(runs: int, kinds, call, seconds_of=None):  # noqa: ANN001, ANN201 - ({kind: median seconds}, {kind: last result})
    """``call(kind)`` for each of ``kinds`` in turn, ``runs`` times (so that all see the
    machine alike): each kind's median seconds (the call's own, or ``seconds_of(result)``
    where the result says what to time) and its last result."""
    seconds: dict[str, list[float]] = {kind: [] for kind in kinds}
    last = {}
    for _ in range(runs):
        for kind in kinds:
            begin = time.perf_counter()
            last[kind] = call(kind)
            spent = time.perf_counter() - begin
            seconds[kind].append(spent if seconds_of is None else seconds_of(last[kind]))
    return {kind: statistics.median(values) for kind, values in seconds.items()}, last


def mechanics_lines(runs: int) -> list[str]:
    """The mechanics solves' table (Markdown lines): seconds (median of ``runs``) and what
    each solution is (ribbons, how many taut, energy, reaction force): from the affine start
    by SLSQP and by Newton's method, and from the solution at a strain 0.01 lower by both (the
    four solves in turn, so that they see the machine alike); and two strain paths."""
    from kiri_inverse.fabrication.material import material
    from kiri_inverse.fabrication.pattern import make_pattern
    from kiri_inverse.fabrication.ribbons import Ribbons
    from kiri_inverse.forward.mechanics import force_curve, solve
    from kiri_inverse.forward.primitives import biconcave, paper_biconcave, precursor_outline

    import inspect

    stock, spec, circle = material(), paper_biconcave(), precursor_outline("circle:60")
    bic = f"biconcave:{spec[0]:g}x{spec[1]:.2f}:{spec[2]:.2f}"
    cases = [(bic, biconcave(*spec), 1.0, 0.75, 0.75)]
    cases += [("circle:60", circle, 0.30, ribbon, 1.5) for ribbon in (0.5, 0.75, 1.0, 1.5, 2.0, 3.0)]
    segments = inspect.signature(solve).parameters["segments"].default
    lines = [
        f"Mechanics model, one solve ({segments} chain segments; median of {runs}): from the affine start by "
        "SLSQP (the solver before Newton's method) and by Newton's method (the default), and from the solution at "
        "the strain 0.01 lower by Newton's method and by SLSQP, the four in turn:",
        "",
        "| sheet | strain | ribbon / boundary width (mm) | ribbons | taut | energy (N mm) | force (N) | SLSQP (s) | "
        "Newton (s) | warm, Newton (s) | warm, SLSQP (s) | Newton's speed-up over SLSQP, cold / warm |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, outline, eps, width, boundary in cases:
        pattern = make_pattern(outline, width, boundary)
        ribbons = Ribbons(stock, width, boundary)
        start = solve(pattern.boundary, pattern.stations, eps - 0.01, ribbons).phi
        kinds = [(kind, warm) for warm in (False, True) for kind in ("slsqp", "newton")]
        seconds, solved = in_turn(runs, kinds, lambda key: solve(  # noqa: B023 - called at once
            pattern.boundary, pattern.stations, eps, ribbons, start=start if key[1] else None, solver=key[0]))  # noqa: B023
        for (kind, warm), found in solved.items():  # each solve is the same in every run
            if kind == "newton" and found.minimizer != "newton":
                raise SystemExit(f"Newton's method did not converge on {name} at {eps} ({'warm' if warm else 'cold'})")
        solution = solved["newton", True]
        cold_slsqp, cold, slsqp, newton = (seconds[key] for key in
                                           (("slsqp", False), ("newton", False), ("slsqp", True), ("newton", True)))
        lines.append(f"| {name} | {eps:.2f} | {width:g} / {boundary:g} | {len(pattern.stations)} | {solution.taut} | "
                     f"{solution.energy:.4f} | {solution.predicted.force:.4f} | {cold_slsqp:.3f} | {cold:.4f} | "
                     f"{newton:.4f} | {slsqp:.3f} | {cold_slsqp / cold:.0f}x / {cold_slsqp / newton:.0f}x |")
        print(lines[-1], file=sys.stderr)
    paths = [("circle:60", circle, np.linspace(0.05, 0.30, 6), 1.5), (bic, biconcave(*spec), np.linspace(0.2, 1.0, 5), 0.75)]
    lines += ["", "Strain paths (`force_curve`, each strain from the line through the last two solutions; median of "
              f"{runs}, in turn):", "", "| sheet | strains | Newton (s) | SLSQP (s) | speed-up |", "| --- | --- | --- | --- | --- |"]
    for name, outline, strains, width in paths:
        pattern = make_pattern(outline, width, width)
        seconds, _ = in_turn(runs, ("newton", "slsqp"), lambda kind: force_curve(  # noqa: B023 - called at once
            pattern.boundary, pattern.stations, strains, Ribbons(stock, width, width), segments, solver=kind))
        newton, slsqp = seconds["newton"], seconds["slsqp"]
        lines.append(f"| {name} | {strains[0]:g} to {strains[-1]:g} ({len(strains)}) | {newton:.3f} | {slsqp:.3f} | "
                     f"{slsqp / newton:.0f}x |")
        print(lines[-1], file=sys.stderr)
    return lines


def tuned_lines(runs: int) -> list[str]:
    """The tuned design's search (:func:`kiri_inverse.inverse.tuned.map_tuned`, the design's
    default ribbons and shortest cut) on the shipped vase and droplet (Markdown lines): its
    mechanics solves by Newton's method (each from the nearest precursor's solution) and by
    SLSQP (each from the affine start, as before Newton's method), in turn ``runs`` times;
    the median seconds and the tuned distances, which must agree."""
    import inspect

    from kiri_inverse import design
    from kiri_inverse.defaults import SOLVERS, TUNE_EVALUATIONS, TUNE_LEANS
    from kiri_inverse.fabrication.ribbons import Ribbons
    from kiri_inverse.fabrication.rules import Rules
    from kiri_inverse.inverse.isometric import measure_stations
    from kiri_inverse.inverse.tuned import map_tuned

    lines = [
        f"The tuned design's search ({len(TUNE_LEANS)} Nelder-Mead searches sharing {TUNE_EVALUATIONS} evaluations, the "
        f"stations measured once, the searches after the first in child processes alongside it), its mechanics solves "
        f"by Newton's method (from the nearest precursor's solution) and by SLSQP (from the affine start), and by "
        f"Newton's method with the searches one after the other in this process (`parallel=False`), in turn "
        f"{runs} times:",
        "",
        "| target | Newton (s) | SLSQP (s) | speed-up | Newton, searches in turn (s) | searches alongside over in turn | "
        "tuned distance, Newton / SLSQP / in turn |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name in ("vase", "droplet"):
        made = design(ROOT / "targets" / f"{name}.stl", check=False)
        stations = measure_stations(made.target)
        widths = inspect.signature(design).parameters
        ribbons = Ribbons(made.material, widths["ribbon_width"].default, widths["boundary_width"].default)
        kinds = [*SOLVERS, "in turn"]
        seconds, found = in_turn(runs, kinds, lambda kind: map_tuned(  # noqa: B023 - called at once
            made.target, ribbons, Rules().min_cut, stations=stations, solver=SOLVERS[0] if kind == "in turn" else kind,  # noqa: B023
            parallel=kind != "in turn"))
        newton, slsqp, alone = (seconds[kind] for kind in kinds)
        lines.append(f"| {name} | {newton:.2f} | {slsqp:.2f} | {slsqp / newton:.1f}x | {alone:.2f} | "
                     f"{alone / newton:.2f}x | " + " / ".join(f"{100 * found[kind].distance:.4f} %" for kind in kinds)
                     + " |")
        print(lines[-1], file=sys.stderr)
    return lines


def fe_lines(runs: int, targets: list[str]) -> list[str]:
    """The fe model's check of each shipped target's Eq. 4 design, its static path alone and
    the mechanics model's prediction (Markdown lines): the three run in turn ``runs`` times
    a target. A static path that stops short of eps_re is timed to where it stops."""
    from importlib.util import find_spec

    from kiri_inverse import design
    from kiri_inverse.errors import InfeasibleError
    from kiri_inverse.forward.models import predict

    if find_spec("openseespy") is None:
        return ["The fe model's check: not timed (the `fe` extra is not installed)."]
    runs_of = {  # what is timed: the fe check as a design's check runs it, its static path alone, mechanics
        "fe check": {"model": "fe"},
        "static path alone": {"model": "fe", "stability": False},
        "mechanics": {"model": "mechanics"},
    }
    lines = [
        f"The check of the shipped designs under the fe model: each target's Eq. 4 design at its eps_re, the fe check "
        "(its run, the stability check and, where the shape is no stable equilibrium, its settling), the fe "
        "model's static path alone (`stability=False`; where it stops short of eps_re, its time to the stop) and "
        f"the mechanics prediction, run in turn {runs} times a target (seconds, median; fe / mechanics: the median "
        "of the pairs' ratios; settlings: how many times each fe check settled its shape):",
        "",
        "| target | eps_re | ribbons | fe check (s) | fe check (min) | static path alone (s) | mechanics (s) | "
        "fe / mechanics | settlings |",
        "|" + " --- |" * 9,
    ]
    for target in targets:
        made = design(ROOT / "targets" / f"{target}.stl", check=False)
        seconds: dict[str, list[float]] = {name: [] for name in runs_of}
        settlings = []  # the fe check's snaps at the strain asked
        stops: dict[str, list[float]] = {name: [] for name in runs_of}  # where a run stopped short
        for _ in range(runs):
            for name, options in runs_of.items():  # in turn, so that all see the machine alike
                start = time.perf_counter()
                try:
                    shape = predict(made.pattern, made.eps_re, material=made.material, **options)
                except InfeasibleError as error:
                    stops[name].append(error.reached)
                else:
                    if name == "fe check":
                        settlings.append(int(np.sum(shape.snaps > (1.0 - 1e-6) * made.eps_re)))
                seconds[name].append(time.perf_counter() - start)
        checked, static, mechanics = (statistics.median(seconds[name]) for name in runs_of)
        ratio = statistics.median(fe / m for fe, m in zip(seconds["fe check"], seconds["mechanics"], strict=True))

        stopped = {name: f" (stops at {max(at):.4f})" if at else "" for name, at in stops.items()}
        lines.append(f"| {target} | {made.eps_re:.3f} | {len(made.pattern.stations)} | {checked:.2f}"
                     f"{stopped['fe check']} | {checked / 60:.1f} | {static:.2f}{stopped['static path alone']} | "
                     f"{mechanics:.2f} | {ratio:.0f}x | {', '.join(map(str, settlings)) or '-'} |")
        print(lines[-1], file=sys.stderr)
    return lines


def _machine() -> str:
    import os
    import platform

    return f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"


if __name__ == "__main__":
    main()
