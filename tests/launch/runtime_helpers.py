"""Helpers for tests that run real ROS processes (real DDS, a private domain each)."""
from __future__ import annotations

from pathlib import Path

import yaml

from netmrac.graph.generators import make_graph
from netmrac.graph.graph import save_graph

ROOT = Path(__file__).resolve().parents[2]


def write_case(tmp_path: Path, topology: str, m: int, *, tuner: str = "gradient",
               error: str = "local", duration: float = 0.2, delta: float = 0.005,
               gamma: float = 2.0, **changes) -> Path:
    """A short scenario on a generated graph, written into tmp_path; returns its path."""
    graph = tmp_path / f"{topology}_{m}.yaml"
    save_graph(make_graph(topology, m), graph)
    data = yaml.safe_load((ROOT / "netmrac/data/scenarios/default.yaml").read_text())
    data["name"] = f"test-{topology}{m}-{tuner}-{error}"
    data["graph"] = str(graph)
    data["tuner"] = {"kind": tuner, "gamma": gamma, "beta": 5.0, "mu": 0.01}
    data["adaptation"] = {"error": error, "normalisation": "agent", "bias": False}
    data["timing"] = {"dt": 0.001, "delta": delta, "duration": duration}
    data.update(changes)
    path = tmp_path / f"{data['name']}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path
