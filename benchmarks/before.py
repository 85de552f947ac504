"""Benchmark: the mechanics path against an earlier version of it.

    python benchmarks/before.py [--solve-runs 3] [--tuned-runs 1] [--out outputs/benchmark-before.md]

The earlier version ("before") is the commit :data:`BEFORE`, the mechanics path without
its solve's BLAS threads, Newton's method and the tuned design's warm starts; ``git archive`` takes
its ``src`` out into a temporary folder, and it runs from there on this environment's
packages (it imports none that this code does not). Each case runs in a fresh process,
the versions in turn, so that all see the machine alike; the code before twice, as it
ran (the BLAS library's default threads) and with one BLAS thread
(``OPENBLAS_NUM_THREADS=1``, the lesser of its two costs, the first one's waiting in
the BLAS threads growing with the machine's load):

- the mechanics model's solve from the affine start (each version's default chain
  segments) of the paper's 60 mm circle at 0.30 (1.5 mm ribbons and boundary) and of the
  paper-like biconcave sheet at 1.0 (0.75 mm ribbons and boundary): the solve's seconds
  alone (the imports, the pattern and a first, coarse solve of 20 segments that makes the
  first calls left out; median of ``--solve-runs``) and the energy each version finds;
- the whole command ``kiri-inverse TARGET --method tuned`` on the shipped vase and
  droplet (the design, its files and its check, as a user runs it): its wall time (median
  of ``--tuned-runs``) and the eps_re it designs; the code before on one BLAS thread only
  (on the default threads its command ran for many minutes on a loaded machine: the
  solves' table shows what the threads cost); and, in turn with them, this code's command
  without the search (``--model mechanics``: the Eq. 4 design and its mechanics check,
  every step the tuned command takes but its search), what the tuned command costs
  beside its search;
- the same two commands of this code on two targets made here, not shipped, that the
  code was not tuned on (:data:`HELD_OUT`): an egg-shaped dome (the affine model's shape
  of an egg at 0.12, a 301 x 71 grid) and a wide, shallow dome that takes about 80
  ribbons (the code before is not run on them: its tuned command takes about a minute a
  target on the shipped ones).

The two versions' figures differ where the models changed in between, not only their
speed: the table gives both. Writes outputs/benchmark-before.md.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np
from run import in_turn  # benchmarks/

ROOT = Path(__file__).resolve().parents[1]
#: The earlier version: the mechanics path without its BLAS threads, Newton's method and warm starts.
BEFORE = "d03558e4f4bdad5ce45489dd8fd2cfed1e888ccb"

# One solve of the mechanics model from the affine start, after a coarse one that makes
# its imports and first calls: prints its seconds, its energy and the ribbons.
_SOLVE = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    import scipy.optimize  # imported before the clock starts, in either version
    from kiri_inverse.fabrication.material import material
    from kiri_inverse.fabrication.pattern import make_pattern
    from kiri_inverse.fabrication.ribbons import Ribbons
    from kiri_inverse.forward.mechanics import solve
    outline = np.load(sys.argv[1])
    eps, width, boundary = map(float, sys.argv[2:5])
    pattern = make_pattern(outline, width, boundary)
    ribbons = Ribbons(material(), width, boundary)
    solve(pattern.boundary, pattern.stations, eps, ribbons, segments=20)  # its imports and first calls, untimed
    start = time.perf_counter()
    solution = solve(pattern.boundary, pattern.stations, eps, ribbons)
    print(time.perf_counter() - start, solution.energy, len(pattern.stations))
    """
)

TARGETS = ("vase", "droplet")  # the shipped targets the tuned design's command runs on
#: The command's arguments: the tuned design, and the same command without its search.
TUNED, SEARCHLESS = ("--method", "tuned"), ("--model", "mechanics")


def _egg_dome():  # (vertices, faces)
    from kiri_inverse.forward.primitives import egg, predicted_surface

    shape = predicted_surface(egg(35.0, 25.0, skew=0.3), 0.12, stations=301, samples=71)
    return shape.vertices, shape.faces


def _wide_dome():  # (vertices, faces): 144 mm long, 80 mm across, 14 mm high
    from kiri_inverse.forward.primitives import dome

    a = 72.0
    return dome(lambda x: 35.0 * np.sqrt(np.clip(1.0 - (x / a) ** 2, 0.0, None)) * (1.0 + 0.15 * np.cos(np.pi * x / a)),
                -a, a, height_ratio=0.35, stations=200, around=64)


