"""Work in a forked child process: its messages, its end, and its parent's control of it."""

from __future__ import annotations

import time

import pytest

from kiri_inverse.core.forked import Forked, available

pytestmark = pytest.mark.skipif(not available(), reason="no second CPU to fork onto")


def _squares(pipe) -> None:  # noqa: ANN001
    while (number := pipe.recv()) is not None:
        pipe.send(number * number)


def test_a_child_answers_through_its_pipe_and_is_killed_when_closed():
    child = Forked(_squares)
    child.send(7)
    assert child.receive(timeout=10.0) == [49]
    assert child.alive  # waiting for the next number
    started = time.monotonic()
    child.close()
    assert not child.process.is_alive() and time.monotonic() - started < 5.0


def test_a_child_that_fails_ends_quietly_and_says_nothing(capfd):
    child = Forked(lambda pipe: pipe.send(1 / 0))  # noqa: ARG005
    child.process.join(10.0)
    assert not child.alive and child.receive() == []
    child.close()
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_a_child_is_a_copy_of_its_parent_at_the_fork():
    state = {"solved": [1, 2, 3]}
    child = Forked(lambda pipe: pipe.send(sum(state["solved"])))
    state["solved"].append(4)  # after the fork: the child's copy has not changed
    assert child.receive(timeout=10.0) == [6]
    child.close()
