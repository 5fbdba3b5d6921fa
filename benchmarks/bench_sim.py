#!/usr/bin/env python3
"""Benchmark the in-process simulation: m = 13 (paper family, star graph), T = 50 s, dt = 1e-3.

Prints wall and CPU time per tuner and the rounds per second. Target: <= 2 s per run on the
project's 2-core machines. ``--repeat`` takes the best of several runs.
"""
from __future__ import annotations

import time

from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import run_cli
from netmrac.graph.generators import make_graph
from netmrac.base.yamlfile import read_yaml
from netmrac.model.scenario import build_scenario
from netmrac.model.shipped import scenario_path
from netmrac.sim.network import simulate

GAINS = {"gradient": {}, "ht1": {"beta": 1.0, "mu": 0.0}, "ht2": {"beta": 10.0, "mu": 0.01}}


def main() -> int:
    parser = ArgumentParser(prog="bench_sim.py", description=__doc__.splitlines()[0])
    parser.add_argument("--m", type=int, default=13)
    parser.add_argument("--duration", type=float, default=50.0)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--topology", default="star")
    parser.add_argument("--coupling", choices=("sampled", "continuous", "both"), default="both",
                        help="timing.coupling to time (default both)")
    args = parser.parse_args()
    data, _ = read_yaml(scenario_path("paper_m1"), "scenario")
    graph = make_graph(args.topology, args.m)
    base = build_scenario(data, "", "bench", graph, "", duration=args.duration)
    print(f"in-process simulation: {graph.name}, T = {args.duration:g} s, dt = delta = 1e-3, "
          f"{base.timing.rounds} rounds, best of {args.repeat}")
    couplings = ("sampled", "continuous") if args.coupling == "both" else (args.coupling,)
    for coupling, (kind, gains) in ((c, g) for c in couplings for g in GAINS.items()):
        s = base.with_(tuner={"kind": kind, **gains}, timing={"coupling": coupling})
        best_wall = best_cpu = float("inf")
        for _ in range(args.repeat):
            w0, c0 = time.perf_counter(), time.process_time()
            simulate(s, progress=None)   # the timing, not the progress lines
            best_wall = min(best_wall, time.perf_counter() - w0)
            best_cpu = min(best_cpu, time.process_time() - c0)
        print(f"  {coupling:10s} {kind:8s} wall {best_wall:6.2f} s   cpu {best_cpu:6.2f} s   "
              f"{s.timing.rounds / best_wall:8.0f} rounds/s")
    return 0


if __name__ == "__main__":
    run_cli(main)
