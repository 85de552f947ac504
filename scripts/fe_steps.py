"""How the fe model's shape of a design depends on its load steps.

    python scripts/fe_steps.py

The vase's and the droplet's Eq. 4 designs (``fe_reference.MESHED``) under the fe model
at their eps_re, the grip's travel split into ``fe_sheet.STEPS`` nominal steps (the
default) and into half and twice as many; each step is doubled while it converges up to
the nominal one and halved when it does not, as always. For each run: the grip force,
the largest rise, the target -> shape RMS (% of the target's length), where a transient
carried it past a stop of its static path, how far its shape is from the default run's
(the RMS of the distances both ways, % of the target's length, and the largest move of
any vertex, mm: the meshes are the same), whether its shape is a stable equilibrium (the
lowest eigenvalue of its tangent stiffness, the grip held: ``Predicted.stability``; a
shape that is not is settled first, a snap at eps_re) and its time. Writes outputs/fe-steps.md; the
runs go in two processes at once (about forty minutes on two cores, the two that do not
reach their strain the longest).
"""

from __future__ import annotations

from multiprocessing import Pool

import numpy as np
from compare_methods import publish, table  # scripts/
from fe_reference import (  # scripts/
    MESHED,
    PROCESSES,
    InfeasibleError,
    apart,
    fe_design,
    snapped,
    to_target,
)

from kiri_inverse.forward import fe_sheet

#: The load steps the runs take: the default, half and twice as many.
STEPS = (fe_sheet.STEPS // 2, fe_sheet.STEPS, 2 * fe_sheet.STEPS)


def stability(shape) -> str:  # noqa: ANN001 - a Predicted
    """The shape's stability as the table prints it: the lowest eigenvalue, and whether it
    is a stable equilibrium."""
    return f"{shape.stability:+.2e}, {'stable' if shape.stable else 'unstable'}"


def run(case: tuple[str, int]):
    name, steps = case
    return fe_design(name, steps=steps)


def main() -> None:
    cases = [(name, steps) for name in MESHED for steps in STEPS]
    with Pool(PROCESSES) as pool:
        done = dict(zip(cases, pool.map(run, cases, chunksize=1), strict=True))
    rows = []
    for name, steps in cases:
        made, simulation, seconds = done[name, steps]
        cells = [name, f"{steps}"]
        if isinstance(simulation, InfeasibleError):
            rows.append(cells + [f"no shape: {simulation}"] + ["-"] * 5 + [f"{seconds:.0f}"])
            continue
        shape = simulation.predicted
        default = done[name, fe_sheet.STEPS][1]
        if isinstance(default, InfeasibleError):
            away = "-"
        else:
            moved = np.linalg.norm(shape.vertices - default.predicted.vertices, axis=1).max()
            away = f"{apart(shape, default.predicted, made.target.length)} / {moved:.2f}"
        rows.append(cells + [f"{shape.force:.4f}", f"{np.max(np.abs(shape.rises)):.3f}", to_target(made, shape),
                             snapped(shape), away, stability(shape), f"{seconds:.0f}"])
        print(" | ".join(rows[-1]), flush=True)  # noqa: T201
    lines = [
        f"The fe model's load steps, on the vase's and the droplet's Eq. 4 designs at their eps_re: the grip's "
        f"travel in {fe_sheet.STEPS} nominal steps (the default) and in half and twice as many. The target -> shape "
        "RMS, % of the target's length; from the default run's shape: the RMS of the distances both ways, % of the "
        "target's length, and the largest move of any vertex (mm); stability: the lowest eigenvalue of the sheet's "
        "tangent stiffness at the shape, the grip held (below zero: no stable equilibrium; a shape that is not is settled, "
        "a snap at eps_re, and checked again):",
        "",
        *table(["design", "steps", "force (N)", "largest rise (mm)", "RMS (%)", "snaps at",
                "from the default run's shape (%, mm)", "stability", "seconds"], rows),
        "",
    ]
    publish(lines, "fe-steps.md")


if __name__ == "__main__":
    main()
