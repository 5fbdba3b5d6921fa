"""netmrac info: what ros2 bag info prints, plus the run; for netmrac and foreign bags. And bags
of netmrac 0.2 (gains named theta_0, theta_1, ...) still read."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rosbags_convert import convert

import netmrac as nm
from netmrac.analysis.info import bag_info, render_info
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.bag.end_record import write_end_record

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    root = tmp_path_factory.mktemp("info")
    scenario = nm.load_scenario("default", duration=0.3)
    traj = nm.simulate(scenario)
    return scenario, traj, write_bag_from_trajectory(traj, scenario, root / "bag")


def test_a_netmrac_bag_shows_its_topics_counts_span_and_run(run):
    scenario, traj, bag = run
    info = bag_info(bag)
    text = render_info(info)
    assert info.storage == "mcap" and info.files == ["bag_0.mcap"]
    assert info.messages == 13 * 61 and len(info.topics) == 13
    assert info.duration_ns == 300_000_000 + 12 * 1000        # synthetic: +1 us per topic
    lines = text.splitlines()
    assert lines[0] == "Files:             bag_0.mcap"
    assert "Topic information: Topic: /leader/r | Type: sensor_msgs/msg/JointState | " \
           "Count: 61 | Serialization Format: cdr" in text
    assert "Run:               scenario default, graph star-5, m = 5, sync mode" in text
    assert "60 rounds planned" in text and "no end record" in text


def test_the_end_record_says_complete_or_why_not(tmp_path):
    scenario = nm.load_scenario("paper_m1", duration=0.1)
    from netmrac.bag.writer import BagWriter
    from netmrac.bag.run_files import write_run_files
    for name, reason, last in (("done", "finished", 100), ("cut", "the launcher got SIGHUP", 40)):
        with BagWriter(tmp_path / name) as writer:
            write_run_files(writer, scenario.text_beside(), scenario.graph_text,
                            {"scenario": "paper-m1", "graph": "single-1", "m": 1,
                             "mode": "sync", "rounds": 100})
            channel = writer.add_topic("/leader/r", "sensor_msgs/msg/JointState")
            writer.write(channel, b"\x00\x01\x00\x00" + bytes(40), 0)
            write_end_record(writer, reason, last, 100)
        text = render_info(bag_info(tmp_path / name))
        if name == "done":
            assert "complete: rounds 0..100 of 100 recorded (finished)" in text
        else:
            assert "incomplete: ended at round 40 of 100: the launcher got SIGHUP" in text


@pytest.mark.system
def test_a_foreign_bag_through_rosbags(run, tmp_path):
    _, _, bag = run
    sqlite = convert(bag, tmp_path / "sqlite")
    info = bag_info(sqlite)
    assert info.storage == "sqlite3" and info.files[0].endswith(".db3")
    assert info.messages == 13 * 61 and info.run is None
    assert "not a netmrac run" in render_info(info)
    assert bag_info(bag).start_ns == info.start_ns


@pytest.mark.system
def test_the_command_prints_text_and_json(run):
    _, _, bag = run
    out = subprocess.run([sys.executable, "-m", "netmrac", "info", str(bag), "--json"],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["messages"] == 13 * 61 and data["run"]["m"] == 5
    bad = subprocess.run([sys.executable, "-m", "netmrac", "info", "/nonexistent"],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1


def test_bags_with_the_old_gain_names_read_the_same(run, tmp_path, monkeypatch):
    """netmrac 0.2 named the gains theta_0.. (and xi_0..): the reader takes both."""
    import netmrac.agent.core as core

    scenario = nm.load_scenario("default", duration=0.1).with_(tuner={"kind": "ht2"})
    traj = nm.simulate(scenario)
    new = write_bag_from_trajectory(traj, scenario, tmp_path / "new")
    monkeypatch.setattr(core, "sample_names", lambda p, xi: ["y", "e", "u", "g"] + [
        f"theta_{k}" for k in range(p)] + ([f"xi_{k}" for k in range(p)] if xi else []))
    old = write_bag_from_trajectory(traj, scenario, tmp_path / "old")
    cols = nm.load_run(old)
    from netmrac.bag.reader import read_joint_state_columns

    assert read_joint_state_columns(old, ["/agent_1/state"])["/agent_1/state"].names[4] == \
        "theta_0"
    assert read_joint_state_columns(new, ["/agent_1/state"])["/agent_1/state"].names[4] == \
        "theta_r"
    again = nm.load_run(new)
    np.testing.assert_array_equal(cols.theta, traj.theta)
    np.testing.assert_array_equal(again.extra["xi"], cols.extra["xi"])
