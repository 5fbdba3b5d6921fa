"""Shared fixtures: paths of the shipped configuration, a scenario factory, synthetic bags."""
from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest
import yaml

# A suite started as a background job (`nohup make test &`, some CI runners) inherits SIGINT
# ignored, and so would every process a test starts: the tests of Ctrl-C behaviour would then
# test nothing. Each pytest process (xdist workers too) takes SIGINT back, so the processes it
# starts get the default disposition, as under an interactive shell.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "netmrac" / "data"


@pytest.fixture
def repo_root() -> Path:
    return ROOT


@pytest.fixture
def scenario_file(tmp_path):
    """Write a variant of a shipped scenario: ``scenario_file("paper_m1", tuner={...})``."""

    def make(base: str = "paper_m1", graph: str | None = None, **changes) -> Path:
        data = yaml.safe_load((CONFIG / "scenarios" / f"{base}.yaml").read_text())
        data["graph"] = str(CONFIG / "graphs" / (graph or Path(data["graph"]).name))
        for key, value in changes.items():
            if isinstance(value, dict) and isinstance(data.get(key), dict):
                data[key] = {**data[key], **value}
            else:
                data[key] = value
        path = tmp_path / f"{base}_variant_{len(list(tmp_path.iterdir()))}.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path

    return make


@pytest.fixture(scope="session")
def synthetic_bag(tmp_path_factory):
    """Write the bag a launched run would record, from the in-process simulation (no ROS):
    ``synthetic_bag("default", 0.2, graph="star_3", folder=None)`` -> the bag directory."""
    from netmrac.analysis.synthetic import write_bag_from_trajectory
    from netmrac.model.scenario import load_scenario
    from netmrac.sim.network import simulate

    def make(name: str = "default", duration: float = 0.05, graph: str | None = None,
             folder: Path | None = None) -> Path:
        scenario = load_scenario(name, graph=graph, duration=duration)
        folder = folder or tmp_path_factory.mktemp("synthetic") / "bag"
        return write_bag_from_trajectory(simulate(scenario), scenario, folder)

    return make


@pytest.fixture(scope="session")
def sqlite_bag(synthetic_bag, tmp_path_factory) -> Path:
    """A netmrac bag of paper_m1 (0.05 s) rewritten to sqlite3 by rosbags-convert, as
    ``ros2 bag`` would store it (read through rosbags only)."""
    from rosbags_convert import convert

    return convert(synthetic_bag("paper_m1", 0.05), tmp_path_factory.mktemp("sqlite") / "sqlite")


# ---------------------------------------------------------------------------------------------
# Hygiene: a test leaves nothing of its own running or lying around.
#
# Every test: no process of this pytest process's tree may outlive it (cheap: only our own
# tree is read). Tests marked ``ros`` or ``system`` (they start processes) also get the
# /dev/shm and ~/.ros/log checks, and those blame a file on the test only when it is the
# test's own: a watcher thread samples, while the test runs, this process's descendants and
# the owners of Fast DDS's lock files (``<segment or port>_el``, flock()ed by their owner for
# its lifetime; /proc/locks names the pid). A file created during the test, now unused, is
# the test's leftover if every process seen owning it was one of the test's processes. So
# another xdist worker's (or another user's) run is never blamed on this test.

from leftovers import (  # noqa: E402  (tests/ is on sys.path: this conftest's folder)
    LEFTOVER_WAIT_S,
    PROCESS_MARKERS,
    ROS_HOME_LOG,
    SHM_DIR,
    RunWatch,
    cmdline,
    kill_all,
    log_pid,
    own_processes,
    ros_logs,
)


@pytest.fixture(autouse=True)
def no_leftovers(request, tmp_path_factory):
    """Fail a test that leaves its processes, its unused Fast DDS /dev/shm files or its
    ~/.ros/log entries behind (and clean them up, so the next test starts clean)."""
    marker = str(tmp_path_factory.getbasetemp())
    watched = any(request.node.get_closest_marker(m) for m in PROCESS_MARKERS)
    if watched:
        from netmrac.launch.supervisor import shm_in_use, snapshot_shm

        shm_before, logs_before = snapshot_shm(), ros_logs()
        watch = RunWatch(marker)
        watch.sample()
        watch.start()
    yield
    problems = []
    left = own_processes(marker, watched)
    deadline = time.monotonic() + LEFTOVER_WAIT_S
    while left and time.monotonic() < deadline:
        time.sleep(0.2)
        left = own_processes(marker, watched)
    if left:
        problems.append("processes left running: " + "; ".join(
            f"{pid} {cmdline(pid)[:150]}" for pid in sorted(left)))
        kill_all(left)
        if not watched:
            problems.append("(a test that starts processes must be marked ros or system)")
    if watched:
        watch.stop()
        blamed = watch.blamed_shm(shm_before, snapshot_shm, shm_in_use)
        deadline = time.monotonic() + LEFTOVER_WAIT_S
        while blamed and time.monotonic() < deadline:   # a node may still be cleaning up
            time.sleep(0.5)
            blamed = watch.blamed_shm(shm_before, snapshot_shm, shm_in_use)
        if blamed:
            problems.append(f"/dev/shm leftovers: {sorted(blamed)}")
            for name in blamed:
                try:
                    os.unlink(SHM_DIR / name)
                except OSError:
                    pass
        new_logs = [n for n in ros_logs() - logs_before if log_pid(n) in watch.pids]
        if new_logs:
            problems.append(f"new files in {ROS_HOME_LOG} (ROS_LOG_DIR not set for a node): "
                            f"{sorted(new_logs)[:5]}")
    if problems:
        pytest.fail(f"{request.node.nodeid} left: " + " | ".join(problems), pytrace=False)


# ---------------------------------------------------------------------------------------------
# Tiers (tests/README.md): a family of many similar cases runs as a sample in `make test`; the
# rest of it is marked ``exhaustive`` here and runs in `make test-all`.
# test id (without parameters) -> (the group a case is sampled within, rule): ("every", n)
# keeps a group's first case and every n-th after it; ("first", n) its first n cases.

def _bad_input_group(item) -> tuple:
    entry = item.callspec.params["entry"]
    return entry["manifest"], entry["cli"]


SAMPLED_FAMILIES = {
    # the corpus: every 5th case of each (manifest, command) group, 107 of 433
    "tests/bad_inputs/test_bad_inputs.py::test_bad_input_is_one_line_and_exit_2":
        (_bad_input_group, ("every", 5)),
    # CASES' first three cover every topology, every tuner and both error forms
    "tests/launch/test_sync_runs.py::test_sync_run_equals_in_process":
        (lambda item: (), ("first", 3)),
}


def pytest_collection_modifyitems(config, items):
    seen: dict[tuple, int] = {}
    for item in items:
        family = SAMPLED_FAMILIES.get(item.nodeid.split("[", 1)[0])
        if family is None or not hasattr(item, "callspec"):
            continue
        group, (rule, n) = family
        key = (item.nodeid.split("[", 1)[0], *group(item))
        index = seen[key] = seen.get(key, -1) + 1
        if (index % n if rule == "every" else index >= n):
            item.add_marker(pytest.mark.exhaustive)
