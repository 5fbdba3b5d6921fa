"""Many scenarios in one integration: the cells of a table advance together.

:func:`simulate_batch` gives, per scenario, what :func:`netmrac.sim.network.simulate` gives
(to ~1e-12 relative), at a fraction of the cost: scenarios that share a controller design,
reference, leader and timing are stacked into ONE :class:`~netmrac.agent.dynamics.FollowerSet`
(the one implementation of the follower equations), coupled through the block-diagonal
adjacency of their graphs (Eq. 3) and advanced round by round together. Different designs
(e.g. the three tuners of Table T2) form separate groups.

With ``timing.coupling: continuous`` the stacked set is integrated as one ODE
(:class:`~netmrac.sim.continuous.ContinuousCoupling`; the block-diagonal coupling keeps the
scenarios apart); the coupling is part of the timing, so the two never share a group.

A scenario that diverges is retired at that round (its states set to zero) so that it cannot
disturb the others; it yields the :class:`~netmrac.base.errors.RunError` that ``simulate``
would raise.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Callable, Sequence

import numpy as np
import scipy.sparse as sp

from netmrac.agent.core import controller_params, follower_params
from netmrac.agent.coupling import neighbour_reference, round_constant_map
from netmrac.agent.dynamics import FollowerSet
from netmrac.agent.impairments import NetworkLinks, scenario_links
from netmrac.base.errors import RunError

from netmrac.sim.continuous import ContinuousCoupling, leader_stages
from netmrac.model.defaults import DIVERGENCE_BOUND
from netmrac.sim.network import _diverged, leader_outputs, trajectory_from_states
from netmrac.sim.trajectory import Trajectory

MAX_GROUP_BYTES = 2**29   # recorded states per group (rounds x state size x 8 bytes)

Progress = Callable[[int, int], None]


def group_key(scenario) -> tuple:
    """Scenarios with equal keys can share one FollowerSet and one leader.

    A network-wide normalisation (N sums eta over the whole set) couples the agents of a set,
    so such a scenario is kept alone.
    """
    ctrl = controller_params(scenario)
    if ctrl.tuner == "gradient":                 # beta and mu do not enter Eq. 22
        ctrl = replace(ctrl, beta=1.0, mu=0.0)
    alone = id(scenario) if scenario.norm_scope == "network" else None
    return ctrl, scenario.reference, scenario.leader, scenario.timing, alone


def simulate_batch(scenarios: Sequence, *, errors: str = "raise",
                   summarise: Callable[[Trajectory], Any] | None = None,
                   progress: Progress | None = None) -> list:
    """Simulate every scenario; results in input order.

    Parameters
    ----------
    scenarios : sequence of Scenario
    errors : ``"raise"`` (raise the first RunError, like ``simulate``) or ``"return"`` (put the
        RunError of a diverged scenario in its place).
    summarise : optional function applied to each Trajectory before it is kept (e.g. its
        norms), so that long sweeps do not hold every trajectory in memory.
    progress : optional ``progress(done, total)`` callback, called every few hundred rounds.

    Returns
    -------
    list of Trajectory (or ``summarise(trajectory)``) or RunError
    """
    from netmrac.base.errors import ConfigError, quote
    from netmrac.model.scenario import require_scenario

    if errors not in ("raise", "return"):
        raise ConfigError("simulate_batch", "errors", f"is {quote(errors)}", "'raise' | 'return'")
    for name, value in (("summarise", summarise), ("progress", progress)):
        if value is not None and not callable(value):
            raise ConfigError("simulate_batch", name, f"is {quote(value)}, not callable",
                              "a function, or None")
    if isinstance(scenarios, (str, bytes)) or not hasattr(scenarios, "__iter__"):
        raise ConfigError("simulate_batch", "scenarios", f"is {quote(scenarios)}",
                          "a list of Scenario")
    scenarios = list(scenarios)
    for index, s in enumerate(scenarios):
        require_scenario(s, "simulate_batch", f"scenarios[{index}]")
    groups: dict[tuple, list[int]] = {}
    for index, s in enumerate(scenarios):
        groups.setdefault(group_key(s), []).append(index)
    chunks = [chunk for members in groups.values()
              for chunk in _chunks([scenarios[i] for i in members], members)]
    total = sum(chunk[0].timing.rounds for chunk, _ in chunks)
    results: list = [None] * len(scenarios)
    done = 0
    for chunk, indices in chunks:
        report = None if progress is None else (lambda k, d=done: progress(d + k, total))
        for index, result in zip(indices, _Group(chunk).run(report, summarise)):
            results[index] = result
        done += chunk[0].timing.rounds
    if errors == "raise":
        for result in results:
            if isinstance(result, RunError):
                raise result
    return results


def _chunks(members: list, indices: list[int]) -> list[tuple[list, list[int]]]:
    """Split a group so that its recorded states stay within MAX_GROUP_BYTES."""
    rows = members[0].timing.rounds + 1
    per_agent = 8 * rows * (4 * members[0].regressor_size)      # generous: x, z, w, theta, xi
    out, cur, cur_idx, size = [], [], [], 0
    for s, i in zip(members, indices):
        if cur and size + s.m * per_agent > MAX_GROUP_BYTES:
            out.append((cur, cur_idx))
            cur, cur_idx, size = [], [], 0
        cur.append(s)
        cur_idx.append(i)
        size += s.m * per_agent
    return out + [(cur, cur_idx)] if cur else out


@dataclass
class _Member:
    """Where one scenario sits in the stacked set: its agents and state columns."""

    scenario: Any
    offset: int
    columns: np.ndarray
    single: FollowerSet            # the scenario's own set: same layout, for its trajectory
    diverged: RunError | None = None


class _Group:
    """Scenarios of one group key stacked into one FollowerSet with block-diagonal coupling.

    The set's round constants are affine in the state for perfect links (one sparse product
    per round whatever the batch size, :class:`~netmrac.agent.coupling.RoundConstantMap`).
    Impaired links add what the agents hear wrongly: ref += dy, out += de - W^T dy
    (netmrac.agent.impairments).
    """

    def __init__(self, scenarios: list):
        ctrl = controller_params(scenarios[0])
        self.fs = fs = FollowerSet([follower_params(a) for s in scenarios for a in s.agents],
                                   ctrl)
        self.timing = scenarios[0].timing
        self.laplacian = ctrl.error_form == "laplacian"
        self.W = sp.block_diag([s.graph.adjacency for s in scenarios], format="csr")
        self.W_into = self.W.T.tocsr()
        self.a_l = np.concatenate([s.graph.leader_weights for s in scenarios])
        # the set's own matrices (round_constants, outputs), held sparse: they grow with the batch
        Kh, self.output_map = sp.csr_array(fs.held_input_map), sp.csr_array(fs.output_map)
        m = fs.count                       # agents of the whole batch
        self.Kref, self.Kout = Kh[:, 1:1 + m], Kh[:, 1 + m:]
        self.map = round_constant_map(fs, self.W, self.a_l, self.laplacian)
        self.members, offset = [], 0
        links = []
        for s in scenarios:
            single = FollowerSet([follower_params(a) for a in s.agents], ctrl)
            self.members.append(_Member(s, offset, self._columns(offset, s.m), single))
            links += scenario_links(s, offset, fs.count)
            offset += s.m
        self.links = NetworkLinks(fs.count, self.timing.rounds, links) if links else None
        self.first = scenarios[0]          # its leader, reference and timing are the group's
        self.continuous = self.timing.coupling == "continuous"
        self._stages = leader_stages(self.first) if self.continuous else None
        self.coupling = (ContinuousCoupling(fs, self.W, self.a_l, self.laplacian, self._stages,
                                            self.timing) if self.continuous else None)

    def _advance(self, k: int, q: np.ndarray, r: np.ndarray, y_l: np.ndarray) -> np.ndarray:
        """The set's state after round k."""
        tm = self.timing
        if self.continuous:
            return self.coupling.advance(q, k * tm.substeps, tm.substeps)
        return self.fs.advance(q, self._constants(k, q, r, y_l), tm.dt, tm.substeps)

    def _advance_alone(self, mb: _Member, k: int, q: np.ndarray, r, y_l) -> np.ndarray:
        """Member ``mb``'s state after round k, integrated without the others."""
        tm = self.timing
        if self.continuous:
            s = mb.scenario
            alone = ContinuousCoupling(mb.single, s.graph.adjacency, s.graph.leader_weights,
                                       self.laplacian, self._stages, tm)
            return alone.advance(q[mb.columns], k * tm.substeps, tm.substeps)
        c = self._constants(k, q, r, y_l)
        return mb.single.advance(q[mb.columns], self._single_constants(mb, c), tm.dt,
                                 tm.substeps)

    def _columns(self, offset: int, m: int) -> np.ndarray:
        """State columns of agents offset..offset+m-1: [x, z, w] block, theta (, xi)."""
        fs = self.fs
        cols = [np.arange(offset * fs.local_size, (offset + m) * fs.local_size)]
        for start in ([fs.ns, fs.ns + fs.gain_size] if fs.has_xi else [fs.ns]):
            cols.append(start + np.arange(offset * fs.p, (offset + m) * fs.p))
        return np.concatenate(cols)

    def _constants(self, k: int, q: np.ndarray, r: np.ndarray, y_l: np.ndarray) -> np.ndarray:
        """Round-k held inputs of every agent (Eq. 3, Eq. 22) as the set's constant term."""
        c = self.map.at(q, r[k], y_l[k])
        if self.links is None:
            return c
        y = self.output_map @ q + self.fs.output_offset
        dy = self.links.reference_deviation(k, y, y_l[k])
        c += self.Kref @ dy
        if self.laplacian:
            e_heard = y - neighbour_reference(self.W, y, self.a_l, y_l[k]) - dy
            c += self.Kout @ (self.links.error_deviation(k, e_heard) - self.W_into @ dy)
        return c

    def run(self, progress: Callable[[int], None] | None, summarise) -> list:
        fs, tm = self.fs, self.timing
        r, y_l = leader_outputs(self.first)
        K = tm.rounds
        Q = np.empty((K + 1, fs.nq))
        q = fs.q0.copy()
        dead = np.zeros(fs.nq, bool)
        with np.errstate(all="ignore"):
            for k in range(K + 1):
                Q[k] = q
                if k == K:
                    break
                q_next = self._advance(k, q, r, y_l)
                if dead.any():
                    q_next[dead] = 0.0
                if not np.abs(q_next).max() < DIVERGENCE_BOUND:
                    q_next = self._retire(k, q, q_next, Q, dead, r, y_l)
                q = q_next
                if progress is not None and k % 500 == 0:
                    progress(k)
        if progress is not None:
            progress(K)
        out = []
        for mb in self.members:
            if mb.diverged is not None:
                out.append(mb.diverged)
                continue
            traj = trajectory_from_states(mb.scenario, mb.single, Q[:, mb.columns], r, y_l)
            out.append(traj if summarise is None else summarise(traj))
        return out

    def _retire(self, k, q, q_next, Q, dead, r, y_l) -> np.ndarray:
        """Round k left the bound for some scenarios: record their RunError, zero them.

        Each live scenario whose block is bad is re-advanced alone from its round-k state, so
        that a non-finite value of one scenario reaching another through a dense product
        cannot retire a healthy one.
        """
        for mb in self.members:
            if mb.diverged is not None:
                continue
            block = q_next[mb.columns]
            if np.abs(block).max() < DIVERGENCE_BOUND:
                continue
            alone = self._advance_alone(mb, k, q, r, y_l)
            if np.abs(alone).max() < DIVERGENCE_BOUND:
                q_next[mb.columns] = alone
                continue
            rows = np.vstack((Q[:k + 1, mb.columns], alone))
            try:
                _diverged(mb.scenario, mb.single, rows)
            except RunError as exc:
                mb.diverged = exc
            dead[mb.columns] = True
            q_next[mb.columns] = 0.0
        return q_next

    def _single_constants(self, mb: _Member, c: np.ndarray) -> np.ndarray:
        """The rows of the stacked constants ``c`` that belong to member ``mb``."""
        return c[self.fs.constant_rows(np.arange(mb.offset, mb.offset + mb.scenario.m))]
