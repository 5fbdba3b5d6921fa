"""What a follower computes from what it hears: Eq. 3's weighted sum and L_m^T e's two-hop term.

``weights`` rows are w_ij over all agents j (zeros for non-neighbours), so the same functions
serve one node (a single row) and the whole network (the adjacency matrix A_m).
"""
from __future__ import annotations

import numpy as np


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
