"""Designs tuned under the fe model beside Eq. 4 and the design tuned under the mechanics
model, each checked under the fe model.

    python scripts/fe_tuned.py [--time-limit SECONDS]

For the shipped droplet and vase: the fe shape's distance to the target (target -> shape
RMS, shape -> target RMS, and the largest of both ways, % of the target's length) of the
Eq. 4 design, of the design tuned under the mechanics model and of the one tuned under
the fe model (``tune_model="fe"``; each evaluation a simulation, so the search is bounded
by ``--time-limit``, default 1800 s, and the table says how many evaluations it made and
whether it stopped there). The two targets run side by side, one process each. Writes
outputs/fe-tuned.md.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from compare_methods import publish, table  # scripts/, the Markdown table

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ("droplet", "vase")


def under_fe(made) -> str:  # noqa: ANN001 - a Design checked under the fe model
    d = made.distances
    worst = max(d.to_predicted_max, d.to_target_max)
    return (f"{100 * d.to_predicted_rms / d.length:.2f} ({100 * d.to_target_rms / d.length:.2f}; "
            f"{100 * worst / d.length:.1f})")


def row(name: str, time_limit: float) -> list[str]:
    from kiri_inverse import design
    from kiri_inverse.errors import InfeasibleError

    path = ROOT / "targets" / f"{name}.stl"
    cells = [name]
    for method, tune_model in (("eq4", "mechanics"), ("tuned", "mechanics"), ("tuned", "fe")):
        start = time.perf_counter()
        try:
            made = design(path, method=method, model="fe", tune_model=tune_model,
                          time_limit=time_limit if tune_model == "fe" else None)
        except InfeasibleError as error:
            cells.append(f"no shape: {error}")
            continue
        text = under_fe(made)
        if tune_model == "fe":
            text += (f"; {made.precursor.evaluations} evaluations"
                     + (" (stopped at the time limit)" if made.precursor.stopped_early else "")
                     + f", {time.perf_counter() - start:.0f} s")
        cells.append(text)
        print(name, method, tune_model, text, flush=True)  # noqa: T201
    return cells


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=1800.0)
    args = parser.parse_args()
    with ProcessPoolExecutor(max_workers=len(TARGETS)) as pool:
        rows = list(pool.map(row, TARGETS, [args.time_limit] * len(TARGETS)))
    lines = [
        "Checked under the fe model: target -> shape RMS (shape -> target RMS; the largest of both ways), "
        f"% of the target's length. The search under the fe model stops at the first evaluation past "
        f"{args.time_limit:g} s:",
        "",
        *table(["target", "eq4", "tuned under the mechanics model", "tuned under the fe model"], rows),
        "",
    ]
    publish(lines, "fe-tuned.md")


if __name__ == "__main__":
    main()
