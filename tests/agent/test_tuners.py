"""Each tuner's derivative equals its equation on a hand-computed state (Eqs. 22, 33b, 34, 35)."""
import numpy as np
import pytest

from netmrac.agent.dynamics import AgentSet, ControllerParams
from netmrac.model.scenario import AgentSpec
from netmrac.model.transfer import TransferFunction

PLANT = TransferFunction((1.0, 13.0), (1.0, -21.0, 110.0))   # k = 9
GAMMA, BETA, MU, VU, VY = 0.7, 3.0, 0.2, 5.0, 0.5


def make(kind, error="local", bias=False, filter_input="applied"):
    ctrl = ControllerParams(filter_poles=[-1.0], filter_input=filter_input, tuner=kind,
                            gamma=GAMMA, beta=BETA, mu=MU, error_form=error, norm_scope="agent",
                            bias=bias)
    p = 4 + int(bias)
    return AgentSet([AgentSpec(id=0, theta_star=None, plant=PLANT, x0=[0.0, 0.0], input_disturbance=VU,
                                       output_disturbance=VY, theta0=[0.0] * p)], ctrl)


# a hand-picked state: x = (0.3, -0.2), z = 0.4, w = -0.1, theta, xi
X, Z, W = np.array([0.3, -0.2]), 0.4, -0.1
THETA = np.array([1.0, -2.0, 3.0, -4.0])
XI = np.array([0.5, -1.5, 2.0, -3.0])
R, REF, OUT = 10.0, 2.0, 0.7


def by_hand(kind, error="local"):
    y = 13.0 * X[0] + 1.0 * X[1] + VY                     # C = [b0, b1] = [13, 1]
    eta = np.array([R, Z, W, y])
    u = THETA @ eta
    e = y - REF
    g = e - OUT if error == "laplacian" else e
    dx = np.array([X[1], -110.0 * X[0] + 21.0 * X[1] + u + VU])
    dz = -Z + u + VU                                      # applied input, lambda = -1
    dw = -W + y
    forcing = -GAMMA * g * eta
    N = 1.0 + MU * eta @ eta
    if kind == "gradient":
        return np.concatenate([dx, [dz, dw], forcing])
    if kind == "ht1":
        return np.concatenate([dx, [dz, dw], -BETA * N * (THETA - XI), forcing])
    return np.concatenate([dx, [dz, dw], -BETA * (THETA - XI), forcing / N])


@pytest.mark.parametrize("kind", ["gradient", "ht1", "ht2"])
@pytest.mark.parametrize("error", ["local", "laplacian"])
def test_derivative_equals_equation(kind, error):
    fs = make(kind, error)
    q = np.concatenate([X, [Z, W], THETA] + ([XI] if kind != "gradient" else []))
    c = fs.round_constants(R, np.array([REF]), np.array([OUT]))
    np.testing.assert_allclose(fs.derivative(q, c), by_hand(kind, error), rtol=1e-13)


def test_commanded_filter_input_drops_the_disturbance():
    fs = make("gradient", filter_input="commanded")
    q = np.concatenate([X, [Z, W], THETA])
    d = fs.derivative(q, fs.round_constants(R, np.array([REF]), np.array([0.0])))
    expected = by_hand("gradient")
    expected[2] -= VU
    np.testing.assert_allclose(d, expected, rtol=1e-13)


def test_bias_regressor_adds_a_constant_entry():
    fs = make("gradient", bias=True)
    theta = np.append(THETA, 0.25)
    q = np.concatenate([X, [Z, W], theta])
    d = fs.derivative(q, fs.round_constants(R, np.array([REF]), np.array([0.0])))
    y = 13.0 * X[0] + X[1] + VY
    eta = np.array([R, Z, W, y, 1.0])
    np.testing.assert_allclose(d[4:], -GAMMA * (y - REF) * eta, rtol=1e-13)
    assert d[1] == pytest.approx(-110.0 * X[0] + 21.0 * X[1] + theta @ eta + VU)


def test_ht2_equals_ht1_when_mu_is_zero():
    q = np.concatenate([X, [Z, W], THETA, XI])
    sets = []
    for kind in ("ht1", "ht2"):
        ctrl = ControllerParams(filter_poles=[-1.0], filter_input="applied", tuner=kind,
                                gamma=GAMMA, beta=BETA, mu=0.0, error_form="local",
                                norm_scope="agent", bias=False)
        sets.append(AgentSet([AgentSpec(id=0, theta_star=None, plant=PLANT, x0=[0, 0], input_disturbance=VU,
                                                output_disturbance=VY, theta0=[0] * 4)], ctrl))
    c = sets[0].round_constants(R, np.array([REF]), None)
    np.testing.assert_allclose(sets[0].derivative(q, c), sets[1].derivative(q, c), rtol=1e-14)
