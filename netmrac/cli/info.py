"""Show a bag's files, size, storage, duration, topics and counts, and the run it recorded.

    netmrac info BAG [--json]

What ``ros2 bag info`` prints, for any rosbag2 bag (MCAP or sqlite3, netmrac's or another
tool's), followed by the run: scenario, graph, m, mode, and complete or why not.
"""
from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``netmrac info``."""
    parser.add_argument("bag", metavar="BAG", help="a rosbag2 bag directory, .mcap or .db3 file")
    parser.add_argument("--json", action="store_true", help="print the information as JSON")


def run(args: argparse.Namespace) -> int:
    """Print the bag's information."""
    from netmrac.analysis.info import bag_info, info_json, render_info
    from netmrac.cli.main import LOG

    LOG.debug(f"reading {args.bag}")
    info = bag_info(args.bag)
    print(info_json(info) if args.json else render_info(info))
    return 0
