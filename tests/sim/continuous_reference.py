"""An independent continuous-time formulation of the paper's network, for the tests only.

The whole network is ONE ODE  X' = F(t, X)  with X = [x_l, x_i, z_i, omega_i, theta_i (, xi_i)]
over all agents i, written directly from the paper (nothing of netmrac's dynamics, coupling,
filter, tuner, leader or reference code is used; a scenario only supplies plants, gains,
weights, theta(0) and x0, and r(t) is written here from the file's ``reference`` section):

    leader     x_l' = A_l x_l + B_l r(t),   y_l = C_l x_l                               (Eq. 2)
    plant      x_i' = A_i x_i + B_i (u_i + v_u,i),   y_i = C_i x_i + v_y,i               (Eq. 1)
    filters    z_i' = Lam z_i + vt (u_i [+ v_u,i]),  omega_i' = Lam omega_i + vt y_i     (Eqs. 13-15)
    regressor  eta_i = [r, z_i, omega_i, y_i (, 1)],  u_i = theta_i^T eta_i              (Eq. 16a)
    error      e_i = y_i - sum_j w_ij y_j - w_il y_l                                     (Eq. 3)
               g_i = e_i  or  (L_m^T e)_i = e_i - sum_k w_ki e_k                         (Eq. 22)
    gradient   theta_i' = -gamma sgn(k_p,i) g_i eta_i                                    (Eq. 22)
    HT1        xi_i' = -gamma sgn g_i eta_i,      theta_i' = -beta N (theta_i - xi_i)    (Eqs. 34-35)
    HT2        xi_i' = -gamma sgn g_i eta_i / N,  theta_i' = -beta (theta_i - xi_i)      (Eq. 33)
               N = 1 + mu eta_i^T eta_i (agent) or 1 + mu sum_j eta_j^T eta_j (network)

Every signal (r, y_l, the neighbours' y_j, the two-hop sum) is taken at the ODE's own time.
``hold`` replaces the coupling inputs (r, ref_i = sum_j w_ij y_j + w_il y_l, out_i =
sum_k w_ki e_k) of the followers by values frozen at the start of a round, which is the
sampled network a distributed system computes (the leader keeps integrating with r(t)).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp


def reference_signal(spec):
    """r(t) from a scenario file's ``reference`` mapping (step, square, sine, sines)."""
    kind, offset, amplitude = spec["kind"], spec.get("offset", 0.0), spec.get("amplitude", 0.0)
    if kind == "step":
        start = spec.get("start", 0.0)
        return lambda t: offset + (amplitude if t >= start else 0.0)
    if kind == "square":
        period = spec["period"]
        return lambda t: offset + (amplitude if t % period < period / 2 else -amplitude)
    waves = [(c["amplitude"], c["frequency_hz"], c.get("phase", 0.0))
             for c in ([spec] if kind == "sine" else spec["components"])]
    return lambda t: offset + sum(a * math.sin(2 * math.pi * f * t + phase)
                                  for a, f, phase in waves)


def canonical(num, den):
    """Controllable canonical form of a strictly proper, monic-denominator transfer function."""
    den = np.asarray(den, float)
    n = den.size - 1
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = -den[1:][::-1]
    B = np.zeros(n)
    B[-1] = 1.0
    C = np.zeros(n)
    c = np.asarray(num, float)[::-1]
    C[:c.size] = c
    return A, B, C


