"""``nm.launch``: the Python face of ``netmrac launch`` (same options, same code path)."""
from __future__ import annotations

import re
from pathlib import Path

from netmrac.base.errors import ConfigError, RunError, quote
from netmrac.model.defaults import DEFAULT_TIMEOUT, DEFAULT_WINDOW

PROGRESS_LINE = re.compile(r"progress: round (\d+)/(\d+)")


def _scenario(scenario):
    from netmrac.model.scenario import Scenario, load_scenario

    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, Path)):
        return load_scenario(scenario)
    raise ConfigError("launch", "scenario", f"is a {type(scenario).__name__}: {quote(scenario)}",
                      "a Scenario, the name of a shipped scenario or a scenario file")


def _echo(progress):
    """The Supervisor's echo for ``progress``: all lines, all but progress, or a callback."""
    from netmrac.launch.session import quiet_echo

    if progress == "auto":
        return True
    if progress is None:
        return quiet_echo
    if not callable(progress):
        raise ConfigError("launch", "progress", f"is {quote(progress)}",
                          '"auto", None or a callable progress(round, total)')

    def echo(line: str) -> bool:
        match = PROGRESS_LINE.search(line)
        if match is None:
            return True
        progress(int(match.group(1)), int(match.group(2)))
        return False
    return echo


def launch(scenario, *, mode: str = "sync", group: int = 0, out="runs", domain_id=None,
           window=None, timeout=None, discovery: str = "localhost", rt_priority: int = 0,
           progress="auto"):
    """See :func:`netmrac.launch`."""
    from netmrac.launch.run import LaunchOptions
    from netmrac.launch.session import launch_and_keep

    scenario = _scenario(scenario)
    if isinstance(group, bool) or not isinstance(group, int) or group < 0:
        raise ConfigError("launch", "group", f"is {quote(group)}",
                          "an integer K >= 1, or 0 for one process per agent")
    if discovery not in ("localhost", "subnet"):
        raise ConfigError("launch", "discovery", f"is {quote(discovery)}", "localhost | subnet")
    opts = LaunchOptions(mode=mode, out=Path(out), group=group, domain_id=domain_id,
                         window=DEFAULT_WINDOW if window is None else window,
                         timeout=DEFAULT_TIMEOUT if timeout is None else timeout,
                         discovery=discovery, rt_priority=rt_priority, echo=_echo(progress))
    outcome = launch_and_keep(scenario, opts)
    result = outcome.result
    if result.code == 130:
        raise KeyboardInterrupt(f"the run was interrupted; its run folder is {result.run_dir}")
    traj = outcome.trajectory
    if result.code != 0 or traj is None:
        why = (f"{result.failures[0][0]} failed: {result.failure}" if result.failure and
               result.failures else outcome.record["ended"].get("reason")
               or outcome.summary.problem or "unknown")
        error = RunError(f"the run failed (exit code {result.code}): {why}; the run folder "
                         f"{result.run_dir} keeps the logs, the bag up to there and summary.md")
        error.run_dir = result.run_dir
        raise error
    return traj
