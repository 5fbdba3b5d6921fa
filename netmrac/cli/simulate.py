"""Simulate a scenario in one process and print the error norms.

    netmrac simulate SCENARIO [--graph FILE] [--duration S] [--coupling sampled|continuous]
                     [--json] [--plot DIR]
"""
from __future__ import annotations

import argparse
import time

from netmrac.cli.main import LOG
from netmrac.cli.options import add_scenario_arguments, load, output_dir


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``netmrac simulate``."""
    add_scenario_arguments(parser)
    parser.add_argument("--coupling", choices=("sampled", "continuous"),
                        help="replace the scenario's timing.coupling: sampled (a hold over "
                             "each round, what the distributed system computes) or continuous "
                             "(the network as one ODE, every RK4 stage at its own time)")
    parser.add_argument("--json", action="store_true", help="print the norms as JSON")
    parser.add_argument("--plot", metavar="DIR", help="write PNG figures into DIR (created)")


def run(args: argparse.Namespace) -> int:
    """Simulate, print the norms table (or JSON), write the figures."""
    from netmrac.sim.network import simulate
    from netmrac.sim.report import describe, norms_report, norms_table

    output_dir(args.plot, "--plot")
    scenario = load(args)
    if args.coupling:
        scenario = scenario.with_(timing={"coupling": args.coupling})
    LOG.debug(f"scenario {scenario.source}: {scenario.m} agents, graph "
              f"{scenario.graph.name}")
    t0 = time.perf_counter()
    from netmrac.base.progress import Progress

    traj = simulate(scenario, progress=Progress("simulate", quiet=args.verbosity < 0,
                                                 delay=1.0))
    LOG.debug(f"simulated {len(traj.t)} samples in {time.perf_counter() - t0:.2f} s wall")
    report = norms_report(traj)
    if args.json:
        from netmrac.base.text import json_text      # strict JSON: NaN is null

        print(json_text(report, indent=2))
    else:
        print(describe(traj.meta))
        print(norms_table(report))
    if args.plot:
        from netmrac.sim.plots import plot_trajectory

        for path in plot_trajectory(traj, args.plot):
            if not args.json:
                LOG.info(f"wrote {path}")
    return 0
