"""The scripts that make the docs' figures: what they do besides the models."""

from __future__ import annotations

from .conftest import ROOT, load_script


def _fe_reference(monkeypatch):
    """scripts/fe_reference.py as a module (it imports scripts/compare_methods.py)."""
    monkeypatch.syspath_prepend(str(ROOT / "scripts"))
    return load_script("scripts/fe_reference.py", monkeypatch)


def test_the_fe_reference_keeps_each_row_and_does_not_run_it_again(monkeypatch, tmp_path) -> None:
    """With a folder to keep them in, a row's result is written there when it is done and
    read back instead of run the next time (a run stopped part way resumes); each case
    its own file, and no partial file left."""
    script = _fe_reference(monkeypatch)
    calls = []
    monkeypatch.setattr(script, "mesh_row", lambda case: calls.append(case) or [f"row of {case[0]}", case[1]])
    first, other = ("mesh", ("vase", 2.0, 8)), ("mesh", ("vase", 1.0, 16))
    assert script.run(first, tmp_path) == ["row of vase", 2.0]
    assert script.run(first, tmp_path) == ["row of vase", 2.0]
    assert script.run(other, tmp_path) == ["row of vase", 1.0]
    assert calls == [first[1], other[1]]
    assert sorted(path.name for path in tmp_path.iterdir()) == ["mesh-vase-1.0-16.pickle", "mesh-vase-2.0-8.pickle"]
    assert script.run(first) == ["row of vase", 2.0] and len(calls) == 3  # nothing kept: run each time


def _words(path: str) -> str:
    """The text of the file at ``path`` (from the repository's root), its lines joined: its
    words one space apart, as a sentence reads across the source's line breaks."""
    return " ".join((ROOT / path).read_text().split())


def _rows(text: str, first: str) -> list[list[str]]:
    """The Markdown table rows of ``text`` whose first cell is ``first``, as cells."""
    return [[cell.strip() for cell in line.strip("|").split("|")] for line in text.splitlines()
            if line.startswith(f"| {first} |")]


def test_the_fe_load_steps_default_runs_are_the_fe_references_default_mesh_runs(monkeypatch) -> None:
    """A sanity check, not a validation: outputs/fe-steps.md's runs at the default load
    steps are the fe reference's runs at its default mesh (outputs/fe-reference.md): the
    same force, largest rise and target -> shape RMS, and no distance from themselves. It
    fails when the fe model's steps, mesh or stepping change and only one script is run."""
    from kiri_inverse.forward import fe_sheet

    reference = (ROOT / "outputs" / "fe-reference.md").read_text()
    steps = (ROOT / "outputs" / "fe-steps.md").read_text()
    for name in _fe_reference(monkeypatch).MESHED:
        meshed = [row for row in _rows(reference, name) if row[1:3] == [f"{fe_sheet.ELEMENT:g}", f"{fe_sheet.SEGMENTS}"]]
        default = [row for row in _rows(steps, name) if row[1] == f"{fe_sheet.STEPS}"]
        assert len(meshed) == len(default) == 1
        assert default[0][2:5] == meshed[0][4:7]  # force, largest rise, RMS
        assert default[0][6] == "0.00 / 0.00"
    assert len(_rows(steps, "vase")) == len(_rows(steps, "droplet")) == 3


def test_the_readmes_word_on_the_fe_droplets_load_steps_is_what_their_table_says():
    """The README says how far the fe droplet's shape in the default load steps (settled
    at eps_re) is from the stable shape it comes to in half as many: so does
    outputs/fe-steps.md, where every shape the runs reach is a stable equilibrium and the
    runs in the default steps snap at the strain asked (where they were settled)."""
    from kiri_inverse.forward import fe_sheet

    steps = (ROOT / "outputs" / "fe-steps.md").read_text()
    reached = [row for name in ("vase", "droplet") for row in _rows(steps, name) if not row[2].startswith("no shape")]
    assert len(reached) == 4 and all(row[7].endswith(", stable") for row in reached)
    (half,) = [row for row in _rows(steps, "droplet") if row[1] == f"{fe_sheet.STEPS // 2}"]
    apart = float(half[6].split(" / ")[0])
    readme = _words("README.md")
    assert f"settled at eps_re, is {apart:.2f} % of its length from the stable shape it comes to in half" in readme


