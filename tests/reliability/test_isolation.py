"""Parallel runs do not hear each other; a domain in use is refused; every node gets the run's
DDS environment (domain, localhost-only discovery, per-run ROS_LOG_DIR, RMW)."""
from __future__ import annotations

import json
import os
import re
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from fault_helpers import Launcher, children, write_case

from netmrac.analysis.bag_trajectory import read_run
from netmrac.launch import reserve_domain
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]

RUNS = 4


def _environ(pid: int) -> dict[str, str]:
    raw = Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    return dict(item.decode().split("=", 1) for item in raw if b"=" in item)


def _check_environment(env: dict, domain: int, run_dir: Path) -> None:
    assert env["ROS_DOMAIN_ID"] == str(domain)
    assert env["RMW_IMPLEMENTATION"] == "rmw_fastrtps_cpp"
    assert Path(env["ROS_LOG_DIR"]).resolve().is_relative_to(run_dir.resolve())
    # localhost only: either ROS's own LOCALHOST range, or (netmrac's default) the run's
    # Fast DDS profile, which whitelists 127.0.0.1 and announces to 127.0.0.1 only
    if env["ROS_AUTOMATIC_DISCOVERY_RANGE"] != "LOCALHOST":
        assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"
        xml = Path(env["FASTRTPS_DEFAULT_PROFILES_FILE"]).read_text()
        assert "<interfaceWhiteList>" in xml and "<useBuiltinTransports>false" in xml
        addresses = set(re.findall(r"<address>([^<]+)</address>", xml))
        assert addresses == {"127.0.0.1"}, addresses
    for var in ("ROS_LOCALHOST_ONLY", "ROS_STATIC_PEERS", "ROS_DISCOVERY_SERVER"):
        assert var not in env


def _sample_environments(proc, envs: dict[int, dict]) -> None:
    """Record the environment of every netmrac node process of ``proc`` while it runs."""
    deadline = time.monotonic() + 180
    while proc.poll() is None and time.monotonic() < deadline:
        for pid, cmd in children(proc.pid).items():
            if "netmrac." in cmd and pid not in envs:
                try:
                    envs[pid] = _environ(pid)
                except OSError:      # already finished
                    pass
        time.sleep(0.01)


def test_parallel_runs_are_isolated_and_a_used_domain_is_refused(tmp_path):
    # identical scenarios, identical topic names, started at once
    path = write_case(tmp_path, "star", 3, duration=0.3)
    scenario = load_scenario(path)
    launchers = [Launcher(path, "--out", str(tmp_path / f"runs{k}")) for k in range(RUNS)]
    # the environment every node process of run 0 was really given, sampled from the start
    # for as long as run 0 lives (a short run can be over before a later check gets to it)
    envs: dict[int, dict] = {}
    sampler = threading.Thread(target=_sample_environments, daemon=True,
                               args=(launchers[0].proc, envs))
    sampler.start()
    try:
        # a request for a domain a live holder has is refused, naming the holder; the holder
        # is this process (reserve_domain, as a launcher does), so that it is surely alive
        # while the refused launcher asks (run 0 can be over by then on a loaded machine)
        with reserve_domain() as held:
            refused = Launcher(path, "--out", str(tmp_path / "refused"), "--domain-id",
                               str(held.domain_id))
            assert refused.wait(timeout=60) == 2, refused.text
        assert f"--domain-id: ROS domain {held.domain_id} is in use by netmrac run PID " \
               f"{os.getpid()}" in refused.text, refused.text
        assert not (tmp_path / "refused").exists()
        codes = [run.wait(timeout=180) for run in launchers]
        sampler.join(timeout=10)
    finally:
        for run in launchers:
            run.kill()
    assert codes == [0] * RUNS, "\n\n".join(run.text for run in launchers)
    domains, run_dirs = [], []
    for run in launchers:
        m = re.search(r"^run (\S+) on ROS_DOMAIN_ID=(\d+)", run.text, re.M)
        run_dirs.append(Path(m.group(1)))
        domains.append(int(m.group(2)))
    assert len(set(domains)) == RUNS, domains           # automatic, distinct domain ids
    assert envs, "no node process of run 0 could be inspected"
    for env in envs.values():
        _check_environment(env, domains[0], run_dirs[0])
    reference = simulate(scenario)
    for run_dir, domain in zip(run_dirs, domains):
        recorded = json.loads((run_dir / "logs" / "environment.json").read_text())
        _check_environment(recorded, domain, run_dir)
        with warnings.catch_warnings():
            warnings.simplefilter("error")              # complete: no IncompleteRunWarning
            traj = read_run(run_dir / "bag").trajectory
        # nobody heard another run: each run is exactly its solo (in-process) result
        assert len(traj.t) == scenario.timing.rounds + 1
        np.testing.assert_allclose(traj.y, reference.y, rtol=1e-9, atol=1e-12)
        assert any((run_dir / "logs" / "ros").rglob("*.log")) or \
            (run_dir / "logs" / "ros").is_dir()
