"""Every option of every command says in its help what it accepts, and -q/-v are the same
everywhere.

Structural, over the parsers themselves: a numeric option is an ``int``/``float`` whose help
states a range, or a parser carrying ``.range`` (:func:`netmrac.base.cli.with_range`) that its
help repeats; an option with choices names them; every option has a help text; every
subcommand has ``-q``/``-v`` with the one meaning of :mod:`netmrac.base.cli`. ``agent
--help`` is checked as printed (its parser lives in the node's ``main``): no reST markup.
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys

import pytest

from netmrac.base.cli import QUIET_HELP, VERBOSE_HELP, ArgumentParser, add_verbosity_arguments
from netmrac.cli.main import COMMANDS, build_parser

RANGE = re.compile(r"-?\d[\d.e+]*\s*\.\.\s*-?\d|[<>]=?\s*-?\d|at (most|least) -?\d")
"""How a help text states a numeric range: ``1..99``, ``> 0``, ``>= 1``, ``at most 86400``."""
MARKUP = re.compile(r":(class|func|mod|meth|data|attr):`|``")


def subcommand_parsers() -> dict[str, argparse.ArgumentParser]:
    parsers = {}
    for name in COMMANDS:
        root = build_parser(selected=name)
        sub = next(a for a in root._actions if isinstance(a, argparse._SubParsersAction))
        parsers[f"netmrac {name}"] = sub.choices[name]
    replay = ArgumentParser(prog="replay.py")        # ros2 run netmrac replay
    from netmrac.launch import replay as replay_module
    replay_module.add_arguments(replay)
    add_verbosity_arguments(replay)
    parsers["replay (module)"] = replay
    return parsers


PARSERS = subcommand_parsers()
OPTIONS = [(prog, action) for prog, parser in PARSERS.items() for action in parser._actions
           if not isinstance(action, (argparse._HelpAction, argparse._VersionAction))]


def option_id(item) -> str:
    prog, action = item
    return f"{prog.split()[-1]}:{'/'.join(action.option_strings) or action.dest}"


@pytest.mark.parametrize("prog, action", OPTIONS, ids=[option_id(o) for o in OPTIONS])
def test_the_help_states_what_the_option_accepts(prog, action) -> None:
    text = action.help
    assert text and text is not argparse.SUPPRESS, f"{prog} {action.option_strings}: no help"
    kind = action.type
    if kind in (int, float):
        assert RANGE.search(text), f"{prog} {action.option_strings}: no range in {text!r}"
    elif kind is not None and kind is not str:
        assert hasattr(kind, "range"), (f"{prog} {action.option_strings}: the parser {kind!r} "
                                        "declares no range (netmrac.base.cli.with_range)")
        assert kind.range in text, f"{prog} {action.option_strings}: {kind.range!r} not in {text!r}"
    if action.choices is not None and action.metavar is not None:
        missing = [c for c in action.choices if str(c) not in text]
        assert not missing, f"{prog} {action.option_strings}: choices {missing} not in the help"


@pytest.mark.parametrize("prog", list(PARSERS))
def test_every_command_has_the_same_quiet_and_verbose(prog) -> None:
    found = {s: a for a in PARSERS[prog]._actions for s in a.option_strings}
    assert found["-q"] is found["--quiet"] and found["-v"] is found["--verbose"]
    assert (found["-q"].help, found["-v"].help) == (QUIET_HELP, VERBOSE_HELP)
    assert (found["-q"].const, found["-v"].const) == (-1, 1)
    assert found["-q"].dest == found["-v"].dest == "verbosity"


@pytest.mark.system
def test_the_agents_help_has_no_markup() -> None:
    done = subprocess.run([sys.executable, "-m", "netmrac.agent.node", "--help"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert not MARKUP.search(done.stdout), done.stdout
    assert RANGE.search(done.stdout.split("--agents", 2)[-1]), done.stdout


@pytest.mark.parametrize("prog", list(PARSERS))
def test_the_descriptions_have_no_markup(prog) -> None:
    parser = PARSERS[prog]
    assert not MARKUP.search(parser.format_help()), parser.format_help()
