"""Write a docker compose file that runs a scenario with one container per ROS node.

    netmrac compose SCENARIO [--graph FILE] [-o FILE] [--network bridge|host]
                    [--mode sync|realtime] [--duration S] [--domain-id N]
                    [--image NAME] [--group K] [--user UID:GID]

Next to the compose file it writes ``params/`` and ``out/`` (see :mod:`netmrac.launch.compose`
and docs/deployment.md). Build the image first (docker/Dockerfile), then
``docker compose -f FILE up``.
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from netmrac.cli.main import LOG
from netmrac.cli.options import (add_mode_argument, add_scenario_arguments, add_sync_arguments,
                                 load)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``netmrac compose``."""
    from netmrac.launch.compose import DEFAULT_DOMAIN_ID, DEFAULT_IMAGE, MAX_ID, NETWORKS
    from netmrac.graph.graph import MAX_AGENTS
    from netmrac.launch.environment import MAX_DOMAIN_ID

    add_scenario_arguments(parser)
    parser.add_argument("-o", "--output", default="compose/compose.yaml", metavar="FILE",
                        help="compose file to write; params/ and out/ go next to it (default "
                        "compose/compose.yaml)")
    parser.add_argument("--network", choices=NETWORKS, default="bridge",
                        help="bridge: own network, SUBNET multicast discovery (default); "
                             "host: host network, localhost discovery")
    add_mode_argument(parser)
    parser.add_argument("--domain-id", type=int, default=DEFAULT_DOMAIN_ID, metavar="N",
                        help=f"ROS_DOMAIN_ID of every service, 0..{MAX_DOMAIN_ID} (default "
                        f"{DEFAULT_DOMAIN_ID})")
    parser.add_argument("--image", default=DEFAULT_IMAGE, metavar="NAME",
                        help="image built from docker/Dockerfile: [registry/]name[:tag], "
                        f"lower-case name (default {DEFAULT_IMAGE})")
    parser.add_argument("--group", type=int, default=0, metavar="K",
                        help=f"K agent nodes per container, 1..{MAX_AGENTS} (default 0: one "
                        "container per agent)")
    parser.add_argument("--user", metavar="UID[:GID]",
                        help=f"the user the containers run as, ids in 0..{MAX_ID}, e.g. "
                        "\"$(id -u):$(id -g)\" to own out/ (default: the image's user, "
                        "netmrac, uid 1000)")
    add_sync_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Write the compose file, ``params/`` and ``out/``."""
    import yaml

    from netmrac.launch.compose import write_compose

    scenario = load(args)
    path = write_compose(scenario, Path(args.output), network=args.network, mode=args.mode,
                         domain_id=args.domain_id, image=args.image, group=args.group,
                         window=args.window, timeout=args.timeout, user=args.user)
    services = yaml.safe_load(path.read_text())["services"]
    LOG.info(f"wrote {path} ({len(services)} services) and {path.parent / 'params'}{os.sep}")
    LOG.debug(f"services: {', '.join(services)}; network {args.network}, ROS_DOMAIN_ID "
              f"{args.domain_id}, image {args.image}")
    return 0
