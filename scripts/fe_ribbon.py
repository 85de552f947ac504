"""The finite-element engine against the closed-form elastica: one pinned ribbon.

40 mm of the paper's PET (127 um), 1.5 mm wide, as OpenSeesPy corotational beams
(:func:`kiri_inverse.forward.fe.pinned_ribbon`), pushed to the chord ratios of k = 0.3 and
0.6 at several mesh sizes and imperfections; prints the relative errors of the rise and
the end force against ``kL/K`` and ``4 EI K^2 / L^2``, and of the force at chord ratio
0.999 against the Euler load ``pi^2 EI / L^2``, as a Markdown table.

    python scripts/fe_ribbon.py
"""

from __future__ import annotations

import time

import numpy as np
from scipy.special import ellipk

from kiri_inverse.core.elastica import chord_ratio
from kiri_inverse.fabrication.material import material
from kiri_inverse.forward.fe import pinned_ribbon

LENGTH, WIDTH = 40.0, 1.5


def main() -> None:
    pet = material()
    ei = pet.young_modulus * 1e3 * WIDTH * pet.thickness**3 / 12.0
    moduli = (0.3, 0.6)
    ratios = [0.999] + [float(chord_ratio(k)) for k in moduli]
    print("| elements | imperfection | Euler load | rise k=0.3 | force k=0.3 | rise k=0.6 | force k=0.6 | s |")
    print("|---|---|---|---|---|---|---|---|")
    for imperfection in (1e-4, 1e-3):
        for segments in (20, 40, 80, 160):
            start = time.perf_counter()
            onset, *states = pinned_ribbon(LENGTH, WIDTH, pet, ratios, segments=segments, imperfection=imperfection)
            cells = [f"{onset.force / (np.pi**2 * ei / LENGTH**2) - 1:+.3%}"]
            for state, k in zip(states, moduli, strict=True):
                big_k = ellipk(k * k)
                cells += [f"{state.rise / (k * LENGTH / big_k) - 1:+.3%}",
                          f"{state.force / (4 * ei * big_k**2 / LENGTH**2) - 1:+.3%}"]
            print(f"| {segments} | {imperfection:g} L | " + " | ".join(cells) + f" | {time.perf_counter() - start:.1f} |")


if __name__ == "__main__":
    main()
