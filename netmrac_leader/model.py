"""The leader's known stable reference model W_ell(s) (Eq. 2), integrated with RK4.

For a linear model the four RK4 stages collapse into x_{k+1} = M x_k + G0 r(t) + G1 r(t + h/2)
+ G2 r(t + h): exactly the classical RK4 step, evaluated with three small products.
"""
from __future__ import annotations

import numpy as np

from netmrac.model.transfer import TransferFunction, controllable_canonical

from netmrac.model.reference import Reference


class LeaderModel:
    """State of W_ell(s) driven by r(t); ``output()`` is y_ell = k_ell C_ell x_ell."""

    def __init__(self, tf: TransferFunction, reference: Reference, dt: float, x0=None):
        self.tf, self.reference, self.dt = tf, reference, dt
        A, B, self.C = controllable_canonical(tf)
        self.A, self.B = A, B
        hA = dt * A
        n = A.shape[0]
        eye = np.eye(n)
        # RK4 on x' = A x + B r: k1 = A x + B r0, k2 = A(x + h/2 k1) + B r_half, ...
        self.M = eye + hA + hA @ hA / 2 + hA @ hA @ hA / 6 + hA @ hA @ hA @ hA / 24
        hB = dt * B
        self.G0 = (eye / 6 + hA / 6 + hA @ hA / 12 + hA @ hA @ hA / 24) @ hB
        self.G1 = (2 * eye / 3 + hA / 3 + hA @ hA / 12) @ hB
        self.G2 = hB / 6
        self.x = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float).copy()
        self.t = 0.0
        self.step_index = 0

    def output(self) -> float:
        return float(self.C @ self.x)

    def _forcing(self, steps: int) -> np.ndarray:
        """G0 r(t) + G1 r(t + h/2) + G2 r(t + h) for the next ``steps`` steps (steps x n)."""
        times = (self.step_index + np.arange(steps + 1)) * self.dt
        r = self.reference(times)
        r_half = self.reference(times[:-1] + 0.5 * self.dt)
        return (np.outer(r[:-1], self.G0) + np.outer(r_half, self.G1)
                + np.outer(r[1:], self.G2))

    def integrate(self, steps: int, *, record_every: int = 0) -> np.ndarray | None:
        """Advance ``steps`` RK4 steps of size dt (r evaluated at the stage times).

        With ``record_every = k`` returns y_l before the run and after every k steps.
        """
        forcing = self._forcing(steps)
        x, M, C = self.x, self.M, self.C
        record = [] if record_every else None
        for k in range(steps):
            if record_every and k % record_every == 0:
                record.append(C.dot(x))
            x = M.dot(x) + forcing[k]
        if record_every:
            record.append(C @ x)
        self.x = x
        self.step_index += steps
        self.t = self.step_index * self.dt
        return None if record is None else np.array(record)

    def outputs_every(self, rounds: int, substeps: int, *, past_last: bool = True) -> np.ndarray:
        """y_l now and after every ``substeps`` steps: ``rounds`` values (a block of rounds).

        The model ends one round past the last value, or at it with ``past_last=False`` (the
        run's final round); the same steps as :meth:`advance` a round at a time.
        """
        steps = (rounds if past_last else rounds - 1) * substeps
        return self.integrate(steps, record_every=substeps)[:rounds]

    def stage_outputs(self, steps: int) -> np.ndarray:
        """y_l at the four RK4 stages (t, t + h/2, t + h/2, t + h) of the next ``steps`` steps.

        These are the leader's values in an RK4 step of any ODE that contains it (the
        continuous coupling of :mod:`netmrac.sim.continuous`); advances like :meth:`advance`.
        Returns a (steps x 4) array.
        """
        start = self.step_index
        forcing = self._forcing(steps)
        X = np.empty((steps + 1, self.x.size))
        X[0] = self.x
        for k in range(steps):
            X[k + 1] = self.M.dot(X[k]) + forcing[k]
        self.x = X[-1].copy()
        self.step_index += steps
        self.t = self.step_index * self.dt
        X = X[:-1]
        h, A, B = self.dt, self.A, self.B
        times = (start + np.arange(steps)) * h
        r0, r_half = self.reference(times), self.reference(times + 0.5 * h)
        k1 = X @ A.T + np.outer(r0, B)
        s2 = X + 0.5 * h * k1
        k2 = s2 @ A.T + np.outer(r_half, B)
        s3 = X + 0.5 * h * k2
        k3 = s3 @ A.T + np.outer(r_half, B)
        s4 = X + h * k3
        return np.stack([X, s2, s3, s4], axis=1) @ self.C
