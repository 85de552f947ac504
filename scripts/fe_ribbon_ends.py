"""How the fe model's ribbons end, and why its grip force is not the mechanics model's.

    python scripts/fe_ribbon_ends.py [--out outputs/fe-ribbon-ends.md]

The fe sheet's ribbons are joined rigidly to a boundary ribbon that can twist; the
mechanics model's are pinned elastica. For the paper's three basic precursors on the fe
model's static path (the square 60 mm at 0.30, the circle 60 mm at 0.20, the paper-like
biconcave sheet at 1.0 with 0.75 mm ribbons; short of the strains where the square's and
the circle's paths stop; the shapes as the path comes to them, not settled), each
buckled ribbon's ends (``fe_sheet.RibbonEnds``) against the closed forms at its own k
(from its chord ratio):

- the end force over the pinned elastica's ``4 EI K^2 / L^2`` (a clamped strip's is 4);
- the out-of-plane moment at the end over a clamped strip's ``EI 8 k K / L`` (pinned: 0);
- the end element's angle to the chord over the pinned elastica's, sampled at the same
  nodes (``core.elastica.ribbon``; a clamped strip's end is parallel to its chord, and
  its end element's angle is that of the pinned elastica of half its length from its
  midpoint).

Then the two models at the same strain: how far the outline's upper edge has come down
at the first ribbon and at the middle one, the ribbons' median k, how much they are
shortened together (``sum L (1 - r)``) and the grip force, each fe over mechanics; and
each sheet's grip force and median k under the fe model beside the mechanics model's
with its boundary's lateral-torsional cap scaled (and none). Last, on the square at two
strains and the circle at one, the mechanics model so beside the fe sheet as cut and with
its boundary ribbon held in the plane; and the biconcave sheet's critical strain under
the mechanics model so. Writes the tables as Markdown.
"""

from __future__ import annotations

import argparse
import functools
import math
from pathlib import Path

import numpy as np

from kiri_inverse.core.elastica import chord_ratio, end_force, peak_curvature, ribbon
from kiri_inverse.core.geometry import chords
from kiri_inverse.fabrication.material import material
from kiri_inverse.fabrication.pattern import Pattern, make_pattern
from kiri_inverse.fabrication.ribbons import Ribbons
from kiri_inverse.fabrication.sheet import default_tabs
from kiri_inverse.forward import fe_sheet
from kiri_inverse.forward.affine import Predicted
from kiri_inverse.forward.fe import section
from kiri_inverse.forward.mechanics import critical_strain, solve
from kiri_inverse.forward.primitives import paper_biconcave, precursor_outline

ROOT = Path(__file__).resolve().parents[1]
#: The sheets: name, strain, ribbon and boundary ribbon width (mm).
SHEETS = (("rectangle:60x60", 0.30, 1.5), ("circle:60", 0.20, 1.5),
          ("biconcave:40x{1:.2f}:{2:.2f}".format(*paper_biconcave()), 1.0, 0.75))
#: A ribbon counts as buckled from this k on (its chord 0.2 % short of its length).
BUCKLED_K = 0.05
#: On each sheet at its strain, the mechanics model with its boundary's lateral-torsional
#: cap scaled by these (inf: none).
SCALES = (1.0, 2.0, 4.0, 8.0, 16.0, math.inf)
#: The square at two strains and the circle at one (name, strain, ribbon width, and
#: whether the fe sheet's static path gets there with its boundary ribbon held in the
#: plane): the mechanics model with its cap scaled by ``CAPS`` beside the fe sheet as cut
#: and so held.
CAP_CASES = ((SHEETS[0][0], 0.12, 1.5, True), (SHEETS[0][0], 0.30, 1.5, False), (SHEETS[1][0], 0.20, 1.5, True))
CAPS = (1.0, 2.0, 4.0, 8.0, math.inf)


#: The paper-like biconcave sheet's critical strain (its upper edge straight) under the
#: mechanics model with its cap scaled by these, bisected in this bracket.
CRITICAL_CAPS, CRITICAL_BRACKET = (1.0, 4.0, 16.0, math.inf), (1.0, 1.45)


def _cap_label(cap: float) -> str:
    return f"mechanics, cap x {cap:g}" if math.isfinite(cap) else "mechanics, no cap"


