"""Force-strain curves of the paper's three basic precursors under the mechanics model.

    python scripts/force_curves.py

Writes outputs/force-strain.csv and outputs/force-strain.png (PET 127 um, ribbons and
boundary ribbon 1.5 mm): the reaction force between the clamps against the strain,
the derivative of the minimum energy with respect to the ends' separation.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from kiri_inverse.forward_design import precursor_outline
from kiri_inverse.material import material
from kiri_inverse.mechanics import force_curve
from kiri_inverse.pattern import make_pattern

PRECURSORS = {"circle:60": 0.45, "rectangle:60x60": 0.65, "biconcave:40x100:60": 1.5}


def main(folder: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(7, 4.5), dpi=110)
    rows = []
    for name, top in PRECURSORS.items():
        pattern = make_pattern(precursor_outline(name), 1.5, 1.5)
        strains = np.linspace(0.02, top, 24)
        curve = force_curve(pattern.boundary, pattern.stations, strains, material(), 1.5, 1.5)
        axes.plot(curve.strain, curve.force, "o-", ms=3, label=name)
        rows += [[name, f"{e:.4f}", f"{u:.6g}", f"{f:.6g}"] for e, u, f in zip(curve.strain, curve.energy, curve.force)]
    axes.set_xlabel("strain")
    axes.set_ylabel("reaction force (N)")
    axes.set_title("mechanics model: force against strain (PET 127 um)")
    axes.grid(alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(folder / "force-strain.png")
    with open(folder / "force-strain.csv", "w", newline="", encoding="utf-8") as handle:
        out = csv.writer(handle)
        out.writerow(["precursor", "strain", "energy_Nmm", "force_N"])
        out.writerows(rows)


if __name__ == "__main__":
    main(Path(__file__).resolve().parents[1] / "outputs")
