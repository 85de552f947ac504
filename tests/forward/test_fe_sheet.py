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
from kiri_inverse.io.report import path_line, stability_line

from ..conftest import ROOT, load_script


def _circle(eps: float, **options) -> fe_sheet.Simulation:
    """The paper's 60 mm circle (1.5 mm ribbons, PET) pulled to ``eps`` by the fe model."""
    from kiri_inverse.defaults import BOUNDARY_WIDTH, RIBBON_WIDTH
    from kiri_inverse.fabrication import material
    from kiri_inverse.fabrication.pattern import make_pattern
    from kiri_inverse.fabrication.ribbons import Ribbons
    from kiri_inverse.fabrication.sheet import default_tabs
    from kiri_inverse.forward.primitives import precursor_outline

    pattern = make_pattern(precursor_outline("circle:60"), RIBBON_WIDTH, BOUNDARY_WIDTH)
    ribbons = Ribbons(material.material(), RIBBON_WIDTH, BOUNDARY_WIDTH)
    clamps = default_tabs(pattern.boundary, BOUNDARY_WIDTH)
    return fe_sheet.simulate(pattern.boundary, pattern.stations, eps, ribbons, clamps, **options)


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
def test_the_stability_check_finds_ribbons_squeezed_flat_past_their_euler_loads_unstable() -> None:
    """The circle at 0.05 seeded as always buckles and is a stable equilibrium; seeded by
    1e-9 of their lengths its ribbons stay squeezed flat (rises of a third of a
    millimetre, 50 times the force), each past its Euler load: no stable equilibrium. What
    it catches: eigenvalues of the least magnitude taken for the lowest (the engine's
    ARPACK solver gives +9.8e-4 for the squeezed sheet, whose lowest is -1.52). The
    squeezed sheet is only checked here, not settled."""
    buckled = _circle(0.05).predicted
    squeezed = _circle(0.05, imperfection=1e-9, settlings=0).predicted
    assert buckled.rises.max() > 5.0 and squeezed.rises.max() < 1.0
    assert squeezed.force > 20 * buckled.force
    assert buckled.stability > 0.0 > squeezed.stability
    assert stability_line(buckled).startswith("stability   a stable equilibrium")
    assert stability_line(squeezed).endswith("** UNSTABLE **")


@pytest.mark.slow
def test_a_shape_that_is_no_stable_equilibrium_is_settled_to_one_that_is() -> None:
    """The circle at 0.05 seeded by 1e-9 reaches the strain squeezed flat (12.3 N, its
    lowest eigenvalue -1.52); pushed off and brought to rest with the grip held, its
    ribbons buckle, its force falls to that of a buckled sheet, and the shape it ends at is
    stable: a snap at 0.05, the path's last point the settled one. What it catches: no
    settling (the squeezed shape returned), a push that never acts or that is still
    acting at rest (a shape pushed aside, a force that is not the clamps')."""
    buckled = _circle(0.05).predicted
    settled = _circle(0.05, imperfection=1e-9).predicted
    assert settled.stable and list(settled.snaps) == pytest.approx([0.05], rel=1e-9)
    assert np.abs(settled.rises).min() > 1.0 and np.abs(settled.rises).max() > 5.0
    assert buckled.force < settled.force < 2 * buckled.force
    assert settled.path.strains[-2:] == pytest.approx([0.05, 0.05], rel=1e-9)
    assert settled.path.forces[-2] > 10.0 and settled.path.forces[-1] == settled.force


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
    """Newton held to one iteration cannot follow the path, and no transient bridge
    settles: the run says so, with the strain it reached, exits 4 and writes nothing."""
    monkeypatch.setattr(fe_sheet, "SHEET_ITERATIONS", 1)
    monkeypatch.setattr(fe_sheet, "HALVINGS", 0)
    monkeypatch.setattr(fe_sheet._SheetModel, "bridge", lambda model, travel: False)
    with pytest.raises(InfeasibleError, match=r"did not converge past strain \S+ \(asked 0\.1; carried past 0 stops"
                       ) as refused:
        forward_design("circle:60", 0.1, model="fe")
    assert float(str(refused.value).split("past strain ")[1].split()[0]) < 1e-3
    assert f"past strain {refused.value.reached:.4g} " in str(refused.value)  # the strain it carries, as it says
    out = tmp_path / "circle.ply"
    assert main(["forward", "circle:60", "--strain", "0.1", "--model", "fe", "-o", str(out)]) == 4
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "did not converge past strain" in err
    assert list(tmp_path.iterdir()) == []