def _end_element_angle(length: np.ndarray, k: np.ndarray, segments: int, middle: bool = False) -> np.ndarray:
    """The angle to the chord of the first of ``segments`` equal elements of the pinned
    elastica of ``length`` and ``k``; with ``middle``, of the element from its midpoint on:
    a clamped strip of twice the length, whose end is that midpoint (its full wave is two
    such half-waves)."""
    _, y, w = ribbon(length, k, segments + 1)
    a, b = (segments // 2, segments // 2 + 1) if middle else (0, 1)
    return np.arctan2(np.abs(w[:, b] - w[:, a]), y[:, b] - y[:, a])


@functools.cache
def _sheet(name: str, width: float) -> tuple[Pattern, Ribbons, list[np.ndarray]]:
    """A sheet's pattern, ribbons (PET, ``width`` for both) and grip tabs."""
    pattern = make_pattern(precursor_outline(name), width, width)
    return pattern, Ribbons(material(), width, width), default_tabs(pattern.boundary, width)


@functools.cache
def _fe(name: str, eps: float, width: float, planar: bool = False) -> fe_sheet.Simulation:
    """The fe model's run of a sheet on its static path (each run once, whichever table asks),
    its shape as the path comes to it: checked, not settled (``settlings=0``; the circle's
    at 0.20 is no stable equilibrium, and settled its grip force is 0.3907 N, its
    ribbons' median k 0.505)."""
    pattern, ribbons, tabs = _sheet(name, width)
    return fe_sheet.simulate(pattern.boundary, pattern.stations, eps, ribbons, tabs, bridges=0, planar=planar,
                             settlings=0)


@functools.cache
def _mechanics(name: str, eps: float, width: float, cap: float = 1.0) -> Predicted:
    """The mechanics model's shape of a sheet, its cap scaled by ``cap``."""
    pattern, ribbons, _ = _sheet(name, width)
    return solve(pattern.boundary, pattern.stations, eps, ribbons, cap=cap).predicted


def measure(name: str, eps: float, width: float) -> dict:
    """One sheet's figures: each buckled ribbon's end force, moment and angle over the
    closed forms (``force``, ``moment``, ``angle``), the count of ribbons and of buckled
    ones, the fe and the mechanics models' median k, shortening, grip force and upper
    edge's come-down, and the mechanics model's grip force and median k at each cap of
    ``SCALES``."""
    pattern, ribbons, _ = _sheet(name, width)
    run = _fe(name, eps, width)
    shape, ends = run.predicted, run.ends
    mechanics = _mechanics(name, eps, width, 1.0)  # the model as it is (and SCALES' first)
    _, young, _, _, soft, _ = section(width, ribbons.material)
    ei = young * soft
    length, k = shape.lengths, shape.moduli
    buckled = k >= BUCKLED_K
    pinned = _end_element_angle(length, k, fe_sheet.SEGMENTS)
    with np.errstate(divide="ignore", invalid="ignore"):  # a flat ribbon's (k = 0), not kept
        ratios = {"force": ends.force / end_force(length, k, ei),
                  "moment": ends.moment / (ei * 2.0 * peak_curvature(length, k)),  # a clamped end's curvature
                  "angle": ends.angle / pinned,
                  "clamped_angle": _end_element_angle(length / 2.0, k, fe_sheet.SEGMENTS // 2, True) / pinned}

    def shortening(p: Predicted) -> float:
        return float(np.sum(p.lengths * (1.0 - chord_ratio(p.moduli))))

    scaled = [_mechanics(name, eps, width, cap) for cap in SCALES]
    return {
        "name": name, "eps": eps, "ribbons": len(k), "buckled": int(buckled.sum()),
        **{key: ratio[buckled] for key, ratio in ratios.items()},
        "k": (float(np.median(k)), float(np.median(mechanics.moduli))),
        "shortening": (shortening(shape), shortening(mechanics)),
        "pull": (shape.force, mechanics.force),
        "drop": (_drop(shape, pattern), _drop(mechanics, pattern)),
        "caps": [(float(p.force), float(np.median(p.moduli))) for p in scaled],
    }


def _drop(shape: Predicted, pattern: Pattern) -> tuple[float, float]:
    """How far the outline's upper edge has come down (mm) at the first ribbon and at the
    middle one: the flat outline's upper crossing at the ribbon's station, less the
    ribbon's upper end's y (both in the design frame, centred on the outline)."""
    _, high = chords(pattern.boundary, np.sort(pattern.stations))
    flat = high - 0.5 * (pattern.boundary[:, 1].max() + pattern.boundary[:, 1].min())
    come_down = flat - shape.ribbons[:, -1, 1]
    return float(come_down[0]), float(come_down[len(come_down) // 2])


def cap_shapes(name: str, eps: float, width: float, planar: bool) -> dict[str, Predicted]:
    """One case's shapes (``CAP_CASES``), by their labels: the mechanics model at each cap
    of ``CAPS``, the fe sheet as cut and, with ``planar``, with its boundary ribbon held in
    the plane."""
    shapes = {_cap_label(cap): _mechanics(name, eps, width, cap) for cap in CAPS}
    shapes["fe, as cut"] = _fe(name, eps, width).predicted
    if planar:
        shapes["fe, boundary ribbon held in the plane"] = _fe(name, eps, width, planar=True).predicted
    return shapes


def cap_rows(name: str, eps: float, width: float, shapes: dict[str, Predicted]) -> list[str]:
    """One case's rows of the cap table: each shape's grip force, median k and how far the
    upper edge has come down (:func:`_drop`)."""
    pattern, _, _ = _sheet(name, width)
    lines = []
    for label, shape in shapes.items():
        end, middle = _drop(shape, pattern)
        lines.append(f"| {name} | {eps:.2f} | {label} | {shape.force:.4f} | {np.median(shape.moduli):.3f} | "
                     f"{end:.2f}, {middle:.2f} |")
    return lines


def critical_row() -> str:
    """The critical-strain table's row: the biconcave sheet's under the mechanics model at
    each cap of ``CRITICAL_CAPS``."""
    name, _, width = SHEETS[2]
    pattern, ribbons, _ = _sheet(name, width)
    strains = [critical_strain(pattern.boundary, pattern.stations, CRITICAL_BRACKET, ribbons, cap=cap)
               for cap in CRITICAL_CAPS]
    return f"| {name} | " + " | ".join(f"{eps:.3f}" for eps in strains) + " |"


def rows(measured: dict) -> tuple[str, str, str]:
    """The three tables' rows of one sheet's figures (:func:`measure`)."""
    m = measured
    cells = [f"{np.median(m[key]):.3f} ({m[key].min():.3f} to {m[key].max():.3f})"
             for key in ("force", "moment", "angle")]
    (k_fe, k_mech), (short_fe, short_mech), (pull_fe, pull_mech) = m["k"], m["shortening"], m["pull"]
    (end_fe, middle_fe), (end_mech, middle_mech) = m["drop"]
    return (f"| {m['name']} | {m['eps']:.2f} | {m['buckled']} of {m['ribbons']} | " + " | ".join(cells) + " |",
            f"| {m['name']} | {m['eps']:.2f} | {end_fe:.2f}, {middle_fe:.2f} / {end_mech:.2f}, {middle_mech:.2f} | "
            f"{k_fe:.3f} / {k_mech:.3f} | {short_fe:.2f} / {short_mech:.2f} mm "
            f"({short_fe / short_mech:.2f}) | {pull_fe:.4f} / {pull_mech:.4f} N ({pull_fe / pull_mech:.2f}) |",
            f"| {m['name']} | {m['eps']:.2f} | {pull_fe:.4f}, {k_fe:.3f} | "
            + " | ".join(f"{force:.4f}, {k:.3f}" for force, k in m["caps"]) + " |")


def table(rows: list[tuple[str, str, str]], clamped: tuple[float, float], caps: list[str], critical: str) -> str:
    return "\n".join([
        "# How the fe model's ribbons end",
        "",
        "Made by `python scripts/fe_ribbon_ends.py`: the paper's basic precursors on the fe model's static path. "
        f"Each buckled ribbon (k >= {BUCKLED_K:g}) at its own k, median (range):",
        "",
        "| sheet | strain | buckled | end force / pinned elastica's | end moment / clamped strip's | "
        "end angle / pinned elastica's |",
        "| --- | --- | --- | --- | --- | --- |",
        *(ends for ends, _, _ in rows),
        "",
        f"A pinned end reads 1, 0 and 1; a clamped one 4, 1 and {clamped[0]:.3f} to {clamped[1]:.3f} "
        "(its end element's angle at these nodes and k: its end is parallel to the chord).",
        "",
        "The fe and the mechanics models at the same strain (fe / mechanics, and their ratio):",
        "",
        "| sheet | strain | upper edge come down at the first ribbon, at the middle one (mm) | median k | "
        "ribbons shortened, sum L (1 - r) | grip force |",
        "| --- | --- | --- | --- | --- | --- |",
        *(pull for _, pull, _ in rows),
        "",
        "Each sheet's grip force (N) and median k under the fe model, and under the mechanics model with its "
        "boundary's lateral-torsional cap scaled:",
        "",
        "| sheet | strain | fe | " + " | ".join(_cap_label(cap) for cap in SCALES) + " |",
        "| --- | --- | --- |" + " --- |" * len(SCALES),
        *(scaled for _, _, scaled in rows),
        "",
        "The square and the circle: the mechanics model with its boundary's lateral-torsional cap on the in-plane "
        "moment scaled, beside the fe sheet as cut and with its boundary ribbon held in the plane (free to twist; "
        "the square's static path so stops short of 0.30):",
        "",
        "| sheet | strain | model | grip force (N) | median k | upper edge come down at the first ribbon, at the "
        "middle one (mm) |",
        "| --- | --- | --- | --- | --- | --- |",
        *caps,
        "",
        "The paper-like biconcave sheet's critical strain (where its upper edge turns straight) under the mechanics "
        "model with its cap scaled (120 chain segments; the fe model's edge turns straight at about 1.10 to 1.12, "
        "outputs/fe-reference.md):",
        "",
        "| sheet | " + " | ".join(_cap_label(cap) for cap in CRITICAL_CAPS) + " |",
        "| --- |" + " --- |" * len(CRITICAL_CAPS),
        critical,
        "",
    ])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "fe-ribbon-ends.md")
    args = parser.parse_args()
    measured = [measure(*sheet) for sheet in SHEETS]
    clamped = np.concatenate([m["clamped_angle"] for m in measured])
    caps = [row for case in CAP_CASES for row in cap_rows(*case[:3], cap_shapes(*case))]
    text = table([rows(m) for m in measured], (float(clamped.min()), float(clamped.max())), caps, critical_row())
    print(text)
    args.out.write_text(text)


if __name__ == "__main__":
    main()
