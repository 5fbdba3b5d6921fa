"""The whole network in one process, with either coupling of ``timing.coupling``.

**sampled**: each round of length Delta every agent holds r, y_l and its neighbours' outputs at
t_k (what a node that hears them every Delta knows) and advances with RK4 of step dt. This is
what every distributed run is checked against, and a first-order (O(Delta)) discretisation of
the paper's continuous-time network. **continuous**: the network as one ODE, every RK4 stage
seeing every signal at its own time (:mod:`netmrac.sim.continuous`); Delta only sets the
records. The equations are those of :mod:`netmrac.agent.dynamics`, compiled for all m agents
at once; the leader is :class:`netmrac.leader.model.LeaderModel`.

With an ``impairments:`` section the agents hear their neighbours through the lossy, delayed
links of :mod:`netmrac.agent.impairments` (the recorded e stays the true consensus error);
without one nothing of the impairment code runs.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netmrac.agent.core import controller_params
from netmrac.agent.coupling import (consensus_error, neighbour_reference, out_neighbour_term,
                                    round_constant_map)
from netmrac.agent.dynamics import AgentSet
from netmrac.agent.impairments import NetworkLinks
from netmrac.base.errors import RunError
from netmrac.leader.model import LeaderModel

from netmrac.model.defaults import DIVERGENCE_BOUND
from netmrac.model.metadata import run_metadata
from netmrac.sim.continuous import ContinuousCoupling, leader_stages
from netmrac.sim.trajectory import Trajectory

CONSTANT_BLOCK = 4096   # rounds whose input-only constants are made at once
CHECK_EVERY = 50         # rounds between divergence checks (a diverged state stays non-finite)
PROGRESS_EVERY = 500     # rounds between progress calls (a multiple of CHECK_EVERY)


def leader_outputs(scenario) -> tuple[np.ndarray, np.ndarray]:
    """r(t_k) and y_l(t_k) for every round k = 0..K (the leader depends on nobody)."""
    tm = scenario.timing
    leader = LeaderModel(scenario.leader, scenario.reference, tm.dt)
    y = leader.integrate(tm.rounds * tm.substeps, record_every=tm.substeps)
    t = np.arange(tm.rounds + 1) * tm.delta
    return scenario.reference(t), y


@dataclass(frozen=True)
class NetworkSetup:
    """What a simulation loop of one scenario works with, built once (:meth:`of`).

    ``fs`` is the AgentSet of all m agents, ``W`` = A_m and ``W_into`` = A_m^T (Eq. 3,
    Eq. 22), ``a_l`` the leader weights, ``r`` and ``y_l`` the leader's outputs at every
    round t_k (k = 0..K).
    """

    scenario: object
    fs: AgentSet
    W: np.ndarray
    W_into: np.ndarray
    a_l: np.ndarray
    r: np.ndarray
    y_l: np.ndarray

    @classmethod
    def of(cls, scenario) -> "NetworkSetup":
        W = scenario.graph.adjacency
        r, y_l = leader_outputs(scenario)
        return cls(scenario, AgentSet(scenario.agents, controller_params(scenario)), W, W.T,
                   scenario.graph.leader_weights, r, y_l)

    @property
    def laplacian(self) -> bool:
        return self.scenario.error_form == "laplacian"


def simulate(scenario, *, progress="auto") -> Trajectory:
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
    from netmrac.model.scenario import require_scenario

    tm = require_scenario(scenario, "simulate").timing
    progress = progress_callback(progress, "simulate")
    net = NetworkSetup.of(scenario)
    K = tm.rounds
    Q = np.empty((K + 1, net.fs.nq))
    with np.errstate(all="ignore"):      # a diverging run is reported by _diverged
        if tm.coupling == "continuous":
            _run_continuous(net, Q, progress)
        else:
            _run_rounds(net, Q, progress)
    if not (Q.max() < DIVERGENCE_BOUND and Q.min() > -DIVERGENCE_BOUND):   # NaN fails too
        _diverged(scenario, net.fs, Q)
    if progress is not None:
        progress(K, K)
    return trajectory_from_states(scenario, net.fs, Q, net.r, net.y_l)


def trajectory_from_states(scenario, fs: AgentSet, Q: np.ndarray, r: np.ndarray,
                           y_l: np.ndarray) -> Trajectory:
    """The in-process :class:`Trajectory` of the states ``Q`` (rounds x nq) of ``fs``.

    The recorded signals (eta, u) depend on the state and r only, not on what the agents
    heard, so they are rebuilt in bulk from ``Q`` and ``r``.
    """
    return _trajectory(scenario, fs, Q, r, y_l, "inprocess")


def _run_rounds(net: NetworkSetup, Q, progress=None) -> None:
    """Fill Q with the state at every round; on divergence the rows after it are NaN."""
    scenario, fs = net.scenario, net.fs
    tm = scenario.timing
    st = fs.stepper(tm.dt)
    st.load(fs.q0)
    step, substeps = st.step, tm.substeps
    links = NetworkLinks.for_scenario(scenario) if scenario.impairments != "none" else None
    if links is None or links.empty:
        constants = _perfect_link_constants(net, st)
    else:
        constants = _impaired_link_constants(net, st, links)

    def round_of_steps(k):
        constants(k)
        for _ in range(substeps):
            step()

    _record_rounds(Q, st.q, tm.rounds, round_of_steps, progress)


def _run_continuous(net: NetworkSetup, Q, progress=None) -> None:
    """Fill Q with the state every Delta of the network integrated as one ODE."""
    scenario = net.scenario
    tm = scenario.timing
    substeps = tm.substeps
    coupling = ContinuousCoupling(net.fs, net.W, net.a_l, net.laplacian,
                                  leader_stages(scenario), tm)
    coupling.stepper.load(net.fs.q0)
    _record_rounds(Q, coupling.stepper.q, tm.rounds,
                   lambda k: coupling.run(k * substeps, substeps), progress)


def _record_rounds(Q, q, rounds, take_round, progress=None) -> None:
    """Q[k] = q at every round k = 0..rounds, ``take_round(k)`` (in place on q) between;
    checked every CHECK_EVERY rounds, the rows after a diverged one are NaN."""
    for k in range(rounds + 1):
        Q[k] = q
        if k % CHECK_EVERY == 0:
            if not np.abs(q).max() < DIVERGENCE_BOUND:
                Q[k + 1:] = np.nan
                return
            if progress is not None and k % PROGRESS_EVERY == 0:
                progress(k, rounds)
        if k < rounds:
            take_round(k)


def _perfect_link_constants(net: NetworkSetup, st):
    """Round k's constants as one product with the state (:class:`RoundConstantMap`), written
    scaled into the stepper; the parts that depend on r and y_l only are made in blocks."""
    fs, r, y_l = net.fs, net.r, net.y_l
    cmap = round_constant_map(fs, net.W, net.a_l, net.laplacian)
    scale = st.row_scale[:, None]
    M = sp.csr_array(cmap.M[:, :fs.ns].multiply(scale))   # y depends on x only
    out, s = st.constants, st.q[:fs.ns]
    if fs.sparse:
        def state_part():
            out[...] = M @ s
    else:
        M_dot = M.toarray().dot

        def state_part():
            M_dot(s, out)
    cb, kr, kl = (scale[:, 0] * v for v in (cmap.cb, cmap.kr, cmap.kl))
    block: dict = {}

    def constants(k):
        first = k - k % CONSTANT_BLOCK
        if block.get("first") != first:        # element-wise: a BLAS product here would wake
            block["first"] = first             # its threads, which then compete with the loop
            rows = slice(first, first + CONSTANT_BLOCK)
            outer = np.multiply.outer
            block["rows"] = cb + outer(r[rows], kr) + outer(y_l[rows], kl)
        state_part()
        np.add(out, block["rows"][k - first], out)
    return constants


def _impaired_link_constants(net: NetworkSetup, st, links):
    """Round k's constants from what the agents hear through their lossy, delayed links."""
    fs, q, W, a_l, r, y_l = net.fs, st.q, net.W, net.a_l, net.r, net.y_l
    zeros = np.zeros(fs.count)

    def constants(k):
        y = fs.outputs(q)
        ref = neighbour_reference(W, y, a_l, y_l[k]) + links.reference_deviation(k, y, y_l[k])
        out = zeros
        if net.laplacian:
            out = out_neighbour_term(net.W_into, y - ref) + links.error_deviation(k, y - ref)
        st.set_constants(fs.round_constants(r[k], ref, out))
    return constants


