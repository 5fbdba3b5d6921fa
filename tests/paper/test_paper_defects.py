"""The paper's defects: the numbers behind Remark 4 (the semidefinite program)."""
import numpy as np
import pytest

from netmrac.model.matching import theta_star
from netmrac.model.scenario import paper_plant
from netmrac.model.transfer import TransferFunction
from netmrac.paper import defects as D


@pytest.mark.slow
def test_remark4_margin_is_far_below_two():
    plant = paper_plant(1, 1)
    leader = TransferFunction((3.0, 3.0), (1.0, 5.0, 6.0))
    Aa, Ba, Ca = D.closed_loop_matrices(plant, theta_star(plant, leader, (-1.0,)))
    s = 2.0j      # W_gamma = C_a (sI - A_a)^-1 B_a = W_l / k_l (SPR)
    w_gamma = Ca @ np.linalg.solve(s * np.eye(4) - Aa, Ba)
    assert w_gamma == pytest.approx((s + 1) / ((s + 2) * (s + 3)))
    margin, P_a = D.best_kyp_margin(Aa, Ba, Ca)
    assert 0.1 < margin < 0.2 and np.allclose(P_a @ Ba, Ca)
    assert margin == pytest.approx(0.1653, abs=5e-5)             # docs/paper-reproduction.md
    assert np.linalg.eigvalsh(-(Aa.T @ P_a + P_a @ Aa)).min() >= margin - 1e-3
