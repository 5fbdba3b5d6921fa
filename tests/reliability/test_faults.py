"""Runtime faults on real processes (m = 3): a node killed mid-run, the recorder killed, a
diverging run, a node that hangs at start-up. Each ends non-zero, names the culprit, stops the
rest and leaves a readable bag of everything recorded up to the fault."""
from __future__ import annotations

import os
import re
import signal
import time
import warnings

import numpy as np
import pytest
from fault_helpers import Launcher, node_pid, write_case

from netmrac.analysis.bag_trajectory import read_run
from netmrac.model.defaults import DIVERGENCE_BOUND
from netmrac.model.scenario import load_scenario
from netmrac.launch.run import LaunchOptions, launch
from netmrac.sim.network import simulate

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]

HANG_GUARD_S = 60.0   # a wait far above any honest run (the launcher polls exit codes at 10 Hz)


def _noticed_first(text: str, name: str) -> None:
    """The launcher's own report of the dead node is the first error of the run: it saw the
    exit code, no node's watchdog (the recorder's --timeout 20) had to speak first."""
    errors = [ln for ln in text.splitlines() if "error:" in ln]
    assert errors and re.match(rf"error: {name} failed \(exit code -9\)", errors[0]), text


def _load(bag):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")     # IncompleteRunWarning / TruncatedBagWarning
        return read_run(bag)


def _kill_mid_run(tmp_path, needle: str, name: str):
    path = write_case(tmp_path, "star", 3, duration=60.0)
    scenario = load_scenario(path)
    with Launcher(path, "--out", str(tmp_path / "runs"), "--timeout", "20") as run:
        run.wait_for(r"progress: round [1-9]\d*/")          # time is running
        victim = node_pid(run.proc.pid, needle)
        os.kill(victim, signal.SIGKILL)
        run.wait_for(rf"error: {name} failed \(exit code -9\): killed by SIGKILL",
                     timeout=HANG_GUARD_S)
        code = run.wait(timeout=90)
    _noticed_first(run.text, name)
    assert code == 1, run.text
    k = int(re.search(rf"error: {name} stopped after round (\d+)", run.text).group(1))
    assert 0 < k < scenario.timing.rounds, run.text
    bags = [b for b in (tmp_path / "runs").glob("*/bag") if b.parent.name != "latest"]
    assert len(bags) == 1 and (bags[0] / "metadata.yaml").exists(), run.text
    return scenario, k, _load(bags[0]), run.text


