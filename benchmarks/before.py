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
  solves' table shows what the threads cost).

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


def tuned_lines(sources: dict[str, Path], runs: int, folder: Path) -> list[str]:
    versions = (VERSIONS[0], VERSIONS[2])  # the code before on one BLAS thread only: see the module's text
    lines = _table(f"The whole command `kiri-inverse TARGET --method tuned` (wall seconds, median of {runs}, the "
                   "versions in turn); the eps_re each version designs in brackets:", ["target"], versions)
    for target in TARGETS:
        def call(version: str) -> tuple[float, str]:
            key, extra = VERSIONS_BY_NAME[version]
            report = folder / f"{target}-{key}.json"  # noqa: B023 - called at once
            wall, _ = _run(sources[key], extra, "-m", "kiri_inverse.cli", str(ROOT / "targets" / f"{target}.stl"),  # noqa: B023
                           "--method", "tuned", "-o", str(report.with_suffix(".dxf")), "--report", str(report), "-q")
            return wall, f"{json.loads(report.read_text())['eps_re']:.3f}"

        median, found = _timed(versions, runs, call)
        lines.append(_row([target], median, found, 1))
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
