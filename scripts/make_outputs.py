"""Write outputs/ for the shipped targets and the paper's basic shapes, and the docs'
tables from what was written.

    python scripts/make_outputs.py           # run the commands, then write the tables
    python scripts/make_outputs.py --tables  # only the tables, from outputs/*.json

Each shipped target is designed by the command with the options in ``DESIGNS`` (its
cut file, report, predicted surface, SVG and preview; the printed summary goes to
``outputs/NAME.txt``), and each basic precursor stretched by ``kiri-inverse forward``
(``FORWARD``). The README's first run (the vase's summary), the table of the shipped
targets in ``docs/METHOD.md``, those of the basic shapes and of the three design methods
(from ``outputs/methods.md``, which ``scripts/compare_methods.py`` writes) and the paper's
biconcave sample's critical strain (``outputs/critical-strain.md``, from
``scripts/critical_strain.py``) in ``docs/FORWARD.md``, and the finite-element reference's
tables in the README (``outputs/fe-reference.md``, from ``scripts/fe_reference.py``) and
its load steps' in ``docs/DEVELOPMENT.md`` (``outputs/fe-steps.md``, from ``scripts/fe_steps.py``) sit
between ``<!-- generated: NAME -->`` and ``<!-- end generated -->`` and are written
from those files alone; ``tests/test_documents.py`` keeps them equal to what :func:`tables`
makes of ``outputs/*.json``, and the reports equal to what the code makes today.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUTPUTS = ROOT / "outputs"

#: The shipped targets, what each is (for the table), in the order of the table.
TARGETS = {
    "droplet": "a dome over a teardrop 80 mm long: straight flanks from the tip tangent to an arc of radius "
               "22 mm; sections half-ellipses of height 0.6 x half-width",
    "vase": "a dome over a vase outline 100 mm long and 60 mm across the body, with a concave neck opening "
            "into a lip; sections of height 0.3 x half-width",
    "spheroid": "the forward model's shape of a 60 mm circle at strain 0.30 (paper Fig. 1A)",
}

#: The paper's basic shapes: (name, precursor, strain).
FORWARD = (("circle", "circle:60", "0.3"), ("square", "rectangle:60x60", "0.65"),
           ("biconcave", "biconcave:40x100:60", "1.47"))

#: The sweep of the docs: the default precursors over these strains (to near the
#: family's strain limits, 1.5 and more), its summary in outputs/sweep.txt.
SWEEP_ARGV = ["sweep", "--strains", ",".join(f"{0.1 * i:.1f}" for i in range(1, 15)), "-o", "outputs/sweep.csv",
              "--plot", "outputs/sweep.png"]
#: The strains whose across-precursor slopes the docs' table gives.
SWEEP_TABLE_STRAINS = ("0.1", "0.3", "0.5", "1.4")

#: The docs' generated blocks: where each table goes.
BLOCKS = {"first-run": ROOT / "README.md", "shipped-targets": ROOT / "docs" / "METHOD.md",
          "basic-shapes": ROOT / "docs" / "FORWARD.md", "methods": ROOT / "docs" / "FORWARD.md",
          "critical-strain": ROOT / "docs" / "FORWARD.md", "sweep": ROOT / "docs" / "FORWARD.md",
          "fe-reference": ROOT / "README.md", "fe-steps": ROOT / "docs" / "DEVELOPMENT.md"}
_BLOCK = re.compile(r"(<!-- generated: (?P<name>[a-z-]+) -->\n)(?P<body>.*?)(<!-- end generated -->)", re.S)


def design_argv(name: str) -> list[str]:
    """The command line that makes the shipped target ``name``'s outputs (paths from the root)."""
    out = f"outputs/{name}"
    return [f"targets/{name}.stl", "-o", f"{out}.dxf", "--report", f"{out}.json",
            "--predicted", f"{out}-predicted.ply", "--svg", f"{out}.svg", "--preview", f"{out}.png"]


def forward_argv(name: str, precursor: str, strain: str) -> list[str]:
    out = f"outputs/forward-{name}"
    return ["forward", precursor, "--strain", strain, "-o", f"{out}.ply", "--report", f"{out}.json",
            "--preview", f"{out}.png"]


def run() -> None:
    """Run the commands from the repository's root; each summary of a design to NAME.txt."""
    from kiri_inverse.cli import main

    os.chdir(ROOT)
    for name in TARGETS:
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            code = main(design_argv(name))
        if code:
            sys.exit(f"make_outputs: {name}: the command exited {code}")
        (OUTPUTS / f"{name}.txt").write_text(printed.getvalue())
    for name, precursor, strain in FORWARD:
        if main([*forward_argv(name, precursor, strain), "-q"]):
            sys.exit(f"make_outputs: forward {precursor}: the command failed")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        if main(SWEEP_ARGV):
            sys.exit("make_outputs: the sweep failed")
    (OUTPUTS / "sweep.txt").write_text(printed.getvalue())


