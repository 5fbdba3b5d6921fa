"""Realtime mode, nodes started by hand, failures and Ctrl-C -- all on real processes."""
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from runtime_helpers import ROOT, write_case

from netmrac.analysis.bag_trajectory import read_run
from netmrac.bag.reader import read_topics
from netmrac.model.scenario import load_scenario
from netmrac.launch.domains import reserve_domain
from netmrac.launch.environment import child_environment
from netmrac.launch.params_files import write_params_files
from netmrac.launch.run import LaunchOptions, launch
from netmrac.sim.network import simulate
from netmrac.wire import run_topics

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]


def test_realtime_run_completes_and_records_ages(tmp_path):
    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=0.5, delta=0.01))
    result = launch(scenario, LaunchOptions(mode="realtime", out=tmp_path / "runs"))
    assert result.code == 0
    traj = read_run(result.bag).trajectory
    assert len(traj.t) >= 0.9 * (scenario.timing.rounds + 1)
    ages = traj.extra["age"]
    assert set(ages) == {1, 2, 3}
    assert set(ages[1]) == {"r", "leader", "2", "3"}
    flat = np.concatenate([a for per in ages.values() for a in per.values()])
    assert flat.min() >= -1e-3 and np.median(flat) < 0.2
    assert "missed" in traj.extra
    # the coupling is best effort in real time (netmrac.wire.qos.coupling_qos), the rest
    # reliable; the bag holds what the publishers offered
    metadata = yaml.safe_load((result.bag / "metadata.yaml").read_text())
    topics = {t["topic_metadata"]["name"]: t["topic_metadata"]["offered_qos_profiles"]
              for t in metadata["rosbag2_bagfile_information"]["topics_with_message_count"]}
    for name, reliability in (("/agent_1/y", "best_effort"), ("/agent_3/y", "best_effort"),
                              ("/agent_1/state", "reliable"), ("/leader/y", "reliable")):
        profiles = topics[name]
        profiles = yaml.safe_load(profiles) if isinstance(profiles, str) else profiles
        assert profiles and {p["reliability"] for p in profiles} == {reliability}, (name, profiles)


@pytest.mark.parametrize("group", [2, 4])
def test_a_grouped_realtime_run_ticks_once_per_process(tmp_path, group):
    """Realtime agents of one process are stepped as one set by one timer: the group's own
    outputs are those of the round (age of the round), remote ones the latest heard."""
    scenario = load_scenario(write_case(tmp_path, "star", 4, duration=0.5, delta=0.01,
                                        error="laplacian"))
    result = launch(scenario, LaunchOptions(mode="realtime", out=tmp_path / "runs",
                                            group=group))
    assert result.code == 0
    topics = read_topics(result.bag)
    assert {t: info.message_count for t, info in topics.items()} == \
        {t: scenario.timing.rounds + 1 for t in run_topics(4, True, clock=False)}
    traj = read_run(result.bag).trajectory
    ages, missed = traj.extra["age"], traj.extra["missed"]
    # ring 1-2-3-4-1: agent 1 hears 2 (its own process) and 4 (its own with --group 4 only)
    own, other = ages[1]["2"], ages[1]["4"]
    assert own.min() >= -1e-3
    if group == 4:
        np.testing.assert_array_equal(own, other)       # both are of the round
    else:
        # a round taken on time (within Delta of its start) hears the remote agent's round or
        # an older one; a late round may hear a newer one (the latest value is held)
        on_time = own < scenario.timing.delta
        assert on_time.any()
        assert np.all(other[on_time] >= own[on_time] - 1e-9)
    assert missed.shape == (scenario.timing.rounds + 1, 4)       # rounds x agents
    for i in range(2, group + 1):       # one timer: the members of a process miss together
        np.testing.assert_array_equal(missed[:, i - 1], missed[:, 0])
    stdout = (result.run_dir / "logs" / f"agents_1-{group}.log").read_text()
    assert all(f"agent_{i}: missed" in stdout for i in range(1, group + 1))