def _diverged(scenario, fs: AgentSet, Q: np.ndarray) -> None:
    bad_round = int(np.argmax(~(np.abs(Q) < DIVERGENCE_BOUND).all(axis=1)))
    bad_cols = np.flatnonzero(~(np.abs(Q[bad_round]) < DIVERGENCE_BOUND))
    col = int(bad_cols[0])
    agent = fs.agent_of_column(col) + 1
    t = bad_round * scenario.timing.delta
    from netmrac.model.advice import scenario_advice

    raise RunError(f"{scenario.source}: the run diverged: agent {agent} has a non-finite or "
                   f"huge state (> {DIVERGENCE_BOUND:g}) at t = {t:.4g} s; "
                   f"{scenario_advice(scenario)}")


def _trajectory(scenario, fs, Q, r, y_l, mode) -> Trajectory:
    tm = scenario.timing
    sig = fs.signals(Q, r)
    y = sig["y"]
    e = consensus_error(scenario.graph.adjacency, scenario.graph.leader_weights, y, y_l)
    extra = {"xi": sig["xi"]} if sig["xi"] is not None else {}
    t = np.arange(tm.rounds + 1) * tm.delta
    return Trajectory(t=t, r=r, y_leader=y_l, y=y, e=e, u=sig["u"], theta=sig["theta"],
                      agent_ids=tuple(a.id for a in scenario.agents),
                      layers=scenario.graph.layers, meta=run_metadata(scenario, mode),
                      extra=extra, scenario=scenario)