def test_a_step_tries_each_algorithm_in_turn_until_one_converges() -> None:
    """A sanity check of the engine's step (the static path's and the bridge's time
    steps), on a stand-in for the engine: the algorithms in the order given, nothing more
    once one converges, and a step that all fail is a failed step (then halved)."""
    from kiri_inverse.forward.fe import ALGORITHMS

    class Engine:
        def __init__(self, converging: set[str]) -> None:
            self.converging, self.tried, self.now = converging, [], ""

        def algorithm(self, name: str, *options: str) -> None:
            self.now = name

        def analyze(self, steps: int, dt: float) -> int:
            self.tried.append(self.now)
            return 0 if self.now in self.converging else -3

    names = [algorithm[0] for algorithm in ALGORITHMS]
    model = object.__new__(fe_sheet._SheetModel)
    for converging, tried, converged in [(set(names), names[:1], True), ({names[-1]}, names, True),
                                         (set(), names, False)]:
        model.ops = Engine(converging)
        assert model._solve(lambda: model.ops.analyze(1, 0.1), ALGORITHMS) is converged
        assert model.ops.tried == tried
    model.ops = Engine(set())
    assert not model._solve(lambda: model.ops.analyze(1, 0.1), fe_sheet.BRIDGE_ALGORITHMS)
    assert model.ops.tried == [algorithm[0] for algorithm in fe_sheet.BRIDGE_ALGORITHMS]


def _bridged_once_at(strain: float, monkeypatch) -> list:  # -> the bridges' ends (strain, force)
    """Make the static path stop once where the grip passes ``strain`` (every step from
    there fails until a transient bridge has run), as at a stop of a real run."""
    pull, bridge = fe_sheet._SheetModel.pull, fe_sheet._SheetModel.bridge
    ends = []

    def stopping_pull(model, increment):  # noqa: ANN001
        if not ends and model.ops.nodeDisp(model.grip, 1) >= strain * 60.0:  # the circle's span (mm)
            return False
        return pull(model, increment)

    def recorded_bridge(model, travel):  # noqa: ANN001
        settled = bridge(model, travel)
        ends.append((model.ops.nodeDisp(model.grip, 1) / 60.0, model.force()))  # (strain, N)
        return settled

    monkeypatch.setattr(fe_sheet._SheetModel, "pull", stopping_pull)
    monkeypatch.setattr(fe_sheet._SheetModel, "bridge", recorded_bridge)
    return ends


@pytest.mark.slow
def test_a_transient_bridge_ends_at_rest_on_the_static_path(monkeypatch) -> None:
    """Where the static path could have gone on, a bridge carries the sheet to the static
    path's own equilibrium: its end's force (the clamps' reaction) is the static path's at
    that strain within 0.1 %, and the run then ends where the static run ends (force and
    shape). A bridge that read the grip's own reaction (the grip has no element: 0) or one
    that stopped while the sheet still moved (inertia and damping in the reaction) would
    be off; so would one that moved the grip by other than the travel asked."""
    static = _circle(0.02, bridges=0)
    ends = _bridged_once_at(0.01, monkeypatch)
    bridged = _circle(0.02)
    snaps = bridged.predicted.snaps
    assert len(ends) == 1 and snaps.size == 1
    strain, force = ends[0]
    nominal = 0.02 / fe_sheet.STEPS
    assert strain - snaps[0] == pytest.approx(fe_sheet.BRIDGE_TRAVEL * nominal, rel=1e-6)
    assert force == pytest.approx(np.interp(strain, static.predicted.path.strains, static.predicted.path.forces), rel=1e-3)
    assert bridged.predicted.force == pytest.approx(static.predicted.force, rel=1e-5)
    assert np.max(np.abs(bridged.predicted.ribbons - static.predicted.ribbons)) < 1e-4 * static.predicted.rises.max()
    # The shape and its summary say where the sheet was carried on.
    assert not len(static.predicted.snaps)
    assert path_line(bridged.predicted).startswith(f"path        the sheet snaps at strain {snaps[0]:.4f}: ")
    assert path_line(static.predicted) == "path        followed statically to strain 0.0200"


@pytest.mark.slow
def test_a_bridge_that_ends_the_run_gives_the_clamps_force(monkeypatch) -> None:
    """A stop one step short of the strain asked, and a bridge that travels a whole step:
    it carries the sheet to the end, and the shape's force is the clamps' reaction there,
    the static run's within 0.1 % (a sanity check of the run's last step: the new load
    pattern's factor, set to that reaction, reads the same here)."""
    static = _circle(0.02, bridges=0)
    monkeypatch.setattr(fe_sheet, "BRIDGE_TRAVEL", 1.0)
    ends = _bridged_once_at(0.02 - 0.02 / fe_sheet.STEPS, monkeypatch)
    bridged = _circle(0.02)
    assert len(ends) == 1 and ends[0][0] == pytest.approx(0.02, rel=1e-9)
    assert bridged.predicted.path.strains[-1] == pytest.approx(0.02, rel=1e-9)
    assert bridged.predicted.force == pytest.approx(static.predicted.force, rel=1e-3)


@pytest.mark.slow
def test_a_forward_design_on_its_static_path_alone_stops_at_the_first_stop(monkeypatch) -> None:
    """``forward_design(..., bridges=0)`` reaches the simulation: at a stop of the static
    path the run gives up there, with no transient tried (where the default bridges it
    and goes on to the strain asked)."""
    ends = _bridged_once_at(0.01, monkeypatch)
    with pytest.raises(InfeasibleError, match=r"did not converge past strain 0\.01\d* \(asked 0\.02\)$"):
        forward_design("circle:60", 0.02, model="fe", bridges=0)
    assert ends == []
    assert forward_design("circle:60", 0.02, model="fe").predicted.snaps.size == 1


