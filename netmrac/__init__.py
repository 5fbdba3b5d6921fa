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
from typing import Any as _Any

from netmrac.base.errors import ConfigError, NetmracError, RunError
from netmrac.graph.generators import (cyclic_graph, make_graph, path_graph, random_graph,
                                      star_graph)
from netmrac.graph.graph import Graph, save_graph
from netmrac.model.scenario import Scenario, load_scenario
from netmrac.model.shipped import load_graph, shipped_graphs, shipped_scenarios
from netmrac.sim.trajectory import Trajectory


def __getattr__(name: str):
    """The calls that need the simulator, the launcher or the bag reader load them on first
    use (``import netmrac`` stays light): each is the function of its layer, re-exported."""
    if name == "simulate":
        from netmrac.sim.network import simulate as value
    elif name == "simulate_batch":
        from netmrac.sim.batch import simulate_batch as value
    elif name == "launch":
        from netmrac.launch.api import launch as value
    elif name == "load_run":
        from netmrac.analysis.bag_trajectory import load_run as value
    else:
        raise AttributeError(f"module 'netmrac' has no attribute {name!r}")
    globals()[name] = value
    return value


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


class _Package(_types.ModuleType):
    """The package module: ``nm.launch`` stays the function when the subpackage
    ``netmrac.launch`` is imported (the import system would bind the subpackage there).
    Import the subpackage's modules by name (``from netmrac.launch import run``)."""

    def __setattr__(self, name: str, value: _Any) -> None:
        if name == "launch" and isinstance(value, _types.ModuleType):
            return
        super().__setattr__(name, value)


_sys.modules[__name__].__class__ = _Package
