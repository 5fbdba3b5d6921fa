"""Several followers of one process, advanced as one :class:`FollowerSet` per round.

A process that hosts a group G of agents (``netmrac agent --agents 1-13``) knows the outputs
of all of them, so within the group the coupling needs no network: a round of G takes r(t_k),
y_l(t_k) and the outputs y_j(t_k) of the agents outside G that members hear (plus, with the
Laplacian error form, the errors e_k(t_k) of the agents outside G that listen to members),
and advances all members with one RK4 integration of the set. This is the sampled coupling
of the in-process simulation restricted to G, and equals one core per member.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from netmrac.agent.core import sample_names
from netmrac.agent.coupling import neighbour_reference, out_neighbour_term
from netmrac.agent.dynamics import FollowerSet
from netmrac.agent.straight_line import GroupLayout
from netmrac.model.defaults import DIVERGENCE_BOUND



class GroupCore:
    """Plants, filters and tuners of the agents ``configs`` (one process), stepped together
    with the numpy FollowerSet: the reference form of a group's round
    (:class:`netmrac.agent.rounds.RoundCore`; nodes use the generated
    :class:`~netmrac.agent.straight_line.StraightLineCore`, held equal to this one).

    Parameters
    ----------
    configs : sequence of AgentConfig
        The members, each as its node validated it (same controller, dt and Delta).

    Attributes
    ----------
    ids : list of int
        The members' agent ids, in ``configs`` order (the rows of every array here).
    remote_y : list of int
        Agents outside the group whose y_j some member hears (the order of ``y_remote``).
    remote_e : list of int
        Agents outside the group that listen to a member (Laplacian error form: the order of
        ``e_remote``); empty with the local error form.
    """

    def __init__(self, configs: Sequence):
        first = configs[0]
        self.layout = lay = GroupLayout.of(configs)
        self.ids, self.remote_y, self.remote_e = lay.ids, lay.remote_y, lay.remote_e
        self.laplacian = lay.laplacian
        self.weights, self.weights_into = lay.weights, lay.weights_into
        self.leader_weights = lay.leader_weights
        self.set = FollowerSet([c.follower for c in configs], first.ctrl)
        self.dt, self.substeps = first.dt, first.substeps
        G = len(self.ids)
        self.names = sample_names(self.set.p, self.set.has_xi)
        self._stepper = self.set.stepper(self.dt)
        self._stepper.load(self.set.q0)
        self.q = self._stepper.q          # the members' state, advanced in place
        self._y_all = np.zeros(self.weights.shape[1])
        self._e_all = np.zeros(self.weights_into.shape[1])
        self._ref = np.zeros(G)
        self.round = 0

    @classmethod
    def from_scenario(cls, scenario, ids: Sequence[int]) -> "GroupCore":
        """The core of agents ``ids`` of ``scenario``, via the ROS parameters their nodes get."""
        from netmrac.agent.params import agent_configs
        return cls(agent_configs(scenario, ids))

    def outputs(self) -> np.ndarray:
        """y_i of every member at the current round (Eq. 1)."""
        return self.set.outputs(self.q)

    def errors(self, y_remote: Sequence[float], y_leader: float) -> np.ndarray:
        """e_i of every member at the current round (Eq. 3); keeps ref for :meth:`step`."""
        G = len(self.ids)
        self._y_all[:G] = self.outputs()
        self._y_all[G:] = y_remote
        self._ref[:] = neighbour_reference(self.weights, self._y_all, self.leader_weights,
                                           y_leader)
        return self._y_all[:G] - self._ref

    def step(self, r: float, y_remote: Sequence[float], y_leader: float,
             e_remote: Sequence[float] = (), *, advance: bool = True) -> np.ndarray:
        """Take round k's held inputs, return the members' round-k samples (a row each, in
        :func:`sample_names` order) and advance to round k + 1 (not with ``advance=False``)."""
        e = self.errors(y_remote, y_leader)
        G = len(self.ids)
        out = None
        if self.laplacian:                    # g_i = e_i - sum_k w_ki e_k (Eq. 22)
            self._e_all[:G] = e
            self._e_all[G:] = e_remote
            out = out_neighbour_term(self.weights_into, self._e_all)
        c = self.set.round_constants(r, self._ref, out)
        y, u, theta, xi = self.set.sample(self.q, c)
        g = e - out if out is not None else e
        parts = [y[:, None], e[:, None], u[:, None], g[:, None], theta]
        rows = np.hstack(parts + ([xi] if xi is not None else []))
        if advance:
            st = self._stepper
            st.set_constants(c)
            with np.errstate(all="ignore"):      # divergence is reported by diverged()
                for _ in range(self.substeps):
                    st.step()
            self.round += 1
        return rows

    def diverged(self) -> int | None:
        """The id of the first member whose state is non-finite or huge, else None."""
        q = self.q
        if np.abs(q).max() < DIVERGENCE_BOUND:
            return None
        col = int(np.flatnonzero(~(np.abs(q) < DIVERGENCE_BOUND))[0])
        return self.ids[self.set.agent_of_column(col)]