def _contiguous_topics(bag, scenario) -> dict[str, int]:
    """Every topic of the bag holds rounds 0..K_topic without a gap; returns K_topic."""
    from netmrac.bag.reader import read_joint_state_columns
    from netmrac.wire import LEADER_R, LEADER_Y, agent_state, agent_y

    topics = [LEADER_R, LEADER_Y] + [f(i) for i in range(1, scenario.m + 1)
                                     for f in (agent_y, agent_state)]
    cols = read_joint_state_columns(bag, topics=topics)
    last = {}
    delta_ns = int(round(scenario.timing.delta * 1e9))
    for topic in topics:
        rounds = np.sort(np.asarray(cols[topic].stamp_ns) // delta_ns)
        np.testing.assert_array_equal(rounds, np.arange(len(rounds)), err_msg=topic)
        last[topic] = int(rounds[-1])
    return last


def _same_as_simulation(scenario, traj, k_last):
    ref = simulate(scenario.replace(timing=type(scenario.timing)(
        scenario.timing.dt, scenario.timing.delta, (k_last + 1) * scenario.timing.delta)))
    n = len(traj.t)
    np.testing.assert_array_equal(np.round(traj.t / scenario.timing.delta), np.arange(n))
    np.testing.assert_allclose(traj.y, ref.y[:n], rtol=1e-9, atol=1e-12)


def test_agent_killed_mid_run(tmp_path):
    scenario, k, run, out = _kill_mid_run(tmp_path, "--agents 2 ", "agent_2")
    traj = run.trajectory
    # every round up to the fault is in the bag (the others may be one round further)
    assert traj.t[-1] >= (k - 1) * scenario.timing.delta, (k, traj.t[-1])
    _same_as_simulation(scenario, traj, k)
    assert _contiguous_topics(run.trajectory.meta["bag"], scenario)["/agent_2/state"] == k
    assert "bag:" in out           # the summary of what was recorded is printed


def test_a_realtime_run_on_shared_memory_leaves_dev_shm_clean_after_a_kill(tmp_path):
    """A realtime run on this host uses Fast DDS's shared memory (transport auto); a SIGKILLed
    agent cannot remove its segments, the launcher does: nothing new is left in /dev/shm."""
    from pathlib import Path

    shm = Path("/dev/shm")
    before = {p.name for p in shm.iterdir()}
    path = write_case(tmp_path, "star", 3, duration=60.0)
    with Launcher(path, "--mode", "realtime", "--out", str(tmp_path / "runs")) as run:
        run.wait_for(r"\(realtime, 3 agents in 3 processes, shared memory \+ UDP\)")
        run.wait_for(r"READY leader")
        time.sleep(1.0)
        during = {p.name for p in shm.iterdir()} - before
        assert any(name.startswith("fastrtps_") for name in during), sorted(during)
        os.kill(node_pid(run.proc.pid, "--agents 2 "), signal.SIGKILL)
        run.wait_for(r"error: agent_2 failed \(exit code -9\): killed by SIGKILL",
                     timeout=HANG_GUARD_S)
        assert run.wait(timeout=90) == 1, run.text
    left = {p.name for p in shm.iterdir()} - before
    assert not {name for name in left if name in during}, sorted(left & during)


def test_leader_killed_mid_run(tmp_path):
    scenario, k, run, out = _kill_mid_run(tmp_path, "netmrac.leader.node", "leader")
    traj = run.trajectory
    last = _contiguous_topics(run.trajectory.meta["bag"], scenario)
    assert last["/leader/r"] == k
    # the agents are stopped at once: their states lag the leader by at most the window (64)
    assert traj.t[-1] >= (k - 65) * scenario.timing.delta, (k, traj.t[-1])
    _same_as_simulation(scenario, traj, k)


def test_recorder_killed_stops_the_run(tmp_path):
    path = write_case(tmp_path, "star", 3, duration=60.0)
    with Launcher(path, "--out", str(tmp_path / "runs"), "--timeout", "20") as run:
        run.wait_for(r"progress: round [1-9]\d*/")
        import os
        os.kill(node_pid(run.proc.pid, "netmrac.bag.recorder"), signal.SIGKILL)
        run.wait_for(r"error: recorder failed \(exit code -9\)", timeout=HANG_GUARD_S)
        code = run.wait(timeout=90)
    _noticed_first(run.text, "recorder")
    assert code == 1, run.text      # never a run that looks fine without its recording
    # the agents and the leader were stopped by the launcher, not run to the end
    assert "leader: 12000 rounds in" not in run.text
    # the bag was never closed (no metadata.yaml); what reached the file (whole MCAP chunks)
    # is readable with a warning, or -- killed before the first chunk -- it says it is empty
    bags = [b for b in (tmp_path / "runs").glob("*/bag") if b.parent.name != "latest"]
    assert len(bags) == 1 and not (bags[0] / "metadata.yaml").exists()
    from netmrac.bag import TruncatedBagWarning
    from netmrac.base.errors import ConfigError
    # the reason depends on where the kill cut the file: not closed, or a record cut off.
    # (pytest.warns would fail on the ConfigError branch: it checks for a warning even when
    # the block raises)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            traj = read_run(bags[0]).trajectory
        except ConfigError as exc:
            assert "empty bag" in str(exc), exc
            return
    truncated = [w for w in caught if issubclass(w.category, TruncatedBagWarning)]
    assert truncated and re.search("not closed|record is cut off", str(truncated[0].message)), \
        [str(w.message) for w in caught]
    assert len(traj.t) > 0 and np.isfinite(traj.y).all()


def _files_bytes(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_recorder_restarted_by_hand_keeps_every_byte_of_the_killed_one(tmp_path):
    """Issue 24, class 1: kill -9 of the recorder mid-run, then the recorder started again by
    hand from the run's params file (README: any node can be). The killed recorder's bag is
    its run's only record: the new recorder moves it aside whole, says so in one line and
    records anew; not one byte of the old bag changes."""
    import os
    import subprocess
    import sys

    from netmrac.launch.domains import reserve_domain
    from netmrac.launch.environment import child_environment
    from launcher_output import OutputLines

    path = write_case(tmp_path, "star", 3, duration=60.0)
    with Launcher(path, "--out", str(tmp_path / "runs"), "--timeout", "20") as run:
        run.wait_for(r"progress: round [1-9]\d*/")
        os.kill(node_pid(run.proc.pid, "netmrac.bag.recorder"), signal.SIGKILL)
        run.wait_for(r"error: recorder failed \(exit code -9\)", timeout=60)
        assert run.wait(timeout=90) == 1, run.text
    (run_dir,) = [d for d in (tmp_path / "runs").iterdir() if d.name != "latest"]
    bag = run_dir / "bag"
    killed = _files_bytes(bag)
    assert killed and sum(map(len, killed.values())) > 0 and "metadata.yaml" not in killed
    assert (run_dir / ".bag.netmrac-recording").exists()      # the killed one's marker
    # started by hand as the README says, in a domain of its own (no run is there to record)
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "hand-ros-log")
        proc = subprocess.Popen([sys.executable, "-m", "netmrac.bag.recorder", "--ros-args",
                                 "--params-file", str(run_dir / "params" / "recorder.yaml")],
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)
        out = OutputLines(proc)
        try:
            _, said = out.wait_for(r"moved unchanged to (\S+); recording anew", 120)
            out.wait_for(r"netmrac: created recorder", 120)
        finally:
            proc.send_signal(signal.SIGINT)
            code = proc.wait(timeout=60)
            out.join(timeout=10)
    assert code == 130, out.text()
    aside = run_dir / "bag.attempt-1"
    assert said.group(1) == str(aside), out.text()
    assert _files_bytes(aside) == killed          # every byte the killed recorder wrote
    assert (bag / "metadata.yaml").exists()       # the new attempt's own (empty) bag, closed
    assert "Traceback" not in out.text()


def test_a_grouped_process_names_the_silent_neighbour_and_the_round(tmp_path):
    """Agents 1-2 share a process (stepped as one set); agent 3, alone, is frozen (and the
    recorder and the leader, whose own watchdogs could speak first): the group fails after
    sync.timeout naming its nodes, the round and the silent topic."""
    import os
    path = write_case(tmp_path, "star", 3, duration=60.0)
    with Launcher(path, "--out", str(tmp_path / "runs"), "--timeout", "3",
                  "--group", "2") as run:
        run.wait_for(r"progress: round [1-9]\d*/")
        # the recorder's and the leader's watchdogs would speak first on a loaded machine
        frozen = [node_pid(run.proc.pid, "--agents 3 "), node_pid(run.proc.pid, "bag.recorder"),
                  node_pid(run.proc.pid, "netmrac.leader.node")]
        for pid in frozen:
            os.kill(pid, signal.SIGSTOP)
        try:
            _, found = run.wait_for(r"error: agent_1, agent_2: round \d+: nothing heard on "
                                    r"[^\n]*/agent_3/y[^\n]* for 3 s", timeout=60)
        finally:
            for pid in frozen:
                os.kill(pid, signal.SIGCONT)
        code = run.wait(timeout=90)
    assert code == 1, run.text
    line = found.group(0)
    assert "/agent_1/y" not in line and "/agent_2/y" not in line   # in-process, never awaited


@pytest.mark.parametrize("group", [0, 3], ids=["per-process", "one-group"])
def test_diverging_run_names_agent_and_time(tmp_path, capfd, group):
    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=3.0, gamma=3.0e4))
    with pytest.raises(Exception) as inproc:           # the in-process simulation diverges too
        simulate(scenario)
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs", timeout=20.0, group=group))
    err = capfd.readouterr().err
    assert result.code == 1, err
    m = re.search(r"(agent_\d): diverged \(non-finite or > " + re.escape(f"{DIVERGENCE_BOUND:g}")
                  + r" state\) at t = ([0-9.e+-]+) s "
                  r"\(round (\d+)\)", err)
    assert m, err
    t_fail, k_fail = float(m.group(2)), int(m.group(3))
    assert abs(t_fail - k_fail * scenario.timing.delta) < 1e-9 * max(t_fail, 1)
    # the in-process check runs every 50 rounds: it sees the divergence no earlier
    t_inproc = float(re.search(r"t = ([0-9.e+-]+)", str(inproc.value)).group(1))
    assert t_fail <= t_inproc + 1e-9, (t_fail, str(inproc.value))
    run = _load(result.bag)
    traj = run.trajectory
    assert traj.t[-1] >= t_fail - 2 * scenario.timing.delta
    assert np.isfinite(traj.y).all() and np.abs(traj.y).max() <= 1e8
    assert not any(p.name.startswith("fastrtps") for p in (tmp_path / "runs").rglob("*"))