@pytest.mark.slow
def test_a_transient_bridge_carries_the_circle_past_the_static_paths_stop() -> None:
    """The paper's circle on the way to 0.30: its static path stops at 0.226; one bridge
    carries it on (a damped transient of some minutes, docs/DEVELOPMENT.md), and the static path
    goes on past 0.25 before it stops again (near 0.30, where a second bridge takes it to
    the end). A bridge that left the sheet where it stopped (its own travel, a quarter
    step, ends at 0.228) would stop there again."""
    with pytest.raises(InfeasibleError, match="carried past 1 stops by a damped transient") as stopped:
        _circle(0.30, bridges=1)
    assert float(str(stopped.value).split("past strain ")[1].split()[0]) > 0.25


@pytest.mark.slow
def test_the_square_reaches_the_papers_strain_with_every_ribbon_buckled_at_once() -> None:
    """The paper's square 60 mm at 0.65 (its cylinder): the path reaches it with no stop to
    bridge, every ribbon buckled from the first quarter of the strain on (the 37 ribbons
    are of one length: they buckle together), and no part of the sheet goes below its
    clamps. With grip tabs joined to the sheet across their 30 mm width (the
    boundary ribbon held over 30 mm at each end: free to turn straight only to 0.45) the
    path locked near 0.42, the grip's force past 7 N."""
    run = forward_design("rectangle:60x60", 0.65, model="fe").predicted
    assert not len(run.snaps)
    assert run.path.strains[-1] == pytest.approx(0.65)
    assert run.path.flat_at(0.65 / 4) == 0 and run.buckled.all()
    assert run.vertices[:, 2].min() > -1e-6 and run.force < 1.0


@pytest.mark.slow
def test_the_squares_ribbons_end_as_pinned_elastica_and_the_ends_table_is_shipped(monkeypatch) -> None:
    """The paper's square on the fe model's static path at 0.30: every ribbon buckled, and
    each ends as the pinned elastica of its own k, against the closed forms: its end force
    within 20 % of ``4 EI K^2 / L^2`` (a clamped strip's is 4 times it), its end moment
    under a sixth of a clamped strip's ``EI 8 k K / L`` and its end element's angle to the
    chord within 5 % of the pinned elastica's at the same nodes (a clamped strip's: 0.38
    of it). A ring that cannot twist (its torsion and out-of-plane bending 10^3 times
    stiffer) clamps the roots, and the readout then nears the clamped strip's closed
    forms: force 3.98 times the pinned elastica's, moment 1.03 times the clamped strip's,
    angle 0.45 times the pinned elastica's (the medians; each caught). And
    outputs/fe-ribbon-ends.md holds every sheet's rows as the script makes them now."""
    script = load_script("scripts/fe_ribbon_ends.py", monkeypatch)
    square, *others = (script.measure(*sheet) for sheet in script.SHEETS)
    assert square["buckled"] == square["ribbons"] == 37
    assert abs(np.median(square["force"]) - 1.0) < 0.2
    assert np.median(square["moment"]) < 1.0 / 6.0
    assert abs(np.median(square["angle"]) - 1.0) < 0.05
    shipped = (ROOT / "outputs" / "fe-ribbon-ends.md").read_text().splitlines()
    for measured in (square, *others):
        for row in script.rows(measured):
            assert row in shipped


@pytest.mark.slow
def test_the_fe_sheet_held_in_the_plane_buckles_as_the_mechanics_model_without_its_cap(monkeypatch) -> None:
    """Two independent models in the limit they share: with its boundary ribbon held in
    the sheet's plane (it cannot buckle sideways) the fe sheet has its ribbons' median k
    within 6 % of the mechanics model's without its lateral-torsional cap, on the square
    at 0.12 (measured 0.202 against 0.209) and on the circle at 0.20 (0.459 against
    0.437); 6 %, as the fe ribbons run from the boundary ribbon's inner edge and the
    mechanics model's across the outline (57 against 60 mm on the square). The mechanics
    model with its cap (the square: 0.030) and the fe sheet as cut (0.139) are far from
    it: a ``planar`` that held nothing, or a ``cap`` that did not lift the cap, fails.
    And outputs/fe-ribbon-ends.md holds the cap table's rows as the script makes them now."""
    script = load_script("scripts/fe_ribbon_ends.py", monkeypatch)
    shipped = (ROOT / "outputs" / "fe-ribbon-ends.md").read_text().splitlines()
    for case in script.CAP_CASES:
        shapes = script.cap_shapes(*case)
        for row in script.cap_rows(*case[:3], shapes):
            assert row in shipped
        k = {label: np.median(shape.moduli) for label, shape in shapes.items()}
        if case[3]:
            planar, uncapped = k["fe, boundary ribbon held in the plane"], k["mechanics, no cap"]
            assert abs(planar / uncapped - 1.0) < 0.06
        if case[:2] == (script.SHEETS[0][0], 0.12):
            assert k["mechanics, cap x 1"] < 0.5 * uncapped and k["fe, as cut"] < 0.8 * planar
