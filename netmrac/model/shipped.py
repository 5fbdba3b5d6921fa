"""The scenarios and graphs shipped with netmrac (package data under ``netmrac/data``).

A command or :func:`netmrac.load_scenario` accepts either a path or the name of a shipped
file: ``paper_m1`` is ``netmrac/data/scenarios/paper_m1.yaml``, ``star_5`` is
``netmrac/data/graphs/star_5.yaml``. A path that exists always wins over a name, and what is
written as a path (``./default``, ``dir/x``, ``x.yaml``) is only ever a path: a missing file
is an error, never the shipped file of the same name.
"""
from __future__ import annotations

import os
from pathlib import Path

from netmrac.base.errors import ConfigError, quote
from netmrac.base.files import path_exists

DATA_DIR = Path(__file__).resolve().parents[1] / "data"
SCENARIO_DIR = DATA_DIR / "scenarios"
GRAPH_DIR = DATA_DIR / "graphs"


def shipped_scenarios() -> list[str]:
    """Names of the shipped scenarios (``paper_m1``, ``default``, ...).

    Returns
    -------
    list of str
        Sorted; each is accepted wherever a scenario file is.

    Examples
    --------
    >>> "paper_m1" in shipped_scenarios()
    True
    """
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def shipped_graphs() -> list[str]:
    """Names of the shipped graphs (``star_5``, ``path_5``, ...).

    Returns
    -------
    list of str
        Sorted; each is accepted wherever a graph file is.

    Examples
    --------
    >>> "star_5" in shipped_graphs()
    True
    """
    return sorted(p.stem for p in GRAPH_DIR.glob("*.yaml"))


def _resolve(name_or_path: str | Path, directory: Path) -> Path:
    what = directory.name[:-1]              # "scenario" or "graph"
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise ConfigError(f"{what} path", "", f"is {quote(name_or_path)}",
                          f"a {what} file path or the name of a shipped {what} "
                          f"(shipped_{what}s())")
    text = os.fspath(name_or_path)
    path = Path(text)
    written_as_path = isinstance(name_or_path, os.PathLike) or "/" in text or \
        text.startswith(".") or text.startswith("~")
    if path_exists(path) or path.suffix or len(path.parts) > 1:
        return path
    if written_as_path:         # "./default" is missing: its message names it as a path
        return Path(os.path.abspath(os.path.expanduser(text)))
    candidate = directory / f"{path.name}.yaml"
    return candidate if path_exists(candidate, file=True) else path


def scenario_path(name_or_path: str | Path) -> Path:
    """The file of a shipped scenario name, or ``name_or_path`` itself when it is a path."""
    return _resolve(name_or_path, SCENARIO_DIR)


def graph_path(name_or_path: str | Path) -> Path:
    """The file of a shipped graph name, or ``name_or_path`` itself when it is a path."""
    return _resolve(name_or_path, GRAPH_DIR)
