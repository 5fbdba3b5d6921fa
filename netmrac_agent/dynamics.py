"""Closed-loop dynamics of a set of followers, compiled once into a few matrix products.

This is the one implementation of the follower equations. A ROS node compiles the set {i}
(its own agent); the in-process network simulation compiles all m agents. Within a
communication round the neighbour information is held (zero-order hold), so for a round the
set evolves autonomously:

    plant      x_i'   = A_i x_i + B_i (u_i + v_u)            y_i = C_i x_i + v_y     (Eq. 1)
    filters    z_i'   = Lambda z_i + vartheta (u_i [+ v_u])                          (Eq. 14)
               w_i'   = Lambda w_i + vartheta y_i                                    (Eq. 15)
    regressor  eta_i  = [r, z_i, w_i, y_i (, 1)],  u_i = theta_i^T eta_i             (Eq. 16a)
    error      e_i    = y_i - sum_j w_ij y_j - w_il y_l   (D = I)                    (Eq. 3)
               g_i    = e_i (local)  or  (L_m^T e)_i = e_i - sum_k w_ki e_k          (Eq. 22)
    tuner      theta_i', xi_i' from netmrac.agent.tuners, N = 1 + mu eta^T eta       (Eqs. 22-35)

Notation
--------
======================  ==========================  =========================================
symbol (code)           shape                       meaning
======================  ==========================  =========================================
m (``count``)           --                          agents of the set (a node: 1)
n (``order``)           --                          plant order (states per plant)
n - 1 (``nf``)          --                          filter order (Eqs. 13-15)
p (``p``)               --                          regressor size 2n (+ 1 with bias)
Delta, dt               --                          round length; RK4 step (Delta = k dt)
x_i                     (n,)                        plant state, controllable canonical (Eq. 1)
z_i, w_i (omega_i)      (n - 1,)                    input and output filter states (14-15)
s = [x_i, z_i, w_i]     (``ns`` = m (n + 2(n-1)),)  the linear states, agent by agent
theta_i                 (p,)                        adaptive gains (Eq. 16a)
xi_i                    (p,)                        high-order tuner states (Eqs. 33-35)
q = [s, theta, xi]      (``nq``,)                   the set's state
eta_i                   (p,)                        regressor [r, z_i, w_i, y_i (, 1)] (16a)
u_i = theta_i^T eta_i   --                          control input (Eq. 16a)
y_i, y_l                --                          follower / leader output (Eqs. 1-2)
e_i                     --                          consensus error (Eq. 3)
g_i                     --                          adaptation error: e_i or (L_m^T e)_i (22)
N_i                     --                          normaliser 1 + mu eta^T eta (Eqs. 33-35)
h = [r, ref, out]       (1 + 2m,)                   held inputs of a round (below)
K (``linear_map``)      (rows, ns)                  s -> [eta; g factor; linear part of s']
c_0 (``base_constants``)  (rows,)                   constant part of the round constants
K_h (``held_input_map``)  (rows, 1 + 2m)            h -> round constants: c(h) = c_0 + K_h h
B_S (``input_map``)     (ns, m p)                   theta * eta -> s' (u through B, vartheta)
C_y (``output_map``)    (m, nq)                     q -> y (plus ``output_offset`` v_y)
U (``norm_sums``/mu)    (m or 1, m p)               eta * eta -> N - 1 (per agent / network)
======================  ==========================  =========================================

``ref_i = sum_j w_ij y_j + w_il y_l`` and ``out_i = sum_k w_ki e_k`` (used only with the
Laplacian error form) are what agent i hears in a round. Stacking the states, every linear
relation is one matrix: ``K s + c(h)`` yields [eta; -gamma sign(k_p) g_i (a row per agent);
linear part of s'], and the bilinear terms are element-wise products. The RK4 stepper
integrates in preallocated buffers, so an RK4 stage is ~9 numpy calls whatever m is (dense
matrices for small sets, sparse for large; :mod:`netmrac.agent.integrator`). A round's
constants c(h) are affine in what the agents hear
(:func:`netmrac.agent.coupling.round_constant_map` for the whole network).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import scipy.sparse as sp

from netmrac.agent.filters import filter_matrices
from netmrac.model.transfer import TransferFunction, controllable_canonical
from netmrac.agent.tuners import TUNER_RATES, uses_norm, uses_xi

SPARSE_ABOVE = 300   # plant+filter states beyond which sparse products beat dense ones


@dataclass(frozen=True, kw_only=True)
class FollowerParams:
    """What the simulator knows about one follower (the controller only uses sign(k_p))."""

    plant: TransferFunction
    x0: Sequence[float]
    input_disturbance: float
    output_disturbance: float
    theta0: Sequence[float]

    @property
    def kp_sign(self) -> float:
        """sign(k_p) (Assumption 1)."""
        return self.plant.kp_sign


@dataclass(frozen=True, kw_only=True)
class ControllerParams:
    """Controller design shared by the set: filters, tuner, error form, normalisation."""

    filter_poles: Sequence[float]
    filter_input: str          # "applied" (z driven by u + v_u, Eq. 14) | "commanded" (by u)
    tuner: str                 # gradient | ht1 | ht2
    gamma: float
    beta: float
    mu: float
    error_form: str            # local | laplacian
    norm_scope: str            # agent | network
    bias: bool


class FollowerSet:
    """Compiled dynamics of ``len(followers)`` agents sharing one controller design.

    Held inputs are passed per round as arrays ``r`` (scalar), ``ref`` (n_agents) and ``out``
    (n_agents; used only with the Laplacian error form).
    """

    def __init__(self, followers: Sequence[FollowerParams], ctrl: ControllerParams):
        self.ctrl = ctrl
        self.count = len(followers)
        Lam, vartheta = filter_matrices(list(ctrl.filter_poles))
        nf = Lam.shape[0]
        orders = [f.plant.order for f in followers]
        self.order = orders[0]
        if any(o != self.order for o in orders):
            raise ValueError("a FollowerSet needs plants of one order")
        n, count = self.order, self.count
        self.local_size = n + 2 * nf                         # x, z, w per agent
        self.p = 2 * n + int(ctrl.bias)                      # regressor size (Eq. 16a)
        ns, npar = count * self.local_size, count * self.p
        self.ns, self.gain_size = ns, npar                   # m (n + 2 nf) and m p
        self.has_xi = uses_xi(ctrl.tuner)
        self.nq = ns + npar * (2 if self.has_xi else 1)
        rows = npar + count + ns                             # [eta; g-factor; s' linear]
        K = np.zeros((rows, self.nq))
        c0 = np.zeros(rows)
        Kh = np.zeros((rows, 1 + 2 * count))                 # h = [r, ref_1.., out_1..]
        BS = np.zeros((ns, npar))
        Cy = np.zeros((count, self.nq))
        cy = np.zeros(count)
        q0 = np.zeros(self.nq)
        lap = 1.0 if ctrl.error_form == "laplacian" else 0.0
        for a, f in enumerate(followers):
            A, B, C = controllable_canonical(f.plant)
            xs = a * self.local_size                         # column of x_a
            zs, ws = xs + n, xs + n + nf
            e0, g0 = a * self.p, npar + a                    # rows of eta_a and of g-factor
            s0 = npar + count + xs                           # rows of x_a'
            vu, vy = f.input_disturbance, f.output_disturbance
            # output y_a = C x_a + v_y
            Cy[a, xs:xs + n] = C
            cy[a] = vy
            # regressor eta_a = [r, z, w, y (, 1)]                         (Eq. 16a)
            Kh[e0, 0] = 1.0
            K[e0 + 1:e0 + 1 + nf, zs:zs + nf] = np.eye(nf)
            K[e0 + 1 + nf:e0 + 1 + 2 * nf, ws:ws + nf] = np.eye(nf)
            K[e0 + 1 + 2 * nf, xs:xs + n] = C
            c0[e0 + 1 + 2 * nf] = vy
            if ctrl.bias:
                c0[e0 + self.p - 1] = 1.0
            # the factor -gamma sign(k_p) g_a of the gradient direction          (Eq. 22)
            scale = -ctrl.gamma * f.kp_sign
            K[g0, xs:xs + n] = scale * C
            c0[g0] = scale * vy
            Kh[g0, 1 + a] = -scale                           # - ref_a        (Eq. 3)
            Kh[g0, 1 + count + a] = -scale * lap             # - sum_k w_ka e_k (L_m^T e)
            # plant x' = A x + B (u + v_u)                                    (Eq. 1)
            K[s0:s0 + n, xs:xs + n] = A
            c0[s0:s0 + n] = B * vu
            BS[xs:xs + n, e0:e0 + self.p] = B[:, None]
            # filters z' = Lam z + vartheta (u [+ v_u]), w' = Lam w + vartheta y (Eqs. 14-15)
            if nf:
                K[s0 + n:s0 + n + nf, zs:zs + nf] = Lam
                BS[zs:zs + nf, e0:e0 + self.p] = vartheta[:, None]
                if ctrl.filter_input == "applied":
                    c0[s0 + n:s0 + n + nf] = vartheta * vu
                K[s0 + n + nf:s0 + n + 2 * nf, ws:ws + nf] = Lam
                K[s0 + n + nf:s0 + n + 2 * nf, xs:xs + n] = np.outer(vartheta, C)
                c0[s0 + n + nf:s0 + n + 2 * nf] = vartheta * vy
            q0[xs:xs + n] = f.x0
            q0[ns + e0:ns + e0 + self.p] = f.theta0
            if self.has_xi:
                q0[ns + npar + e0:ns + npar + e0 + self.p] = f.theta0   # xi(0) = theta(0)
        # sums of the regressor entries of each agent: u_i = theta_i^T eta_i, and N
        entry_sums = np.kron(np.eye(count), np.ones((1, self.p)))
        # N = 1 + mu * (sum of eta^2 over the agent, or over the whole network)
        norm_rows = entry_sums if ctrl.norm_scope == "agent" else np.ones((1, npar))
        # only s = [x, z, w] enters the linear part: the gain columns of K are zero
        K = np.ascontiguousarray(K[:, :ns])
        self.sparse = ns > SPARSE_ABOVE
        self.linear_map_dense, self.input_map, self.base_constants = K, BS, c0
        self.held_input_map, self.output_map, self.output_offset = Kh, Cy, cy
        self.linear_map = sp.csr_array(K) if self.sparse else K
        self.norm_sums = ctrl.mu * norm_rows          # N - 1 = (mu U)(eta * eta), one row per N
        self._entry_sums = sp.csr_array(entry_sums) if self.sparse else entry_sums
        self.rows = rows
        self.q0 = q0
        self._rates = TUNER_RATES[ctrl.tuner]
        # N = 1 exactly when mu = 0: then it is not computed (HT2 = HT1 there)
        self._needs_norm = uses_norm(ctrl.tuner) and ctrl.mu != 0.0
        self._steppers: dict = {}
        self._unit_rate = None

    # -- per round -------------------------------------------------------------------------
    def round_constants(self, r: float, ref: np.ndarray, out: np.ndarray | None = None):
        """The constant term c(h) of ``K s + c`` for one round of held inputs."""
        if out is None:
            out = np.zeros(self.count)
        return self.base_constants + self.held_input_map @ np.concatenate(((r,), ref, out))

    def outputs(self, q: np.ndarray) -> np.ndarray:
        """y_i = C_i x_i + v_y for every agent of the set (Eq. 1)."""
        return self.output_map.dot(q) + self.output_offset

    def constant_rows(self, agents: np.ndarray) -> np.ndarray:
        """Rows of the round constants that belong to the set's agents ``agents`` (0-based)."""
        eta = (agents[:, None] * self.p + np.arange(self.p)).ravel()
        s = (agents[:, None] * self.local_size + np.arange(self.local_size)).ravel()
        return np.concatenate((eta, self.gain_size + agents, self.gain_size + self.count + s))

    def agent_of_column(self, col: int) -> int:
        """The set's agent (0-based) that state column ``col`` of ``q`` belongs to."""
        if col < self.ns:
            return col // self.local_size
        return ((col - self.ns) % self.gain_size) // self.p

    # -- dynamics --------------------------------------------------------------------------
    def derivative(self, q: np.ndarray, c: np.ndarray) -> np.ndarray:
        """dq/dt for held-input constants ``c`` (see the module docstring)."""
        from netmrac.agent.integrator import ScaledRate

        if self._unit_rate is None:
            self._unit_rate = ScaledRate(self, 1.0)
        return self._unit_rate.evaluate(q, c)

    def stepper(self, dt: float):
        """The (cached) :class:`~netmrac.agent.integrator.RK4Stepper` of this set, step ``dt``."""
        from netmrac.agent.integrator import RK4Stepper

        st = self._steppers.get(dt)
        if st is None:
            st = self._steppers[dt] = RK4Stepper(self, dt)
        return st

    def advance(self, q: np.ndarray, c: np.ndarray, dt: float, steps: int) -> np.ndarray:
        """``steps`` classical RK4 steps of size dt with the round's held inputs."""
        st = self.stepper(dt)
        st.load(q)
        st.set_constants(c)
        for _ in range(steps):
            st.step()
        return st.q.copy()

    def sample(self, q: np.ndarray, c: np.ndarray):
        """(y, u, theta, xi) of one state ``q`` with round constants ``c`` (cheap, per round)."""
        npar, ns, count, p = self.gain_size, self.ns, self.count, self.p
        eta = self.linear_map[:npar].dot(q[:ns]) + c[:npar]
        theta = q[ns:ns + npar]
        u = self._entry_sums.dot(theta * eta)            # u_i = theta_i^T eta_i (Eq. 16a)
        xi = q[ns + npar:].reshape(count, p) if self.has_xi else None
        return self.output_map.dot(q) + self.output_offset, u, theta.reshape(count, p), xi

    # -- signals for recording ---------------------------------------------------------------
    def signals(self, Q: np.ndarray, r: np.ndarray) -> dict[str, np.ndarray]:
        """Per-sample signals from states ``Q`` (K x nq) and the reference ``r`` (K,).

        The regressor rows of the round constants hold r (and constants) only, so eta needs
        nothing of what the agents heard.

        Returns y, u (K x count), eta, theta and xi (K x count x p; xi None for gradient).
        """
        npar, ns, count, p = self.gain_size, self.ns, self.count, self.p
        eta_c = self.base_constants[:npar] + np.multiply.outer(r, self.held_input_map[:npar, 0])
        eta = (Q[:, :ns] @ self.linear_map_dense[:npar].T + eta_c).reshape(-1, count, p)
        theta = Q[:, ns:ns + npar].reshape(-1, count, p)
        return {"y": Q @ self.output_map.T + self.output_offset, "u": (theta * eta).sum(axis=2), "eta": eta,
                "theta": theta,
                "xi": Q[:, ns + npar:].reshape(-1, count, p) if self.has_xi else None}
