"""The ``netmrac`` command: one entry point whose subcommands are the project's tools.

    netmrac [--version] [-q | -v] COMMAND [ARGS...]

Each subcommand lives in its own module of :mod:`netmrac.cli` exposing ``add_arguments(parser)``
and ``run(args) -> int``. Errors follow :func:`netmrac.base.errors.run_cli`: one line and exit
code 2 for bad input, 1 for a failed run, 130 for Ctrl-C. The files of ``scripts/`` call
:func:`script`, which runs one subcommand under the old script's name.
"""
from __future__ import annotations

import argparse
import importlib
import logging
import warnings
import sys
from types import ModuleType

from netmrac.base.cli import ArgumentParser, add_verbosity_arguments
from netmrac.base.errors import RunError, run_cli

COMMANDS = {
    "simulate": "simulate.py",
    "launch": "launch.py",
    "analyze": "analyze.py",
    "replay": "replay.py",
    "info": "info.py",
    "paper": "paper.py",
    "graph": "make_graph.py",
    "compose": "make_compose.py",
}
"""Subcommand -> the name of the script in ``scripts/`` that runs it (its ``prog``)."""

DESCRIPTION = ("Distributed model-reference adaptive control of networked systems on ROS 2: "
               "simulate in one process, run as ROS nodes, analyse and replay the bags.")

LOG = logging.getLogger("netmrac.cli")
"""Human messages of the command layer (``wrote <file>``, warnings, ``-v`` details)."""


class ConsoleHandler(logging.Handler):
    """INFO lines on stdout (where the scripts always printed them); DEBUG lines and
    ``warning: ...`` lines on stderr, so ``--json`` output stays clean with ``-v``."""

    def emit(self, record: logging.LogRecord) -> None:
        text = record.getMessage()
        if record.levelno >= logging.WARNING:
            print(f"{record.levelname.lower()}: {text}", file=sys.stderr, flush=True)
        elif record.levelno >= logging.INFO:
            print(text, file=sys.stdout, flush=True)
        else:
            print(text, file=sys.stderr, flush=True)


def _warning_line(message, category, filename, lineno, file=None, line=None) -> None:
    """A Python warning that reaches the console (a bag read around a bad metadata.yaml, a
    cut-off chunk) as one ``warning: ...`` line, not Python's two-line form with source."""
    LOG.warning(" ".join(str(message).split()))


def configure_logging(verbosity: int) -> None:
    """Log level of :data:`LOG`: -1 quiet (warnings only), 0 normal, 1 verbose (debug).
    Python warnings shown on the console become one ``warning:`` line each."""
    level = {-1: logging.WARNING, 0: logging.INFO}.get(verbosity, logging.DEBUG)
    LOG.handlers[:] = [ConsoleHandler()]
    LOG.setLevel(level)
    LOG.propagate = False
    warnings.showwarning = _warning_line


def version() -> str:
    """``netmrac.__version__``, read from the package root, which Python has always loaded
    before any of its submodules (the layers do not import the public API)."""
    return sys.modules["netmrac"].__version__


def command_module(name: str) -> ModuleType:
    """The module of subcommand ``name`` (imported on use: ``--help`` stays fast)."""
    return importlib.import_module(f"netmrac.cli.{name}")


def _summary(module: ModuleType) -> str:
    return (module.__doc__ or "").strip().splitlines()[0] if module.__doc__ else ""


def _add_command_arguments(parser: argparse.ArgumentParser, module: ModuleType) -> None:
    module.add_arguments(parser)
    try:
        # also after the subcommand (`netmrac simulate X -q`); never over a command's own -q/-v
        add_verbosity_arguments(parser, argparse.SUPPRESS)
    except argparse.ArgumentError:
        pass


def _selected(argv: list[str]) -> str | None:
    """The subcommand named on a command line: its first word (the global options take no
    value), or None."""
    return next((word for word in argv if not word.startswith("-")), None)


def build_parser(script_name: str | None = None, selected: str | None = None) -> ArgumentParser:
    """The ``netmrac`` parser, or with ``script_name`` that one subcommand's parser alone.

    Only the ``selected`` subcommand gets its options (the others' modules, and what they
    import, stay unloaded); every subcommand is listed in ``--help``.
    """
    if script_name is not None:
        module = command_module(script_name)
        parser = ArgumentParser(prog=COMMANDS[script_name], description=_summary(module))
        _add_command_arguments(parser, module)
        parser.set_defaults(command=script_name)
        return parser
    parser = ArgumentParser(prog="netmrac", description=DESCRIPTION,
                            epilog="`netmrac COMMAND --help` shows a command's options.")
    parser.add_argument("--version", action="version", version=f"netmrac {version()}")
    add_verbosity_arguments(parser, 0)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", title="commands",
                                     parser_class=ArgumentParser)
    commands.required = True
    for name in COMMANDS:
        module = command_module(name)
        sub = commands.add_parser(name, help=_summary(module), description=_summary(module))
        if name == selected:
            _add_command_arguments(sub, module)
    return parser


def parse(argv: list[str], script_name: str | None = None) -> argparse.Namespace:
    """Parse a command line (without the program name); ROS arguments (``--ros-args ...``)
    are kept aside in ``args.ros_args`` for commands that start rclpy."""
    ros_args = ["netmrac", *argv]
    if "--ros-args" in argv:
        from rclpy.utilities import remove_ros_args

        argv = remove_ros_args(ros_args)[1:]
    args = build_parser(script_name, _selected(argv)).parse_args(argv)
    args.ros_args = ros_args
    if not hasattr(args, "verbosity"):
        args.verbosity = 0
    return args


def _run(argv: list[str], script_name: str | None = None) -> int:
    args = parse(argv, script_name)
    configure_logging(args.verbosity)
    try:
        return command_module(args.command).run(args)
    except ModuleNotFoundError as exc:
        from netmrac.base.extras import missing_module_message

        message = missing_module_message(exc, COMMANDS[args.command] if script_name
                                         else f"netmrac {args.command}")
        if message is None:
            raise
        raise RunError(message) from None


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``netmrac`` console script and of ``python -m netmrac``."""
    run_cli(lambda: _run(sys.argv[1:] if argv is None else list(argv)))


def script(name: str) -> None:
    """Run subcommand ``name`` with this process's arguments under its old script name."""
    run_cli(lambda: _run(sys.argv[1:], script_name=name))