#: Targets made here, not shipped, for the tuned command: name and maker.
HELD_OUT = (("egg dome", _egg_dome), ("wide dome", _wide_dome))
#: The versions, in the order they run: name, source folder key, extra environment.
VERSIONS = (
    ("now", "now", {}),
    ("before, default BLAS threads", "before", {}),
    ("before, one BLAS thread", "before", {"OPENBLAS_NUM_THREADS": "1"}),
)
VERSIONS_BY_NAME = {name: (key, extra) for name, key, extra in VERSIONS}


def _environment(source: Path, extra: dict[str, str]) -> dict[str, str]:
    environment = {key: value for key, value in os.environ.items() if not key.endswith("_NUM_THREADS")}
    return {**environment, "PYTHONPATH": str(source), **extra}


def _run(source: Path, extra: dict[str, str], *arguments: str) -> tuple[float, str]:
    """A fresh process on the code in ``source`` (a ``src`` folder): its wall seconds and
    its output."""
    start = time.perf_counter()
    out = subprocess.run([sys.executable, *arguments], capture_output=True, text=True,
                         env=_environment(source, extra), cwd=source.parent)
    seconds = time.perf_counter() - start
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(arguments[:3])} on {source} failed:\n{out.stderr}")
    return seconds, out.stdout


def _timed(versions, runs: int, call) -> tuple[dict[str, float], dict[str, str]]:
    """:func:`run.in_turn` over ``versions`` by name, ``call(name)`` giving (the seconds
    to count, what it found): each version's median seconds and what it found last."""
    median, last = in_turn(runs, [name for name, _, _ in versions], call, seconds_of=lambda result: result[0])
    return median, {name: found for name, (_, found) in last.items()}


def _table(caption: str, first: list[str], versions) -> list[str]:
    """A table's caption and head: the ``first`` columns, each version's seconds, the speed-ups."""
    names = [name for name, _, _ in versions]
    head = [*first, *(f"{name} (s)" for name in names), *(f"speed-up over {name}" for name in names[1:])]
    return [caption, "", f"| {' | '.join(head)} |", "|" + " --- |" * len(head)]


def _row(first: list[str], median: dict[str, float], found: dict[str, str], digits: int) -> str:
    """A table's row: the ``first`` cells, each version's seconds (what it found in brackets),
    the speed-ups of the first version over each other."""
    now = next(iter(median.values()))
    cells = [*first, *(f"{seconds:.{digits}f} ({found[name]})" for name, seconds in median.items()),
             *(f"{seconds / now:.0f}x" for seconds in list(median.values())[1:])]
    return f"| {' | '.join(cells)} |"


def solve_lines(sources: dict[str, Path], runs: int, folder: Path) -> list[str]:
    from kiri_inverse.forward.primitives import biconcave, paper_biconcave, precursor_outline

    spec = paper_biconcave()
    cases = [("circle:60", precursor_outline("circle:60"), 0.30, 1.5, 1.5),
             (f"biconcave:{spec[0]:g}x{spec[1]:.2f}:{spec[2]:.2f}", biconcave(*spec), 1.0, 0.75, 0.75)]
    lines = _table(f"The mechanics model's solve from the affine start (median of {runs}, the versions in turn); "
                   "the energy (N mm) each version finds in brackets:", ["sheet", "strain", "ribbons"], VERSIONS)
    for name, outline, eps, width, boundary in cases:
        path = folder / f"{name.split(':')[0]}.npy"
        np.save(path, outline)
        ribbons = []

        def call(version: str) -> tuple[float, str]:
            key, extra = VERSIONS_BY_NAME[version]
            _, out = _run(sources[key], extra, "-c", _SOLVE, str(path), str(eps), str(width), str(boundary))  # noqa: B023
            solved, energy, count = out.split()
            ribbons.append(count)  # noqa: B023 - called at once
            return float(solved), f"{float(energy):.4f}"  # the solve's own seconds, in its process

        median, found = _timed(VERSIONS, runs, call)
        lines.append(_row([name, f"{eps:.2f}", ribbons[-1]], median, found, 3))
        print(lines[-1], file=sys.stderr)
    return lines


def _command(source: Path, extra: dict[str, str], target: Path, arguments: tuple[str, ...], report: Path
             ) -> tuple[float, dict]:
    """The command on ``target`` in a fresh process: its wall seconds and its report."""
    wall, _ = _run(source, extra, "-m", "kiri_inverse.cli", str(target), *arguments,
                   "-o", str(report.with_suffix(".dxf")), "--report", str(report), "-q")
    return wall, json.loads(report.read_text())


