"""The DXF opens where it is used: LibreCAD (CAD) and MeerK40t (laser software).

Both are run headless, under ``timeout``. ``.ci/run`` installs them (Debian
``librecad`` and ``poppler-utils``; PyPI ``meerk40t[dxf]`` and ``Pillow`` in a virtual
environment of their own, found through ``KIRI_MEERK40T``). Where a program is not
installed the test is skipped, saying so.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Polygon

import kiri_inverse as ki

from .conftest import ROOT


def _program(name: str, variable: str | None = None) -> str:
    found = os.environ.get(variable or "", "") or shutil.which(name)
    if not found or not Path(found).exists():
        pytest.skip(f"{name} is not installed here ({variable or name} not found): not tested")
    return found


@pytest.fixture(scope="module", params=["droplet", "vase"])
def written(request, tmp_path_factory):
    folder = tmp_path_factory.mktemp(request.param)
    result = ki.design(ROOT / "targets" / f"{request.param}.stl", check=False)
    path = folder / f"{request.param}.dxf"
    result.write_dxf(path)
    return result, path


def test_librecad_draws_the_sheet(written):
    librecad = _program("librecad")
    pdftoppm = _program("pdftoppm")
    result, path = written
    folder = path.parent / "librecad"
    folder.mkdir(exist_ok=True)
    run = subprocess.run(
        ["timeout", "120", librecad, "dxf2pdf", "-a", "-t", str(folder), str(path)],
        env={**os.environ, "QT_QPA_PLATFORM": "offscreen"},
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    pdf = folder / f"{path.stem}.pdf"
    assert pdf.is_file() and pdf.stat().st_size > 0
    subprocess.run(
        ["timeout", "60", pdftoppm, "-r", "100", "-png", "-singlefile", str(pdf), str(folder / "page")],
        check=True,
    )
    from PIL import Image

    pixels = np.asarray(Image.open(folder / "page.png").convert("RGB")).astype(int)
    red = (pixels[..., 0] > 150) & (pixels[..., 1] < 100) & (pixels[..., 2] < 100)
    blue = (pixels[..., 2] > 150) & (pixels[..., 0] < 100) & (pixels[..., 1] < 100)
    assert red.sum() > 200, "no outline drawn"
    assert blue.sum() > 200, "no cuts drawn"
    # The red outline's extent on the page has the sheet's proportions.
    rows, cols = np.nonzero(red)
    width, height = result.pattern.size
    assert (np.ptp(cols) / np.ptp(rows)) == pytest.approx(width / height, rel=0.03)
    # Every cut lies inside the drawn outline's extent.
    brows, bcols = np.nonzero(blue)
    assert cols.min() <= bcols.min() and bcols.max() <= cols.max()
    assert rows.min() <= brows.min() and brows.max() <= rows.max()


def test_meerk40t_loads_every_element_in_mm(written):
    meerk40t = _program("meerk40t", "KIRI_MEERK40T")
    result, path = written
    run = subprocess.run(
        ["timeout", "120", meerk40t, "-Z", "-X", "-A", "-e", f"load {path}",
         "-e", "element0 area", "-e", "quit"],
        capture_output=True,
        text=True,
    )
    log = run.stdout + run.stderr
    added = re.search(r"added: (\d+)", log)
    assert added, log[-2000:]
    assert int(added.group(1)) == 1 + len(result.pattern.cuts)
    area = re.search(r"Area= ([0-9.]+) mm", log)
    assert area, log[-2000:]
    assert float(area.group(1)) == pytest.approx(Polygon(result.pattern.outline).area, rel=1e-3)
