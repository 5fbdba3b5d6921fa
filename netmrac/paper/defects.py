"""Numbers behind the paper's defects, each recomputed from a simulation or a small program.

1. Remark 3 says the constant disturbances are cancelled; with the matching gains frozen they
   are not (the filter H(s) = 1/(s + 1) has DC gain 1 and there is no integral action). A
   bias regressor makes them matchable; in the adaptive runs the adaptation rejects them.
2. Remark 4 asks for Q_a >= 2 I under P_a B_a = C_a^T; :func:`best_kyp_margin`, a small
   semidefinite program, shows the supremum of lambda_min(Q_a) is far below 2.
3. The identity of Eq. 20a / Remark 3 holds only for identical agents.
4. Lemma 2 uses k* = 1/k_p where Section 3 uses k* = k_l/k_p; only the latter matches.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
import yaml

from netmrac.graph.generators import make_graph
from netmrac.graph.graph import dump_graph_yaml
from netmrac.model.matching import theta_star
from netmrac.model.scenario import Scenario, build_scenario, paper_plant
from netmrac.model.transfer import controllable_canonical
from netmrac.paper.cells import base_data
from netmrac.sim.network import simulate


def _frozen(bias: bool, filter_input: str, theta: Sequence[float] | str,
            disturbed: bool = True, gamma: float = 1e-12, amplitude: float = 10.0,
            duration: float = 30.0) -> Scenario:
    """m = 1 with gains frozen (gamma = 1e-12) at ``theta``, T = 30 s (or as given)."""
    data = base_data()
    data.update(name="defect-check", graph="<generated star-1>",
                initial={"theta": theta if isinstance(theta, str) else [float(v) for v in theta]},
                tuner={"kind": "gradient", "gamma": gamma},
                reference={"kind": "step", "amplitude": amplitude},
                adaptation={"error": "local", "bias": bias},
                filter={"poles": [-1.0], "input": filter_input},
                timing={"dt": 0.001, "delta": 0.002, "duration": duration})
    if not disturbed:
        data["disturbance"] = {"input": 0.0, "output": 0.0}
    graph = make_graph("star", 1)
    return build_scenario(data, yaml.safe_dump(data), "<defect-check>", graph,
                          dump_graph_yaml(graph))


def closed_loop_matrices(plant, theta: Sequence[float], lam: float = -1.0):
    """(A_a, B_a, C_a) of Eqs. 17-18 for one agent with constant gains, n = 2, no disturbance.

    State [x, z, omega]; u = theta_r r + psi z + phi omega + tau y, y = C x; the input of
    B_a is the gain error term theta~^T eta (Eq. 17).
    """
    A, B, C = controllable_canonical(plant)
    _, psi, phi, tau = theta
    Aa = np.zeros((4, 4))
    Aa[:2, :2] = A + tau * np.outer(B, C)
    Aa[:2, 2], Aa[:2, 3] = B * psi, B * phi
    Aa[2, :2], Aa[2, 2], Aa[2, 3] = tau * C, lam + psi, phi
    Aa[3, :2], Aa[3, 3] = C, lam
    return Aa, np.array([B[0], B[1], 1.0, 0.0]), np.array([C[0], C[1], 0.0, 0.0])


def _controllable_basis(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Orthonormal basis of span{B, A B, A^2 B, ...} (Arnoldi, re-orthogonalised)."""
    scale = max(np.linalg.norm(A), 1.0)
    basis = [B / np.linalg.norm(B)]
    while len(basis) < A.shape[0]:
        q = A @ basis[-1]
        for _ in range(2):
            q = q - np.column_stack(basis) @ (np.column_stack(basis).T @ q)
        if np.linalg.norm(q) <= 1e-10 * scale:
            break
        basis.append(q / np.linalg.norm(q))
    return np.column_stack(basis)


def _max_min_eigenvalue(F0: np.ndarray, Fs: Sequence[np.ndarray],
                        gap: float = 1e-10) -> tuple[float, np.ndarray]:
    """max t subject to F0 + sum_k x_k F_k - t I >= 0, by a Newton log-barrier path.

    For each mu (divided by 10 from 1) damped Newton steps minimise
    -t - mu log det(F0 + sum x_k F_k - t I); the result is within n mu <= ``gap`` of the
    optimum (the barrier's duality gap). Needs a bounded problem.

    Returns
    -------
    t : float
        The optimum.
    x : ndarray
        The x that attains it.
    """
    n, k = F0.shape[0], len(Fs)
    directions = [*Fs, -np.eye(n)]
    cost = np.zeros(k + 1)
    cost[k] = -1.0

    def constraint(y):
        return F0 + sum(v * F for v, F in zip(y, directions))

    def objective(y, mu):
        try:
            chol = np.linalg.cholesky(constraint(y))
        except np.linalg.LinAlgError:             # not positive definite: outside
            return np.inf
        return cost @ y - 2.0 * mu * np.log(np.diag(chol)).sum()

    y = np.zeros(k + 1)
    y[k] = np.linalg.eigvalsh(F0).min() - 1.0
    mu = 1.0
    while n * mu > gap:
        for _ in range(200):
            S = [np.linalg.solve(constraint(y), F) for F in directions]
            grad = cost - mu * np.array([np.trace(a) for a in S])
            hess = mu * np.array([[np.sum(a * b.T) for b in S] for a in S])
            step = -np.linalg.solve(hess, grad)
            decrement = -grad @ step
            if decrement <= 1e-14:
                break
            a, f0 = 1.0, objective(y, mu)           # backtrack: stay inside, decrease enough
            while a >= 1e-12 and objective(y + a * step, mu) > f0 - 0.25 * a * decrement:
                a *= 0.5
            if a < 1e-12:                             # no progress left at this mu
                break
            y = y + a * step
        mu *= 0.1
    return float(y[k]), y[:k]


