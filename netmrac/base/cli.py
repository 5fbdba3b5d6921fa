"""Argument parsing for the command-line tools: a usage error is one line and exit code 2;
``-q``/``-v`` mean the same everywhere."""
from __future__ import annotations

import argparse

from netmrac.base.errors import ConfigError


class ArgumentParser(argparse.ArgumentParser):
    """argparse whose errors are one-line :class:`ConfigError` s (reported by ``run_cli``)."""

    def error(self, message: str):  # type: ignore[override]
        raise ConfigError(self.prog, "arguments", message, "see --help")


def with_range(parse, text: str):
    """Mark the argparse ``type`` ``parse`` with the range it accepts, as its help states it
    (``"1..4096"``, ``"> 0"``): every numeric option is an int, a float or such a parser, and
    tests/cli/test_option_help.py checks that its help names the range."""
    parse.range = text
    return parse


def number_arg(option: str, *, low: float | None = None, high: float | None = None,
               low_open: bool = False):
    """An argparse ``type``: a finite number within the bounds, else one ConfigError line
    naming ``option``; ``.range`` states the bounds."""
    from netmrac.base.yamlfile import check_number

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise ConfigError(option, "", f"is {text[:60]!r}", "a number") from None
        return check_number(value, option, "", low=low, high=high, low_open=low_open)

    bounds = ([f"{'>' if low_open else '>='} {low:g}"] if low is not None else []) + \
        ([f"at most {high:g}"] if high is not None else [])
    return with_range(parse, ", ".join(bounds) or "finite")


QUIET_HELP = "print only results (tables, JSON, YAML), warnings and errors"
VERBOSE_HELP = "also print details of what is done (on stderr)"


def add_verbosity_arguments(parser: argparse.ArgumentParser, default=0) -> None:
    """``-q/--quiet`` (``verbosity`` -1) and ``-v/--verbose`` (1), mutually exclusive; the
    one meaning of both for every command (``default``: the value when neither is given)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("-q", "--quiet", dest="verbosity", action="store_const", const=-1,
                       default=default, help=QUIET_HELP)
    group.add_argument("-v", "--verbose", dest="verbosity", action="store_const", const=1,
                       default=default, help=VERBOSE_HELP)
