"""scripts/replay.py publishing a bag to a subscriber in another process (real rclpy, own domain).

The listener (tests/analysis/replay_listener.py) subscribes raw and writes what arrived;
every message must arrive on its topic in recorded order with the recorded bytes.
"""
from __future__ import annotations

import importlib.util
import json
import runpy
import signal
import sys
from pathlib import Path

import pytest

import netmrac.bag
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.model.scenario import load_scenario
from netmrac.launch import (ChildSpec, Supervisor, child_environment, cleanup_shm,
                            reserve_domain, snapshot_shm)
from netmrac.sim.network import simulate

pytestmark = [pytest.mark.ros, pytest.mark.system,
              pytest.mark.skipif(importlib.util.find_spec("rclpy") is None,
                                reason="needs rclpy (the [ros] extra)")]

ROOT = Path(__file__).resolve().parents[2]
LISTENER = ROOT / "tests" / "analysis" / "replay_listener.py"
REPLAY = ROOT / "scripts" / "replay.py"


@pytest.fixture(scope="module")
def bag(synthetic_bag) -> Path:
    """default.yaml on star_3 for 0.2 s as the nodes publish it: 41 rounds x 9 topics."""
    return synthetic_bag("default", 0.2, graph="star_3")


def recorded(bag: Path, topics: list[str]) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {t: [] for t in topics}
    for m in netmrac.bag.read_raw(bag, topics):
        out[m.topic].append(bytes(m.data).hex())
    return out


def replay_to_listener(tmp_path: Path, bag: Path, expected: dict[str, int], replay_args: list,
                       sim_time: bool = False,
                       wait: tuple = ("--wait-subscribers", "1")) -> tuple[dict, list[str]]:
    """Run listener and replay in a reserved domain; return what arrived and replay's output."""
    shm_before = snapshot_shm()
    got = tmp_path / "got.json"
    py = sys.executable
    listener = [py, str(LISTENER), str(got), json.dumps(expected)] + (
        ["--sim-time"] if sim_time else [])
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
        with Supervisor(tmp_path / "logs", pass_fds=[domain.fileno()]) as sup:
            sup.start_many([ChildSpec("listener", listener, env, "READY", 60)])
            sup.start("replay", [py, str(REPLAY), str(bag), *wait, *map(str, replay_args)], env)
            exited = set()
            for _ in range(2):
                exited |= set(sup.wait_for_exit(set(sup.names()) - {n for n, _ in exited},
                                                timeout=120))
            output = sup.output("replay")
            codes = dict(exited)
            sup.stop()
    cleanup_shm(shm_before)
    assert codes == {"listener": 0, "replay": 0}, output + sup.output("listener")
    return json.loads(got.read_text()), output


def test_every_message_arrives_in_order_with_the_recorded_bytes(tmp_path: Path, bag: Path):
    topics = list(netmrac.bag.read_topics(bag))
    expected = recorded(bag, topics)
    rate = 0.5
    got, output = replay_to_listener(tmp_path, bag, {t: len(v) for t, v in expected.items()},
                                     ["--rate", rate])
    assert got["messages"] == expected
    assert any("published 369 messages" in line for line in output)
    # recorded timing: the log times span 0.2 s, so at half speed the arrivals span ~0.4 s
    log = [m.log_time_ns for m in netmrac.bag.read_raw(bag)]
    arrivals = [t for times in got["arrivals"].values() for t in times]
    assert max(arrivals) - min(arrivals) >= 0.8 * (log[-1] - log[0]) / 1e9 / rate


def test_clock_from_the_stamps_drives_a_sim_time_node(tmp_path: Path, bag: Path):
    topics = ["/leader/y", "/agent_2/state"]
    expected = recorded(bag, topics + ["/clock"])   # the clock made from stamps = recorded one
    got, _ = replay_to_listener(tmp_path, bag, {t: len(v) for t, v in expected.items()},
                                ["--rate", 4, "--clock", "--topics", *topics], sim_time=True)
    assert got["messages"] == expected
    assert got["now_ns"] == 200_000_000                 # the node's clock is the last stamp


def test_no_subscriber_in_time_is_exit_1(tmp_path: Path, bag: Path):
    import subprocess

    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
        res = subprocess.run([sys.executable, str(REPLAY), str(bag), "--wait-subscribers", "1",
                              "--wait-timeout", "1", "--topics", "/leader/r"], env=env,
                             capture_output=True, text=True, timeout=60)
    assert res.returncode == 1, res.stdout + res.stderr
    assert "not 1 subscriber(s) within 1 s on /leader/r (0/1)" in res.stderr


