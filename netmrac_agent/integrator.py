"""Classical RK4 of a :class:`~netmrac.agent.dynamics.FollowerSet`, in preallocated buffers.

The set's rate ``f(q)`` (the module docstring of :mod:`netmrac.agent.dynamics`) is evaluated
scaled by the stage factor dt/2 (:class:`ScaledRate`), so that a stage is one evaluation and
one addition; :class:`RK4Stepper` combines four of them. The in-process simulation, the batch
simulation, the continuous coupling and the numpy core of a node all integrate with it; the
straight-line round of :mod:`netmrac.agent.straight_line` follows its stages term by term.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

RK4_WEIGHTS = np.array([1.0, 2.0, 2.0, 1.0]) / 3.0
"""q' = q + (a1 + 2 a2 + 2 a3 + a4) / 3 with the stages' scaled rates a_j = (dt/2) f."""


class ScaledRate:
    """``scale * f(state)`` of a set, evaluated into preallocated buffers.

    The rows of the round constants that are not regressor rows, B, vartheta and beta are
    multiplied by ``scale`` once (the RK4 stepper uses dt/2, so that a stage is one evaluation
    and one addition). The constant term rides on the matrix product: the state buffers carry
    a leading 1 and the first column of [c | K] holds the constants.
    """

    def __init__(self, fs, scale: float, coupling=None):
        self.fs = fs
        rows, ns, npar = fs.rows, fs.ns, fs.gain_size
        self.row_scale = np.full(rows, float(scale))
        self.row_scale[:npar] = 1.0
        K = fs.linear_map_dense
        if coupling is not None:                 # continuous coupling: its state part
            K = K + sp.csr_array(coupling).toarray()
        K = K * self.row_scale[:, None]
        BS = scale * fs.input_map
        # [1 | mu U]: N = 1 + mu eta^T eta from [1, eta * eta] in one product
        norm_sums = np.hstack((np.ones((fs.norm_sums.shape[0], 1)), fs.norm_sums))
        if fs.sparse:
            self.constants = consts = np.zeros(rows)
            Ks, BSs, norm_rows = sp.csr_array(K), sp.csr_array(BS), sp.csr_array(norm_sums)

            def kdot(x, out):
                np.add(Ks @ x[1:], consts, out)

            def bdot(x, out):
                out[...] = BSs @ x

            def ndot(x, out):
                out[...] = norm_rows @ x
        else:
            KcT = np.empty((1 + ns, rows))       # [c | K] transposed: row 0 holds c
            KcT[0] = 0.0
            KcT[1:] = K.T
            self.constants = KcT[0]
            kdot, bdot, ndot = KcT.T.dot, BS.dot, norm_sums.dot
        self._products = kdot, bdot, ndot
        self.beta = np.array(scale * fs.ctrl.beta)   # 0-d: the cheapest operand of a ufunc

    def set_constants(self, c: np.ndarray) -> None:
        """Take the round constants ``c`` of :meth:`FollowerSet.round_constants`."""
        np.multiply(c, self.row_scale, self.constants)

    def bind(self, mem: np.ndarray, out: np.ndarray):
        """A no-argument function writing ``scale * f`` of the state ``mem[1:]`` into ``out``
        (``mem[0]`` must be 1)."""
        fs = self.fs
        ns, npar, count, p = fs.ns, fs.gain_size, fs.count, fs.p
        kdot, bdot, ndot = self._products
        s_aug = mem[:1 + ns]
        theta_flat = mem[1 + ns:1 + ns + npar]
        theta = theta_flat.reshape(count, p)
        xi = mem[1 + ns + npar:].reshape(count, p) if fs.has_xi else None
        d_s = out[:ns]
        d_theta = out[ns:ns + npar].reshape(count, p)
        d_xi = out[ns + npar:].reshape(count, p) if fs.has_xi else None
        v = np.empty(fs.rows)
        eta = v[:npar]
        eta2 = eta.reshape(count, p)
        step = v[npar:npar + count].reshape(count, 1)   # -gamma sign(k_p) g_i per agent
        lin = v[npar + count:]
        te, bs, tmp = np.empty(npar), np.empty(ns), np.empty((count, p))
        rates, beta = fs._rates, self.beta
        multiply, add = np.multiply, np.add

        if not fs._needs_norm:
            def rate():
                kdot(s_aug, v)                       # eta, g-factor, linear part of s'
                multiply(theta_flat, eta, te)        # u_i = theta_i^T eta_i ...
                bdot(te, bs)                         # ... through B and vartheta
                add(lin, bs, d_s)
                rates(step, eta2, theta, xi, None, beta, d_theta, d_xi, tmp)
            return rate

        ee_mem = np.ones(1 + npar)                   # [1, eta * eta]: N in one product
        ee = ee_mem[1:]
        norm = np.empty(fs.norm_sums.shape[0])
        norm2 = norm.reshape(-1, 1)

        def rate():
            kdot(s_aug, v)
            multiply(theta_flat, eta, te)
            bdot(te, bs)
            add(lin, bs, d_s)
            multiply(eta, eta, ee)
            ndot(ee_mem, norm)                       # N = 1 + mu eta^T eta
            rates(step, eta2, theta, xi, norm2, beta, d_theta, d_xi, tmp)
        return rate

    def evaluate(self, q: np.ndarray, c: np.ndarray) -> np.ndarray:
        """``scale * f(q)`` for round constants ``c`` as a new array (not for hot loops)."""
        mem = np.concatenate(((1.0,), q))
        out = np.empty(self.fs.nq)
        self.set_constants(c)
        self.bind(mem, out)()
        return out


class RK4Stepper:
    """Classical RK4 with step dt of a :class:`FollowerSet`, in preallocated buffers.

    With a_j = (dt/2) f(stage j): stages q, q + a1, q + a2, q + 2 a3, and
    q' = q + (a1 + 2 a2 + 2 a3 + a4) / 3. The state lives in :attr:`q` (a view, updated in
    place by :meth:`step`); :meth:`set_constants` takes a round's held inputs, or a caller
    that builds them itself writes ``row_scale * c`` into :attr:`constants`.

    Continuous coupling (:mod:`netmrac.sim.continuous`): ``coupling`` (rows x ns) adds the
    part of the constants that is linear in the state, ``coupling @ s``, to every stage's
    linear part, and ``stage_constants(j)`` is called before stage j = 0..3 to write the
    rest (what depends on the stage time only) into :attr:`constants`.
    """

    def __init__(self, fs, dt: float, coupling=None, stage_constants=None):
        self.dt = dt
        rate = ScaledRate(fs, 0.5 * dt, coupling)
        self.constants, self.row_scale = rate.constants, rate.row_scale
        self.set_constants = rate.set_constants
        q_mem, s_mem = np.zeros(1 + fs.nq), np.zeros(1 + fs.nq)
        q_mem[0] = s_mem[0] = 1.0
        self.q = q = q_mem[1:]
        stage = s_mem[1:]
        a = np.empty((4, fs.nq))
        a1, a2, a3 = a[0], a[1], a[2]
        weights = RK4_WEIGHTS
        f1, f2, f3, f4 = (rate.bind(q_mem, a[0]), rate.bind(s_mem, a[1]),
                          rate.bind(s_mem, a[2]), rate.bind(s_mem, a[3]))
        add, multiply, dot = np.add, np.multiply, np.dot
        if stage_constants is not None:
            f1, f2, f3, f4 = (_after(stage_constants, j, f) for j, f in
                              enumerate((f1, f2, f3, f4)))

        def step():
            f1()
            add(q, a1, stage)
            f2()
            add(q, a2, stage)
            f3()
            multiply(a3, 2.0, stage)
            add(stage, q, stage)
            f4()
            dot(weights, a, stage)
            add(q, stage, q)
        self.step = step

    def load(self, q: np.ndarray) -> None:
        np.copyto(self.q, q)


def _after(first, stage: int, rate):
    """``rate`` preceded by ``first(stage)``."""
    def evaluate():
        first(stage)
        rate()
    return evaluate
