"""The stops (SIGINT, SIGTERM, SIGHUP) raised where the work can be left, and nowhere else."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from kiri_inverse.core import stops

#: Many stops, each at another moment of two threads' imports; prints one word a trial.
IMPORTS_STOPPED = r"""
import importlib, os, random, signal, sys, threading
from kiri_inverse.core import stops
signal.signal(signal.SIGINT, signal.default_int_handler)  # whatever the test runner inherited
signal.signal(signal.SIGALRM, signal.SIG_DFL)
if sys.argv[2] == "unguarded":  # the handler without its import guard: what the test must catch
    stops._importing = lambda frame: False
sys.path.insert(0, sys.argv[1])
names = iter(range(10**9))

def imports(prefix, until):
    while not until.is_set():
        name = f"{prefix}{next(names) % 300}"
        importlib.import_module(name)
        del sys.modules[name]

def watch(started):  # a trial stuck for 10 s (they take 0.1 s): the main thread itself waits for a lock
    while True:
        begun = started[-1]
        threading.Event().wait(10)
        if started[-1] is begun and begun is not None:
            print("stuck", flush=True)
            os._exit(3)

started = [None]
threading.Thread(target=watch, args=(started,), daemon=True).start()
for trial in range(int(sys.argv[3])):
    started.append(object())
    until = threading.Event()
    helper = threading.Thread(target=imports, args=("b", until), daemon=True)
    timer = threading.Timer(random.uniform(0.001, 0.02), os.kill, (os.getpid(), signal.SIGINT))
    try:
        with stops.as_exceptions():
            helper.start()
            timer.start()
            imports("a", threading.Event())
    except KeyboardInterrupt:
        pass
    until.set()
    helper.join(10)
    print("hung" if helper.is_alive() else "stopped", flush=True)
    if helper.is_alive():
        os._exit(3)
"""


def _stopped_imports(tmp_path, mode: str, trials: int) -> list[str]:
    for prefix in "ab":
        for i in range(300):
            (tmp_path / f"{prefix}{i}.py").write_text("x = [i * i for i in range(200)]\n")
    run = subprocess.run([sys.executable, "-B", "-c", IMPORTS_STOPPED, str(tmp_path), mode, str(trials)],
                         capture_output=True, text=True, timeout=120)
    return run.stdout.split()


@pytest.mark.slow
def test_a_stop_inside_an_import_never_leaves_the_import_locks_taken(tmp_path):
    """Two threads import, a stop comes at a random moment, 300 times: each trial stops
    and the other thread's imports go on. Without the guard (raising wherever the stop
    comes, in importlib's own code too) some trial leaves a lock taken: the other thread,
    or the main thread, then waits forever (about 4 trials in 100, measured here)."""
    said = _stopped_imports(tmp_path, "guarded", 300)
    assert said == ["stopped"] * 300


@pytest.mark.slow
def test_the_imports_test_catches_a_handler_without_the_guard(tmp_path):
    said = _stopped_imports(tmp_path, "unguarded", 300)
    assert said[-1] in ("hung", "stuck"), said[-3:]


@pytest.fixture
def at_default():
    """The stops at their defaults in this process, whatever the test runner inherited (a
    background job's SIGINT is ignored), and as they were afterwards."""
    defaults = {signal.SIGINT: signal.default_int_handler, signal.SIGTERM: signal.SIG_DFL,
                signal.SIGALRM: signal.SIG_DFL}
    previous = {number: signal.signal(number, handler) for number, handler in defaults.items()}
    yield
    for number, handler in previous.items():
        signal.signal(number, handler)


def test_a_stop_while_held_is_raised_as_the_block_ends_though_another_thread_takes_it(at_default):
    """The main thread blocks the stops while held; another thread (as a BLAS worker does)
    does not, so the kernel gives it the signal and Python runs the handler in the main
    thread anyway: the handler must wait for the block's end."""
    awake = threading.Event()
    other = threading.Thread(target=awake.wait, daemon=True)
    other.start()
    done = []
    with pytest.raises(KeyboardInterrupt), stops.as_exceptions():
        with stops.held():
            os.kill(os.getpid(), signal.SIGINT)
            for step in range(50):  # time and bytecodes for the handler to run
                time.sleep(0.001)
                done.append(step)
        done.append("after")
    awake.set()
    assert done == list(range(50))  # the whole block, and nothing after it
    assert stops.RECEIVED == [signal.SIGINT]


def test_a_stop_raises_at_once_outside_held_blocks_and_imports(at_default):
    with pytest.raises(stops.Signalled) as raised, stops.as_exceptions():
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(1000):
            time.sleep(0.001)
    assert raised.value.number == signal.SIGTERM
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # given back
    assert signal.getsignal(signal.SIGALRM) is signal.SIG_DFL


def test_a_stop_that_waits_for_another_threads_held_block_is_raised_in_the_main_thread(at_default):
    """Held in a worker thread, the block's end must not raise the stop there (that thread
    would die of it and the main thread go on): the main thread raises it."""
    inside, release, said = threading.Event(), threading.Event(), []

    def worker() -> None:
        try:
            with stops.held():
                inside.set()
                release.wait(5)
        except BaseException as error:  # noqa: BLE001 - what the test looks for
            said.append(type(error).__name__)

    with pytest.raises(KeyboardInterrupt), stops.as_exceptions():
        thread = threading.Thread(target=worker)
        thread.start()
        inside.wait(5)
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(20):  # the stop waits while the worker holds
            time.sleep(0.001)
        release.set()
        thread.join(5)
        for _ in range(1000):
            time.sleep(0.001)
    assert said == []


def test_an_inner_as_exceptions_leaves_the_outer_one_in_charge(at_default):
    with pytest.raises(KeyboardInterrupt), stops.as_exceptions():
        with pytest.raises(stops.Signalled):  # noted before the inner one: it must stay noted
            os.kill(os.getpid(), signal.SIGTERM)
            for _ in range(1000):
                time.sleep(0.001)
        with stops.as_exceptions():
            pass
        assert stops.RECEIVED == [signal.SIGTERM]
        assert signal.getsignal(signal.SIGALRM) is not signal.SIG_DFL  # the outer one's retries
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(1000):
            time.sleep(0.001)
