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
    "simulate", "simulate_batch", "load_run", "Trajectory",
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


def simulate(scenario: Scenario) -> Trajectory:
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
    from netmrac.sim.network import simulate as _simulate

    return _simulate(scenario)


def simulate_batch(scenarios: _Sequence[Scenario], *, errors: str = "raise",
                   summarise: _Callable[[Trajectory], _Any] | None = None,
                   progress: _Callable[[int, int], None] | None = None) -> list:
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
    progress : callable, optional
        ``progress(done, total)`` in rounds, called every few hundred rounds.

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
    from netmrac.sim.batch import simulate_batch as _simulate_batch

    return _simulate_batch(scenarios, errors=errors, summarise=summarise, progress=progress)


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
