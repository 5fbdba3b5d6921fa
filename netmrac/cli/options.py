"""Options several subcommands share: the scenario, its graph and duration, sync-mode limits."""
from __future__ import annotations

import argparse

from netmrac.base.cli import with_range
from netmrac.model.defaults import MAX_TIMEOUT, MAX_WINDOW

SCENARIO_HELP = "scenario YAML file, or the name of a shipped scenario (e.g. paper_m1, default)"
GRAPH_HELP = ("graph YAML file, or the name of a shipped graph (e.g. star_5), replacing the "
              "scenario's graph")


def _number(option: str, text: str, kind: type = float):
    """``text`` as a number, or one ConfigError line naming ``option``."""
    from netmrac.base.errors import ConfigError, quote

    try:
        return kind(text)
    except ValueError:
        raise ConfigError(option, "", f"is {quote(text)}", "an integer" if kind is int
                          else "a number") from None


def duration_arg(text: str) -> float:
    """``--duration``: a finite number of s > 0 (the scenario caps the steps it makes)."""
    from netmrac.base.yamlfile import check_number

    return check_number(_number("--duration", text), "--duration", "", low=0.0, low_open=True)


def time_arg(option: str):
    """An argparse type for a time in s (``--from``, ``--to``): a finite number."""
    def parse(text: str) -> float:
        from netmrac.base.yamlfile import check_number

        return check_number(_number(option, text), option, "")

    return with_range(parse, "a finite number")


def window_arg(text: str) -> int:
    """``--window``: an integer in 1..MAX_WINDOW."""
    from netmrac.model.validate import check_window

    return check_window(_number("--window", text, int), "--window", "")


def timeout_arg(text: str) -> float:
    """``--timeout``: s > 0, at most MAX_TIMEOUT (a day)."""
    from netmrac.model.validate import check_timeout

    return check_timeout(_number("--timeout", text), "--timeout", "")


with_range(duration_arg, "> 0")
with_range(window_arg, f"1..{MAX_WINDOW}")
with_range(timeout_arg, f"> 0, at most {MAX_TIMEOUT:g}")


def output_dir(path: str | None, option: str) -> None:
    """Refuse, before anything runs, an output directory that is a file, a device or lies
    below one (:func:`netmrac.base.files.check_output_dir`)."""
    if path is not None:
        from netmrac.base.files import check_output_dir

        check_output_dir(path, option)


def add_scenario_arguments(parser: argparse.ArgumentParser) -> None:
    """``SCENARIO [--graph FILE] [--duration S]`` (resolved by ``load_scenario``)."""
    parser.add_argument("scenario", help=SCENARIO_HELP)
    parser.add_argument("--graph", metavar="FILE|NAME", help=GRAPH_HELP)
    parser.add_argument("--duration", type=duration_arg, metavar="S",
                        help=f"simulated time T in s, {duration_arg.range}, whole rounds of "
                        "the scenario's delta (default: its timing.duration)")
    parser.add_argument("--set", dest="settings", action="append", default=[],
                        metavar="KEY=VALUE",
                        help="change a scenario field, checked as in the file (repeatable): "
                             "tuner.gamma=2.0, tuner.kind=ht2, timing.dt=5e-4, "
                             "plants.agents.3.num=[1,5]")


def add_mode_argument(parser: argparse.ArgumentParser) -> None:
    """``--mode sync|realtime``."""
    parser.add_argument("--mode", choices=("sync", "realtime"), default="sync",
                        help="sync (default): lockstep rounds, nothing skipped, equal to the "
                        "in-process simulation; realtime: wall-clock rounds every delta, "
                        "latest value held, misses and data ages reported")


def add_sync_arguments(parser: argparse.ArgumentParser) -> None:
    """``--window W --timeout S`` of sync mode."""
    from netmrac.model.defaults import DEFAULT_TIMEOUT, DEFAULT_WINDOW

    parser.add_argument("--window", type=window_arg, default=DEFAULT_WINDOW,
                        metavar="W", help="rounds the leader may run ahead of the recorder "
                        f"(sync; {window_arg.range}, default {DEFAULT_WINDOW})")
    parser.add_argument("--timeout", type=timeout_arg, default=DEFAULT_TIMEOUT,
                        metavar="S", help="s a sync node waits for a neighbour before "
                        f"failing the run ({timeout_arg.range}, default {DEFAULT_TIMEOUT:g})")


def load(args: argparse.Namespace):
    """The scenario the parsed ``args`` name, with their ``--graph`` and ``--duration``."""
    from netmrac.model.overrides import apply_settings
    from netmrac.model.scenario import load_scenario

    scenario = load_scenario(args.scenario, graph=args.graph, duration=args.duration)
    return apply_settings(scenario, getattr(args, "settings", None) or ())
