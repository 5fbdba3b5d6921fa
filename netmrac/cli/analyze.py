"""Analyse recorded netmrac bags: error norms, final gains beside theta*, run metadata, plots.

    netmrac analyze BAG... [--json | --csv | --md] [--plot DIR] [--from T0] [--to T1]
                    [--scenario FILE] [--graph FILE] [--wide]

One bag: tables per agent (norms of e_i and y_i - y_l, final gains and theta*, realtime ages
and missed deadlines). Several bags: one comparison table, a row per bag. ``--json`` prints
the report of ``netmrac simulate --json`` (plus ``theta`` and ``realtime``), a list for several
bags. Warnings (e.g. a bag cut off by a crash) go to stderr; a path that is not a netmrac bag
ends with one line and exit code 2.
"""
from __future__ import annotations

import argparse

from netmrac.base.errors import ConfigError
from netmrac.cli.main import LOG
from netmrac.cli.options import output_dir, time_arg


TIME_FROM = time_arg("--from")
TIME_TO = time_arg("--to")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``netmrac analyze``."""
    parser.add_argument("bags", nargs="+", metavar="BAG",
                        help="bag directory, .mcap or .db3 file (several: a comparison table)")
    form = parser.add_mutually_exclusive_group()
    form.add_argument("--json", action="store_true", help="print the reports as JSON")
    form.add_argument("--csv", action="store_true", help="print the table as CSV")
    form.add_argument("--md", action="store_true", help="print Markdown tables")
    parser.add_argument("--plot", metavar="DIR", help="write PNG figures into DIR (created; "
                        "several bags: also overlay.png comparing them)")
    parser.add_argument("--from", dest="t0", type=TIME_FROM, metavar="T0",
                        help=f"analyse from simulated time T0 s on, {TIME_FROM.range} "
                        "(default: the start)")
    parser.add_argument("--to", dest="t1", type=TIME_TO, metavar="T1",
                        help=f"analyse up to simulated time T1 s, {TIME_TO.range}, >= T0 "
                        "(default: the end)")
    parser.add_argument("--scenario", metavar="FILE",
                        help="the scenario the run ran (with its graph), for bags without "
                        "run files (ros2 bag record, rosbags-convert); overrides the bag's")
    parser.add_argument("--graph", metavar="FILE",
                        help="the graph the run used; overrides the scenario's or the bag's")
    parser.add_argument("--wide", action="store_true",
                        help="several bags: every column (default: the key columns, 120 wide)")


def run(args: argparse.Namespace) -> int:
    """Analyse every bag, print the tables (or JSON / CSV / Markdown), write the figures."""
    from netmrac.analysis.summary import (agent_tables, analyse_bag, bag_label,
                                          comparison_rows, fit_labels, joined, render,
                                          unique_labels)

    if args.t0 is not None and args.t1 is not None and args.t1 < args.t0:
        raise ConfigError("--to", "", f"is {args.t1:g} s, before --from {args.t0:g} s",
                          "T1 >= T0")
    output_dir(args.plot, "--plot")
    fmt = "csv" if args.csv else "md" if args.md else "text"
    args.bags = _distinct(args.bags)
    labels = unique_labels([bag_label(b) for b in args.bags])
    analyses = []
    from netmrac.base.progress import Progress

    progress = Progress("analyze", unit="bags", quiet=args.verbosity < 0, delay=2.0)
    for bag, label in zip(args.bags, labels):
        LOG.debug(f"reading {bag}")
        analysis = analyse_bag(bag, args.t0, args.t1, label, scenario=args.scenario,
                               graph=args.graph)
        for note in analysis.warnings:
            LOG.warning(note)
        analyses.append(analysis)
        progress(len(analyses), len(args.bags))

    if args.json:
        reports = [a.report for a in analyses]
        from netmrac.base.text import json_text      # strict JSON: NaN is null

        print(json_text(reports[0] if len(reports) == 1 else reports, indent=2))
    elif len(analyses) > 1:
        table = comparison_rows(analyses, wide=args.wide or fmt == "csv")
        print(render(table if args.wide or fmt != "text" else fit_labels(table), fmt))
    elif fmt == "csv":
        print(render(joined(agent_tables(analyses[0].report)), fmt))
    else:
        _print_one(analyses[0], fmt)

    if args.plot:
        from netmrac.sim.plots import plot_trajectory, write_overlay

        paths = []
        for a in analyses:
            prefix = f"{a.label}_" if len(analyses) > 1 else ""
            paths += plot_trajectory(a.trajectory, args.plot, prefix, theta_star=a.theta_star)
        if len(analyses) > 1:       # one figure comparing the bags' network errors
            paths.append(write_overlay([a.trajectory for a in analyses],
                                       [a.label for a in analyses], args.plot))
        for path in paths:
            if fmt == "text" and not args.json:
                LOG.info(f"wrote {path}")
    return 0


def _print_one(analysis, fmt: str) -> None:
    """Header lines and the per-agent tables of one bag, as text or Markdown."""
    from netmrac.analysis.summary import agent_tables, header_lines, render

    for line in header_lines(analysis):
        print(f"{line}  " if fmt == "md" else line)
    for title, table in agent_tables(analysis.report):
        print(f"\n### {title}\n" if fmt == "md" else f"\n{title}")
        print(render(table, fmt))


def _distinct(bags: list[str]) -> list[str]:
    """``bags`` without repeats of one bag under another name (``runs/*/bag`` also matches
    ``runs/latest/bag``, a link to the newest run): each bag once, under the name that is not
    through a link when there is one, in the order of those names."""
    import os

    names: dict[str, list[str]] = {}
    for bag in bags:
        names.setdefault(os.path.realpath(bag), []).append(bag)
    out = []
    for real, same in names.items():
        direct = [b for b in same if os.path.abspath(b) == real]
        out.append((direct or same)[0])
        if len(same) > 1:
            LOG.debug(f"{', '.join(same)} are one bag ({real}): analysed once")
    return sorted(out, key=bags.index)
