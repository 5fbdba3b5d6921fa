"""The buffered RK4 stepper and the affine round constants against plain formulas."""
import numpy as np
import pytest

from netmrac.agent.coupling import neighbour_reference, out_neighbour_term, round_constant_map
from netmrac.agent.dynamics import AgentSet, ControllerParams
from netmrac.model.scenario import AgentSpec
from netmrac.model.transfer import TransferFunction
from netmrac.graph.generators import make_graph


def make_set(kind, m=4, mu=0.2, scope="agent", error="local"):
    ctrl = ControllerParams(filter_poles=[-1.0], filter_input="applied", tuner=kind, gamma=0.7,
                            beta=3.0, mu=mu, error_form=error, norm_scope=scope, bias=False)
    followers = [AgentSpec(id=0, theta_star=None, plant=TransferFunction((1.0, 5.0 + i), (1.0, -3.0 - i, 2.0 + i)),
                                x0=[0.1 * i, -0.2], input_disturbance=5.0, output_disturbance=0.5,
                                theta0=[0.3, -0.1 * i, 0.2, -0.4])
                 for i in range(m)]
    return AgentSet(followers, ctrl)


def textbook_rk4(f, q, dt, steps):
    for _ in range(steps):
        k1 = f(q)
        k2 = f(q + dt / 2 * k1)
        k3 = f(q + dt / 2 * k2)
        k4 = f(q + dt * k3)
        q = q + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return q


@pytest.mark.parametrize("kind", ["gradient", "ht1", "ht2"])
@pytest.mark.parametrize("scope", ["agent", "network"])
def test_stepper_is_classical_rk4(kind, scope):
    fs = make_set(kind, scope=scope)
    rng = np.random.default_rng(3)
    q = fs.q0 + 0.1 * rng.standard_normal(fs.nq)
    c = fs.round_constants(2.0, rng.standard_normal(fs.count), rng.standard_normal(fs.count))
    expected = textbook_rk4(lambda x: fs.derivative(x, c), q, 0.01, 7)
    np.testing.assert_allclose(fs.integrate(q, c, 0.01, 7), expected, rtol=1e-13, atol=1e-14)
    # the cached stepper keeps no state between calls
    np.testing.assert_allclose(fs.integrate(q, c, 0.01, 7), expected, rtol=1e-13, atol=1e-14)


@pytest.mark.parametrize("error", ["local", "laplacian"])
def test_round_constant_map_equals_the_coupling_functions(error):
    graph = make_graph("cyclic", 4)
    fs = make_set("ht2", error=error)
    W, a_l = graph.adjacency, graph.leader_weights
    cmap = round_constant_map(fs, W, a_l, error == "laplacian")
    rng = np.random.default_rng(5)
    for _ in range(3):
        q = rng.standard_normal(fs.nq)
        r, y_l = rng.standard_normal(2)
        y = fs.outputs(q)
        ref = neighbour_reference(W, y, a_l, y_l)
        out = out_neighbour_term(W.T, y - ref) if error == "laplacian" else None
        np.testing.assert_allclose(cmap.at(q, r, y_l), fs.round_constants(r, ref, out),
                                   rtol=1e-12, atol=1e-12)