def test_a_realtime_priority_reaches_the_agents_ticks(tmp_path):
    """--rt-priority: each agent process runs its spin loop (the ticks) under SCHED_FIFO, and
    says so; the leader and the recorder keep normal scheduling."""
    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=0.3, delta=0.01))
    result = launch(scenario, LaunchOptions(mode="realtime", out=tmp_path / "runs", group=2,
                                            rt_priority=7))
    assert result.code == 0
    logs = result.run_dir / "logs"
    # may this machine's processes take SCHED_FIFO (root or CAP_SYS_NICE)? else one warning
    allowed = subprocess.run([sys.executable, "-c", "import os; os.sched_setscheduler(0, "
                              "os.SCHED_FIFO, os.sched_param(7))"]).returncode == 0
    said = "real-time priority 7 (SCHED_FIFO)" if allowed else \
        "no real-time priority '7' (Operation not permitted); the ticks run at normal priority"
    assert f"agent_1: {said}" in (logs / "agents_1-2.log").read_text()
    assert f"agent_3: {said}" in (logs / "agent_3.log").read_text()
    assert "real-time priority" not in (logs / "leader.log").read_text()


def test_nodes_started_by_hand_from_params_files(tmp_path):
    """What a user does without the launcher: write params files, start each node."""
    scenario = load_scenario(write_case(tmp_path, "path", 2, duration=0.05))
    bag = tmp_path / "bag"
    (tmp_path / "s.yaml").write_text(scenario.text)
    (tmp_path / "g.yaml").write_text(scenario.graph_text)
    recorder = {"bag.path": str(bag), "topics": run_topics(2, False),
                "timing.delta": scenario.timing.delta, "timing.rounds": scenario.timing.rounds,
                "mode": "sync", "run.scenario_file": str(tmp_path / "s.yaml"),
                "run.graph_file": str(tmp_path / "g.yaml"),
                "run.info_json": '{"delta": %r}' % scenario.timing.delta,
                "sync.window": 8, "sync.timeout": 20.0}
    files = write_params_files(scenario, tmp_path / "params", mode="sync", window=8,
                               timeout=20.0, recorder=recorder)
    assert yaml.safe_load(files["agents"].read_text())["agent_1"]["ros__parameters"][
        "agent_id"] == 1
    py = sys.executable
    commands = [[py, "-m", "netmrac.bag.recorder", "--ros-args", "--params-file",
                 str(files["recorder"])],
                [py, "-m", "netmrac.agent.node", "--agents", "1", "--ros-args", "--params-file",
                 str(files["agents"])],
                [py, "-m", "netmrac.agent.node", "--agents", "2", "--ros-args", "--params-file",
                 str(files["agents"])],
                [py, "-m", "netmrac.leader.node", "--ros-args", "--params-file",
                 str(files["leader"])]]
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "log")
        procs = [subprocess.Popen(c, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True) for c in commands]
        try:
            outs = [p.communicate(timeout=120)[0] for p in procs]
        finally:
            for p in procs:
                if p.poll() is None:
                    p.kill()
                    p.wait()
    assert [p.returncode for p in procs] == [0, 0, 0, 0], outs
    np.testing.assert_allclose(read_run(bag).trajectory.y, simulate(scenario).y, rtol=1e-9)


def test_launcher_exits_non_zero_naming_a_diverging_agent(tmp_path, capfd):
    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=3.0,
                                        gamma=3.0e4))
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs"))
    assert result.code == 1
    err = capfd.readouterr().err
    assert "diverged" in err and "agent_" in err and "t = " in err
    import re
    t_fail = float(re.search(r"t = ([0-9.e+-]+) s", err).group(1))
    run = read_run(result.bag)        # the bag is readable up to the failure
    assert run.trajectory.t[-1] >= t_fail - 2 * scenario.timing.delta


def test_ctrl_c_leaves_a_readable_bag(tmp_path):
    path = write_case(tmp_path, "star", 3, duration=60.0)
    proc = subprocess.Popen([sys.executable, str(ROOT / "scripts/launch.py"), str(path),
                             "--out", str(tmp_path / "runs")], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, cwd=ROOT)
    lines = []
    try:
        deadline = time.monotonic() + 120
        for line in proc.stdout:
            lines.append(line)
            if "progress: round" in line and not line.strip().endswith("(0 rounds/s)"):
                break
            assert time.monotonic() < deadline, "".join(lines)
        proc.send_signal(signal.SIGINT)
        rest, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, "".join(lines) + rest
    bags = [b for b in (tmp_path / "runs").glob("*/bag") if b.parent.name != "latest"]
    assert len(bags) == 1 and (bags[0] / "metadata.yaml").exists()
    assert len(read_run(bags[0]).trajectory.t) > 10
    assert "network" in rest        # the summary table was printed
