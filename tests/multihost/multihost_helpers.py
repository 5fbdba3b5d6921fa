"""Helpers for the multi-host tests: scenarios, launchers inside namespaces, bag checks."""
from __future__ import annotations

import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import yaml
from launcher_output import OutputLines

ROOT = Path(__file__).resolve().parents[2]
PY = sys.executable
LAUNCH = ROOT / "scripts" / "launch.py"
PEERS_LAUNCH = """
import sys
from pathlib import Path
from netmrac.model.scenario import load_scenario
from netmrac.launch.run import LaunchOptions, launch, parse_only
scenario_file, only, domain, out, peers = sys.argv[1:]
scenario = load_scenario(scenario_file)
result = launch(scenario, LaunchOptions(out=Path(out), domain_id=int(domain), discovery="subnet",
                                        only=parse_only(only, scenario.m),
                                        extra_env={"ROS_STATIC_PEERS": peers}))
sys.exit(result.code)
"""


def write_case(tmp_path: Path, name: str, rows: dict, *, tuner: str = "gradient",
               error: str = "local", duration: float = 0.2, delta: float = 0.005) -> Path:
    """A short scenario on the graph ``rows`` (agent -> {neighbour: weight}); returns its path."""
    graph = tmp_path / f"{name}-graph.yaml"
    graph.write_text(yaml.safe_dump({"name": name, "agents": len(rows), "weights": rows},
                                     sort_keys=False))
    data = yaml.safe_load((ROOT / "netmrac/data/scenarios/default.yaml").read_text())
    data["name"] = f"multihost-{name}-{tuner}-{error}"
    data["graph"] = str(graph)
    data["tuner"] = {"kind": tuner, "gamma": 2.0, "beta": 5.0, "mu": 0.01}
    data["adaptation"] = {"error": error, "normalisation": "agent", "bias": False}
    data["timing"] = {"dt": 0.001, "delta": delta, "duration": duration}
    path = tmp_path / f"{data['name']}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


class Launcher:
    """``scripts/launch.py SCENARIO --only PART --discovery subnet`` inside one host namespace.

    Each launcher gets its own ``/tmp/netmrac-domains`` (see :meth:`netns.Lab.host_argv`).

    Output lines are collected by a thread with their arrival time, so tests wait on them
    (:meth:`wait_for`) instead of sleeping.
    """

    def __init__(self, lab, host, scenario: Path, only: str, domain_id: int, out: Path,
                 extra: tuple[str, ...] = (), discovery: str = "subnet",
                 static_peers: str | None = None):
        self.host, self.only, self.out = host, only, out
        argv = [PY, str(LAUNCH), str(scenario), "--only", only, "--domain-id", str(domain_id),
                "--discovery", discovery, "--out", str(out), *extra]
        if static_peers is not None:          # no CLI option: through the Python API
            argv = [PY, "-c", PEERS_LAUNCH, str(scenario), only, str(domain_id), str(out),
                    static_peers]
        self.started = time.monotonic()
        self.proc = lab.popen(host, argv, cwd=ROOT, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, bufsize=1)
        self.out = OutputLines(self.proc)

    @property
    def lines(self):
        return self.out.lines

    def text(self) -> str:
        return self.out.text()

    def find(self, pattern: str) -> tuple[float, str] | None:
        return self.out.find(pattern)

    def wait_for(self, pattern: str, timeout: float) -> tuple[float, str]:
        """First output line matching ``pattern``; AssertionError after ``timeout`` or at exit."""
        t, match = self.out.wait_for(pattern, timeout, what=self.only)
        return t, match.string

    def wait(self, timeout: float) -> int:
        try:
            code = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{self.only}: still running after {timeout:.0f} s:\n"
                                 f"{self.text()}") from None
        self.out.join(timeout=5)
        return code


def node_logs(root: Path) -> str:
    """Every launcher's per-node log under ``root`` (for failure messages)."""
    parts = []
    for log in sorted(root.glob("host*/*/logs/*.log")):
        lines = log.read_text(errors="replace").splitlines()
        parts.append(f"--- {log.relative_to(root)} (last 15 of {len(lines)} lines)\n"
                     + "\n".join(lines[-15:]))
    return "\n".join(parts)


@contextmanager
def explained(root: Path, launchers):
    """Append every launcher's output and node log to an AssertionError raised inside."""
    try:
        yield
    except AssertionError as exc:
        outputs = "\n".join(f"=== {ln.only} on {ln.host.netns} (exit {ln.proc.poll()})\n"
                            f"{ln.text()}" for ln in launchers)
        raise AssertionError(f"{exc}\n{outputs}\n{node_logs(root)}") from None


def single_bag(out: Path) -> Path:
    """The bag directory of the only run folder under ``out``."""
    bags = sorted(b for b in out.glob("*/bag") if b.parent.name != "latest")
    assert len(bags) == 1, f"expected one run folder with a bag in {out}, found {bags}"
    return bags[0]


def assert_bag_equals_in_process(bag: Path, scenario) -> None:
    """Every signal of the bag equals the in-process simulation; one message per topic and round."""
    from netmrac.analysis.bag_trajectory import load_run
    from netmrac.bag.reader import read_topics
    from netmrac.sim.network import simulate
    from netmrac.wire import run_topics

    run = load_run(bag)
    ref = simulate(scenario)
    for name in ("y", "e", "u", "theta", "y_leader", "r"):
        np.testing.assert_allclose(getattr(run.trajectory, name), getattr(ref, name),
                                   rtol=1e-9, atol=1e-12, err_msg=name)
    rounds = scenario.timing.rounds
    topics = read_topics(bag)
    expected = run_topics(scenario.m, scenario.error_form == "laplacian")
    assert sorted(topics) == sorted(expected)
    assert {t: info.message_count for t, info in topics.items()} == \
        {t: rounds + 1 for t in expected}