class ReferenceNetwork:
    """The paper's network as one ODE (see the module docstring)."""

    def __init__(self, s):
        self.s = s
        self.r = reference_signal(s.data["reference"])
        self.m = m = s.m
        self.W = np.asarray(s.graph.adjacency, float)
        self.a_l = np.asarray(s.graph.leader_weights, float)
        self.Al, self.Bl, self.Cl = canonical(s.leader.num, s.leader.den)
        self.nl = self.Al.shape[0]
        plants = [canonical(a.plant.num, a.plant.den) for a in s.agents]
        self.A = np.array([p[0] for p in plants])          # m x n x n
        self.B = np.array([p[1] for p in plants])          # m x n
        self.C = np.array([p[2] for p in plants])          # m x n
        self.n = n = self.A.shape[1]
        poles = list(s.filter_poles)
        self.nf = nf = len(poles)
        coeffs = np.poly(poles) if nf else np.ones(1)
        self.Lam = np.zeros((nf, nf))
        self.vt = np.zeros(nf)
        if nf:
            self.Lam[:-1, 1:] = np.eye(nf - 1)
            self.Lam[-1, :] = -coeffs[1:][::-1]
            self.vt[-1] = 1.0
        self.vu = np.array([a.input_disturbance for a in s.agents])
        self.vy = np.array([a.output_disturbance for a in s.agents])
        self.sgn = np.array([np.sign(a.plant.num[0]) for a in s.agents])
        self.p = p = 2 * n + int(s.bias)
        self.kind = s.tuner.kind
        self.gamma, self.beta, self.mu = s.tuner.gamma, s.tuner.beta, s.tuner.mu
        self.laplacian = s.error_form == "laplacian"
        self.network_norm = s.norm_scope == "network"
        self.applied = s.filter_input == "applied"
        self.has_xi = self.kind != "gradient"
        sizes = [self.nl, m * n, m * nf, m * nf, m * p] + ([m * p] if self.has_xi else [])
        self.cuts = np.cumsum(sizes)[:-1]
        self.size = int(sum(sizes))
        th0 = np.array([a.theta0 for a in s.agents], float)
        parts = [np.zeros(self.nl), np.array([a.x0 for a in s.agents], float).ravel(),
                 np.zeros(m * nf), np.zeros(m * nf), th0.ravel()]
        self.X0 = np.concatenate(parts + ([th0.ravel()] if self.has_xi else []))

    # -- pieces -----------------------------------------------------------------------------
    def split(self, X):
        m, n, nf, p = self.m, self.n, self.nf, self.p
        parts = np.split(X, self.cuts)
        xl, x = parts[0], parts[1].reshape(m, n)
        z, w = parts[2].reshape(m, nf), parts[3].reshape(m, nf)
        th = parts[4].reshape(m, p)
        xi = parts[5].reshape(m, p) if self.has_xi else None
        return xl, x, z, w, th, xi

    def outputs(self, X):
        """(y_l, y) of a state."""
        xl, x = self.split(X)[:2]
        return self.Cl @ xl, np.einsum("ij,ij->i", self.C, x) + self.vy

    def coupling(self, t, X):
        """(r, ref, out) at time t from the state X: what the followers hear (Eqs. 3, 22)."""
        yl, y = self.outputs(X)
        ref = self.W @ y + self.a_l * yl
        out = self.W.T @ (y - ref)
        return self.r(t), ref, out

    def rhs(self, t, X, held=None):
        """dX/dt; ``held = (r, ref, out)`` freezes the followers' inputs (sampled network)."""
        xl, x, z, w, th, xi = self.split(X)
        r_now = self.r(t)
        r, ref, out = self.coupling(t, X) if held is None else held
        y = np.einsum("ij,ij->i", self.C, x) + self.vy
        cols = [np.full((self.m, 1), r), z, w, y[:, None]]
        if self.s.bias:
            cols.append(np.ones((self.m, 1)))
        eta = np.hstack(cols)
        u = np.sum(th * eta, axis=1)
        e = y - ref
        g = e - out if self.laplacian else e
        dxl = self.Al @ xl + self.Bl * r_now
        dx = np.einsum("ijk,ik->ij", self.A, x) + self.B * (u + self.vu)[:, None]
        uf = u + self.vu if self.applied else u
        dz = z @ self.Lam.T + np.outer(uf, self.vt)
        dw = w @ self.Lam.T + np.outer(y, self.vt)
        grad = -self.gamma * (self.sgn * g)[:, None] * eta
        ee = np.sum(eta * eta, axis=1)
        N = (1.0 + self.mu * (ee.sum() if self.network_norm else ee))
        N = np.broadcast_to(N, (self.m,))[:, None]
        if self.kind == "gradient":
            dth, rest = grad, []
        elif self.kind == "ht1":
            dth, rest = -self.beta * N * (th - xi), [grad]
        else:
            dth, rest = -self.beta * (th - xi), [grad / N]
        return np.concatenate([dxl, dx.ravel(), dz.ravel(), dw.ravel(), dth.ravel()]
                              + [v.ravel() for v in rest])

    def record(self, Xs):
        """y (K x m) and theta (K x m x p) of states Xs (K x size)."""
        y = np.array([self.outputs(X)[1] for X in Xs])
        th = np.array([self.split(X)[4] for X in Xs])
        return y, th

    # -- integrators ------------------------------------------------------------------------
    def rk4(self, dt: float, delta: float, duration: float, *, hold: bool = False,
            bound: float = np.inf):
        """Classical RK4 with step dt, states every delta; ``hold``: the sampled network.

        Stops at the first recorded state beyond ``bound`` (or non-finite): then the last row
        is that state, at time ``(len - 1) * delta``.
        """
        sub = int(round(delta / dt))
        rounds = int(round(duration / delta))
        X = self.X0.copy()
        out = [X.copy()]
        for k in range(rounds):
            t0 = k * delta
            held = self.coupling(t0, X) if hold else None
            for j in range(sub):
                t = t0 + j * dt
                k1 = self.rhs(t, X, held)
                k2 = self.rhs(t + dt / 2, X + dt / 2 * k1, held)
                k3 = self.rhs(t + dt / 2, X + dt / 2 * k2, held)
                k4 = self.rhs(t + dt, X + dt * k3, held)
                X = X + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            out.append(X.copy())
            if not np.abs(X).max() <= bound:
                break
        return np.array(out)

    def dop853(self, times, rtol: float = 1e-12, atol: float = 1e-12):
        """The continuous-time solution at ``times`` (scipy DOP853, tight tolerances)."""
        sol = solve_ivp(self.rhs, (times[0], times[-1]), self.X0, method="DOP853",
                        t_eval=times, rtol=rtol, atol=atol)
        assert sol.success, sol.message
        return sol.y.T
