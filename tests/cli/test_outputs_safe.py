"""Nothing lost: outputs that would overwrite an input or each other, devices, long names,
a run that fails or is stopped partway, concurrent runs, signals and standard streams."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from kiri_inverse.cli import main
from kiri_inverse.io.dxf import read_dxf

from ..conftest import ROOT, load_script

VASE = ROOT / "targets" / "vase.stl"
#: The command as a user runs it: the installed script.
COMMAND = [str(Path(sys.executable).with_name("kiri-inverse"))]


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _refused(argv: list[str], capsys) -> str:  # noqa: ANN001
    assert main(argv) == 5, argv
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("kiri-inverse: error: "), err
    return err


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("in.stl").write_bytes(VASE.read_bytes())
    Path("w.json").write_text((ROOT / "examples" / "wave.json").read_text())
    return tmp_path


@pytest.mark.parametrize("argv, says", [
    (["in.stl", "-o", "in.stl"], "--output: in.stl is the input"),
    (["in.stl", "--report", "in.stl"], "--report: in.stl is the input"),
    (["in.stl", "-o", "same.json", "--report", "same.json"], "--report: same.json is also the output of --output"),
    (["in.stl", "--predicted", "x.stl", "-o", "x.stl"], "x.stl is also the output of --output"),
    (["in.stl", "-o", "./sub/../x.dxf", "--svg", "x.dxf"], "x.dxf is also the output of --output"),
    (["forward", "w.json", "--dxf", "w.json"], "--dxf: w.json is the input"),
    (["forward", "circle:60", "--strain", "0.3", "-o", "a.stl", "--report", "a.stl"], "a.stl is also the output"),
    (["sweep", "-o", "s.png", "--plot", "s.png"], "--plot: s.png is also the output of --output"),
])
def test_an_output_that_is_an_input_or_another_output_is_refused_before_any_work(argv, says, folder, capsys):
    (folder / "sub").mkdir()
    before = {p.name: _digest(p) for p in folder.iterdir() if p.is_file()}
    assert says in _refused(argv, capsys)
    assert {p.name: _digest(p) for p in folder.iterdir() if p.is_file()} == before


def test_links_to_the_input_are_the_input(folder, capsys):
    os.link("in.stl", "hard.dxf")
    os.symlink("in.stl", "soft.dxf")
    for name in ("hard.dxf", "soft.dxf"):
        assert "is the input" in _refused(["in.stl", "-o", name], capsys)
    assert _digest(folder / "in.stl") == _digest(VASE)


def test_devices_and_fifos_are_not_replaced(folder, capsys):
    os.mkfifo("pipe.dxf")
    for name in ("pipe.dxf", os.devnull):
        assert "is not a regular file" in _refused(["in.stl", "-o", name], capsys)
    assert Path("pipe.dxf").is_fifo() and Path(os.devnull).is_char_device()


def test_a_name_too_long_for_its_temporary_file_is_refused_at_once(folder, capsys):
    start = time.perf_counter()
    assert "at most 240 here" in _refused(["in.stl", "-o", "a" * 241 + ".dxf"], capsys)
    assert time.perf_counter() - start < 1.0  # before the design, not after it


def _first_set(capsys) -> dict[str, str]:  # noqa: ANN001
    assert main(["in.stl", "-o", "x.dxf", "--report", "x.json", "--svg", "x.svg", "-q"]) == 0
    capsys.readouterr()
    return {name: _digest(Path(name)) for name in ("x.dxf", "x.json", "x.svg")}


@pytest.mark.parametrize("stop, code", [(None, 5), (KeyboardInterrupt, 130)])
def test_a_run_that_fails_or_is_stopped_while_writing_leaves_the_earlier_set_whole(stop, code, folder, capsys,
                                                                                   monkeypatch):
    """The DXF and the SVG are written, then writing the report fails (or Ctrl-C comes):
    none of the new set replaces the old one."""
    from kiri_inverse.errors import OutputError
    from kiri_inverse.inverse.design import Design

    earlier = _first_set(capsys)

    def broken(self, path):  # noqa: ANN001, ARG001
        if stop is None:
            raise OutputError(f"{path}: cannot write there (File too large)")
        raise stop

    monkeypatch.setattr(Design, "write_report", broken)
    assert main(["in.stl", "-o", "x.dxf", "--report", "x.json", "--svg", "x.svg", "--ribbon-width", "3"]) == code
    assert capsys.readouterr().err.count("\n") == 1
    assert {name: _digest(Path(name)) for name in earlier} == earlier
    assert not list(folder.glob(".*.part"))


def _defaults() -> None:
    """In the child: the signals at their defaults, whatever the test runner inherited
    (under nohup, SIGHUP is ignored, and the command keeps it so)."""
    for number in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(number, signal.SIG_DFL)


def _run(argv: list[str], cwd: Path) -> subprocess.Popen:
    return subprocess.Popen([*COMMAND, *argv], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_defaults)  # noqa: PLW1509 - no threads are started before exec


@pytest.mark.slow
def test_concurrent_runs_on_the_same_paths_leave_one_runs_whole_set(folder):
    for _ in range(2):
        runs = [_run(["in.stl", "-o", "x.dxf", "--report", "x.json", "--ribbon-width", str(w), "-q"], folder)
                for w in (1.5, 2.0, 2.5, 3.0)]
        assert [(run.communicate(timeout=120), run.returncode)[1] for run in runs] == [0, 0, 0, 0]
        report = json.loads((folder / "x.json").read_text())
        assert len(read_dxf(folder / "x.dxf").cuts) == report["n_cuts"]  # one run's DXF and its report
        assert not list(folder.glob(".*.part"))


@pytest.mark.slow
def test_no_clobber_lets_one_of_concurrent_runs_write_a_new_path(folder):
    runs = [_run(["in.stl", "-o", "new.dxf", "--report", "new.json", "--no-clobber", "-q",
                  "--ribbon-width", str(w)], folder) for w in (1.5, 2.0, 2.5, 3.0)]
    finished = [(run.communicate(timeout=120)[1], run.returncode) for run in runs]
    assert sorted(code for _, code in finished) == [0, 5, 5, 5]
    errors = [err for err, code in finished if code]
    assert all(e.count("\n") == 1 and "exists already (--no-clobber)" in e for e in errors)
    assert len(read_dxf(folder / "new.dxf").cuts) == json.loads((folder / "new.json").read_text())["n_cuts"]


def now_whole(folder: Path) -> bool:
    """The DXF and the report are of one run."""
    return len(read_dxf(folder / "x.dxf").cuts) == json.loads((folder / "x.json").read_text())["n_cuts"]


@pytest.mark.slow
@pytest.mark.parametrize("number, code, says", [(signal.SIGTERM, 143, "terminated"), (signal.SIGHUP, 129, "hung up"),
                                                (signal.SIGINT, 130, "interrupted")])
def test_a_signal_at_any_moment_leaves_no_temporary_file_and_the_earlier_set_or_a_new_whole_one(number, code, says,
                                                                                              folder, capsys):
    """Ten runs, each stopped at another moment of its ~2 s (the last ones while writing,
    or after it): each leaves the earlier set, or a whole new one."""
    outputs = ["-o", "x.dxf", "--report", "x.json", "--predicted", "x.ply", "--preview", "x.png"]
    assert main(["in.stl", *outputs, "-q"]) == 0
    earlier = {name: _digest(folder / name) for name in ("x.dxf", "x.json", "x.ply", "x.png")}
    stopped = 0
    for i in range(10):  # each run another ribbon width: another set
        delay = 0.6 + 0.2 * i  # after Python's start-up and the imports (a signal there ends it as any program)
        run = _run(["in.stl", *outputs, "--ribbon-width", f"{2.0 + 0.1 * i:.1f}", "-q"], folder)
        time.sleep(delay)
        run.send_signal(number)
        _, err = run.communicate(timeout=120)
        returned = run.returncode
        now = {name: _digest(folder / name) for name in earlier}
        # Past the end of the command's work, the signal ends the interpreter as it ends any program.
        assert returned in (0, code) or (returned == -number and err == "" and now_whole(folder)), \
            (delay, returned, err)
        assert not list(folder.glob(".*.part")), delay
        if returned == code:
            stopped += 1
            assert err.count("\n") == 1 and says in err and "no output was left half-written" in err
        if now != earlier:  # a new set: the whole of it
            assert now_whole(folder)
            assert all(now[name] != earlier[name] for name in ("x.dxf", "x.json", "x.ply"))
            earlier = now
    assert stopped >= 3


@pytest.mark.slow
def test_standard_streams_behave_as_in_other_unix_tools(folder):
    """A reader that goes away: exit 141 and nothing said; a full disk on stdout: exit 5
    and one line; a closed stderr: the run goes on."""
    piped = subprocess.run(f"{COMMAND[0]} in.stl -o a.dxf | true", shell=True, cwd=folder,
                           capture_output=True, text=True, executable="/bin/bash")
    assert piped.stderr == ""
    status = subprocess.run(f"{COMMAND[0]} in.stl -o a.dxf | true; echo ${{PIPESTATUS[0]}}",
                            shell=True, cwd=folder, capture_output=True, text=True, executable="/bin/bash")
    assert status.stdout.strip() == "141"
    with open("/dev/full", "w") as stdout:
        full = subprocess.run([*COMMAND, "in.stl", "-o", "b.dxf"], cwd=folder, stdout=stdout, stderr=subprocess.PIPE,
                              text=True)
    assert full.returncode == 5 and full.stderr == "kiri-inverse: error: cannot write to standard output (No space " \
                                                    "left on device)\n"
    closed = subprocess.run(f"{COMMAND[0]} in.stl -o c.dxf 2>&-", shell=True, cwd=folder,
                            capture_output=True, text=True)
    assert closed.returncode == 0 and (folder / "c.dxf").stat().st_size > 0


def test_the_command_leaves_its_callers_signal_handlers_as_they_were(folder, capsys):
    before = {number: signal.getsignal(number) for number in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT)}
    assert main(["in.stl", "-o", "x.dxf", "-q"]) == 0
    assert {number: signal.getsignal(number) for number in before} == before


KINDS = ("fresh", "input", "hard link", "soft link", "fifo", "long", "same as the first")


@pytest.mark.slow
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kinds=st.lists(st.sampled_from(KINDS), min_size=3, max_size=3))
@example(kinds=["fresh", "fresh", "fresh"])
def test_no_combination_of_output_paths_loses_an_input_byte(kinds, tmp_path_factory):
    """The DXF, the report and the SVG each at a fresh name, the input itself, a link to
    it, a FIFO, a name too long or the DXF's path: the input is never changed, and a run
    that succeeds leaves three distinct regular files."""
    folder = tmp_path_factory.mktemp("paths")
    target = folder / "in.stl"
    target.write_bytes(VASE.read_bytes())
    paths = []
    for kind, suffix in zip(kinds, (".dxf", ".json", ".svg"), strict=True):
        path = folder / f"out{suffix}"
        if kind == "input":
            path = target
        elif kind == "hard link":
            os.link(target, path)
        elif kind == "soft link":
            os.symlink(target, path)
        elif kind == "fifo":
            os.mkfifo(path)
        elif kind == "long":
            path = folder / ("n" * 250 + suffix)
        elif kind == "same as the first" and paths:
            path = paths[0]
        paths.append(path)
    argv = [str(target), "-o", str(paths[0]), "--report", str(paths[1]), "--svg", str(paths[2]), "--no-check", "-q"]
    code = main(argv)
    assert _digest(target) == _digest(VASE)
    assert code in (0, 2, 5)  # 2: the first's suffix given to --svg
    if code == 0:
        assert len({p.resolve() for p in paths}) == 3 and all(p.is_file() and not p.is_symlink() for p in paths)
    assert not list(folder.glob(".*.part"))


@pytest.mark.slow
def test_ctrl_c_on_a_large_target_never_crashes(tmp_path, monkeypatch):
    """Ten Ctrl-Cs, spread over a 10^6-face target's run (its load, geodesic and check):
    each ends with exit 130 and one line (or the run had finished), never a crash. Past
    the end of the command's work (on an idle machine the run is done before the last
    Ctrl-Cs) the signal ends the interpreter as it ends any program, its files written."""
    target, _ = load_script("benchmarks/run.py", monkeypatch).make_target(1e6, tmp_path)
    for i in range(10):
        run = _run([str(target), "-o", "x.dxf", "--report", "x.json"], tmp_path)
        time.sleep(1.0 + 0.3 * i)
        run.send_signal(signal.SIGINT)
        _, err = run.communicate(timeout=300)
        finished = (run.returncode == -signal.SIGINT and "Traceback" not in err and (tmp_path / "x.dxf").exists()
                    and (tmp_path / "x.json").exists())
        assert run.returncode in (0, 130) or finished, (i, run.returncode, err)
        assert run.returncode != 130 or err == "kiri-inverse: interrupted; no output was left half-written\n"
        assert not list(tmp_path.glob(".*.part"))


@pytest.mark.slow
def test_an_ignored_hangup_stays_ignored(folder):
    """Under ``nohup`` (SIGHUP ignored) a hang-up does not stop the run."""
    run = subprocess.Popen([*COMMAND, "in.stl", "-o", "x.dxf", "-q"], cwd=folder, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True,
                           preexec_fn=lambda: signal.signal(signal.SIGHUP, signal.SIG_IGN))  # noqa: PLW1509
    time.sleep(0.8)
    run.send_signal(signal.SIGHUP)
    out, err = run.communicate(timeout=120)
    assert (run.returncode, out, err) == (0, "", "")
    assert (folder / "x.dxf").stat().st_size > 0


_STOPPED_PROGRAM = """
import atexit, os, signal, sys
from kiri_inverse import cli
from kiri_inverse.cli import design

