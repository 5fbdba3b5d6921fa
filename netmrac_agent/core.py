"""What a follower's round is built from: its controller and plant as FollowerSet takes
them, and the fields of its state sample.

The ROS nodes step their agents with the cores of :mod:`netmrac.agent.rounds`; the in-process
network simulation uses the same :class:`~netmrac.agent.dynamics.FollowerSet` for all agents.
"""
from __future__ import annotations

from netmrac.agent.dynamics import ControllerParams, FollowerParams


def controller_params(scenario) -> ControllerParams:
    """The controller design of a scenario (shared by every agent)."""
    t = scenario.tuner
    return ControllerParams(filter_poles=scenario.filter_poles,
                            filter_input=scenario.filter_input, tuner=t.kind, gamma=t.gamma,
                            beta=t.beta, mu=t.mu, error_form=scenario.error_form,
                            norm_scope=scenario.norm_scope, bias=scenario.bias)


def follower_params(spec) -> FollowerParams:
    """What the simulator knows of agent ``spec`` (a :class:`~netmrac.model.scenario.AgentSpec`)."""
    return FollowerParams(plant=spec.plant, x0=spec.x0, input_disturbance=spec.input_disturbance,
                          output_disturbance=spec.output_disturbance, theta0=spec.theta0)


def sample_names(p: int, has_xi: bool) -> list[str]:
    """Field names of an agent's state sample (the ``/agent_<i>/state`` layout):
    ``y, e, u, g, theta_r.., (xi_r..)`` (:mod:`netmrac.model.signals`)."""
    from netmrac.model.signals import gain_names, xi_names

    return ["y", "e", "u", "g"] + gain_names(p) + (xi_names(p) if has_xi else [])
