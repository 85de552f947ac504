"""Force-strain curves of the paper's three basic precursors under the mechanics model.

    python scripts/force_curves.py

Writes outputs/force-strain.csv and outputs/force-strain.png (PET 127 um; ribbons and
boundary ribbon 1.5 mm, 0.75 mm for the biconcave sheet as in the paper): the reaction
force between the clamps against the strain, the derivative of the minimum energy with
respect to the ends' separation, and how many ribbons are still taut. Prints, for each
precursor, the strains between which its last taut ribbon buckles.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from kiri_inverse.forward_design import precursor_outline
from kiri_inverse.material import material
from kiri_inverse.mechanics import force_curve
from kiri_inverse.pattern import make_pattern

#: Precursor: (largest strain, ribbon and boundary ribbon width in mm; the paper's biconcave
#: sample has 0.75 mm ribbons).
PRECURSORS = {"circle:60": (0.45, 1.5), "rectangle:60x60": (0.65, 1.5), "biconcave:40x100:60": (1.5, 0.75)}


def main(folder: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(7, 4.5), dpi=110)
    rows = []
    for name, (top, width) in PRECURSORS.items():
        pattern = make_pattern(precursor_outline(name), width, width)
        strains = np.linspace(0.02, top, 30)
        curve = force_curve(pattern.boundary, pattern.stations, strains, material(), width, width)
        axes.plot(curve.strain, curve.force, "o-", ms=3, label=f"{name} ({width:g} mm ribbons)")
        rows += [[name, width, f"{e:.4f}", f"{u:.6g}", f"{f:.6g}", n]
                 for e, u, f, n in zip(curve.strain, curve.energy, curve.force, curve.taut)]
        last = np.flatnonzero(curve.taut > 0)
        if len(last) and last[-1] + 1 < len(strains):
            print(f"{name}: {len(pattern.stations)} ribbons, {curve.taut[0]} taut at {strains[0]:.3f}; "
                  f"the last taut one buckles between {strains[last[-1]]:.3f} and {strains[last[-1] + 1]:.3f}")
    axes.set_xlabel("strain")
    axes.set_ylabel("reaction force (N)")
    axes.set_title("mechanics model: force against strain (PET 127 um)")
    axes.grid(alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(folder / "force-strain.png")
    with open(folder / "force-strain.csv", "w", newline="", encoding="utf-8") as handle:
        out = csv.writer(handle)
        out.writerow(["precursor", "width_mm", "strain", "energy_Nmm", "force_N", "taut_ribbons"])
        out.writerows(rows)


if __name__ == "__main__":
    main(Path(__file__).resolve().parents[1] / "outputs")
