#!/usr/bin/env python3
"""Benchmark bag analysis: load_run + norms for an m = 13, 50 000-round run (~1.45 M messages).

    python benchmarks/bench_analysis.py [--rounds 50000] [--agents 13] [--topology random]
                                     [--keep DIR | --bag DIR]

The bag is synthesized without ROS: the scenario (``netmrac/data/scenarios/default.yaml`` on a
generated graph) is simulated in process and its trajectory written as the nodes publish it
(:func:`netmrac.analysis.synthetic.write_bag_from_trajectory`). ``--bag DIR`` analyses an
existing bag instead. Prints the time of each step and checks the analysed norms against the
simulation's. Target: analysis (load_run + norms) <= 10 s.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from netmrac.analysis.bag_trajectory import read_run
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.bag import open_bag
from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import ConfigError, run_cli
from netmrac.graph.generators import TOPOLOGIES, make_graph
from netmrac.graph.graph import save_graph
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate
from netmrac.sim.norms import trajectory_norms

SCENARIO = "default"
"""The shipped scenario the bag is made of (netmrac/data/scenarios/default.yaml)."""
TARGET_S = 10.0


class Stopwatch:
    """Wall and CPU time of one step, printed when it ends."""

    def __init__(self, what: str):
        self.what = what

    def __enter__(self) -> "Stopwatch":
        self.wall, self.cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc) -> None:
        self.wall = time.perf_counter() - self.wall
        self.cpu = time.process_time() - self.cpu
        print(f"{self.what + ':':26}{self.wall:7.2f} s wall {self.cpu:7.2f} s CPU", flush=True)


def main() -> int:
    parser = ArgumentParser(prog="bench_analysis.py", description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=50_000, help="rounds K (default 50000)")
    parser.add_argument("--agents", type=int, default=13, help="followers m (default 13)")
    parser.add_argument("--topology", choices=sorted(TOPOLOGIES), default="random")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--keep", metavar="DIR", help="write the bag to DIR and keep it")
    where.add_argument("--bag", metavar="DIR", help="analyse this bag instead of synthesizing")
    args = parser.parse_args()
    if args.rounds < 1 or args.agents < 1:
        raise ConfigError("--rounds/--agents", "", "must be >= 1")
    with tempfile.TemporaryDirectory(prefix="netmrac-bench-analysis-") as tmp:
        reference = None
        bag = Path(args.bag) if args.bag else Path(args.keep or Path(tmp) / "bag")
        if not args.bag:
            reference = _synthesize(args, Path(tmp), bag)
        opened = open_bag(bag)
        size = opened.mcap_path.stat().st_size
        print(f"bag: {bag}: {opened.message_count:,} messages on {len(opened.topics)} topics, "
              f"{size / 1e6:.1f} MB", flush=True)
        with Stopwatch("load_run") as load:
            run = read_run(bag)
        with Stopwatch("norms") as norm:
            norms = trajectory_norms(run.trajectory)
    total = load.wall + norm.wall
    rate = opened.message_count / total
    print(f"analysis (load_run + norms): {total:.2f} s wall, {load.cpu + norm.cpu:.2f} s CPU, "
          f"{rate:,.0f} messages/s; target <= {TARGET_S:g} s: "
          f"{'met' if total <= TARGET_S else 'MISSED'}")
    if reference is not None:
        worst = _worst_relative(norms, reference)
        print(f"norms vs the in-process simulation: largest relative difference {worst:.1e}")
        if worst > 1e-9:
            return 1
    return 0


def _synthesize(args, tmp: Path, bag: Path) -> dict:
    """Simulate the scenario in process, write it as a bag; return the simulation's norms."""
    graph_file = tmp / "graph.yaml"
    save_graph(make_graph(args.topology, args.agents), graph_file)
    base = load_scenario(SCENARIO, graph=graph_file)
    scenario = load_scenario(SCENARIO, graph=graph_file,
                             duration=args.rounds * base.timing.delta)
    print(f"scenario: {scenario.name} on {scenario.graph.name}, m = {scenario.m}, "
          f"{scenario.timing.rounds} rounds of {scenario.timing.delta:g} s", flush=True)
    with Stopwatch("simulate in process"):
        traj = simulate(scenario, progress=None)
    with Stopwatch("write synthetic bag"):
        write_bag_from_trajectory(traj, scenario, bag)
    return trajectory_norms(traj)


def _worst_relative(ours: dict, reference: dict) -> float:
    """Largest relative difference over every norm of the two reports."""
    def flat(report: dict) -> list[float]:
        parts = [report["network"], *report["agents"].values()]
        if "tracking" in report:
            parts += flat(report["tracking"])
        return [v for p in parts for v in (p.values() if isinstance(p, dict) else [p])]

    a, b = np.array(flat(ours)), np.array(flat(reference))
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


if __name__ == "__main__":
    run_cli(main)
