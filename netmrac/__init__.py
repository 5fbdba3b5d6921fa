"""netmrac: distributed model-reference adaptive control of networked unstable systems.

The Python interface, in the style of python-control::

    import netmrac as nm

    s = nm.load_scenario("paper_m1")          # a shipped name or a path
    traj = nm.simulate(s)                      # a Trajectory
    traj.norms()["network"]                    # the JSON of ``netmrac simulate --json``
    figs = traj.plot()                         # matplotlib Figures by kind

``import netmrac`` loads neither rclpy nor matplotlib, nor the simulator: those come with the
first call that needs them. See ``docs/python-api.md``.
"""
__version__ = "0.2.0"

from netmrac.base.extras import install_excepthook as _install_excepthook

_install_excepthook()     # a missing optional module: one line naming the extra, no traceback

import sys as _sys
import types as _types
from pathlib import Path as _Path
from typing import Any as _Any, Callable as _Callable, Sequence as _Sequence

from netmrac.base.errors import ConfigError, NetmracError, RunError
from netmrac.graph.generators import (cyclic_graph, make_graph, path_graph, random_graph,
                                      star_graph)
from netmrac.graph.graph import Graph, save_graph
from netmrac.model.scenario import Scenario
from netmrac.model.shipped import shipped_graphs, shipped_scenarios
from netmrac.sim.trajectory import Trajectory

__all__ = [
    "__version__",
    # scenarios and graphs
    "Scenario", "load_scenario", "shipped_scenarios",
    "Graph", "load_graph", "save_graph", "shipped_graphs",
    "make_graph", "star_graph", "cyclic_graph", "path_graph", "random_graph",
    # runs
    "simulate", "simulate_batch", "launch", "load_run", "Trajectory",
    # errors
    "NetmracError", "ConfigError", "RunError",
]


def load_scenario(path: str | _Path, *, graph: str | _Path | Graph | None = None,
                  duration: float | None = None) -> Scenario:
    """Load and validate a scenario file.

    Parameters
    ----------
    path : str or Path
        A scenario YAML file, or the name of a shipped one (see :func:`shipped_scenarios`),
        e.g. ``"paper_m1"``.
    graph : str, Path or Graph, optional
        Replaces the scenario's graph: a graph file, the name of a shipped graph (see
        :func:`shipped_graphs`, e.g. ``"star_5"``) or a :class:`Graph` (e.g. from
        :func:`make_graph`).
    duration : float, optional
        Replaces the simulated time T in s.

    Returns
    -------
    Scenario
        Validated: Assumption 1 for every plant and the leader, the graph's checks, timing.

    Raises
    ------
    ConfigError
        One line naming the file, the field, the problem and what is allowed.

    Examples
    --------
    >>> import netmrac as nm
    >>> s = nm.load_scenario("paper_m1")
    >>> s.m, s.tuner.kind, s.timing.duration
    (1, 'gradient', 20.0)
    >>> nm.load_scenario("default", graph=nm.path_graph(3), duration=2.0).m
    3
    """
    from netmrac.model import scenario as _scenario

    if isinstance(graph, Graph):
        return load_scenario(path, duration=duration).with_(graph=graph)
    return _scenario.load_scenario(path, graph=graph, duration=duration)


def load_graph(path: str | _Path) -> Graph:
    """Load and validate a graph file.

    Parameters
    ----------
    path : str or Path
        A graph YAML file (``docs/graph-format.md``), or the name of a shipped one (see
        :func:`shipped_graphs`), e.g. ``"star_5"``.

    Returns
    -------
    Graph
        Checked: rows sum to 1, the network is balanced, the leader reaches every agent and
        every eigenvalue of L_m has a positive real part (Remarks 1-2).

    Raises
    ------
    ConfigError
        One line naming the file, the field, the problem and what is allowed.

    Examples
    --------
    >>> import netmrac as nm
    >>> g = nm.load_graph("path_5")
    >>> g.m, [int(q) for q in g.layers]
    (5, [1, 2, 3, 4, 5])
    """
    from netmrac.graph.graph import load_graph as _load_graph
    from netmrac.model.shipped import graph_path

    return _load_graph(graph_path(path))


def simulate(scenario: Scenario, *,
             progress: str | _Callable[[int, int], None] | None = "auto") -> Trajectory:
    """Simulate the whole network in this process, in the scenario's ``timing.coupling``.

    Each agent integrates its plant (Eq. 1), filters (Eqs. 14-15) and tuner (Eqs. 22, 33-35)
    with classical RK4 of step dt. ``sampled`` (the default): over every round of length
    Delta each agent holds r, y_l and its neighbours' outputs at t_k, which is what a ROS run
    computes (a sync run equals it to 1e-9). ``continuous``: the paper's network as one ODE,
    every RK4 stage sees every signal at its own time (in process only).

    Parameters
    ----------
    scenario : Scenario
        From :func:`load_scenario`, possibly changed with :meth:`Scenario.with_`.
    progress : "auto", callable or None
        ``"auto"``: a stderr line with the rounds done and their rate, once the run has taken
        more than 2 s; a callable ``progress(done, total)`` in rounds; None: nothing.

    Returns
    -------
    Trajectory
        Samples at t_k = k Delta, k = 0..K; ``scenario`` attached.

    Raises
    ------
    RunError
        The run diverged; the message names the agent and the time.

    Examples
    --------
    >>> import netmrac as nm
    >>> traj = nm.simulate(nm.load_scenario("paper_m1"))
    >>> round(traj.norms()["network"]["l2_sampled"], 2)
    77.19
    """
    from netmrac.base.progress import progress_callback
    from netmrac.sim.network import simulate as _simulate

    return _simulate(scenario, progress=progress_callback(progress, "simulate"))


