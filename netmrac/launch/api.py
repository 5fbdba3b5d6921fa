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
           transport: str = "auto", progress="auto"):
    """Run the scenario as a distributed ROS 2 system and return the recorded run.

    Exactly what ``netmrac launch`` does (one code path): a leader, the agent processes and a
    recorder on a free ``ROS_DOMAIN_ID``, the bag and the logs in a new run folder under
    ``out`` (``<out>/latest`` points to it), ``summary.json`` and ``summary.md`` beside them.
    Needs ROS 2 (the ``[ros]`` extra).

    Parameters
    ----------
    scenario : Scenario, str or Path
        A :class:`Scenario` (e.g. changed with :meth:`Scenario.with_`; the run folder keeps
        its file), a shipped name or a scenario file.
    mode : {"sync", "realtime"}
        Lockstep rounds (equal to :func:`simulate` to ~1e-9), or wall-clock rounds.
    group : int
        Agent nodes per process (``--group``); 0: one process per agent.
    out : str or Path
        Folder of the run folders.
    domain_id : int, optional
        ROS_DOMAIN_ID; default a free one, reserved for the run.
    window, timeout : optional
        Sync mode: rounds the leader may run ahead of the recorder, and s a node waits for a
        neighbour (``--window``, ``--timeout``).
    discovery : {"localhost", "subnet"}
        DDS discovery range.
    rt_priority : int
        Realtime: SCHED_FIFO priority of the agents' ticks (0: normal scheduling).
    transport : {"auto", "udp", "default"}
        Fast DDS transports of the nodes (``--transport``): ``"auto"`` is shared memory + UDP
        for a realtime run on this host, UDP only otherwise.
    progress : "auto", callable or None
        ``"auto"``: the nodes' lines on stdout as the command prints them (the leader's
        progress included); a callable ``progress(round, total)`` gets the leader's progress
        instead of those lines; None: no progress lines (errors still print).

    Returns
    -------
    Trajectory
        The recorded run, as :func:`load_run` reads it; ``traj.run_dir`` is the run folder
        (``traj.meta["bag"]`` the bag).

    Raises
    ------
    ConfigError
        A bad scenario or option (one line).
    RunError
        The run failed (a node failed, diverged or went silent): the message names it and
        the run folder, which keeps the logs, the bag up to there and ``summary.md``.
    KeyboardInterrupt
        Interrupted; the bag is finalised.

    Examples
    --------
    >>> import netmrac as nm
    >>> s = nm.load_scenario("default", duration=0.5).with_(tuner={"gamma": 2.0})
    >>> ros = nm.launch(s, out="runs")                          # doctest: +SKIP
    >>> abs(ros.y - nm.simulate(s).y).max() < 1e-9, ros.run_dir.parent.name   # doctest: +SKIP
    (True, 'runs')
    """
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
                         discovery=discovery, rt_priority=rt_priority, transport=transport,
                         echo=_echo(progress))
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
