"""Continuous coupling: the paper's continuous-time network as one ODE, with classical RK4.

The sampled coupling (:mod:`netmrac.sim.network`) holds what an agent hears over a round,
which is what a distributed node knows, and a first-order (O(Delta)) discretisation of the
paper's network. Here every RK4 stage of step dt sees every signal at its own time and state:
r(t), y_l(t), the neighbours' y_j(t) and, with the Laplacian error form, the two-hop term
sum_k w_ki e_k(t) (Eqs. 3, 22), so the whole network is integrated at RK4's (fourth) order.
Delta then only sets how often the state is recorded.

Nothing of the follower equations is repeated: a stage's coupling is the
:class:`~netmrac.agent.coupling.RoundConstantMap` of the set evaluated at the stage's state,
written into the :class:`~netmrac.agent.integrator.RK4Stepper` before each of its four
evaluations. The leader does not depend on the followers; its RK4 stage values (those of the
joint ODE) come from :meth:`netmrac.leader.model.LeaderModel.stage_outputs`.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from netmrac.agent.coupling import round_constant_map
from netmrac.agent.dynamics import FollowerSet
from netmrac.agent.integrator import RK4Stepper
from netmrac.leader.model import LeaderModel

BLOCK_VALUES = 2**21      # floats of the precomputed input-only stage constants per block


def leader_stages(scenario) -> tuple[np.ndarray, np.ndarray]:
    """r and y_l at the four RK4 stage times of every step (steps x 4 each)."""
    tm = scenario.timing
    steps = tm.rounds * tm.substeps
    t = np.arange(steps)[:, None] * tm.dt + np.array([0.0, 0.5, 0.5, 1.0]) * tm.dt
    leader = LeaderModel(scenario.leader, scenario.reference, tm.dt)
    return scenario.reference(t), leader.stage_outputs(steps)


class ContinuousCoupling:
    """Integrates a :class:`FollowerSet` whose agents hear each other continuously.

    Parameters
    ----------
    fs : FollowerSet
        The agents (one scenario's, or a batch stacked block-diagonally).
    weights, leader_weights : array
        A_m of the set (dense or sparse) and diag(A_l) (Eq. 3).
    laplacian : bool
        Error form (L_m^T e)_i of Eq. 22 (adds the two-hop term).
    stages : (r, y_l)
        :func:`leader_stages` of the scenario (shared by the scenarios of a batch).
    timing : Timing
        dt and the steps per recorded round (Delta / dt).
    """

    def __init__(self, fs: FollowerSet, weights, leader_weights, laplacian: bool, stages,
                 timing):
        self.fs, self.timing = fs, timing
        self.r_stage, self.yl_stage = stages
        cmap = round_constant_map(fs, weights, leader_weights, laplacian)
        M = sp.csr_array(cmap.M[:, :fs.ns])               # y depends on x only
        # the state part M s of the coupling joins the set's linear part K s; the rest,
        # cb + kr r + kl y_l, changes with the stage time only
        self.stepper = st = RK4Stepper(fs, timing.dt, coupling=M,
                                       stage_constants=self._stage)
        scale = st.row_scale
        self.rows = varying = np.flatnonzero((cmap.kr != 0) | (cmap.kl != 0))
        self._cb = (scale * cmap.cb)[varying]
        self._kr, self._kl = (scale * cmap.kr)[varying], (scale * cmap.kl)[varying]
        st.constants[...] = scale * cmap.cb               # rows that never change
        self._constants = st.constants
        self._block_len = max(16, BLOCK_VALUES // (4 * max(1, varying.size)))
        self._block_first = -1
        self._block = np.empty(0)
        self._row = 0                                     # index of (step, stage) in the block

    def _fill_block(self, first: int) -> None:
        """cb + kr r + kl y_l of the varying rows for every stage of steps first.. (element-wise:
        a BLAS product here would wake its threads, which then compete with the loop)."""
        rows = slice(first, first + self._block_len)
        r, yl = self.r_stage[rows].ravel(), self.yl_stage[rows].ravel()
        outer = np.multiply.outer
        self._block = self._cb + outer(r, self._kr) + outer(yl, self._kl)
        self._block_first = first

    def _stage(self, stage: int) -> None:
        """Write the time-dependent coupling of RK4 stage ``stage`` into the stepper."""
        self._constants[self.rows] = self._block[self._row + stage]

    def advance(self, q: np.ndarray, step_index: int, steps: int) -> np.ndarray:
        """``steps`` RK4 steps from state ``q`` at step ``step_index``; the new state."""
        st = self.stepper
        st.load(q)
        self.run(step_index, steps)
        return st.q.copy()

    def run(self, step_index: int, steps: int) -> None:
        """``steps`` RK4 steps of the stepper's state (:attr:`stepper.q`, in place)."""
        step, length = self.stepper.step, self._block_len
        for n in range(step_index, step_index + steps):
            first = n - n % length
            if first != self._block_first:
                self._fill_block(first)
            self._row = 4 * (n - first)
            step()