def best_kyp_margin(Aa: np.ndarray, Ba: np.ndarray, Ca: np.ndarray,
                    within: float = 1e-3) -> tuple[float, np.ndarray]:
    """sup lambda_min(Q) over P = P^T with P B_a = C_a^T, A_a^T P + P A_a = -Q (Remark 4).

    The supremum is not attained when (A_a, B_a) has an uncontrollable mode (for one agent
    at theta = theta*, s = -1): with V an orthonormal basis of the orthogonal
    complement of the controllable subspace span W, P + s V X V^T still satisfies
    P B_a = C_a^T and adds s V V^T to Q, so lambda_min(Q) tends to lambda_min(W^T Q W) as
    s grows, and never exceeds it. The supremum is therefore the maximum of
    lambda_min(W^T Q(P) W), a bounded semidefinite program over the free parameters of P
    (10 entries less the 4 equations of P B_a = C_a^T) solved by a Newton log-barrier path
    to a gap of 1e-10. Searching the unbounded problem directly chases P to infinity and
    stops where the optimiser's tolerances happen to stop it.

    Parameters
    ----------
    Aa, Ba, Ca : ndarray
        The closed loop of Eqs. 17-18 (:func:`closed_loop_matrices`).
    within : float
        How close to the supremum the returned P must come.

    Returns
    -------
    margin : float
        The supremum of lambda_min(Q).
    P : ndarray
        A P_a with P_a B_a = C_a^T and lambda_min(Q) >= margin - ``within``: the part that
        solves the reduced program plus the smallest power of 10 times V X V^T that gets there.
    """
    n = Aa.shape[0]
    iu = np.triu_indices(n)

    def sym(v):
        P = np.zeros((n, n))
        P[iu] = v
        return P + np.triu(P, 1).T

    def q_of(P):
        return -(Aa.T @ P + P @ Aa)

    basis = [sym(np.eye(len(iu[0]))[k]) for k in range(len(iu[0]))]
    M = np.array([Pk @ Ba for Pk in basis]).T         # P B = sum_k v_k (E_k B)
    p0 = np.linalg.lstsq(M, Ca, rcond=None)[0]
    null = np.linalg.svd(M)[2][np.linalg.matrix_rank(M):].T
    W = _controllable_basis(Aa, Ba)
    F0 = W.T @ q_of(sym(p0)) @ W
    Fk = np.array([W.T @ q_of(sym(null[:, j])) @ W for j in range(null.shape[1])])
    # keep the combinations of the free parameters that change W^T Q W (the others only
    # move P along V, which the reduction has already taken to infinity)
    _, sv, vt = np.linalg.svd(Fk.reshape(len(Fk), -1).T, full_matrices=False)
    effective = vt[sv > 1e-9 * sv[0]]
    margin, x = _max_min_eigenvalue(F0, [np.tensordot(d, Fk, 1) for d in effective])
    P = sym(p0 + null @ (effective.T @ x))
    if W.shape[1] == n:
        return margin, P
    V = np.linalg.svd(np.eye(n) - W @ W.T)[0][:, :n - W.shape[1]]
    V -= W @ (W.T @ V)                                # exactly orthogonal to B_a
    Lam = V.T @ Aa.T @ V                              # A_a^T V = V Lam
    k = len(Lam)
    X = np.linalg.solve(np.kron(np.eye(k), Lam) + np.kron(Lam, np.eye(k)),
                        -np.eye(k).ravel()).reshape(k, k)
    grow = V @ X @ V.T                                # q_of(grow) = V V^T
    for s in 10.0 ** np.arange(0, 13):
        if np.linalg.eigvalsh(q_of(P + s * grow)).min() >= margin - within:
            return margin, P + s * grow
    raise RuntimeError(f"no P within {within} of the margin {margin}")


