"""The three inverse designs of the shipped targets, each checked under both models.

    python scripts/compare_methods.py

For each target and method (eq4, isometric, tuned) the design is made once and its
forward check run under the affine and the mechanics model, as :func:`kiri_inverse.design`
runs it (:func:`kiri_inverse.forward.models.predict`, 10^4 points on each surface, the mechanics
model with 160 chain segments). Prints a Markdown table of the target -> predicted RMS (and
predicted -> target) as a share of the target's length, with eps_re, and writes it to
outputs/methods.md. The tuned designs take about ten seconds each.

A second table checks the Eq. 4 and the isometric designs under the mechanics model for
other boundary ribbon widths and cut pitches than the defaults (1.5 mm each), both
designs alike: whether the isometric design's distance is owed to those choices.
"""

from __future__ import annotations

import time
from pathlib import Path

from kiri_inverse import design
from kiri_inverse.defaults import CHECK_SAMPLES, CHECK_SEED, METHODS, MODELS
from kiri_inverse.forward.distance import Surface, compare
from kiri_inverse.forward.models import predict

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ("droplet", "vase", "spheroid")
#: The models the designs are checked under (the fe reference has a table of its own).
CHECKED = MODELS[:2]
#: The targets of the second table.
WIDTH_TARGETS = ("droplet", "vase")
#: (boundary ribbon width, cut pitch) in mm for the second table.
WIDTHS = ((0.75, 1.5), (1.5, 1.5), (3.0, 1.5), (6.0, 1.5), (1.5, 0.75), (1.5, 3.0))


def distances(made, model: str) -> str:  # noqa: ANN001 - a Design
    """The design's check under ``model``, as the table prints it."""
    target = Surface(made.target.vertices, made.target.faces, CHECK_SAMPLES, CHECK_SEED + 1)
    predicted = predict(made.pattern, made.eps_re, model, made.material)
    on_predicted = Surface(predicted.vertices, predicted.faces, CHECK_SAMPLES, CHECK_SEED)
    result = compare(on_predicted, predicted.backbone, target, made.curves.backbone, made.target.length)
    return f"{100 * result.to_predicted_rms / result.length:.2f} % ({100 * result.to_target_rms / result.length:.2f} %)"


def publish(lines: list[str], name: str) -> None:
    """Print the Markdown ``lines`` and write them to ``outputs/NAME``."""
    text = "\n".join(lines)
    print(text)  # noqa: T201
    (ROOT / "outputs" / name).write_text(text)


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |",
            *("| " + " | ".join(row) + " |" for row in rows)]


def main() -> None:
    rows = []
    for name in TARGETS:
        for method in METHODS:
            start = time.perf_counter()
            made = design(ROOT / "targets" / f"{name}.stl", method=method, check=False)
            seconds = time.perf_counter() - start
            cells = [name, method, f"{made.eps_re:.3f}", *(distances(made, model) for model in CHECKED)]
            rows.append(cells)
            print(f"{' | '.join(cells)}  ({seconds:.0f} s)", flush=True)  # noqa: T201
    widths = []
    for name in WIDTH_TARGETS:
        for boundary, pitch in WIDTHS:
            cells = [name, f"{boundary:g}", f"{pitch:g}"]
            for method in ("eq4", "isometric"):
                made = design(ROOT / "targets" / f"{name}.stl", method=method, check=False,
                              boundary_width=boundary, ribbon_width=pitch)
                cells.append(distances(made, "mechanics"))
            widths.append(cells)
            print(" | ".join(cells), flush=True)  # noqa: T201
    header = ["target", "method", "eps_re", *(f"checked, {model}" for model in CHECKED)]
    lines = [
        "# Inverse designs checked under both forward models",
        "",
        "Made by `python scripts/compare_methods.py`. Each check: target -> predicted RMS "
        "(predicted -> target RMS), as a share of the target's length.",
        "",
        *table(header, rows),
        "",
        "The Eq. 4 and the isometric designs checked under the mechanics model, with other "
        "boundary ribbon widths and cut pitches (mm; both designs alike):",
        "",
        *table(["target", "boundary ribbon", "pitch", "eq4, mechanics", "isometric, mechanics"], widths),
        "",
    ]
    publish(lines, "methods.md")


if __name__ == "__main__":
    main()