def test_the_fe_tuned_tables_eq4_and_mechanics_tuned_designs_are_the_fe_references(monkeypatch) -> None:
    """A sanity check, not a validation: outputs/fe-tuned.md checks the droplet's and the
    vase's Eq. 4 designs and their designs tuned under the mechanics model under the fe
    model, as outputs/fe-reference.md does: the same distances (target -> shape RMS,
    shape -> target RMS, the largest of both ways). It fails when the fe model changes
    and only one of the two scripts is run again."""
    reference = (ROOT / "outputs" / "fe-reference.md").read_text()
    tuned = (ROOT / "outputs" / "fe-tuned.md").read_text()
    monkeypatch.syspath_prepend(str(ROOT / "scripts"))  # fe_tuned imports compare_methods
    for name in load_script("scripts/fe_tuned.py", monkeypatch).TARGETS:
        (row,) = _rows(tuned, name)
        for method, cell in (("eq4", row[1]), ("tuned", row[2])):
            (checked,) = [line for line in _rows(reference, name) if line[1] == method]
            assert cell == checked[5].split(")")[0] + ")"


def test_the_forward_docs_word_on_the_fe_tuned_designs_is_what_their_table_says() -> None:
    """docs/FORWARD.md's figures of the designs checked under the fe model (Eq. 4 and
    tuned under the mechanics model, nearer; the search under the fe model, its
    evaluations and where it ended) are outputs/fe-tuned.md's."""
    tuned = (ROOT / "outputs" / "fe-tuned.md").read_text()
    docs = _words("docs/FORWARD.md")
    rows = {}
    for name in ("droplet", "vase"):
        (rows[name],) = _rows(tuned, name)
    rms = {name: [cell.split()[0] for cell in row[1:]] for name, row in rows.items()}
    evaluations = {name: row[3].split("); ")[1].split()[0] for name, row in rows.items()}
    limit = tuned.split("past ")[1].split(" s:")[0]
    assert all(float(eq4) > float(mechanics) for eq4, mechanics, _ in rms.values())  # as the docs say: nearer
    assert (f"the droplet {rms['droplet'][1]} against {rms['droplet'][0]} %, the vase {rms['vase'][1]} against "
            f"{rms['vase'][0]} %); within a search limit of {limit} s the search under the fe model made "
            f"{evaluations['droplet']} evaluations on the droplet and {evaluations['vase']} on the vase and ended no "
            f"nearer by the check's measure (the droplet {rms['droplet'][2]} %, the vase {rms['vase'][2]} %") in docs
    assert all(float(fe) >= float(mechanics) for _, mechanics, fe in rms.values())  # "no nearer"


