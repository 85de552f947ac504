"""The HTML report: one self-contained page that works offline.

- the 3D view (three.js r111 and its OrbitControls, vendored in ``io/web`` under their MIT
  licence, inlined into the page): each mesh with a checkbox to show or hide it, the
  coloured one with its colour bar; drag to rotate, wheel to zoom, right-drag to pan;
- the flat pattern at scale (the cut file's SVG, in millimetres), with a strip under it
  marking the side each ribbon pops to;
- the summary, as the command prints it, and any warnings.

The meshes travel as base64 of their little-endian float32 vertices, uint32 faces and
uint8 RGB colours. A mesh of more than :data:`HTML_FACES` faces is shown coarser (its
vertices merged on a grid), so that a 10^6-face target makes a page of a few MB.
"""

from __future__ import annotations

import base64
import json
import os
import re
from dataclasses import dataclass
from html import escape
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .files import atomic_write
from .svg import svg_text

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..fabrication.sheet import Sheet

__all__ = ["HTML_FACES", "ColourBar", "SceneMesh", "html_text", "write_html"]

#: The most faces a mesh is shown with; larger ones are merged on a grid down to it.
HTML_FACES = 200_000
#: The colours of the pop strip: up (+z) and down.
UP, DOWN = "#c0392b", "#2e6fb7"


@dataclass(frozen=True)
class SceneMesh:
    """One mesh of the 3D view: per-vertex ``colours`` (``(n, 3)`` or ``(n, 4)`` uint8) or
    one ``colour`` (CSS hex); ``behind`` draws it a little behind coincident surfaces."""

    name: str
    label: str
    vertices: npt.NDArray[np.float64]
    faces: npt.NDArray[np.int64]
    colours: npt.NDArray[np.uint8] | None = None
    colour: str = "#a6a6a6"
    behind: bool = False


@dataclass(frozen=True)
class ColourBar:
    """The coloured mesh's scale: ``colours`` (RGB rows) evenly from ``low`` to ``high``."""

    label: str
    low: float
    high: float
    colours: npt.NDArray[np.uint8]


