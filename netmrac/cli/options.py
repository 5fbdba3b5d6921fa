"""Options several subcommands share: the scenario, its graph and duration, sync-mode limits."""
from __future__ import annotations

import argparse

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

    return parse


def window_arg(text: str) -> int:
    """``--window``: an integer in 1..MAX_WINDOW."""
    from netmrac.model.validate import check_window

    return check_window(_number("--window", text, int), "--window", "")


def timeout_arg(text: str) -> float:
    """``--timeout``: s > 0, at most MAX_TIMEOUT (a day)."""
    from netmrac.model.validate import check_timeout

    return check_timeout(_number("--timeout", text), "--timeout", "")


def output_dir(path: str | None, option: str) -> None:
    """Refuse, before anything runs, an output directory that is a file, a device or lies
    below one (:func:`netmrac.base.files.check_output_dir`)."""
    if path is not None:
        from netmrac.base.files import check_output_dir

        check_output_dir(path, option)


def add_scenario_arguments(parser: argparse.ArgumentParser) -> None:
    """``SCENARIO [--graph FILE] [--duration S]`` (resolved by ``load_scenario``)."""
    parser.add_argument("scenario", help=SCENARIO_HELP)
    parser.add_argument("--graph", help=GRAPH_HELP)
    parser.add_argument("--duration", type=duration_arg, help="simulated time T in s")
    parser.add_argument("--set", dest="settings", action="append", default=[],
                        metavar="KEY=VALUE",
                        help="change a scenario field, checked as in the file (repeatable): "
                             "tuner.gamma=2.0, tuner.kind=ht2, timing.dt=5e-4, "
                             "plants.agents.3.num=[1,5]")


def add_mode_argument(parser: argparse.ArgumentParser) -> None:
    """``--mode sync|realtime``."""
    parser.add_argument("--mode", choices=("sync", "realtime"), default="sync")


def add_sync_arguments(parser: argparse.ArgumentParser) -> None:
    """``--window W --timeout S`` of sync mode."""
    from netmrac.model.defaults import DEFAULT_TIMEOUT, DEFAULT_WINDOW, MAX_TIMEOUT, MAX_WINDOW

    parser.add_argument("--window", type=window_arg, default=DEFAULT_WINDOW,
                        help="rounds the leader may run ahead of the recorder (sync; "
                             f"1..{MAX_WINDOW}, default {DEFAULT_WINDOW})")
    parser.add_argument("--timeout", type=timeout_arg, default=DEFAULT_TIMEOUT,
                        help="s a sync node waits for a neighbour before failing the run "
                             f"(at most {MAX_TIMEOUT:g}, default {DEFAULT_TIMEOUT:g})")


def load(args: argparse.Namespace):
    """The scenario the parsed ``args`` name, with their ``--graph`` and ``--duration``."""
    from netmrac.model.overrides import apply_settings
    from netmrac.model.scenario import load_scenario

    scenario = load_scenario(args.scenario, graph=args.graph, duration=args.duration)
    return apply_settings(scenario, getattr(args, "settings", None) or ())
