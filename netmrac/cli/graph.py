"""Generate a communication graph file (docs/graph-format.md).

    netmrac graph {star,cyclic,path,random} M [--seed S] [-o FILE]

The YAML goes to stdout without ``-o``. Bad arguments give one ``error:`` line and exit code 2.
"""
from __future__ import annotations

import argparse
import sys

from netmrac.base.errors import ConfigError
from netmrac.cli.main import LOG
from netmrac.graph.generators import TOPOLOGIES


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``netmrac graph``."""
    from netmrac.graph.graph import MAX_AGENTS

    parser.add_argument("topology", choices=sorted(TOPOLOGIES), help="network shape (Section 5): star, cyclic, path or random")
    parser.add_argument("m", metavar="M", type=int,
                        help=f"number of followers, 1..{MAX_AGENTS}")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="seed of the random topology, an integer >= 0 (default 0)")
    parser.add_argument("-o", "--output", metavar="FILE", help="write here instead of stdout")
    parser.set_defaults(graph_prog=parser.prog)


def run(args: argparse.Namespace) -> int:
    """Generate the graph; write it to ``--output`` or stdout."""
    from netmrac.graph.generators import make_graph
    from netmrac.graph.graph import dump_graph_yaml, save_graph

    from netmrac.base.files import check_output_file
    from netmrac.graph.graph import MAX_AGENTS

    if args.m < 1:
        raise ConfigError(args.graph_prog, "M", f"is {args.m}", "a number of agents >= 1")
    if args.m > MAX_AGENTS:
        raise ConfigError(args.graph_prog, "M", f"is {args.m}", f"a number of agents >= 1 and "
                          f"<= {MAX_AGENTS} (MAX_AGENTS)")
    if args.output:
        check_output_file(args.output, "-o")
    graph = make_graph(args.topology, args.m, seed=args.seed)
    LOG.debug(f"{args.topology} graph of {args.m} followers (seed {args.seed})")
    if args.output:
        save_graph(graph, args.output)
        LOG.info(f"wrote {args.output}")
    else:
        sys.stdout.write(dump_graph_yaml(graph))
    return 0
