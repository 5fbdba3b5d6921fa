"""A run survives its launcher: SIGHUP, a SIGKILLed launcher, a double Ctrl-C, a hung node.

Each leaves a finalised bag whose end record (``netmrac-end.json``) says the run ended early,
why, and at which round, and no process behind (also checked by the hygiene fixture).
"""
from __future__ import annotations

import os
import re
import signal
import time
import warnings

import pytest
from fault_helpers import Launcher, children, node_pid, write_case

from netmrac.bag.end_record import read_end_record

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _wait_gone(pids, timeout: float) -> list[int]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        left = [p for p in pids if _alive(p)]
        if not left:
            return []
        time.sleep(0.1)
    return [p for p in pids if _alive(p)]


def _only_bag(tmp_path):
    bags = [b for b in (tmp_path / "runs").glob("*/bag") if b.parent.name != "latest"]
    assert len(bags) == 1, bags
    return bags[0]


def _ended_early(bag, reason: str):
    assert (bag / "metadata.yaml").exists(), "the bag was not finalised"
    record = read_end_record(bag)
    assert record is not None, "the bag has no end record"
    assert record.early and not record.complete, record
    assert reason in record.reason, record
    assert 0 <= record.round < record.planned_rounds == 12000, record
    from netmrac.analysis.bag_trajectory import IncompleteRunWarning, load_run
    with warnings.catch_warnings(record=True) as caught:     # analyze warns, naming why
        warnings.simplefilter("always")
        load_run(bag)
    said = [str(w.message) for w in caught if issubclass(w.category, IncompleteRunWarning)]
    assert any("incomplete" in s and reason in s for s in said), said
    return record


def _running_run(tmp_path):
    path = write_case(tmp_path, "star", 3, duration=60.0)
    run = Launcher(path, "--out", str(tmp_path / "runs"), "--timeout", "20")
    run.wait_for(r"progress: round [1-9]\d*/")          # time is running
    return run


def test_sighup_to_the_launcher_stops_the_run_and_finalises_the_bag(tmp_path):
    with _running_run(tmp_path) as run:
        nodes = list(children(run.proc.pid))
        run.proc.send_signal(signal.SIGHUP)
        code = run.wait(timeout=60)
    assert code == 130, run.text
    assert not _wait_gone(nodes, 10)
    _ended_early(_only_bag(tmp_path), "the launcher got SIGHUP")


def test_sigkilled_launcher_takes_its_nodes_with_it(tmp_path):
    with _running_run(tmp_path) as run:
        nodes = list(children(run.proc.pid))
        assert len(nodes) == 5, nodes
        os.kill(run.proc.pid, signal.SIGKILL)
        run.wait(timeout=30)
        left = _wait_gone(nodes, 60)     # a hang guard: they go within a second or two
    assert not left, f"node processes outlived the launcher: {left}"
    _ended_early(_only_bag(tmp_path), "launcher died")


def test_double_ctrl_c_still_finalises_the_bag(tmp_path):
    with _running_run(tmp_path) as run:
        nodes = list(children(run.proc.pid))
        recorder = node_pid(run.proc.pid, "netmrac.bag.recorder")
        run.proc.send_signal(signal.SIGINT)
        time.sleep(0.05)
        run.proc.send_signal(signal.SIGINT)             # "kill now": the nodes, not the recorder
        code = run.wait(timeout=60)
    assert code == 130, run.text
    assert not _wait_gone(nodes, 10)
    assert recorder in nodes
    assert re.search(r"\[recorder\] recorder: \d+ messages in .*ended early", run.text), run.text
    _ended_early(_only_bag(tmp_path), "the launcher got SIGINT")


def test_hung_agent_is_named_as_the_node_that_stopped_first(tmp_path):
    path = write_case(tmp_path, "star", 3, duration=60.0)
    with Launcher(path, "--out", str(tmp_path / "runs"), "--timeout", "3") as run:
        run.wait_for(r"progress: round [1-9]\d*/")
        hung = node_pid(run.proc.pid, "--agents 3 ")
        os.kill(hung, signal.SIGSTOP)                   # agent_3 hangs (does not die)
        code = run.wait(timeout=90)
    assert code == 1, run.text
    line = [ln for ln in run.text.splitlines() if "stopped first" in ln]
    assert line and line[0].startswith("error: agent_3 stopped first"), run.text
    assert "/agent_3/state" in run.text                 # the recorder's error says what is missing
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _ended_early(_only_bag(tmp_path), "failed: recorder: round")