def test_agent_killed_right_after_creation_is_restarted_not_taken_for_a_forger(tmp_path):
    """Issue 24, class 6: kill -9 of an agent right after it is created. The launcher starts
    it again; its dead participant stays in the others' DDS discovery until its lease runs
    out, under the same node name. The input guard tells that dead participant (its process
    is gone) from a forger (a live process), so the run completes and equals the
    simulation -- no false security alarm, no 60 s wait."""
    import os

    path = write_case(tmp_path, "star", 3, duration=1.0)
    scenario = load_scenario(path)
    with Launcher(path, "--out", str(tmp_path / "runs"), "--timeout", "20") as run:
        run.wait_for(r"\[agent_2\] netmrac: created agent_2")
        os.kill(node_pid(run.proc.pid, "--agents 2 "), signal.SIGKILL)
        code = run.wait(timeout=240)
    assert code == 0, run.text
    assert re.search(r"agent_2.*exited with code -9 before printing 'READY agent_2'; "
                     r"starting it again \(attempt 2\)", run.text), run.text
    assert "forge" not in run.text and "cannot trust" not in run.text, run.text
    (bag,) = [b for b in (tmp_path / "runs").glob("*/bag") if b.parent.name != "latest"]
    traj = _load(bag).trajectory
    np.testing.assert_allclose(traj.y, simulate(scenario).y, rtol=1e-9, atol=1e-12)


