"""The fe forward model: the sheet as cut, simulated by the finite-element engine and
pulled at its grip tabs.

What these catch: a pull that does not reach the tied nodes (OpenSees's transformation of
the constraints ignores the grip's own fixities: the sheet then stays flat, rises of
0.01 mm and no force, and the run crawls for minutes), a pull that reaches the clamp's nodes unevenly (the shape loses the mirror
symmetry of a symmetric sheet: clamped node by node with imposed displacements, the rises
of a rectangle fell from 3.35 mm at the fixed end to 2.27 mm at the pulled one), a round
end that its grip tab does not hold (the tab overlaps the outline by less than a ring
element), and a run that does not converge giving a shape or a file.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

try:
    import openseespy.opensees  # noqa: F401
except (ImportError, RuntimeError) as error:  # RuntimeError: installed, its library did not load
    pytest.skip(f"the finite-element extra (pip install -e '.[fe]'; Debian: apt install libblas3 liblapack3): "
                f"{error}", allow_module_level=True)

from kiri_inverse.cli import main
from kiri_inverse.errors import InfeasibleError
from kiri_inverse.forward import fe_sheet
from kiri_inverse.forward.design import forward_design

from ..conftest import ROOT


@pytest.mark.slow
def test_the_circle_is_pulled_evenly_and_keeps_its_mirror_symmetries() -> None:
    """The paper's 60 mm circle at 0.05: its ribbons buckle (the largest rise well above
    the 1e-4 L imperfection), the grip carries a force, and the shape is the same at the
    fixed and at the pulled end (x -> -x) and on both sides of the mid-line (y -> -y)."""
    shape = forward_design("circle:60", 0.05, model="fe").predicted
    rises = shape.rises
    assert rises.max() > 5.0 and shape.force > 0.05
    assert np.allclose(shape.stations, -shape.stations[::-1], atol=1e-9)
    assert np.max(np.abs(rises - rises[::-1])) < 1e-3 * rises.max()
    mirrored = shape.ribbons[:, ::-1] * np.array([1.0, -1.0, 1.0])
    assert np.max(np.abs(shape.ribbons - mirrored)) < 1e-3 * rises.max()


@pytest.mark.slow
def test_a_design_with_round_ends_is_held_and_pops_up() -> None:
    """The shipped vase (round ends, which its tabs overlap by 0.375 mm) at its eps_re:
    converges with a pull, and every ribbon that has buckled (rise at least
    ``FLAT_RISE`` of its length) went up, the side its seed gave it. (Two nearly flat
    ribbons at the neck, 25 and 24 mm long, end 0.25 and 0.35 mm below their chords.)"""
    eps_re = json.loads((ROOT / "outputs" / "vase.json").read_text())["eps_re"]
    shape = forward_design(str(ROOT / "outputs" / "vase.dxf"), eps_re, model="fe").predicted
    buckled = shape.buckled
    assert shape.force > 0.0 and buckled.sum() > 0.8 * len(buckled)
    assert np.all(shape.rises[buckled] > 0.0)
    assert [len(off) for off in shape.off_branch()] == [0, 0]


def test_a_run_that_does_not_converge_gives_no_shape(tmp_path, capsys, monkeypatch) -> None:
    """Newton held to one iteration cannot follow the path: the run says so, with the
    strain it reached, exits 4 and writes nothing."""
    monkeypatch.setattr(fe_sheet, "SHEET_ITERATIONS", 1)
    monkeypatch.setattr(fe_sheet, "HALVINGS", 0)
    with pytest.raises(InfeasibleError, match=r"did not converge past strain \S+ \(asked 0\.1\)") as refused:
        forward_design("circle:60", 0.1, model="fe")
    assert float(str(refused.value).split("past strain ")[1].split()[0]) < 1e-3
    out = tmp_path / "circle.ply"
    assert main(["forward", "circle:60", "--strain", "0.1", "--model", "fe", "-o", str(out)]) == 4
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "did not converge past strain" in err
    assert list(tmp_path.iterdir()) == []