def sweep_table(outputs: Path) -> str:
    """The sweep's slopes as its summary (outputs/sweep.txt) prints them: across the
    precursors at a few strains, and each precursor over the strains."""
    lines = (outputs / "sweep.txt").read_text().splitlines()
    across = {tuple(part.strip() for part in line.split(":")[0].removeprefix("strain ").split(",")):
              line.split("= ")[1].split()[0] for line in lines if line.startswith("strain ")}
    rows = ["| strain | slope across precursors, concave (K < 0) | convex (K > 0) | the paper |",
            "| --- | --- | --- | --- |"]
    rows += [f"| {strain} | {across[strain, 'concave']} | {across[strain, 'convex']} | about 1 |"
             for strain in SWEEP_TABLE_STRAINS]
    own = [(line.split(",")[0].removeprefix("k_bo "), line.split("= ")[1].split()[0])
           for line in lines if line.startswith("k_bo ")]
    rows += ["", "| k_bo | " + " | ".join(k for k, _ in own) + " |", "| --- |" + " --- |" * len(own),
             "| slope over the strains | " + " | ".join(slope for _, slope in own) + " |"]
    return "\n" + "\n".join(rows) + "\n\n"


def _percent(fraction: float) -> str:
    return f"{100 * fraction:.2f} %"


def _scientific(value: float) -> str:
    """``+6.97e-4``: three figures, the exponent without padding."""
    mantissa, exponent = f"{value:+.2e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def shipped_targets(outputs: Path) -> str:
    """The shipped targets' table: Eq. 4's factors and strain, and the forward check."""
    lines = ["| target | shape | eta_x | eta_y | eps_re | forward check, target -> predicted RMS / max |",
             "| --- | --- | --- | --- | --- | --- |"]
    for name, shape in TARGETS.items():
        report = json.loads((outputs / f"{name}.json").read_text())
        check = report["check"]
        lines.append(f"| `{name}.stl` | {shape} | {report['eta_x']:.4f} | {report['eta_y']:.4f} | "
                     f"{report['eps_re']:.3f} | {_percent(check['to_predicted_rms_fraction'])} / "
                     f"{_percent(check['to_predicted_max_fraction'])} |")
    return "\n".join(lines) + "\n"


def basic_shapes(outputs: Path) -> str:
    """The basic shapes' table: the strain, the model's limit, K at C and Gauss-Bonnet."""
    lines = ["| precursor | strain (paper) | the model's limit | K at C (1/mm^2) | K a^2 | "
             "peak bending strain, largest / longest ribbon | Gauss-Bonnet sum / 2 pi chi |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, precursor, _ in FORWARD:
        report = json.loads((outputs / f"forward-{name}.json").read_text())
        curvature = report["curvature"]
        normalized = curvature["K_centre_normalized"]
        kind = ("cylinder, K = 0" if abs(normalized) < 1e-9 else
                "spheroid, K > 0" if normalized > 0 else "saddle, K < 0")
        lines.append(f"| `{precursor}` | {report['strain']:.2f} | {report['strain_limit']:.3f} | "
                     f"{_scientific(curvature['K_centre'])} | "
                     f"{'0.000' if abs(normalized) < 5e-4 else f'{normalized:+.3f}'} ({kind}) | "
                     f"{_percent(report['ribbon_strain']['worst'])} / {_percent(report['ribbon_strain']['widest'])} | "
                     f"{curvature['gauss_bonnet_sum']:.6f} / {curvature['two_pi_chi']:.6f} |")
    return "\n".join(lines) + "\n"


def first_run(outputs: Path) -> str:
    """The README's first run: the vase's summary as the command prints it (its last
    line, the files written, left out), indented as a code block."""
    lines = (outputs / "vase.txt").read_text().splitlines()
    return "\n" + "\n".join(f"    {line}" for line in lines if not line.startswith("wrote ")) + "\n\n"


def methods(outputs: Path) -> str:
    """The three designs under both models: the first table of ``methods.md`` (written by
    ``scripts/compare_methods.py``), the nearest under the mechanics model in bold."""
    text = (outputs / "methods.md").read_text()
    first = text[text.index("| target | method |"):].split("\n\n")[0].splitlines()
    header, rows = first[:2], [line.strip("|").split(" | ") for line in first[2:]]
    cells = [[cell.strip() for cell in row] for row in rows]
    for name in dict.fromkeys(row[0] for row in cells):
        mine = [row for row in cells if row[0] == name]
        best = min(mine, key=lambda row: float(row[4].split(" %")[0]))
        best[4] = f"**{best[4]}**"
    return "\n".join(header + ["| " + " | ".join(row) + " |" for row in cells]) + "\n"


def tables(outputs: Path = OUTPUTS) -> dict[str, str]:
    """Each generated block's text, from the outputs in ``outputs``."""
    return {"first-run": first_run(outputs), "shipped-targets": shipped_targets(outputs),
            "basic-shapes": basic_shapes(outputs), "methods": methods(outputs),
            "critical-strain": "\n" + (outputs / "critical-strain.md").read_text() + "\n",
            "sweep": sweep_table(outputs),
            "fe-reference": "\n" + (outputs / "fe-reference.md").read_text() + "\n",
            "fe-steps": "\n" + (outputs / "fe-steps.md").read_text() + "\n"}


def blocks(text: str) -> dict[str, str]:
    """The generated blocks of a document, by name."""
    return {match["name"]: match["body"] for match in _BLOCK.finditer(text)}


def write_tables(outputs: Path = OUTPUTS) -> None:
    made = tables(outputs)
    for path in set(BLOCKS.values()):
        text = path.read_text()
        for name in (name for name, place in BLOCKS.items() if place == path and name not in blocks(text)):
            sys.exit(f"make_outputs: {path.name} has no block '<!-- generated: {name} -->'")
        path.write_text(_BLOCK.sub(lambda m: m[1] + made[m["name"]] + m[4], text))


if __name__ == "__main__":
    if "--tables" not in sys.argv[1:]:
        run()
    write_tables()
