"""The three inverse designs of the shipped droplet and vase, each checked under both models.

    python scripts/compare_methods.py

For each target and method (eq4, isometric, tuned) the design is made once and its
forward check run under the affine and the mechanics model, as :func:`kiri_inverse.design`
runs it (:func:`kiri_inverse.pipeline.predict`, 10^4 points on each surface, the mechanics
model with 160 chain segments). Prints a Markdown table of the target -> predicted RMS (and
predicted -> target) as a share of the target's length, with eps_re, and writes it to
outputs/methods.md. The tuned designs take ~30 s each.
"""

from __future__ import annotations

import time
from pathlib import Path

from kiri_inverse import design
from kiri_inverse.check import Surface, compare
from kiri_inverse.defaults import CHECK_SAMPLES, CHECK_SEED
from kiri_inverse.pipeline import METHODS, predict

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ("droplet", "vase")
MODELS = ("affine", "mechanics")


def main() -> None:
    rows = []
    for name in TARGETS:
        for method in METHODS:
            start = time.perf_counter()
            made = design(ROOT / "targets" / f"{name}.stl", method=method, check=False)
            seconds = time.perf_counter() - start
            target = Surface(made.target.vertices, made.target.faces, CHECK_SAMPLES, CHECK_SEED + 1)
            cells = [name, method, f"{made.eps_re:.3f}"]
            for model in MODELS:
                predicted = predict(made.pattern, made.eps_re, model, made.material)
                on_predicted = Surface(predicted.vertices, predicted.faces, CHECK_SAMPLES, CHECK_SEED)
                result = compare(on_predicted, predicted.backbone, target, made.curves.backbone, made.target.length)
                cells.append(f"{100 * result.to_predicted_rms / result.length:.2f} % "
                             f"({100 * result.to_target_rms / result.length:.2f} %)")
            rows.append(cells)
            print(f"{' | '.join(cells)}  ({seconds:.0f} s)", flush=True)  # noqa: T201
    header = ["target", "method", "eps_re", *(f"checked, {model}" for model in MODELS)]
    lines = [
        "# Inverse designs checked under both forward models",
        "",
        "Made by `python scripts/compare_methods.py`. Each check: target -> predicted RMS "
        "(predicted -> target RMS), as a share of the target's length.",
        "",
        "| " + " | ".join(header) + " |",
        "| " + " | ".join("---" for _ in header) + " |",
        *("| " + " | ".join(row) + " |" for row in rows),
        "",
    ]
    text = "\n".join(lines)
    print(text)  # noqa: T201
    (ROOT / "outputs" / "methods.md").write_text(text)


if __name__ == "__main__":
    main()
