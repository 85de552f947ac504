"""The command line, run in-process: outputs, report, and one-line errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from kiri_inverse.cli import main
from kiri_inverse.forward import primitives as shapes
from kiri_inverse.io.files import write_mesh

from ..conftest import ROOT, read_dxf_checked

DROPLET = str(ROOT / "targets" / "droplet.stl")

REPORT_FIELDS = {
    "eta_x", "eta_y", "eps_re", "k", "m", "station_x", "geodesic_length", "chord",
    "fit_rms", "n_ribbons", "sheet_size_mm", "precursor_boundary", "check",
}


def test_droplet_end_to_end(tmp_path, capsys):
    out, report, predicted = tmp_path / "d.dxf", tmp_path / "d.json", tmp_path / "d.stl"
    code = main([DROPLET, "-o", str(out), "--report", str(report), "--predicted", str(predicted)])
    assert code == 0
    printed = capsys.readouterr().out
    assert "eta_x = 0.8898" in printed and "eps_re = 0.1239" in printed
    assert "peak bending strain" in printed
    data = json.loads(report.read_text())
    assert REPORT_FIELDS <= set(data)
    assert data["eps_re"] == pytest.approx(0.124, abs=1e-3)
    assert data["m"] == pytest.approx(data["k"] ** 2)
    assert data["geodesic_length"] / data["chord"] == pytest.approx(data["eta_y"])
    assert data["n_ribbons"] == data["n_cuts"] - 1
    check = data["check"]
    for name in ("to_target_rms", "to_target_max", "to_predicted_rms", "to_predicted_max",
                 "backbone_rms", "backbone_max"):
        assert check[f"{name}_fraction"] == pytest.approx(check[name] / 80.0)
    # The affine model misses the droplet mostly at its tip: about 1.7 % RMS (MODEL.md).
    assert 0.01 < check["to_predicted_rms_fraction"] < 0.025
    outline, _ = read_dxf_checked(out, data["n_cuts"])
    assert data["sheet_size_mm"] == pytest.approx(np.ptp(outline, axis=0).tolist())
    assert data["precursor_size_mm"] == pytest.approx(np.ptp(data["precursor_boundary"], axis=0).tolist())
    import trimesh

    mesh = trimesh.load(predicted)
    assert len(mesh.faces) > 1000
    assert mesh.bounds[1, 2] > 10  # a dome, not a flat sheet


def test_default_output_is_the_target_name_here(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main([DROPLET, "--quiet", "--no-check"]) == 0
    assert (tmp_path / "droplet.dxf").is_file()
    assert capsys.readouterr().out == ""


def test_units_scale_the_target(tmp_path, capsys):
    vertices, faces = shapes.dome(*shapes.teardrop_half_width(8.0, 2.2), height_ratio=0.6)
    path = tmp_path / "small.stl"
    write_mesh(vertices, faces, path)
    report = tmp_path / "r.json"
    assert main([str(path), "-o", str(tmp_path / "s.dxf"), "--units", "cm", "--no-check",
                 "--report", str(report)]) == 0
    data = json.loads(report.read_text())
    assert data["units"] == "cm"
    assert data["target_length"] == pytest.approx(80.0, rel=1e-9)
    assert data["eps_re"] == pytest.approx(0.124, abs=1e-3)


def _bad_inputs(tmp_path):
    empty = tmp_path / "empty.stl"
    empty.write_bytes(b"")
    text = tmp_path / "text.stl"
    text.write_text("this is not a mesh\n")
    truncated = tmp_path / "truncated.stl"
    truncated.write_bytes((ROOT / "targets" / "droplet.stl").read_bytes()[:5000])
    unknown = tmp_path / "mesh.xyz"
    unknown.write_text("1 2 3\n")
    import trimesh

    closed = tmp_path / "closed.stl"
    trimesh.creation.icosphere().export(closed)
    flat = tmp_path / "flat.stl"
    write_mesh(*shapes.dome(*shapes.teardrop_half_width(), height_ratio=0.0), flat)
    vertices, faces = shapes.dome(*shapes.teardrop_half_width(), stations=60, around=24)
    nan = tmp_path / "nan.obj"
    broken = vertices.copy()
    broken[100] = np.nan
    trimesh.Trimesh(broken, faces, process=False).export(nan)
    fin = tmp_path / "fin.ply"
    edge = faces[500][:2]
    trimesh.Trimesh(
        np.vstack([vertices, vertices[edge].mean(axis=0) + [0, 0, 5]]),
        np.vstack([faces, [[edge[0], edge[1], len(vertices)]]]),
        process=False,
    ).export(fin)
    holes = tmp_path / "holes.stl"
    # A hole: every face around one inner vertex removed.
    write_mesh(vertices, faces[~(faces == 30 * 25 + 12).any(axis=1)], holes)
    pieces = tmp_path / "pieces.stl"
    write_mesh(np.vstack([vertices, vertices + [100, 0, 0]]), np.vstack([faces, faces + len(vertices)]), pieces)
    skew = tmp_path / "skew.stl"
    write_mesh(vertices + np.outer(vertices[:, 0], [0, 0.2, 0]), faces, skew)
    existing = tmp_path / "existing.json"
    existing.write_text("{}")
    return [
        ([str(tmp_path / "missing.stl")], 3, "missing.stl: no such file"),
        ([str(tmp_path)], 3, "not a file"),
        ([str(empty)], 3, "empty.stl: the file is empty"),
        ([str(text)], 3, "text.stl:"),
        ([str(truncated)], 3, "truncated.stl:"),
        ([str(unknown)], 3, "unknown format '.xyz'"),
        ([str(closed)], 6, "closed.stl: the outline is nearly round"),
        ([str(nan)], 6, "nan.obj: 1 vertices have NaN or infinite coordinates"),
        ([str(fin)], 6, "fin.ply: 1 edges are shared by more than two faces (non-manifold)"),
        ([str(holes)], 6, "holes.stl: the mesh has 2 boundary loops"),
        ([str(pieces), "--strict"], 6, "pieces.stl: the mesh is in 2 separate pieces"),
        ([str(skew)], 6, "skew.stl: the target is not mirror-symmetric about its xz plane"),
        ([DROPLET, "--report", str(existing), "--no-clobber"], 5, "exists already (--no-clobber)"),
        ([DROPLET, "--scale", "-2"], 2, "--scale: must be a positive number, not -2"),
        ([DROPLET, "--length", "0"], 2, "--length: must be a positive length"),
        ([DROPLET, "--cut-plane", "q"], 2, "--cut-plane: 'q' is not an axis"),
        ([str(flat)], 4, "no longer than its chord"),
        ([DROPLET, "--ribbon-width", "-1"], 2, "--ribbon-width: must be a positive length"),
        ([DROPLET, "--boundary-width", "nan"], 2, "--boundary-width: must be a positive length"),
        ([DROPLET, "--station", "90"], 2, "--station: 90 mm is outside the target"),
        ([DROPLET, "--stretch-axis", "w"], 2, "--stretch-axis: 'w' is not an axis"),
        ([DROPLET, "--stretch-axis", "z"], 2, "--stretch-axis: the axis given is normal"),
        ([DROPLET, "--units", "ft"], 2, "--units"),
        ([DROPLET, "--boundary-width", "40"], 4, "leaves no room"),
        ([DROPLET, "--scale", "0.03"], 4, "the target is 2.4 mm across as read (--units mm, --scale 0.03): is its unit right? (--units cm: 24 mm, --units in: 60.96 mm)"),
        ([DROPLET, "--predicted", str(tmp_path / "p.obj")], 2, "--predicted:"),
        ([DROPLET, "--no-check", "--model", "mechanics"], 2, "--model needs the forward check; drop --no-check"),
    ]


def test_bad_input_gets_one_line_and_no_output(tmp_path, capsys):
    out = tmp_path / "out.dxf"
    for argv, code, message in _bad_inputs(tmp_path):
        assert main([*argv, "-o", str(out)]) == code, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1, err
        assert message in err, err
        assert "Traceback" not in err
        assert not out.exists(), argv
    assert not list(tmp_path.glob("*.part"))


@pytest.mark.parametrize(
    "option, make, message",
    [
        ("-o", lambda p: p / "nowhere" / "x.dxf", "the folder"),
        ("-o", lambda p: p, "is a directory"),
        ("--report", lambda p: p / "nowhere" / "r.json", "--report: the folder"),
    ],
)
def test_bad_output_paths_exit_5(tmp_path, capsys, option, make, message):
    argv = [DROPLET, option, str(make(tmp_path))]
    if option != "-o":
        argv += ["-o", str(tmp_path / "ok.dxf")]
    assert main(argv) == 5
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not (tmp_path / "ok.dxf").exists()


def test_a_failure_leaves_an_existing_output_unchanged(tmp_path, capsys):
    out = tmp_path / "out.dxf"
    out.write_text("a good earlier file")
    assert main([DROPLET, "-o", str(out), "--station", "-45"]) == 2
    assert out.read_text() == "a good earlier file"


def test_debug_shows_the_traceback(tmp_path):
    with pytest.raises(Exception, match="no such file"):
        main([str(tmp_path / "missing.stl"), "--debug"])


def test_a_time_limit_is_only_for_the_tuned_method(capsys):
    assert main([str(ROOT / "targets" / "vase.stl"), "--time-limit", "10"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--time-limit: only the tuned method searches" in err
    assert main([str(ROOT / "targets" / "vase.stl"), "--method", "tuned", "--time-limit", "0"]) == 2
    assert "--time-limit" in capsys.readouterr().err


def test_a_tune_model_is_only_for_the_tuned_method(capsys, tmp_path):
    assert main([str(ROOT / "targets" / "vase.stl"), "--tune-model", "fe", "-o", str(tmp_path / "v.dxf")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--tune-model: only the tuned method searches" in err
    assert not list(tmp_path.iterdir())
    assert main([str(ROOT / "targets" / "vase.stl"), "--method", "tuned", "--tune-model", "affine"]) == 2
    assert "--tune-model" in capsys.readouterr().err


def test_progress_tells_the_share_done_and_the_time_left():
    """A counted step: the share done and the time left at the pace so far (30 of 120 in
    10 s: 30 s more); on a terminal a bar, off one a line of its own."""
    import io

    from kiri_inverse.cli.progress import PREFIX, Progress

    for terminal, says in ((True, "[######..................]  25 % (30 of at most 120), about 30 s left"),
                           (False, "finding the precursor: 30 of at most 120 (25 %), 10 s so far, about 30 s left")):
        shown = Progress(io.StringIO(), terminal=terminal)
        shown("map", 30, 120)
        assert says in shown.text(shown.started + 10.0)
        assert shown.text(shown.started + 0.5) is None  # nothing in the first second
    off = io.StringIO()
    with Progress(off, delay=0.0, terminal=False, every=0.3) as progress:
        progress("forward")
        import time

        time.sleep(1.1)
    lines = off.getvalue().splitlines()
    assert 2 <= len(lines) <= 4 and all(line.startswith(PREFIX + "predicting the shape ... ") for line in lines)
    assert "\r" not in off.getvalue()  # lines, not a redrawn one


def test_a_batch_summary_leaves_out_the_progress_lines(monkeypatch):
    import subprocess

    from kiri_inverse.cli import batch
    from kiri_inverse.cli.progress import PREFIX

    done = subprocess.CompletedProcess([], 0, "", f"{PREFIX}finding the precursor ... 5 s\nkiri-inverse: warning: w\n"
                                                 f"{PREFIX}predicting the shape ... 10 s\n")
    monkeypatch.setattr(subprocess, "run", lambda *args, **kwargs: done)
    assert batch._design_one(["x.stl"]) == (0, "warning: w")
