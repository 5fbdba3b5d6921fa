"""Guarded inputs (issue 12 item 4; docs/security.md): a sync run with a third-party
publisher on ``/agent_2/y`` never ends with exit 0 and changed numbers.

The choice: an untrusted input ends the run with one line naming the topic and the intruder
(exit 1 from the launcher). A foreign node on the topic is caught by the publisher check (the
ROS graph's node names) or by its first sample (frame_id); a forged node name by the second
publisher it adds under that name, and a malformed sample by the per-sample layout check --
and no node prints a traceback.
"""
from __future__ import annotations

import re
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from runtime_helpers import write_case

from netmrac.launch import child_environment
from netmrac.model.scenario import load_scenario

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]

INTRUDER = textwrap.dedent("""\
    import sys, time
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from sensor_msgs.msg import JointState
    name, kind, topic = sys.argv[1], sys.argv[2], sys.argv[3]
    rclpy.init()
    node = rclpy.create_node(name)
    pub = node.create_publisher(JointState, topic, 10)
    msg = JointState()
    msg.header.frame_id = name
    msg.name = ["y"]
    msg.position = [1000.0]
    try:
        end = time.monotonic() + 60
        while time.monotonic() < end and rclpy.ok():
            if kind == "garbage":
                pub.publish(b"\\x00\\x01\\x00\\x00 these bytes are not CDR")
            elif kind == "short":
                pub.publish(b"\\x00\\x01\\x00\\x00abc")
            else:
                pub.publish(msg)
            time.sleep(0.005)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    """)


def _run_with_intruder(tmp_path: Path, name: str, kind: str, topic: str = "/agent_2/y"):
    """A 3-agent path (agent_3 hears agent_2) long enough to be running when the intruder,
    started once the leader says time starts, is discovered. Returns (code, output, run dir)."""
    case = write_case(tmp_path, "path", 3, duration=600.0, delta=0.01)
    (tmp_path / "intruder.py").write_text(INTRUDER)
    launcher = subprocess.Popen([sys.executable, "-m", "netmrac", "launch", str(case), "--out",
                                 str(tmp_path / "runs"), "--timeout", "10"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(launcher.stdout), daemon=True)
    reader.start()
    intruder = None
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and launcher.poll() is None:
            text = "".join(lines)
            if intruder is None and "time starts" in text:
                found = re.search(r"^run (\S+) on ROS_DOMAIN_ID=(\d+)", text, re.M)
                env = child_environment(int(found.group(2)), log_dir=tmp_path / "ros-log")
                intruder = subprocess.Popen([sys.executable, str(tmp_path / "intruder.py"),
                                             name, kind, topic], env=env, stdout=subprocess.PIPE,
                                            stderr=subprocess.STDOUT, text=True)
            time.sleep(0.05)
        code = launcher.wait(timeout=120)
    finally:
        if launcher.poll() is None:
            launcher.kill()
            launcher.wait()
        if intruder is not None:
            intruder.send_signal(2)
            intruder.communicate(timeout=30)
    reader.join(timeout=10)
    text = "".join(lines)
    run_dir = Path(re.search(r"^run (\S+) on ROS_DOMAIN_ID", text, re.M).group(1))
    assert intruder is not None, text[-3000:]
    return code, text, run_dir


def _node_output(run_dir: Path) -> str:
    return "".join(p.read_text(errors="replace") for p in (run_dir / "logs").rglob("*")
                   if p.is_file())


def _numbers_unchanged(case_run: Path, tmp_path: Path) -> bool:
    from netmrac.analysis.bag_trajectory import read_run
    from netmrac.sim.network import simulate

    run = read_run(case_run / "bag")
    ref = simulate(load_scenario(next(tmp_path.glob("test-*.yaml"))))
    return np.allclose(run.trajectory.y, ref.y, rtol=1e-9, atol=1e-12)


def test_a_foreign_publisher_on_an_input_ends_the_run(tmp_path):
    code, text, run_dir = _run_with_intruder(tmp_path, "intruder", "joint_state")
    if code == 0:           # never: but if the run outran discovery, the numbers must stand
        assert _numbers_unchanged(run_dir, tmp_path), text[-3000:]
        pytest.fail("the run finished before the intruder was seen: " + text[-2000:])
    assert code == 1, text[-3000:]
    error = [ln for ln in text.splitlines() if ln.startswith("error: ") and " failed (exit" in ln]
    assert error and "agent_3" in error[-1] and "/agent_2/y" in error[-1], text[-3000:]
    assert "intruder" in error[-1], error[-1]
    assert "Traceback" not in text + _node_output(run_dir)


def test_a_second_publisher_forging_the_senders_name_ends_the_run(tmp_path):
    """A node that calls itself agent_2 and sends well-formed JointState samples: the name and
    the layout pass, but the topic then has two publishers named /agent_2."""
    code, text, run_dir = _run_with_intruder(tmp_path, "agent_2", "joint_state")
    if code == 0:
        assert _numbers_unchanged(run_dir, tmp_path), text[-3000:]
        pytest.fail("the run finished before the forger was seen: " + text[-2000:])
    assert code == 1, text[-3000:]
    error = [ln for ln in text.splitlines() if ln.startswith("error: ") and " failed (exit" in ln]
    assert error and "agent_3" in error[-1] and "/agent_2/y" in error[-1], text[-3000:]
    assert "2 publishers that call themselves /agent_2" in error[-1], error[-1]
    assert "Traceback" not in text + _node_output(run_dir)


def test_a_malformed_sample_under_a_forged_name_is_one_line_no_traceback(tmp_path):
    """Whichever check sees the forger first, its second publisher or its first sample (both
    unit-tested in tests/node/test_input_guard.py), the run ends in one line."""
    code, text, run_dir = _run_with_intruder(tmp_path, "agent_2", "garbage")
    assert code == 1, text[-3000:]
    error = [ln for ln in text.splitlines() if ln.startswith("error: ") and " failed (exit" in ln]
    assert error and ("/agent_2/y: rejected a sample" in error[-1] and
                      "not a CDR JointState" in error[-1] or
                      "/agent_2/y: published by 2 publishers that call themselves /agent_2"
                      in error[-1]), text[-3000:]
    assert "Traceback" not in text + _node_output(run_dir)


def test_a_leader_block_too_short_for_a_stamp_is_one_line_no_traceback(tmp_path):
    """A block is read by its stamp first (to pick the checks of its length): a sample too
    short to hold one is rejected like any malformed sample, not a struct.error."""
    code, text, run_dir = _run_with_intruder(tmp_path, "leader", "short", "/netmrac/leader_block")
    assert code == 1, text[-3000:]
    error = [ln for ln in text.splitlines() if ln.startswith("error: ") and " failed (exit" in ln]
    assert error and "/netmrac/leader_block" in error[-1], text[-3000:]   # agent or recorder
    # a subscriber refuses the block, or sees a second publisher named /leader first (the
    # recorder may be the first to end the run)
    refusals = [ln for ln in text.splitlines() if "/netmrac/leader_block: " in ln and (
        "rejected a sample: " in ln and "bytes, no header" in ln or "not a netmrac batch" in ln
        or "2 publishers that call themselves /leader" in ln)]
    assert refusals, text[-3000:]
    assert "Traceback" not in text + _node_output(run_dir)