def tuned_lines(sources: dict[str, Path], runs: int, folder: Path) -> list[str]:
    """The tuned command's table, now and before, with this code's command without the
    search beside it; then the held-out targets' (this code only)."""
    from kiri_inverse.io.files import write_mesh

    searchless = "now, without the search"
    versions = (VERSIONS[0], VERSIONS[2], (searchless, "now", {}))  # before on one BLAS thread only: the module's text
    by_name = {name: (key, extra) for name, key, extra in versions}
    lines = [f"The whole command `kiri-inverse TARGET --method tuned` (wall seconds, median of {runs}, the versions in "
             "turn; the eps_re each designs in brackets), and beside them this code's command without the search "
             "(`--model mechanics`: the Eq. 4 design and its mechanics check, every step of the tuned command but "
             "its search):", "",
             "| target | now (s) | before, one BLAS thread (s) | speed-up over before | now, without the search (s) | "
             "20 times as fast as before (s) |", "|" + " --- |" * 6]
    for target in TARGETS:
        def call(version: str) -> tuple[float, str]:
            key, extra = by_name[version]
            arguments = SEARCHLESS if version == searchless else TUNED
            wall, report = _command(sources[key], extra, ROOT / "targets" / f"{target}.stl", arguments,  # noqa: B023
                                    folder / f"{target}-{key}-{arguments[-1]}.json")  # noqa: B023 - called at once
            return wall, f"{report['eps_re']:.3f}"

        median, found = _timed(versions, runs, call)
        now, before, bare = (median[name] for name, _, _ in versions)
        lines.append(f"| {target} | {now:.1f} ({found['now']}) | {before:.1f} ({found[versions[1][0]]}) | "
                     f"{before / now:.0f}x | {bare:.1f} | {before / 20.0:.1f} |")
        print(lines[-1], file=sys.stderr)
    lines += ["", f"On targets made here, not shipped (`HELD_OUT`), this code's two commands (median of {runs}, in "
              "turn; the code before is not run on them):", "",
              "| target | faces | ribbons | tuned (s) | eps_re, tuned | without the search (s) |", "|" + " --- |" * 6]
    for name, make in HELD_OUT:
        vertices, faces = make()
        path = folder / f"{name.replace(' ', '-')}.stl"
        write_mesh(vertices, faces, path)

        def held(arguments: tuple[str, ...]) -> tuple[float, dict]:
            return _command(sources["now"], {}, path, arguments,  # noqa: B023 - called at once
                            folder / f"{path.stem}-{arguments[-1]}.json")  # noqa: B023

        median, last = in_turn(runs, [TUNED, SEARCHLESS], held, seconds_of=lambda result: result[0])
        tuned = last[TUNED][1]  # the tuned command's report
        lines.append(f"| {name} | {len(faces)} | {tuned['n_ribbons']} | {median[TUNED]:.1f} | {tuned['eps_re']:.3f} | "
                     f"{median[SEARCHLESS]:.1f} |")
        print(lines[-1], file=sys.stderr)
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solve-runs", type=int, default=3, help="times each solve is run (median; 0 skips them)")
    parser.add_argument("--tuned-runs", type=int, default=1, help="times each tuned design is run (median; 0 skips)")
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "benchmark-before.md")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as temporary:
        folder = Path(temporary)
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", BEFORE, "src"], capture_output=True, check=True)
        (folder / "before").mkdir()
        subprocess.run(["tar", "-x", "-C", str(folder / "before")], input=archive.stdout, check=True)
        sources = {"now": ROOT / "src", "before": folder / "before" / "src"}
        lines = [
            "# The mechanics path, now and before",
            "",
            f"Made by `python benchmarks/before.py` on {time.strftime('%Y-%m-%d')}: this code against the commit "
            f"{BEFORE[:7]} (the mechanics path without its BLAS threads, Newton's method and warm starts), each case in a fresh process, the versions "
            f"in turn, on a machine ({os.cpu_count()} cores, Python {sys.version.split()[0]}).",
        ]
        if args.solve_runs > 0:
            lines += ["", *solve_lines(sources, args.solve_runs, folder)]
        if args.tuned_runs > 0:
            lines += ["", *tuned_lines(sources, args.tuned_runs, folder)]
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
