"""Whether the fe droplet's shapes in two load steps are one shape and its mirror image.

    python scripts/fe_mirror.py

The droplet's Eq. 4 design under the fe model at its eps_re in ``fe_sheet.STEPS``
nominal load steps (the default; settled there, ``outputs/fe-steps.md``) and in half as
many (stable as it comes), as ``scripts/fe_steps.py`` runs them. The outline is its own
mirror image across the stretch axis (y = 0 in the design frame). For the half-steps
shape: its distance from the default run's shape (the RMS of the distances both ways, %
of the target's length) as it is and mirrored across that axis (y -> -y), and the largest
difference between the two runs' ribbon rises (a ribbon's rise is its own mirror's).
Writes outputs/fe-mirror.md; the two runs go in two processes at once (about ten
minutes on two cores).
"""

from __future__ import annotations

import dataclasses
from multiprocessing import Pool

import numpy as np
from compare_methods import publish, table  # scripts/
from fe_reference import apart  # scripts/
from fe_steps import run  # scripts/
from shapely import Polygon

from kiri_inverse.forward import fe_sheet

NAME = "droplet"
STEPS = (fe_sheet.STEPS, fe_sheet.STEPS // 2)  # the default first


def mirrored(shape):  # a Predicted, and its mirror image across y = 0 (the design frame's stretch axis)
    vertices = shape.vertices * np.array([1.0, -1.0, 1.0])
    return dataclasses.replace(shape, vertices=vertices)


def main() -> None:
    with Pool(len(STEPS)) as pool:
        (made, default, _), (_, half, _) = pool.map(run, [(NAME, steps) for steps in STEPS], chunksize=1)
    boundary = made.pattern.boundary  # the sheet's frame: its mirror across the middle of its y range
    image = boundary * np.array([1.0, -1.0]) + np.array([0.0, boundary[:, 1].max() + boundary[:, 1].min()])
    off_axis = Polygon(boundary).hausdorff_distance(Polygon(image))
    a, b = default.predicted, half.predicted
    length = made.target.length
    rows = [[NAME, f"{steps}", f"{shape.force:.4f}", f"{np.max(np.abs(shape.rises)):.3f}",
             apart(shape, a, length), apart(mirrored(shape), a, length),
             f"{np.max(np.abs(shape.rises - a.rises)):.3f}"] for steps, shape in zip(STEPS, (a, b), strict=True)]
    for row in rows:
        print(" | ".join(row), flush=True)  # noqa: T201
    lines = [
        f"The fe droplet's Eq. 4 design at its eps_re in {fe_sheet.STEPS} nominal load steps (the default) and in "
        f"half as many: each shape's distance from the default run's shape (RMS of the distances both ways, % of "
        f"the target's length) as it is and mirrored across the stretch axis (y -> -y; the outline is its own "
        f"mirror image to {off_axis:.1e} mm), and the largest difference of its ribbons' rises from the default run's:",
        "",
        *table(["design", "steps", "force (N)", "largest rise (mm)", "from the default shape (%)",
                "mirrored, from the default shape (%)", "rises' largest difference (mm)"], rows),
        "",
    ]
    publish(lines, "fe-mirror.md")


if __name__ == "__main__":
    main()