def test_a_node_that_fails_after_it_is_ready_ends_the_start_with_its_own_error():
    """While the start waits for others, a node that was ready and then failed is the cause:
    the start ends at once with its error line, not with a start-up timeout of another node."""
    import sys

    from netmrac.base.errors import RunError
    from netmrac.launch.supervisor import ChildSpec, Supervisor

    py = sys.executable
    sup = Supervisor()
    try:
        with pytest.raises(RunError) as caught:
            sup.start_many([
                ChildSpec("quick", (py, "-c", "import sys, time; print('READY quick', flush="
                                    "True); time.sleep(0.5); print('error: quick: bad input "
                                    "seen', flush=True); sys.exit(3)"), ready_line="READY quick"),
                ChildSpec("slow", (py, "-c", "import time; time.sleep(120)"),
                          ready_line="READY slow", ready_timeout=100)])
        assert str(caught.value) == "quick failed (exit code 3): quick: bad input seen"
    finally:
        sup.stop()


def test_node_hanging_at_start_is_restarted_once(tmp_path, capfd):
    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=0.1))
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs", ready_timeout=25.0,
                                            extra_env={"NETMRAC_TEST_HANG_AT_START":
                                                       "agent_2:1"}))
    out = capfd.readouterr().out
    assert result.code == 0, out
    assert "[agent_2] netmrac: did not start within 25 s; starting it again (attempt 2)" in out
    assert out.count("starting it again") == 1, out      # only the stuck node was restarted
    np.testing.assert_allclose(_load(result.bag).trajectory.y, simulate(scenario).y, rtol=1e-9)


def test_node_hanging_at_start_fails_after_one_retry(tmp_path, capfd):
    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=0.1))
    t0 = time.monotonic()
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs", ready_timeout=5.0,
                                            extra_env={"NETMRAC_TEST_HANG_AT_START":
                                                       "agent_2"}))
    wall = time.monotonic() - t0
    err = capfd.readouterr().err
    assert result.code == 1, err
    line = [ln for ln in err.splitlines() if ln.startswith("error:")][0]
    assert "agent_2 did not start within 5 s (tried 2 times)" in line, err
    assert "agent_1" not in line and "agent_3" not in line and "recorder" not in line, line
    assert wall < 150, wall       # a hang guard (honest: two 5 s attempts and the start)


def test_node_hanging_in_teardown_after_finishing_does_not_fail_the_run(tmp_path, capfd):
    # seen rarely: an agent delivered everything, then spun inside rclpy's Node.destroy_node
    # (holding the GIL, so its own exit guard never ran); the run is complete all the same
    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=0.1))
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs",
                                            extra_env={"NETMRAC_TEST_HANG_AT_EXIT":
                                                       "agent_2"}))
    out = capfd.readouterr().out
    assert result.code == 0, out
    assert "netmrac: agent_2 had finished but hung in rclpy teardown; stopped it" in out
    np.testing.assert_allclose(_load(result.bag).trajectory.y, simulate(scenario).y, rtol=1e-9)
