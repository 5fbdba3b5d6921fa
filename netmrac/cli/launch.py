"""Run a scenario as a distributed ROS 2 system: a leader, one node per agent, a recorder.

    netmrac launch SCENARIO [--graph FILE] [--mode sync|realtime] [--duration S]
                   [--out DIR] [--group K] [--domain-id N]

Prints every node's output prefixed with its name (with ``-q`` only their warnings and errors),
then the norms table of the recorded bag.
Exit code 0 on success, 1 when a node failed, 2 for bad input, 130 when interrupted.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from netmrac.base.errors import ConfigError
from netmrac.cli.main import LOG
from netmrac.cli.options import (add_mode_argument, add_scenario_arguments, add_sync_arguments,
                                 load, output_dir)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``netmrac launch``."""
    add_scenario_arguments(parser)
    add_mode_argument(parser)
    from netmrac.launch.domains import max_domain_id
    from netmrac.launch.fastdds import DEFAULT_MAX_PARTICIPANTS, RUN_TRANSPORTS
    from netmrac.graph.graph import MAX_AGENTS
    from netmrac.node.realtime import MAX_RT_PRIORITY

    parser.add_argument("--out", default="runs", metavar="DIR",
                        help="directory for run folders (created; default runs)")
    parser.add_argument("--group", type=int, default=0, metavar="K",
                        help=f"K agent nodes per process, 1..{MAX_AGENTS} (default 0: one "
                        "process per agent)")
    parser.add_argument("--domain-id", type=int, metavar="N",
                        help=f"ROS_DOMAIN_ID, 0..{max_domain_id(DEFAULT_MAX_PARTICIPANTS)} "
                        "(default: a free one, reserved for the run)")
    add_sync_arguments(parser)
    parser.add_argument("--only", metavar="NODES",
                        help="start only these nodes (multi-host): a comma list of leader, "
                        "recorder, agent_<i>, agents:<i>-<j> with ids in 1..m, e.g. "
                        "leader,recorder or agents:1-4; needs the same --domain-id everywhere")
    parser.add_argument("--discovery", choices=("localhost", "subnet"), default="localhost",
                        help="DDS discovery range: localhost (default) or subnet (multicast "
                        "on the network)")
    parser.add_argument("--transport", choices=RUN_TRANSPORTS, default="auto",
                        help="Fast DDS transports of the nodes: auto (default: shared memory + "
                             "UDP for a realtime run on this host, else UDP only), udp, or "
                             "default (shared memory + UDP)")
    parser.add_argument("--rt-priority", type=int, default=0, metavar="N",
                        help=f"realtime: run the agents' ticks at SCHED_FIFO priority N, "
                        f"1..{MAX_RT_PRIORITY} (needs root or CAP_SYS_NICE; default 0: normal "
                        "scheduling)")


def run(args: argparse.Namespace) -> int:
    """Launch the run, then print the summary of its bag; the run's exit code."""
    from netmrac.launch.run import LaunchOptions, check_group, parse_only
    from netmrac.launch.session import launch_and_keep, quiet_echo

    check_group(args.group)
    output_dir(args.out, "--out")
    scenario = load(args)
    only = parse_only(args.only, scenario.m) if args.only is not None else ()
    if only and args.domain_id is None:
        raise ConfigError("--only", "", "needs --domain-id: every host of the run must use "
                          "the same domain", "--domain-id N")
    outcome = launch_and_keep(scenario, LaunchOptions(
        mode=args.mode, out=Path(args.out), group=args.group, domain_id=args.domain_id,
        window=args.window, timeout=args.timeout, only=only, discovery=args.discovery,
        rt_priority=args.rt_priority, transport=args.transport,
        echo=True if args.verbosity >= 0 else quiet_echo))
    result, summary = outcome.result, outcome.summary
    LOG.debug(f"run folder {result.run_dir}, ROS_DOMAIN_ID {result.domain_id}, node logs "
              f"in {result.run_dir / 'logs'}, params files in {result.run_dir / 'params'}")
    if summary.problem:
        print(summary.problem, file=sys.stderr)
    for note in summary.warnings:
        LOG.warning(note)
    lines = list(summary.lines)
    while args.verbosity < 0 and lines and not lines[0].strip():
        lines.pop(0)        # the blank line that separates the nodes' output
    for line in lines:
        print(line)
    LOG.info(f"kept {result.run_dir / 'summary.md'} and summary.json")
    return result.code
