"""One follower as its ROS node runs it: hear round-k values, advance one round, report.

The node is a thin shell around :class:`AgentCore`; the in-process network simulation uses the
same :class:`~netmrac.agent.dynamics.FollowerSet` and coupling functions for all agents.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from netmrac.agent.coupling import neighbour_reference, out_neighbour_term
from netmrac.agent.dynamics import ControllerParams, FollowerParams, FollowerSet
from netmrac.model.defaults import DIVERGENCE_BOUND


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


@dataclass
class AgentSample:
    """Agent i at the start of a round: output, consensus error, input, adaptation error, gains."""

    y: float
    e: float
    u: float
    g: float
    theta: np.ndarray
    xi: np.ndarray | None

    def values(self) -> list[float]:
        vals = [self.y, self.e, self.u, self.g, *self.theta.tolist()]
        return vals + (self.xi.tolist() if self.xi is not None else [])


class AgentCore:
    """Plant, filters and tuner of one agent, advanced round by round from what it hears."""

    def __init__(self, config):
        self.config = config
        self.id = config.agent_id
        self.set = FollowerSet([config.follower], config.ctrl)
        self.leader_weight = config.leader_weight
        self.in_neighbours = sorted(config.in_weights)
        self.laplacian = config.ctrl.error_form == "laplacian"
        self.out_neighbours = sorted(config.out_weights) if self.laplacian else []
        # the rows of A_m the agent knows, over its own neighbours only (Eq. 3, L_m^T e)
        self.weights = np.array([config.in_weights[j] for j in self.in_neighbours])
        self.weights_into = np.array([config.out_weights[k] for k in self.out_neighbours])
        self.q = self.set.q0.copy()
        self.round = 0

    @classmethod
    def from_scenario(cls, scenario, agent_id: int) -> "AgentCore":
        """The core a node of ``scenario`` builds, via the same ROS parameters it receives."""
        from netmrac.agent.params import agent_config, agent_parameters
        return cls(agent_config(agent_parameters(scenario, agent_id)))

    @property
    def hears_leader(self) -> bool:
        return self.leader_weight > 0

    def output(self) -> float:
        """y_i at the current round (Eq. 1)."""
        return float(self.set.outputs(self.q)[0])

    @staticmethod
    def _values(values: Mapping[int, float], ids: list[int]) -> np.ndarray:
        return np.array([values[j] for j in ids], dtype=float)

    def error(self, y_neighbours: Mapping[int, float], y_leader: float) -> float:
        """e_i at the current round from the in-neighbours' outputs (Eq. 3)."""
        ref = neighbour_reference(self.weights, self._values(y_neighbours, self.in_neighbours),
                                  self.leader_weight, y_leader)
        return self.output() - float(ref)

    def step(self, r: float, y_neighbours: Mapping[int, float], y_leader: float,
             e_out: Mapping[int, float] | None = None, *, advance: bool = True) -> AgentSample:
        """Take round k's held inputs, return the round-k sample and advance to round k + 1.

        ``y_neighbours`` maps each in-neighbour j to y_j(t_k); ``e_out`` maps each out-neighbour
        k to e_k(t_k) (needed only with the Laplacian error form, Eq. 22). With
        ``advance=False`` only the sample is computed (the last round of a run).
        """
        ref = float(neighbour_reference(
            self.weights, self._values(y_neighbours, self.in_neighbours), self.leader_weight,
            y_leader))
        out = float(out_neighbour_term(
            self.weights_into, self._values(e_out or {}, self.out_neighbours))) \
            if self.out_neighbours else 0.0
        c = self.set.round_constants(r, np.array([ref]), np.array([out]))
        y_vec, u_vec, theta, xi = self.set.sample(self.q, c)
        y = float(y_vec[0])
        e = y - ref
        g = e - out if self.laplacian else e
        sample = AgentSample(y, e, float(u_vec[0]), g, theta[0].copy(),
                             None if xi is None else xi[0].copy())
        if advance:
            with np.errstate(all="ignore"):      # divergence is reported by finite()
                self.q = self.set.advance(self.q, c, self.config.dt, self.config.substeps)
            self.round += 1
        return sample

    def finite(self) -> bool:
        """False once the state has left the finite range (a diverging run)."""
        return bool(np.abs(self.q).max() < DIVERGENCE_BOUND)