def test_the_docs_speed_figures_are_the_last_benchmarks() -> None:
    """docs/BENCHMARK.md's figures of the floor at 10^6 faces and docs/DEVELOPMENT.md's
    speed-ups of Newton's method over SLSQP on cold solves, and both's of the tuned
    searches alongside against one after the other, are outputs/benchmark.md's;
    docs/REFERENCE.md's time of the fe check and of the tuned command and docs/BENCHMARK.md's
    speed-ups over the earlier version are outputs/benchmark.md's and
    outputs/benchmark-before.md's."""
    import re

    bench = (ROOT / "outputs" / "benchmark.md").read_text()
    speed = _words("docs/BENCHMARK.md")
    development = _words("docs/DEVELOPMENT.md")
    fixed, floor, times = re.search(r"the files\) (\S+) s, .*: (\S+) s\. End to end is (\S+) times that", bench).groups()
    goal = re.search(r"20 times as fast as the heat build would be (\S+) s end to end", bench).group(1)
    assert (f"({goal} s, against fixed costs of {fixed} s and a floor of {floor} s in the last run, where the "
            f"command took {times} times the floor)") in speed
    solves = [row for row in _rows(bench, "circle:60") + _rows(bench, "biconcave:40x48.33:21.04") if len(row) == 12]
    circle = [int(row[11].split("x")[0]) for row in solves if row[0] == "circle:60"]  # cold, over SLSQP
    (biconcave,) = [row for row in solves if row[0] != "circle:60"]
    assert f"{min(circle)} to {max(circle)} times faster cold on the circle" in development
    assert f"and {biconcave[11].split('x')[0]} times on the biconcave sheet" in development
    vase, droplet = (next(row for row in _rows(bench, name) if len(row) == 7) for name in ("vase", "droplet"))
    assert (f"vase's search {vase[1]} s against {vase[4]} s one after the other, {vase[5][:-1]} times as fast, the "
            f"droplet's {droplet[1]} s against {droplet[4]} s, {droplet[5][:-1]} times;") in speed
    assert (f"The search alongside is {vase[5][:-1]} times as fast as one after the other on the vase and "
            f"{droplet[5][:-1]} times on the droplet") in development
    checks = {name: next(row for row in _rows(bench, name) if len(row) == 9) for name in ("vase", "droplet", "spheroid")}
    reference = _words("docs/REFERENCE.md")
    vase_check, vase_static = checks["vase"][4], float(checks["vase"][5].split()[0])
    assert f"the shipped vase's Eq. 4 design {vase_check} min, its static path alone {vase_static:.0f} s" in reference
    assert (f"the droplet's {checks['droplet'][4]} min and the spheroid's {checks['spheroid'][4]} min") in reference
    before = (ROOT / "outputs" / "benchmark-before.md").read_text()
    solved = [_rows(before, "circle:60")[0], _rows(before, "biconcave:40x48.33:21.04")[0]]
    tuned = [_rows(before, "vase")[0], _rows(before, "droplet")[0]]
    assert (f"the solves {solved[0][7][:-1]} and {solved[1][7][:-1]} times as fast as before on one thread "
            f"({solved[0][6][:-1]} and {solved[1][6][:-1]} times on the default threads), the tuned command "
            f"{tuned[0][3][:-1]} and {tuned[1][3][:-1]} times ({tuned[0][1].split()[0]} and "
            f"{tuned[1][1].split()[0]} s;") in speed
    assert (f"(the whole command {tuned[0][1].split()[0]} and {tuned[1][1].split()[0]} s on the shipped vase and "
            "droplet, its two searches on two CPUs;") in reference
    bare, goal = ([row[column] for row in tuned] for column in (4, 5))
    reach = ", ".join(f"on the {name} " + (f"a search of {float(g) - float(b):.1f} s" if float(g) > float(b) else
                                         "less than the command takes without its search")
                      for name, b, g in zip(("vase", "droplet"), bare, goal, strict=True))
    assert (f"Without its search the command took {bare[0]} and {bare[1]} s, where 20 times as fast as before would "
            f"be {goal[0]} and {goal[1]} s: {reach}") in speed
    egg, wide = _rows(before, "egg dome")[0], _rows(before, "wide dome")[0]
    assert (f"an egg-shaped dome of {egg[1]} faces ({egg[2]} ribbons) and a wide dome of {wide[2]} ribbons, the "
            f"tuned command took {egg[3]} and {wide[3]} s.") in speed