def defect_evidence() -> list[str]:
    """One paragraph of numbers per defect of the paper (each recomputed here).

    Takes several seconds: a dozen m = 1 simulations of 30-60 s and the program of
    :func:`best_kyp_margin`.
    """
    lines = []
    # 1. Remark 3: constant disturbances are not cancelled by theta = theta*
    steady = {}
    for fin in ("applied", "commanded"):
        steady[fin] = float(simulate(_frozen(False, fin, "theta_star"), progress=None).e[-1, 0])
    star = list(_frozen(True, "applied", "theta_star").agents[0].theta_star)
    probe = [float(simulate(_frozen(True, "applied", star[:-1] + [b]), progress=None).e[-1, 0])
             for b in (0.0, 1.0)]
    b_star = -probe[0] / (probe[1] - probe[0])        # e is affine in the frozen bias gain
    fixed = float(simulate(_frozen(True, "applied", star[:-1] + [b_star]), progress=None).e[-1, 0])
    adapted = simulate(_frozen(False, "commanded", "zeros", gamma=0.95, amplitude=0.0,
                               duration=60.0), progress=None)
    tail = float(np.abs(adapted.e[adapted.t >= 50.0, 0]).max())
    lines.append(
        "Remark 3 (disturbance 'cancelled'): theta = theta* frozen, k = 9, v_u = 5, v_y = 0.5, "
        f"t = 30 s: steady e = {steady['applied']:.4f} (filter on u + v_u), "
        f"{steady['commanded']:.4f} (filter on u). With the bias regressor eta = [.., 1] the "
        f"matching bias theta_b* = {b_star:.4f} (from two frozen runs, e is affine in theta_b) "
        f"gives steady e = {fixed:.2e}. What rejects v_u, v_y in the adaptive runs is the "
        "adaptation itself: with r = 0 (theta_r r cannot act as a bias), filter on u, no bias, "
        f"gamma = 0.95, theta(0) = 0, max |e| over t in [50, 60] s is {tail:.1e} and theta_z "
        f"-> {adapted.theta[-1, 0, 1]:.4f} (z' = -z + u with u = 1 z + ... is an integrator).")
    # 2. Remark 4: Q_a >= 2 I with P_a B_a = C_a^T is infeasible
    plant = paper_plant(1, 1)
    th = theta_star(plant, _frozen(False, "applied", "zeros").leader, (-1.0,))
    Aa, Ba, Ca = closed_loop_matrices(plant, th)
    lam, P = best_kyp_margin(Aa, Ba, Ca)
    lines.append(
        "Remark 4 (Q_a >= 2I): m = 1, k = 9, theta = theta*: the supremum of lambda_min(Q_a) over "
        f"all P_a = P_a^T with P_a B_a = C_a^T is {lam:.4f} (< 2; not attained: it is approached "
        "as P_a grows along the mode s = -1 that B_a does not reach; a P_a within 1e-3 of it has "
        f"eigenvalues {', '.join(f'{v:.3g}' for v in np.linalg.eigvalsh(P))}), so Q_a >= 2I is "
        "infeasible; and the mu bound needs P_a, which depends on the unknown plant.")
    # 3. Eq. 20a / Remark 3 identity e_a^T P_a L B_a = e^T L_m needs (L_m (x) I_n) C^T = C^T L_m
    g = make_graph("star", 3)
    L = g.laplacian

    def mismatch(plants):
        Cs = [controllable_canonical(p)[2] for p in plants]
        Cbar = np.zeros((3, 6))
        for i, c in enumerate(Cs):
            Cbar[i, 2 * i:2 * i + 2] = c
        return float(np.abs(np.kron(L, np.eye(2)) @ Cbar.T - Cbar.T @ L).max())

    lines.append(
        "Eq. 20a / Remark 3 (e_a^T P_a L B_a = e^T L_m): star m = 3, "
        "max |(L_m (x) I_n) C^T - C^T L_m| = "
        f"{mismatch([paper_plant(1, 1)] * 3):.3g} for identical agents (k = 9) and "
        f"{mismatch([paper_plant(3, i) for i in (1, 2, 3)]):.3g} for the paper's agents "
        "(k = 1, 5, 9): the identity holds only for identical agents.")
    # 4. Lemma 2 uses k* = 1/k_p; Section 3 uses k* = k_l / k_p
    errs = {}
    for name, th_r in (("k_l/k_p = 3", 3.0), ("1/k_p = 1", 1.0)):
        s = _frozen(False, "applied", [th_r, *th[1:]], disturbed=False)
        errs[name] = float(np.abs(simulate(s, progress=None).e[-1, 0]))
    lines.append(
        "Lemma 2 (k* = k_p^-1) vs Section 3 (k* = k_l k_p^-1): frozen matching gains without "
        "disturbance, steady |e| = " + ", ".join(f"{v:.3g} with theta_r = {k}"
                                                 for k, v in errs.items()) +
        ": only k* = k_l / k_p matches the leader (k_l = 3).")
    return lines
