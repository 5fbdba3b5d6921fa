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
    tuner      theta_i', xi_i' from netmrac_agent.tuners, N = 1 + mu eta^T eta       (Eqs. 22-35)

with held inputs h = (r, ref_i = sum_j w_ij y_j + w_il y_l, out_i = sum_k w_ki e_k). Stacking
the states q = [s, theta, xi] (s = all [x_i, z_i, w_i]), every linear relation is one matrix:
``K q + c(h)`` yields [eta; -gamma sign(k_p) g (per entry); linear part of s'], and the
bilinear terms are element-wise products. That keeps an RK4 stage at ~10 numpy calls
whatever m is (dense matrices for small sets, sparse for large).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import scipy.sparse as sp

from .filters import filter_matrices
from .plant import TransferFunction, controllable_canonical
from .tuners import TUNER_RATES, uses_norm, uses_xi

SPARSE_ABOVE = 300   # plant+filter states beyond which sparse products beat dense ones


@dataclass(frozen=True)
class FollowerParams:
    """What the simulator knows about one follower (the controller only uses sign(k_p))."""

    plant: TransferFunction
    x0: Sequence[float]
    input_disturbance: float
    output_disturbance: float
    theta0: Sequence[float]
    kp_sign: float


@dataclass(frozen=True)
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
        self.n = orders[0]
        if any(o != self.n for o in orders):
            raise ValueError("a FollowerSet needs plants of one order")
        n, count = self.n, self.count
        self.local_size = n + 2 * nf                         # x, z, w per agent
        self.p = 2 * n + int(ctrl.bias)                      # regressor size (Eq. 16a)
        ns, npar = count * self.local_size, count * self.p
        self.ns, self.np = ns, npar
        self.has_xi = uses_xi(ctrl.tuner)
        self.nq = ns + npar * (2 if self.has_xi else 1)
        rows = 2 * npar + ns                                 # [eta; g-forcing; s' linear]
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
            e0, g0 = a * self.p, npar + a * self.p           # rows of eta_a and of g-forcing
            s0 = 2 * npar + xs                               # rows of x_a'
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
            # forcing factor -gamma sign(k_p) g_a, one row per regressor entry  (Eq. 22)
            scale = -ctrl.gamma * f.kp_sign
            gr = slice(g0, g0 + self.p)
            K[gr, xs:xs + n] = scale * C
            c0[gr] = scale * vy
            Kh[gr, 1 + a] = -scale                           # - ref_a        (Eq. 3)
            Kh[gr, 1 + count + a] = -scale * lap             # - sum_k w_ka e_k (L_m^T e)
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
        # N = 1 + mu * (sum of eta^2 over the agent, or over the whole network)
        if ctrl.norm_scope == "agent":
            Mn = ctrl.mu * np.kron(np.eye(count), np.ones((self.p, self.p)))
        else:
            Mn = np.full((npar, npar), ctrl.mu)
        # only s = [x, z, w] enters the linear part: the gain columns of K are zero
        K = np.ascontiguousarray(K[:, :ns])
        self._sparse = ns > SPARSE_ABOVE
        conv = (lambda M: sp.csr_array(M)) if self._sparse else (lambda M: M)
        self.K, self.BS, self.Mn = conv(K), conv(BS), conv(Mn)
        self.K_dense, self.c0, self.Kh, self.Cy, self.cy = K, c0, Kh, Cy, cy
        self.q0 = q0
        self._rates = TUNER_RATES[ctrl.tuner]
        self._beta = ctrl.beta
        self._needs_norm = uses_norm(ctrl.tuner)
        self._derivative = self._make_derivative()

    # -- per round -------------------------------------------------------------------------
    def round_constants(self, r: float, ref: np.ndarray, out: np.ndarray | None = None):
        """The constant term c(h) of ``K q + c`` for one round of held inputs."""
        if out is None:
            out = np.zeros(self.count)
        return self.c0 + self.Kh @ np.concatenate(((r,), ref, out))

    def outputs(self, q: np.ndarray) -> np.ndarray:
        """y_i = C_i x_i + v_y for every agent of the set (Eq. 1)."""
        return self.Cy @ q + self.cy

    # -- dynamics --------------------------------------------------------------------------
    def derivative(self, q: np.ndarray, c: np.ndarray) -> np.ndarray:
        """dq/dt for held-input constants ``c`` (see the module docstring)."""
        return self._derivative(q, c)

    def _make_derivative(self):
        """The derivative as a closure over its matrices and slices (an RK4 stage is ~10 numpy
        calls, so attribute look-ups are a visible share of it)."""
        K, BS, Mn, rates, beta = self.K, self.BS, self.Mn, self._rates, self._beta
        s_part, theta_part, xi_part = slice(0, self.ns), slice(self.ns, self.ns + self.np), \
            slice(self.ns + self.np, None)
        eta_rows, g_rows, s_rows = slice(0, self.np), slice(self.np, 2 * self.np), \
            slice(2 * self.np, None)
        concatenate = np.concatenate

        if not self.has_xi:
            def derivative(q, c):
                v = K @ q[s_part] + c
                eta = v[eta_rows]
                # u_i = theta_i^T eta_i enters through B and vartheta; theta' = -gamma sgn g eta
                return concatenate((v[s_rows] + BS @ (q[theta_part] * eta), v[g_rows] * eta))
            return derivative

        needs_norm = self._needs_norm

        def derivative(q, c):
            v = K @ q[s_part] + c
            eta = v[eta_rows]
            theta = q[theta_part]
            norm = 1.0 + Mn @ (eta * eta) if needs_norm else 1.0
            dtheta, dxi = rates(v[g_rows] * eta, theta, q[xi_part], norm, beta)
            return concatenate((v[s_rows] + BS @ (theta * eta), dtheta, dxi))
        return derivative

    def advance(self, q: np.ndarray, c: np.ndarray, dt: float, steps: int) -> np.ndarray:
        """``steps`` classical RK4 steps of size dt with the round's held inputs."""
        f = self._derivative
        half, sixth = 0.5 * dt, dt / 6.0
        for _ in range(steps):
            k1 = f(q, c)
            k2 = f(q + half * k1, c)
            k3 = f(q + half * k2, c)
            k4 = f(q + dt * k3, c)
            q = q + sixth * (k1 + 2.0 * (k2 + k3) + k4)
        return q

    def sample(self, q: np.ndarray, c: np.ndarray):
        """(y, u, theta, xi) of one state ``q`` with round constants ``c`` (cheap, per round)."""
        npar, ns, count, p = self.np, self.ns, self.count, self.p
        eta = self.K[:npar] @ q[:ns] + c[:npar]
        theta = q[ns:ns + npar]
        u = (theta * eta).reshape(count, p).sum(axis=1)
        xi = q[ns + npar:].reshape(count, p) if self.has_xi else None
        return self.Cy @ q + self.cy, u, theta.reshape(count, p), xi

    # -- signals for recording ---------------------------------------------------------------
    def signals(self, Q: np.ndarray, r: np.ndarray) -> dict[str, np.ndarray]:
        """Per-sample signals from states ``Q`` (K x nq) and the reference ``r`` (K,).

        The regressor rows of the round constants hold r (and constants) only, so eta needs
        nothing of what the agents heard.

        Returns y, u (K x count), eta, theta and xi (K x count x p; xi None for gradient).
        """
        npar, ns, count, p = self.np, self.ns, self.count, self.p
        eta_c = self.c0[:npar] + np.multiply.outer(r, self.Kh[:npar, 0])
        eta = (Q[:, :ns] @ self.K_dense[:npar].T + eta_c).reshape(-1, count, p)
        theta = Q[:, ns:ns + npar].reshape(-1, count, p)
        return {"y": Q @ self.Cy.T + self.cy, "u": (theta * eta).sum(axis=2), "eta": eta,
                "theta": theta,
                "xi": Q[:, ns + npar:].reshape(-1, count, p) if self.has_xi else None}
