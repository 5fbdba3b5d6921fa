"""One real run: two rclpy processes started the netmrac way exchange a JointState.

Checks, end to end: auto-reserved domain, child_environment (the Fast DDS profile is loaded
without error, discovery works on localhost), Supervisor readiness and clean stop, no
/dev/shm files of the nodes remain after stop + cleanup_shm, and ROS logs land in
ROS_LOG_DIR rather than ~/.ros/log.
"""
from __future__ import annotations

import importlib.util
import io
import os
import sys
import textwrap
from pathlib import Path

import pytest

from netmrac.launch import (
    ChildSpec,
    Supervisor,
    child_environment,
    cleanup_shm,
    reserve_domain,
    snapshot_shm,
)

pytestmark = [pytest.mark.ros, pytest.mark.system,
              pytest.mark.skipif(importlib.util.find_spec("rclpy") is None,
                                reason="needs rclpy (the [ros] extra)")]

PROLOGUE = textwrap.dedent("""\
    import sys
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy._rclpy_pybind11 import RCLError
    from sensor_msgs.msg import JointState
    rclpy.init()
    node = rclpy.create_node(NAME)
    """)
EPILOGUE = textwrap.dedent("""\
    except (KeyboardInterrupt, ExternalShutdownException, RCLError):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    """)

SUBSCRIBER = "NAME = 'probe_sub'\n" + PROLOGUE + textwrap.dedent("""\
    got = []
    def on_msg(msg):
        print(f"GOT name={list(msg.name)} position={list(msg.position)}", flush=True)
        got.append(msg)
    node.create_subscription(JointState, 'netmrac_probe/joints', on_msg, 10)
    node.get_logger().info('subscriber up')
    print('READY', flush=True)
    try:
        while not got:
            rclpy.spin_once(node, timeout_sec=0.1)
    """) + EPILOGUE

PUBLISHER = "NAME = 'probe_pub'\n" + PROLOGUE + textwrap.dedent("""\
    pub = node.create_publisher(JointState, 'netmrac_probe/joints', 10)
    msg = JointState()
    msg.name = ['j1', 'j2']
    msg.position = [1.5, -0.25]
    node.create_timer(0.1, lambda: pub.publish(msg))
    node.get_logger().info('publisher up')
    print('READY', flush=True)
    try:
        rclpy.spin(node)
    """) + EPILOGUE


def shm_files_of(pid: int) -> set[str]:
    """Fast DDS files in /dev/shm that process ``pid`` has open or mapped."""
    paths: list[str] = []
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                paths.append(os.readlink(f"/proc/{pid}/fd/{fd}"))
            except OSError:
                pass
        with open(f"/proc/{pid}/maps") as fh:
            paths += [parts[5].strip() for ln in fh if len(parts := ln.split(None, 5)) == 6]
    except OSError:
        return set()
    names = {p[len("/dev/shm/"):] for p in paths if p.startswith("/dev/shm/")}
    return {n for n in names if "fastrtps" in n or "fastdds" in n}


def test_joint_state_crosses_between_two_node_processes(tmp_path: Path) -> None:
    ros_home_log = Path.home() / ".ros" / "log"
    shm_before = snapshot_shm()
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
        (tmp_path / "sub.py").write_text(SUBSCRIBER)
        (tmp_path / "pub.py").write_text(PUBLISHER)
        python = sys.executable
        out = io.StringIO()
        with Supervisor(tmp_path / "logs", out=out, pass_fds=[domain.fileno()]) as sup:
            sup.start_many([
                ChildSpec("sub", [python, str(tmp_path / "sub.py")], env, "READY", 20),
                ChildSpec("pub", [python, str(tmp_path / "pub.py")], env, "READY", 20),
            ])
            pids = {n: sup.pid(n) for n in ("sub", "pub")}
            shm_used = shm_files_of(pids["sub"]) | shm_files_of(pids["pub"])
            exited = sup.wait_for_exit(["sub"], timeout=30)  # discovery may take ~3 s
            assert exited == [("sub", 0)], sup.output("sub")[-10:]
            codes = sup.stop(grace=(10.0, 3.0))
            assert codes == {"sub": 0, "pub": 0}, out.getvalue()[-2000:]
            assert "GOT name=['j1', 'j2'] position=[1.5, -0.25]" in sup.output("sub")
            text = out.getvalue()
            assert "[sub] READY" in text and "[pub] READY" in text
            assert "XMLPARSER" not in text  # the profile was accepted
    cleanup_shm(shm_before)
    # UDP-only profile: the nodes used no shared memory, and nothing of theirs is left
    assert shm_used == set()
    assert shm_used & snapshot_shm() == set()
    # ROS log files carry the pid in their name: ours are under ROS_LOG_DIR, none in ~/.ros/log
    logs = [p.name for p in (tmp_path / "ros-log").iterdir()]
    for pid in pids.values():
        assert any(f"_{pid}_" in name for name in logs), logs
        if ros_home_log.is_dir():
            assert not [p for p in ros_home_log.iterdir() if f"_{pid}_" in p.name]