def html_text(
    title: str,
    meshes: Sequence[SceneMesh],
    colour_bar: ColourBar,
    sheet: Sheet,
    pops: tuple[npt.ArrayLike, npt.ArrayLike],
    summary: str,
    warnings: Sequence[str] = (),
) -> str:
    """The report page; ``pops`` are the ribbons' x in ``sheet``'s frame and the side each
    pops to (+1 up, -1 down)."""
    data = {"meshes": [_mesh_data(mesh) for mesh in meshes]}
    toggles = "\n".join(
        f'<label><input type="checkbox" data-mesh="{escape(mesh.name)}" checked> {escape(mesh.label)}</label>'
        for mesh in meshes)
    stops = ", ".join(f"rgb({r},{g},{b})" for r, g, b in colour_bar.colours[:, :3])
    warned = "".join(f"<li>{escape(warning)}</li>" for warning in warnings)
    body = f"""<h1>{escape(title)}</h1>
<div id="scene">
<canvas id="view"></canvas>
<div id="panel">
<p class="hint">drag: rotate · wheel: zoom · right-drag: pan</p>
{toggles}
<div class="bar"><span class="name">{escape(colour_bar.label)}</span>
<div class="gradient" style="background: linear-gradient(to right, {stops})"></div>
<span class="ends"><span>{colour_bar.low:.3g}</span><span>{colour_bar.high:.3g}</span></span></div>
</div>
</div>
{f'<h2>Warnings</h2><ul class="warnings">{warned}</ul>' if warnings else ''}
<h2>Summary</h2>
<pre id="summary">{escape(summary)}</pre>
<h2>Flat pattern, at scale</h2>
<p>The cut file's drawing in millimetres (at its true size on a screen that shows CSS millimetres
as such); under it, the side each ribbon pops to when stretched:
<span style="color:{UP}">&#9650; up (+z)</span>, <span style="color:{DOWN}">&#9660; down</span>.</p>
<div id="pattern">
{_inline(svg_text(sheet))}
{_pop_strip(sheet, pops)}
</div>
"""
    script = "\n".join(_asset(name) for name in ("three.min.js", "OrbitControls.js"))
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>{escape(title)}</title>
<style>{STYLE}</style>
</head>
<body>
{body}
<script type="application/json" id="kiri-data">{_script_safe(json.dumps(data))}</script>
<script>{script}</script>
<script>{_asset("viewer.js")}</script>
</body></html>
"""


def write_html(path: str | os.PathLike[str], text: str) -> None:
    """Write a page (:func:`html_text`) to ``path``, atomically."""
    atomic_write(path, lambda temporary: Path(temporary).write_text(text, encoding="utf-8"))


STYLE = """
body {font-family: sans-serif; margin: 1em 2em; color: rgb(34, 34, 34)}
h1 {font-size: 1.3em} h2 {font-size: 1.1em; margin-top: 1.2em}
#scene {display: flex; gap: 1em; align-items: flex-start}
#view {width: min(70vw, 900px); height: min(60vh, 620px); border: 1px solid #ccc; display: block}
#panel label {display: block; margin: 0.3em 0}
.hint {color: rgb(102, 102, 102); font-size: 0.85em}
.bar {margin-top: 1em; width: 14em; font-size: 0.85em}
.gradient {height: 0.9em; border: 1px solid rgb(153, 153, 153); margin: 0.2em 0}
.ends {display: flex; justify-content: space-between}
#pattern {overflow: auto; border: 1px solid #ccc; padding: 4px; background: #fff}
#pattern svg {display: block}
.warnings li {color: #a04000}
pre {background: #f6f6f6; padding: 0.6em; overflow: auto}
"""


def _mesh_data(mesh: SceneMesh) -> dict[str, object]:
    vertices, faces, colours = _fewer_faces(mesh.vertices, mesh.faces, mesh.colours, HTML_FACES)
    item: dict[str, object] = {
        "name": mesh.name,
        "positions": _base64(vertices, "<f4"),
        "faces": _base64(faces, "<u4"),
        "behind": mesh.behind,
    }
    if colours is None:
        item["colour"] = mesh.colour
    else:
        item["colours"] = _base64(colours[:, :3], "u1")
    return item


def _fewer_faces(vertices: npt.NDArray[np.float64], faces: npt.NDArray[np.int64],
                 colours: npt.NDArray[np.uint8] | None, limit: int) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """At most ``limit`` faces: the vertices merged on a grid (each cell's mean, its colours
    averaged), growing the cell until few enough faces are left."""
    vertices, faces = np.asarray(vertices, dtype=float), np.asarray(faces)
    if len(faces) <= limit:
        return vertices, faces, colours
    edges = vertices[faces[:, 1]] - vertices[faces[:, 0]]
    cell = float(np.median(np.linalg.norm(edges, axis=1))) * np.sqrt(len(faces) / limit)
    while True:
        keys = np.floor((vertices - vertices.min(axis=0)) / cell).astype(np.int64)
        _, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
        inverse = inverse.ravel()
        merged = inverse[faces]
        merged = merged[(merged[:, 0] != merged[:, 1]) & (merged[:, 1] != merged[:, 2]) & (merged[:, 0] != merged[:, 2])]
        first = np.unique(np.sort(merged, axis=1), axis=0, return_index=True)[1]
        if len(first) <= limit:
            break
        cell *= 1.25
    new_faces = merged[np.sort(first)]  # the first of each set of duplicates, its winding kept
    sums = np.zeros((len(counts), 3))
    np.add.at(sums, inverse, vertices)
    new_colours = None
    if colours is not None:
        totals = np.zeros((len(counts), colours.shape[1]))
        np.add.at(totals, inverse, colours)
        new_colours = np.round(totals / counts[:, None]).astype(np.uint8)
    return sums / counts[:, None], new_faces, new_colours


def _base64(values: npt.ArrayLike, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(values, dtype=dtype).tobytes()).decode("ascii")


def _inline(svg: str) -> str:
    """An SVG document as an element of the page (without its XML declaration)."""
    return svg.split("?>", 1)[1].strip() if svg.startswith("<?xml") else svg


def _pop_strip(sheet: Sheet, pops: tuple[npt.ArrayLike, npt.ArrayLike]) -> str:
    """A strip as wide as the sheet (same scale): a triangle at each ribbon, up or down."""
    xs, signs = (np.asarray(values, dtype=float) for values in pops)
    low, high = sheet.extents
    width = high[0] - low[0]
    gaps = np.diff(np.sort(xs))
    half = 0.3 * float(min(gaps.min() if gaps.size else 2.0, 3.0))
    marks = []
    for x, sign in zip(xs, signs, strict=True):
        tip, base, colour = (1.0, 5.0, UP) if sign > 0 else (5.0, 1.0, DOWN)
        marks.append(f'<polygon points="{x - low[0] - half:.3f},{base} {x - low[0] + half:.3f},{base} '
                     f'{x - low[0]:.3f},{tip}" fill="{colour}"/>')
    return (f'<svg id="pops" xmlns="http://www.w3.org/2000/svg" width="{width:.4f}mm" height="6mm" '
            f'viewBox="0 0 {width:.4f} 6">' + "".join(marks) + "</svg>")


def _asset(name: str) -> str:
    return _script_safe(resources.files(__package__).joinpath("web", name).read_text(encoding="utf-8"))


def _script_safe(text: str) -> str:
    """Text that cannot end its ``<script>`` element early (``<\\/script`` reads the same
    in a JavaScript or JSON string; the vendored code has none outside one)."""
    return re.sub("</(script)", r"<\\/\1", text, flags=re.IGNORECASE)