def simulate_batch(scenarios: _Sequence[Scenario], *, errors: str = "raise",
                   summarise: _Callable[[Trajectory], _Any] | None = None,
                   progress: str | _Callable[[int, int], None] | None = "auto") -> list:
    """Simulate many scenarios in one integration; same results as :func:`simulate`.

    Scenarios that share a controller design, reference, leader and timing advance together
    (e.g. the cells of a table, a sweep over graphs); to ~1e-12 of :func:`simulate`.

    Parameters
    ----------
    scenarios : sequence of Scenario
        The runs.
    errors : {"raise", "return"}
        ``"raise"``: raise the first :class:`RunError` (like :func:`simulate`);
        ``"return"``: put the RunError of a diverged scenario in its place.
    summarise : callable, optional
        Applied to each Trajectory before it is kept (e.g. ``Trajectory.norms``), so that a
        long sweep does not hold every trajectory in memory.
    progress : "auto", callable or None
        ``"auto"``: a stderr line with the rounds done (over all scenarios) and their rate,
        once the batch has taken more than 2 s; a callable ``progress(done, total)`` in
        rounds, called every few hundred rounds; None: nothing.

    Returns
    -------
    list
        In input order: a Trajectory (or ``summarise(trajectory)``) per scenario, or its
        RunError with ``errors="return"``.

    Examples
    --------
    >>> import netmrac as nm
    >>> s = nm.load_scenario("paper_m1", duration=2.0)
    >>> runs = nm.simulate_batch([s.with_(tuner={"gamma": g}) for g in (0.5, 0.95)])
    >>> [type(run).__name__ for run in runs]
    ['Trajectory', 'Trajectory']
    """
    from netmrac.base.progress import progress_callback
    from netmrac.sim.batch import simulate_batch as _simulate_batch

    return _simulate_batch(scenarios, errors=errors, summarise=summarise,
                           progress=progress_callback(progress, "simulate_batch"))


def launch(scenario: Scenario | str | _Path, *, mode: str = "sync", group: int = 0,
           out: str | _Path = "runs", domain_id: int | None = None, window: int | None = None,
           timeout: float | None = None, discovery: str = "localhost", rt_priority: int = 0,
           progress: str | _Callable[[int, int], None] | None = "auto") -> Trajectory:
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
    from netmrac.launch.api import launch as _launch

    return _launch(scenario, mode=mode, group=group, out=out, domain_id=domain_id,
                   window=window, timeout=timeout, discovery=discovery,
                   rt_priority=rt_priority, progress=progress)


def load_run(bag: str | _Path) -> Trajectory:
    """Read a recorded run (a rosbag2 MCAP bag of ``netmrac launch``) into a Trajectory.

    The bag carries its scenario and graph, so the bag alone is enough. Only the rounds that
    every topic holds are kept.

    Parameters
    ----------
    bag : str or Path
        A bag directory or its ``.mcap`` file.

    Returns
    -------
    Trajectory
        The same fields as :func:`simulate` gives; ``scenario`` is the scenario that ran
        (``None`` if the bag lacks it), ``meta`` has the recorder's run info (mode, rounds,
        ...) and ``bag``. Realtime runs add ``extra["age"]`` and ``extra["missed"]``.

    Raises
    ------
    ConfigError
        ``bag`` is not a netmrac bag, or holds no complete round.

    Warns
    -----
    netmrac.bag.reader.TruncatedBagWarning
        The file is cut off; the messages before the damage are used.
    netmrac.analysis.bag_trajectory.IncompleteRunWarning
        Topics hold different numbers of rounds; the rounds all of them have are used.

    Examples
    --------
    >>> import netmrac as nm
    >>> traj = nm.load_run("runs/paper_m1/bag")           # doctest: +SKIP
    >>> traj.meta["mode"], traj.scenario.name              # doctest: +SKIP
    ('sync', 'paper-m1')
    """
    from netmrac.analysis.bag_trajectory import load_run as _load_run

    return _load_run(bag).trajectory


class _Package(_types.ModuleType):
    """The package module: ``nm.launch`` stays the function when the subpackage
    ``netmrac.launch`` is imported (the import system would bind the subpackage there).
    Import the subpackage's modules by name (``from netmrac.launch import run``)."""

    def __setattr__(self, name: str, value: _Any) -> None:
        if name == "launch" and isinstance(value, _types.ModuleType):
            return
        super().__setattr__(name, value)


_sys.modules[__name__].__class__ = _Package
