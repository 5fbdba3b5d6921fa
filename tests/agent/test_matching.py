"""theta* of Lemma 2 / Eq. 23, checked against the closed loop it must produce."""
import numpy as np
import pytest

from netmrac.model.matching import theta_star
from netmrac.model.transfer import TransferFunction
from netmrac.model.scenario import paper_plant

LEADER = TransferFunction((3.0, 3.0), (1.0, 5.0, 6.0))


def closed_loop(plant, leader_num_monic, gains, poles):
    """Numerator and denominator of y/r for u = theta^T [r, z, w, y] (n = 2, scalar filters)."""
    th_r, psi, phi, tau = gains
    d_lam = np.poly(poles)
    P, D = np.asarray(plant.num), np.asarray(plant.den)
    den = np.polysub(np.polymul(np.polysub(d_lam, [psi]), D),
                     np.polymul(P, np.polyadd([phi], tau * d_lam)))
    return th_r * np.polymul(P, d_lam), den


def test_theta_star_for_k9_is_the_papers_value():
    np.testing.assert_allclose(theta_star(paper_plant(1, 1), LEADER, [-1.0]),
                               [3.0, -12.0, 130.0, -26.0], atol=1e-10)


@pytest.mark.parametrize("m", [1, 3, 5, 7, 9, 11, 13])
def test_theta_star_makes_every_paper_plant_match_the_leader(m):
    for i in range(1, m + 1):
        plant = paper_plant(m, i)
        gains = theta_star(plant, LEADER, [-1.0])
        num, den = closed_loop(plant, [1, 1], gains, [-1.0])
        # y/r = num/den must equal 3(s+1)/(s^2+5s+6): cross-multiplied polynomials agree
        np.testing.assert_allclose(np.polymul(num, LEADER.den), np.polymul(den, LEADER.num),
                                   rtol=1e-9, atol=1e-7)


def test_theta_star_is_none_when_filter_does_not_match_leader_zero():
    assert theta_star(paper_plant(1, 1), LEADER, [-2.0]) is None


def test_theta_star_third_order_solves_the_identity():
    plant = TransferFunction((2.0, 6.0, 5.0), (1.0, -1.0, 2.0, -3.0))
    leader = TransferFunction((4.0, 12.0, 8.0), (1.0, 6.0, 11.0, 6.0))   # zeros -1, -2
    gains = theta_star(plant, leader, [-1.0, -2.0])
    th_r, psi, phi, tau = gains[0], gains[1:3], gains[3:5], gains[5]
    d_lam = np.poly([-1.0, -2.0])
    a = [np.array([1.0]), np.array([1.0, 0.0])]                    # a(s) = [1, s]
    psi_a = np.polyadd(psi[0] * a[0], psi[1] * a[1])
    phi_a = np.polyadd(phi[0] * a[0], phi[1] * a[1])
    P, D = np.asarray(plant.num), np.asarray(plant.den)
    den = np.polysub(np.polymul(np.polysub(d_lam, psi_a), D),
                     np.polymul(P, np.polyadd(phi_a, tau * d_lam)))
    num = th_r * np.polymul(P, d_lam)
    np.testing.assert_allclose(np.polymul(num, leader.den), np.polymul(den, leader.num),
                               rtol=1e-9, atol=1e-8)
    assert th_r == pytest.approx(4.0 / 2.0)