@pytest.mark.parametrize("args, phrase", [
    (["{missing}"], "does not exist"),
    (["{bag}", "--rate", "0"], "--rate"),
    (["{bag}", "--rate", "fast"], "--rate"),
    (["{bag}", "--topics", "/nope"], "/nope: is not a topic of this bag"),
    (["{bag}", "--clock", "--topics", "/clock"], "selects no topic"),
    (["{bag}", "--domain-id", "999"], "is 999 (allowed: an integer in 0..231"),
    (["{bag}", "--wait-subscribers", "-1"], "--wait-subscribers"),
    (["{bag}", "--topics", "/leader/y", "--wait-subscribers", "/leader/r"],
     "/leader/r: is not a replayed topic"),
    (["{bag}", "--timeline", "later"], "invalid choice"),
    (["{bag}", "--bogus"], "unrecognized arguments"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path: Path, bag: Path, capsys, monkeypatch,
                                         args: list[str], phrase: str):
    argv = [a.format(bag=bag, missing=tmp_path / "missing") for a in args]
    monkeypatch.setattr(sys, "argv", ["replay.py", *argv])
    with pytest.raises(SystemExit) as done:
        runpy.run_path(str(REPLAY), run_name="__main__")
    err = capsys.readouterr().err
    assert done.value.code == 2, err
    assert phrase in err and len(err.strip().splitlines()) == 1 and err.startswith("error: ")


# -- the timeline, the start, the signals ------------------------------------------------------

@pytest.fixture(scope="module")
def fast_recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 4 s sync run (star_3, Delta = 5 ms) whose recorder received it 4x faster than
    simulated time (log times compressed), as a fast sync run records it."""
    from netmrac.bag import BagWriter

    scenario = load_scenario(ROOT / "netmrac/data/scenarios/default.yaml",
                             graph=ROOT / "netmrac/data/graphs/star_3.yaml", duration=4.0)
    root = tmp_path_factory.mktemp("fast")
    original = netmrac.bag.open_bag(write_bag_from_trajectory(simulate(scenario), scenario,
                                                              root / "original"))
    start = min(m.log_time_ns for m in original.messages(["/leader/r"]))
    with BagWriter(root / "fast") as writer:
        for name, data in original.attachments().items():
            writer.add_attachment(name, data, "application/yaml")
        writer.add_metadata("netmrac", original.metadata()["netmrac"])
        for t in original.topics.values():
            writer.add_topic(t.topic, t.msg_type, t.offered_qos_profiles)
        for m in original.messages():
            writer.write(m.topic, bytes(m.data), start + (m.log_time_ns - start) // 4)
    return root / "fast"


def _published_seconds(output: list[str]) -> float:
    line = next(line for line in output if "published" in line and " messages in " in line)
    return float(line.rsplit(" in ", 1)[1].split()[0])


@pytest.mark.ros
# the lower bounds are the behaviour (the player waits for its timeline: 4 s of simulated time,
# about 1.5 s of log time); the upper ones are hang guards, not timings (issue 24, class 8)
@pytest.mark.parametrize("timeline, low, high", [("auto", 3.0, 60.0), ("wall", 0.5, 60.0)])
def test_a_sync_bag_replays_on_simulated_time(tmp_path: Path, fast_recorded: Path,
                                             timeline: str, low: float, high: float):
    expected = recorded(fast_recorded, ["/leader/r"])
    got, output = replay_to_listener(tmp_path, fast_recorded, {"/leader/r": 801},
                                     ["--timeline", timeline],
                                     wait=("--wait-subscribers", "/leader/r"))
    assert got["messages"] == expected
    arrivals = got["arrivals"]["/leader/r"]
    assert low <= max(arrivals) - min(arrivals) <= high, (max(arrivals) - min(arrivals))
    assert low <= _published_seconds(output) <= high
    assert any(("simulated time" if timeline == "auto" else "wall-clock") in line
               for line in output)


@pytest.mark.ros
def test_wait_subscribers_takes_one_topic(tmp_path: Path, bag: Path):
    expected = recorded(bag, ["/agent_2/y"])
    got, output = replay_to_listener(tmp_path, bag, {"/agent_2/y": 41}, ["--rate", 4],
                                     wait=("--wait-subscribers", "/agent_2/y"))
    assert got["messages"] == expected
    assert any("waiting for 1 subscriber(s) on /agent_2/y" in line for line in output)


@pytest.mark.ros
def test_a_running_subscriber_loses_nothing_without_waiting(tmp_path: Path, bag: Path):
    expected = recorded(bag, ["/leader/y"])
    # without --wait-subscribers the player only waits for discovery; on a loaded 2-core CI
    # machine the default 1 s was once too short for the listener's subscription to show
    got, _ = replay_to_listener(tmp_path, bag, {"/leader/y": 41},
                                ["--rate", 4, "--discovery-time", 4], wait=())
    assert got["messages"] == expected


@pytest.mark.ros
@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 0), (signal.SIGINT, 130)],
                         ids=["SIGTERM", "SIGINT"])
def test_a_signal_stops_the_replay_cleanly(tmp_path: Path, fast_recorded: Path, sig, code):
    import subprocess
    import time

    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
        # a quarter of the recorded speed: 16 s of replay, so the signal lands mid-replay
        # however slowly a loaded machine gets to it
        proc = subprocess.Popen([sys.executable, str(REPLAY), str(fast_recorded),
                                 "--discovery-time", "0.2", "--rate", "0.25"], env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            deadline = time.monotonic() + 60
            for line in proc.stdout:
                if line.startswith("READY") or time.monotonic() > deadline:
                    break
            time.sleep(0.5)
            proc.send_signal(sig)
            out, err = proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    assert proc.returncode == code, out + err
    name = "SIGTERM" if sig == signal.SIGTERM else "SIGINT"
    assert f"replay: stopped by {name} after" in err
    assert "Traceback" not in err and "RCLError" not in err, err


@pytest.fixture(scope="module")
def lagging_recorded(tmp_path_factory: pytest.TempPathFactory, fast_recorded: Path) -> Path:
    """fast_recorded as a recorder stores it when agents run 64 rounds behind the leader (its
    window): every agent message logged 64 rounds after the leader's message of its round."""
    from netmrac.bag import BagWriter

    original = netmrac.bag.open_bag(fast_recorded)
    leader_log = {stamp: m.log_time_ns for m in original.messages(["/leader/r"])
                  for stamp in [int.from_bytes(bytes(m.data)[4:8], "little") * 10**9
                                + int.from_bytes(bytes(m.data)[8:12], "little")]}
    stamps = sorted(leader_log)
    later = {s: leader_log[stamps[min(k + 64, len(stamps) - 1)]] for k, s in enumerate(stamps)}
    messages = []
    for m in original.messages():
        stamp = int.from_bytes(bytes(m.data)[4:8], "little") * 10**9 + int.from_bytes(
            bytes(m.data)[8:12], "little")
        late = m.topic.startswith("/agent_") and stamp in later
        messages.append((later[stamp] + 1 if late else m.log_time_ns, m))
    messages.sort(key=lambda item: item[0])
    root = tmp_path_factory.mktemp("lagging") / "bag"
    with BagWriter(root) as writer:
        for name, data in original.attachments().items():
            writer.add_attachment(name, data, "application/yaml")
        writer.add_metadata("netmrac", original.metadata()["netmrac"])
        for t in original.topics.values():
            writer.add_topic(t.topic, t.msg_type, t.offered_qos_profiles)
        for log_time, m in messages:
            writer.write(m.topic, bytes(m.data), log_time)
    return root


@pytest.mark.ros
def test_on_sim_time_a_lagging_topic_arrives_with_its_round(tmp_path: Path,
                                                             lagging_recorded: Path):
    """Stored 64 rounds (0.32 s) late, /agent_2/y still arrives with the /leader/r of its
    round: the sim timeline publishes by stamp, not by storage order."""
    got, _ = replay_to_listener(tmp_path, lagging_recorded, {"/leader/r": 801, "/agent_2/y": 801},
                                [], wait=("--wait-subscribers", "/leader/r", "/agent_2/y"))
    assert got["messages"] == recorded(lagging_recorded, ["/leader/r", "/agent_2/y"])
    leader, agent = got["arrivals"]["/leader/r"], got["arrivals"]["/agent_2/y"]
    late = max(a - b for a, b in zip(agent, leader))
    assert late < 0.1, f"/agent_2/y up to {late:.3f} s after the /leader/r of its round"
