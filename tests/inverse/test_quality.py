"""The quality gate: a poor design says so, and --strict refuses it."""

from __future__ import annotations

import json

import pytest

import kiri_inverse as ki
from kiri_inverse.cli import main
from kiri_inverse.defaults import MAX_DEVIATION, MAX_STRAIN
from kiri_inverse.forward import primitives as shapes
from kiri_inverse.forward.distance import Distances
from kiri_inverse.inverse.quality import quality_warnings
from kiri_inverse.io.files import write_mesh

from ..conftest import ROOT


def _distances(worst: float, length: float = 100.0) -> Distances:
    return Distances(length=length, to_target_rms=1.0, to_target_max=worst, to_predicted_rms=1.0,
                     to_predicted_max=1.0, backbone_rms=1.0, backbone_max=1.0)


def test_each_threshold_warns_just_past_it():
    assert quality_warnings(_distances(MAX_DEVIATION * 100.0 - 0.01), MAX_STRAIN - 0.01, None) == []
    (deviation,) = quality_warnings(_distances(MAX_DEVIATION * 100.0 + 0.01), 0.1, None)
    assert "5.0 % of its length, past 5 %" in deviation
    (strain,) = quality_warnings(None, MAX_STRAIN + 0.01, None)
    assert "61.0 %, past 60 %" in strain


def test_an_fe_shape_that_is_no_stable_equilibrium_warns_and_a_stable_one_does_not():
    import dataclasses

    from kiri_inverse.forward.design import forward_design

    shape = forward_design("circle:60", 0.1).predicted  # the affine model's, given the fe model's stabilities
    assert quality_warnings(None, 0.1, None, shape=shape) == []  # not checked: nothing to say
    assert quality_warnings(None, 0.1, None, shape=dataclasses.replace(shape, stability=5.7e-5)) == []
    (unstable,) = quality_warnings(None, 0.1, None, shape=dataclasses.replace(shape, stability=-1.4e-3))
    assert "no stable equilibrium" in unstable and "-0.0014" in unstable


def test_a_deep_droplet_is_warned_about_and_refused_with_strict(tmp_path, capsys):
    """The shipped droplet made deeper (sections 0.9 x half-width, not 0.6): its checked
    shape strays 6.3 % of its length from the target at its round end, and its 6.8 mm
    tip ribbon bends past PET's 1.5 %."""
    target, out, report = tmp_path / "deep.stl", tmp_path / "d.dxf", tmp_path / "d.json"
    write_mesh(*shapes.dome(*shapes.teardrop_half_width(80.0, 22.0), height_ratio=0.9), target)
    assert main([str(target), "-o", str(out), "--report", str(report)]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and all(line.startswith("kiri-inverse: warning: ") for line in err)
    assert "strays up to 5.04 mm from the target, 6.3 % of its length" in err[0]
    assert "6.8 mm long" in err[1] and "past the 1.50 % allowed" in err[1]
    assert json.loads(report.read_text())["warnings"] == [line.removeprefix("kiri-inverse: warning: ")
                                                          .removesuffix(" (--strict refuses it)") for line in err]
    out.unlink()
    assert main([str(target), "-o", str(out), "--strict"]) == 7
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "(--strict)" in err and not out.exists()
    with pytest.raises(ki.DesignRuleError, match="strict_quality"):
        ki.design(target, strict_quality=True)


def test_the_shipped_droplet_is_warned_about_its_tip_ribbon(capsys):
    """Its shape stays within 5 % of the target; its 6.6 mm tip ribbon bends to 2.95 %."""
    (warning,) = ki.design(ROOT / "targets" / "droplet.stl").warnings
    assert "a ribbon 6.6 mm long" in warning and "peak strain of 2.95 %" in warning


@pytest.mark.parametrize("name", ["vase", "spheroid"])
def test_good_designs_pass_the_gate_silently(name, tmp_path, capsys):
    assert ki.design(ROOT / "targets" / f"{name}.stl").warnings == ()
    assert main([str(ROOT / "targets" / f"{name}.stl"), "-o", str(tmp_path / "x.dxf"), "--strict"]) == 0
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("name", ["droplet", "vase", "spheroid"])
@pytest.mark.parametrize("version", ["R2010", "R12"])
def test_quiet_leaves_stdout_and_stderr_empty(name, version, tmp_path, capsys):
    argv = [str(ROOT / "targets" / f"{name}.stl"), "-o", str(tmp_path / "x.dxf"), "--dxf-version", version, "-q"]
    assert main(argv) == 0
    assert capsys.readouterr() == ("", "")