def test_the_development_notes_word_on_the_fe_mesh_is_what_the_reference_says() -> None:
    """docs/DEVELOPMENT.md's figures of how the droplet's fe shape moves at half the
    element sizes (force, largest rise) are outputs/fe-reference.md's mesh rows'."""
    reference = (ROOT / "outputs" / "fe-reference.md").read_text()
    development = _words("docs/DEVELOPMENT.md")
    coarse, fine = (row for row in _rows(reference, "droplet") if len(row) == 10)
    force, rise = (100 * abs(float(fine[i]) / float(coarse[i]) - 1) for i in (4, 5))
    assert f"moves by {force:.1f} % in force ({coarse[4]} -> {fine[4]} N), {rise:.1f} % in the largest rise" in development
    assert f"(4) Its figures move by about {force:.0f} % at half the element sizes (the droplet's force; its rise " \
           f"{rise:.1f} %)" in development
    assert f"not converged in the mesh to better than about {force:.0f} %" in development


def test_the_fe_droplets_two_shapes_are_mirror_images_as_the_docs_say() -> None:
    """outputs/fe-mirror.md's runs are outputs/fe-steps.md's droplet runs in the default and
    half the load steps (the same force, largest rise and distance apart: a sanity check),
    and the README's and docs/DEVELOPMENT.md's figures of how far one is from the other's
    mirror image are its."""
    from kiri_inverse.forward import fe_sheet

    mirror = (ROOT / "outputs" / "fe-mirror.md").read_text()
    steps = {row[1]: row for row in _rows((ROOT / "outputs" / "fe-steps.md").read_text(), "droplet")}
    rows = {row[1]: row for row in _rows(mirror, "droplet")}
    default, half = rows[f"{fe_sheet.STEPS}"], rows[f"{fe_sheet.STEPS // 2}"]
    for row in (default, half):
        assert row[2:4] == steps[row[1]][2:4]  # force, largest rise
    assert half[4] == steps[half[1]][6].split(" / ")[0] and default[4] == "0.00"
    assert float(half[5]) < 0.1 * float(half[4])  # mirrored, one tenth as far: one shape and its mirror image
    readme = _words("README.md")
    development = _words("docs/DEVELOPMENT.md")
    assert f"mirrored across the stretch axis, that shape is {half[5]} % from it" in readme
    assert (f"the shape in {half[1]} steps is {half[5]} % of the length from the default run's, the ribbons' rises within "
            f"{half[6]} mm") in development
    assert f"the default shape is {default[5]} % from its own mirror image" in development
    assert f"(its mirror image, to {half[5]} %)" in development


def test_the_benchmarks_fe_table_has_a_row_a_target_and_says_where_a_run_stopped(monkeypatch) -> None:
    """A sanity check of benchmarks/run.py's fe table, not of the fe model (stood in for, so
    that it takes no minutes): one row for each target asked, with its design's eps_re and
    ribbons; a run that stops short is timed and says the strain it reached; a check's
    settlings are its snaps at eps_re."""
    import types

    import numpy as np
    import pytest

    pytest.importorskip("openseespy")
    import kiri_inverse
    from kiri_inverse.errors import InfeasibleError
    from kiri_inverse.forward import models

    script = load_script("benchmarks/run.py", monkeypatch)
    made = types.SimpleNamespace(pattern=types.SimpleNamespace(stations=np.arange(5.0)), eps_re=0.2, material=None)
    monkeypatch.setattr(kiri_inverse, "design", lambda target, check: made)

    def predict(pattern, eps, material, model, stability=True):  # noqa: ANN001, ANN202
        if model == "fe" and not stability:
            raise InfeasibleError("stopped", reached=0.125)
        return types.SimpleNamespace(snaps=np.array([0.1, eps]) if model == "fe" else np.zeros(0))

    monkeypatch.setattr(models, "predict", predict)
    table = "\n".join(script.fe_lines(2, ["vase", "droplet"]))
    rows = _rows(table, "vase") + _rows(table, "droplet")
    assert [row[0] for row in rows] == ["vase", "droplet"]
    for row in rows:
        assert row[1:3] == ["0.200", "5"] and row[5].endswith("(stops at 0.1250)") and row[8] == "1, 1"
        assert "stops" not in row[3]