atexit.register(lambda: print("finalized"))
build = design.build_parser

def stopping_parser():
    parser = build()
    parse = parser.parse_args

    def parse_args(argv):
        args = parse(argv)
        args.run = {run}
        return args

    parser.parse_args = parse_args
    return parser

design.build_parser = stopping_parser
sys.argv = ["kiri-inverse", "in.stl", "-q"]
cli.program()
"""


@pytest.mark.parametrize("name, code", [("SIGHUP", 129), ("SIGTERM", 143), ("SIGINT", 130), (None, 0)])
def test_a_stopped_program_ends_without_the_interpreters_finalization(name, code, folder):
    """Once a signal has stopped it, the program exits at once with 128 + the signal's
    number, its line written, and no interpreter finalization (which tears down what the
    signal left half done, an import or a thread, and could abort the process); a run that
    ends by itself finalizes as usual."""
    run = f"lambda _args: os.kill(os.getpid(), signal.{name})" if name else "lambda _args: 0"
    script = _STOPPED_PROGRAM.replace("{run}", run)
    run = subprocess.run([sys.executable, "-c", script], cwd=folder, capture_output=True, text=True, timeout=120,
                         preexec_fn=_defaults)  # noqa: PLW1509
    assert run.returncode == code, run.stderr
    assert ("finalized" in run.stdout) == (name is None)
    assert run.stderr.count("no output was left half-written") == (name is not None)


def _children(pid: int) -> list[int]:
    """The processes whose parent is ``pid`` (from /proc)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:  # ended meanwhile
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the processes from /proc")
@pytest.mark.parametrize("number, code, says, group", [(signal.SIGTERM, 143, "terminated", False),
                                                       (signal.SIGINT, 130, "interrupted", True)])
