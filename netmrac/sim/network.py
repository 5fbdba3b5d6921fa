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

import numpy as np
import scipy.sparse as sp

from netmrac.agent.core import controller_params, follower_params
from netmrac.agent.coupling import (consensus_error, neighbour_reference, out_neighbour_term,
                                    round_constant_map)
from netmrac.agent.dynamics import FollowerSet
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
    y = leader.advance(tm.rounds * tm.substeps, record_every=tm.substeps)
    t = np.arange(tm.rounds + 1) * tm.delta
    return scenario.reference(t), y


def simulate(scenario, progress=None) -> Trajectory:
    """Simulate ``scenario`` in process; raise RunError naming agent and time on divergence.

    ``progress(done, total)`` (rounds), if given, is called every few hundred rounds."""
    from netmrac.model.scenario import require_scenario

    tm = require_scenario(scenario, "simulate").timing
    fs = FollowerSet([follower_params(a) for a in scenario.agents], controller_params(scenario))
    W = scenario.graph.adjacency
    a_l = scenario.graph.leader_weights
    W_into = W.T
    laplacian = scenario.error_form == "laplacian"
    r, y_l = leader_outputs(scenario)
    K = tm.rounds
    Q = np.empty((K + 1, fs.nq))
    q = fs.q0.copy()
    zeros = np.zeros(fs.count)
    with np.errstate(all="ignore"):      # a diverging run is reported by _diverged
        if tm.coupling == "continuous":
            _run_continuous(scenario, fs, Q, q, W, a_l, laplacian, progress)
        else:
            _run_rounds(scenario, fs, Q, q, W, W_into, a_l, r, y_l, laplacian, zeros, progress)
    if not (Q.max() < DIVERGENCE_BOUND and Q.min() > -DIVERGENCE_BOUND):   # NaN fails too
        _diverged(scenario, fs, Q)
    if progress is not None:
        progress(K, K)
    return trajectory_from_states(scenario, fs, Q, r, y_l)


def trajectory_from_states(scenario, fs: FollowerSet, Q: np.ndarray, r: np.ndarray,
                           y_l: np.ndarray) -> Trajectory:
    """The in-process :class:`Trajectory` of the states ``Q`` (rounds x nq) of ``fs``.

    The recorded signals (eta, u) depend on the state and r only, not on what the agents
    heard, so they are rebuilt in bulk from ``Q`` and ``r``.
    """
    return _trajectory(scenario, fs, Q, r, y_l, "inprocess")


def _run_rounds(scenario, fs, Q, q, W, W_into, a_l, r, y_l, laplacian, zeros,
                progress=None) -> None:
    """Fill Q with the state at every round; on divergence the rows after it are NaN."""
    tm = scenario.timing
    K, substeps = tm.rounds, tm.substeps
    st = fs.stepper(tm.dt)
    st.load(q)
    q, step = st.q, st.step
    links = NetworkLinks.for_scenario(scenario) if scenario.impairments != "none" else None
    if links is None or links.empty:
        constants = _perfect_link_constants(fs, st, W, a_l, laplacian, r, y_l)
    else:
        constants = _impaired_link_constants(fs, st, links, W, W_into, a_l, r, y_l, laplacian,
                                             zeros)

    def advance_round(k):
        constants(k)
        for _ in range(substeps):
            step()

    _record_rounds(Q, q, K, advance_round, progress)


def _run_continuous(scenario, fs, Q, q, W, a_l, laplacian, progress=None) -> None:
    """Fill Q with the state every Delta of the network integrated as one ODE."""
    tm = scenario.timing
    K, substeps = tm.rounds, tm.substeps
    coupling = ContinuousCoupling(fs, W, a_l, laplacian, leader_stages(scenario), tm)
    coupling.stepper.load(q)
    _record_rounds(Q, coupling.stepper.q, K, lambda k: coupling.run(k * substeps, substeps),
                   progress)


def _record_rounds(Q, q, rounds, advance_round, progress=None) -> None:
    """Q[k] = q at every round k = 0..rounds, ``advance_round(k)`` (in place on q) between;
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
            advance_round(k)


def _perfect_link_constants(fs, st, W, a_l, laplacian, r, y_l):
    """Round k's constants as one product with the state (:class:`RoundConstantMap`), written
    scaled into the stepper; the parts that depend on r and y_l only are made in blocks."""
    cmap = round_constant_map(fs, W, a_l, laplacian)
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


def _impaired_link_constants(fs, st, links, W, W_into, a_l, r, y_l, laplacian, zeros):
    """Round k's constants from what the agents hear through their lossy, delayed links."""
    q = st.q

    def constants(k):
        y = fs.outputs(q)
        ref = neighbour_reference(W, y, a_l, y_l[k]) + links.reference_deviation(k, y, y_l[k])
        out = zeros
        if laplacian:
            out = out_neighbour_term(W_into, y - ref) + links.error_deviation(k, y - ref)
        st.set_constants(fs.round_constants(r[k], ref, out))
    return constants


def _diverged(scenario, fs: FollowerSet, Q: np.ndarray) -> None:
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
