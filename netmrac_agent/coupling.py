"""What a follower computes from what it hears: Eq. 3's weighted sum and L_m^T e's two-hop term.

``weights`` pair with the values they weigh: a node passes its own neighbours' weights and
values, the whole network the adjacency matrix A_m and all outputs; the same functions serve
both.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


def neighbour_reference(weights: np.ndarray, y: np.ndarray, leader_weights, y_leader):
    """ref_i = sum_j w_ij y_j + w_il y_l, so that e_i = y_i - ref_i (Eq. 3 with D = I)."""
    return weights @ y + leader_weights * y_leader


def consensus_error(weights: np.ndarray, leader_weights, y: np.ndarray, y_leader) -> np.ndarray:
    """e = L_m y - A_l 1 y_l for samples y (... x m) and y_leader (...) (Eq. 3, Eq. 26)."""
    y = np.asarray(y, dtype=float)
    y_leader = np.asarray(y_leader, dtype=float)
    return y - (y @ np.asarray(weights).T + np.multiply.outer(y_leader, leader_weights))


def out_neighbour_term(weights_into: np.ndarray, e: np.ndarray):
    """out_i = sum_k w_ki e_k over the agents k that listen to i, so (L_m^T e)_i = e_i - out_i.

    ``weights_into`` rows are w_ki over all k, i.e. column i of A_m (A_m^T for the network).
    """
    return weights_into @ e


@dataclass(frozen=True)
class RoundConstantMap:
    """A set's round constants under perfect links, c = cb + kr r + kl y_l + M q.

    With y = Cy q + cy, ref = W y + a_l y_l (Eq. 3) and out = W^T (y - ref) (Laplacian form,
    Eq. 22), the constants c0 + Kh [r; ref; out] of
    :meth:`~netmrac.agent.dynamics.AgentSet.round_constants` are affine in the state.
    ``M`` is sparse (it grows with the set).
    """

    M: sp.csr_array
    cb: np.ndarray
    kr: np.ndarray
    kl: np.ndarray

    def at(self, q: np.ndarray, r: float, y_leader: float) -> np.ndarray:
        return self.cb + r * self.kr + y_leader * self.kl + self.M @ q


def round_constant_map(fs, weights, leader_weights, laplacian: bool) -> RoundConstantMap:
    """The :class:`RoundConstantMap` of the AgentSet ``fs`` whose agents hear each other
    with ``weights`` (A_m, dense or sparse) and the leader with ``leader_weights``; built by
    applying the functions above to the affine parts of y."""
    W = sp.csr_array(weights)
    Cy, cy = sp.csr_array(fs.output_map), fs.output_offset
    m = fs.count
    Kh = sp.csr_array(fs.held_input_map)
    Kref, Kout = Kh[:, 1:1 + m], Kh[:, 1 + m:]
    a_l = np.asarray(leader_weights, dtype=float)
    # ref = ref_q q + ref_c + ref_l y_l
    ref_q = sp.csr_array(neighbour_reference(W, Cy, 0.0, 0.0))
    ref_c = neighbour_reference(W, cy, 0.0, 0.0)
    ref_l = neighbour_reference(W, np.zeros(m), a_l, 1.0)
    M, cb, kl = Kref @ ref_q, fs.base_constants + Kref @ ref_c, Kref @ ref_l
    if laplacian:
        W_into = W.T.tocsr()
        M = M + Kout @ sp.csr_array(out_neighbour_term(W_into, Cy - ref_q))
        cb = cb + Kout @ out_neighbour_term(W_into, cy - ref_c)
        kl = kl + Kout @ out_neighbour_term(W_into, -ref_l)
    return RoundConstantMap(sp.csr_array(M), cb, fs.held_input_map[:, 0].copy(), kl)