def test_a_signal_during_the_tuned_search_stops_its_child_process_too(number, code, says, group, folder):
    """The tuned design's second search runs in a child process. SIGTERM to the command
    alone, or Ctrl-C to its whole process group, stops the command as anywhere else (one
    line, no traceback, no file) and leaves no child behind."""
    from kiri_inverse.core.forked import available

    if not available():
        pytest.skip("no second CPU to fork onto")
    run = subprocess.Popen([*COMMAND, "in.stl", "--method", "tuned", "-o", "t.dxf"], cwd=folder, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, preexec_fn=_defaults,  # noqa: PLW1509
                           start_new_session=group)
    children, deadline = [], time.monotonic() + 120
    while not children and run.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
        children = _children(run.pid)
    assert children, "the search made no child process"
    time.sleep(0.5)  # into the searches
    if group:
        os.killpg(run.pid, number)
    else:
        run.send_signal(number)
    _, err = run.communicate(timeout=60)
    assert run.returncode == code and err.count("\n") == 1 and says in err and "Traceback" not in err, err
    for _ in range(40):
        left = [pid for pid in children if Path(f"/proc/{pid}").exists()]
        if not left:
            break
        time.sleep(0.05)
    assert not left
    assert not (folder / "t.dxf").exists() and not list(folder.glob(".*.part"))
