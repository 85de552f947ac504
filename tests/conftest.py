"""Shared fixtures: small analytic meshes, a DXF checker, and a script as a module."""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

from kiri_inverse.forward import primitives as shapes

ROOT = Path(__file__).resolve().parents[1]


def load_script(path: str, monkeypatch):  # noqa: ANN201 - the module
    """The script at ``path`` (from the repository's root) as a module, registered under its
    name for the test's duration."""
    spec = importlib.util.spec_from_file_location(Path(path).stem, ROOT / path)
    module = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, module)
    spec.loader.exec_module(module)
    return module


# CI replays the same examples every run (a found failure is kept in .hypothesis
# locally); a developer's runs keep exploring new ones.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


def ellipsoid_half_width(a: float = 40.0, b: float = 25.0):
    """Half-width of the ellipse outline of semi-axes a (x) and b (y)."""
    return lambda x: b * np.sqrt(np.clip(1.0 - (np.asarray(x) / a) ** 2, 0.0, None))


@pytest.fixture(scope="session")
def half_ellipsoid():
    """The half ellipsoid (40, 25, 20) as an open dome, a row of vertices at x = 0."""
    return shapes.dome(ellipsoid_half_width(), -40.0, 40.0, height_ratio=0.8, stations=101, around=96)


@pytest.fixture(scope="session")
def droplet_mesh():
    return shapes.dome(*shapes.teardrop_half_width(80.0, 22.0), height_ratio=0.6)


def read_dxf_checked(path, expected_cuts: int):
    """Read a written DXF back, audit it and check what every kiri-inverse DXF must hold.

    Returns the outline (n, 2) and the cuts (c, 2, 2).
    """
    import ezdxf
    from shapely.geometry import LineString, Polygon

    doc = ezdxf.readfile(path)
    auditor = doc.audit()
    assert not auditor.has_errors, auditor.errors
    assert doc.dxfversion == "AC1024"  # R2010
    assert doc.header["$INSUNITS"] == 4  # millimetres
    assert {"OUTLINE", "SLITS"} <= {layer.dxf.name for layer in doc.layers}
    msp = doc.modelspace()
    outlines = msp.query("LWPOLYLINE[layer=='OUTLINE']")
    assert len(outlines) == 1
    assert outlines[0].closed
    assert len(msp.query("*[layer=='OUTLINE']")) == 1
    outline = np.array([p[:2] for p in outlines[0].get_points("xy")])
    lines = msp.query("LINE[layer=='SLITS']")
    assert len(lines) == expected_cuts
    assert len(msp.query("*[layer=='SLITS']")) == expected_cuts
    cuts = np.array([[tuple(line.dxf.start)[:2], tuple(line.dxf.end)[:2]] for line in lines])
    # Parallel to DXF Y, inside the outline.
    np.testing.assert_allclose(cuts[:, 0, 0], cuts[:, 1, 0], atol=1e-9)
    sheet = Polygon(outline)
    assert sheet.is_valid
    for cut in cuts:
        assert sheet.contains(LineString(cut))
    return outline, cuts
