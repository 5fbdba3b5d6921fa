"""The in-process network simulation against the paper, an independent integrator and the node core."""
import dataclasses

import numpy as np
import pytest

from netmrac.agent.straight_line import StraightLineCore
from netmrac.base.errors import RunError
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate
from netmrac.sim.norms import trajectory_norms


def with_timing(s, **kw):
    return s.replace(timing=dataclasses.replace(s.timing, **kw))


def with_tuner(s, **kw):
    return s.replace(tuner=dataclasses.replace(s.tuner, **kw))


@pytest.mark.slow
def test_matching_gains_track_the_leader_exactly(scenario_file):
    # theta(0) = theta*, no disturbance, zero states; adaptation frozen (gamma ~ 0): Lemma 2.
    s = load_scenario(scenario_file(disturbance={"input": 0.0, "output": 0.0},
                                    initial={"theta": "theta_star"},
                                    tuner={"kind": "gradient", "gamma": 1e-12}))
    traj = simulate(s)
    assert np.abs(traj.e).max() <= 1e-8
    np.testing.assert_allclose(traj.theta[-1, 0], [3.0, -12.0, 130.0, -26.0], atol=1e-9)


def test_adapting_from_theta_star_stays_close_and_shrinks_with_delta(scenario_file):
    # With adaptation on, the zero-order hold of y_l over a round excites the tuner by O(Delta).
    s = load_scenario(scenario_file(disturbance={"input": 0.0, "output": 0.0},
                                    initial={"theta": "theta_star"}, timing={"duration": 5.0}))
    coarse = np.abs(simulate(with_timing(s, dt=2e-3, delta=2e-3)).e).max()
    fine = np.abs(simulate(s).e).max()
    assert fine < 0.05 and fine < 0.7 * coarse


@pytest.mark.slow
def test_paper_m1_reproduces_the_papers_cell():
    norms = trajectory_norms(simulate(load_scenario("netmrac/data/scenarios/paper_m1.yaml")))
    assert norms["network"]["l2_sampled"] == pytest.approx(76.88, rel=0.02)
    assert norms["network"]["linf"] == pytest.approx(27.10, rel=0.02)
    # the continuous L2 is ~10x smaller (docs/paper-reproduction.md, "Two norm conventions")
    assert norms["network"]["l2"] == pytest.approx(norms["network"]["l2_sampled"] / 10, rel=0.01)


@pytest.mark.slow
def test_rk4_is_converged_for_paper_m1():
    s = load_scenario("netmrac/data/scenarios/paper_m1.yaml")
    base = trajectory_norms(simulate(s))["network"]
    for timing in ({"dt": 5e-4}, {"dt": 5e-4, "delta": 5e-4}):
        n = trajectory_norms(simulate(with_timing(s, **timing)))["network"]
        assert abs(n["l2"] / base["l2"] - 1) < 1e-4
        assert abs(n["linf"] / base["linf"] - 1) < 1e-3


def reference_integration(s):
    """An independent, plain per-agent RK4 of the whole network (no shared code but plants)."""
    g, tm = s.graph, s.timing
    W, a_l = g.adjacency, g.leader_weights
    m, h = s.m, tm.dt
    A_l = np.array([[0.0, 1.0], [-s.leader.den[2], -s.leader.den[1]]])
    c_l = np.array([s.leader.num[1], s.leader.num[0]])
    xl = np.zeros(2)
    x = np.zeros((m, 2))
    z = np.zeros(m)
    w = np.zeros(m)
    th = np.array([a.theta0 for a in s.agents], float)
    xi = th.copy()
    a0 = np.array([a.plant.den[2] for a in s.agents])
    a1 = np.array([a.plant.den[1] for a in s.agents])
    b0 = np.array([a.plant.num[1] for a in s.agents])
    b1 = np.array([a.plant.num[0] for a in s.agents])
    vu, vy = s.agents[0].input_disturbance, s.agents[0].output_disturbance
    gam, beta, mu = s.tuner.gamma, s.tuner.beta, s.tuner.mu
    lam = s.filter_poles[0]
    out_y = []

    def f(state, r, ref, out):
        x, z, w, th, xi = state
        y = b0 * x[:, 0] + b1 * x[:, 1] + vy
        eta = np.stack([np.full(m, r), z, w, y], axis=1)
        u = np.sum(th * eta, axis=1)
        e = y - ref
        gg = e - out if s.error_form == "laplacian" else e
        dx = np.stack([x[:, 1], -a0 * x[:, 0] - a1 * x[:, 1] + u + vu], axis=1)
        dz = lam * z + u + vu
        dw = lam * w + y
        forcing = -gam * gg[:, None] * eta
        N = 1 + mu * np.sum(eta * eta, axis=1)[:, None]
        if s.tuner.kind == "gradient":
            return [dx, dz, dw, forcing, 0 * xi]
        if s.tuner.kind == "ht1":
            return [dx, dz, dw, -beta * N * (th - xi), forcing]
        return [dx, dz, dw, -beta * (th - xi), forcing / N]

    def rk4(state, *args):
        k1 = f(state, *args)
        k2 = f([a + h / 2 * b for a, b in zip(state, k1)], *args)
        k3 = f([a + h / 2 * b for a, b in zip(state, k2)], *args)
        k4 = f([a + h * b for a, b in zip(state, k3)], *args)
        return [a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(state, k1, k2, k3, k4)]

    state = [x, z, w, th, xi]
    for k in range(tm.rounds + 1):
        t = k * tm.delta
        y = b0 * state[0][:, 0] + b1 * state[0][:, 1] + vy
        yl = c_l @ xl
        out_y.append(y)
        ref = W @ y + a_l * yl
        out = W.T @ (y - ref)
        r = s.reference(t)
        for j in range(tm.substeps):
            state = rk4(state, r, ref, out)
            tt = t + j * h
            k1 = A_l @ xl + np.array([0, s.reference(tt)])
            k2 = A_l @ (xl + h / 2 * k1) + np.array([0, s.reference(tt + h / 2)])
            k3 = A_l @ (xl + h / 2 * k2) + np.array([0, s.reference(tt + h / 2)])
            k4 = A_l @ (xl + h * k3) + np.array([0, s.reference(tt + h)])
            xl = xl + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.array(out_y)


CASES = [("star_3.yaml", "gradient", "local"), ("cyclic_5.yaml", "ht1", "laplacian"),
         ("path_5.yaml", "ht2", "laplacian"), ("star_5.yaml", "ht2", "local")]


@pytest.mark.slow
@pytest.mark.parametrize("graph, kind, error", CASES)
def test_network_equals_an_independent_integration(scenario_file, graph, kind, error):
    s = load_scenario(scenario_file("default", graph=graph, tuner={"kind": kind, "gamma": 1.0,
                                                                   "beta": 10.0, "mu": 0.01},
                                    adaptation={"error": error},
                                    reference={"kind": "sine", "amplitude": 5.0,
                                               "frequency_hz": 0.5},
                                    timing={"dt": 0.001, "delta": 0.003, "duration": 0.75}))
    np.testing.assert_allclose(simulate(s).y, reference_integration(s), rtol=1e-9, atol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("graph, kind, error", CASES)
def test_node_cores_reproduce_the_network(scenario_file, graph, kind, error):
    """m lone-agent cores exchanging round values (what the ROS nodes do) equal the
    simulation."""
    s = load_scenario(scenario_file("default", graph=graph, tuner={"kind": kind, "gamma": 2.0,
                                                                   "beta": 3.0, "mu": 0.05},
                                    adaptation={"error": error},
                                    timing={"duration": 1.0}))
    traj = simulate(s)
    cores = {i: StraightLineCore.from_scenario(s, [i]) for i in s.graph.agent_ids}
    p = traj.theta.shape[2]
    y_rows, theta_rows = [], []
    for k in range(s.timing.rounds + 1):
        y = {i: c.outputs()[0] for i, c in cores.items()}
        e = {i: c.errors([y[j] for j in c.remote_y], traj.y_leader[k])[0]
             for i, c in cores.items()}
        y_rows.append([y[i] for i in sorted(y)])
        samples = {i: c.step(traj.r[k], [y[j] for j in c.remote_y], traj.y_leader[k],
                             [e[j] for j in c.remote_e])[0] for i, c in cores.items()}
        theta_rows.append([samples[i][4:4 + p] for i in sorted(samples)])
        for i, row in samples.items():
            assert row[1] == pytest.approx(traj.e[k, i - 1], rel=1e-9, abs=1e-12)
    np.testing.assert_allclose(np.array(y_rows), traj.y, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.array(theta_rows), traj.theta, rtol=1e-12, atol=1e-12)


def test_divergence_names_the_agent_and_time(scenario_file):
    s = load_scenario(scenario_file("default", tuner={"gamma": 1e6},
                                    timing={"duration": 2.0}))
    with pytest.raises(RunError, match=r"agent \d+ .* at t = [0-9.]+ s"):
        simulate(s)


@pytest.mark.slow
@pytest.mark.parametrize("filter_input, steady", [("applied", 10.0), ("commanded", 20.0)])
def test_matching_gains_do_not_cancel_the_disturbance(scenario_file, filter_input, steady):
    # Remark 3 says the disturbance is cancelled; with theta = theta* it is not (the paper's
    # first defect in docs/paper-reproduction.md):
    # H(s) = 1/(s+1) has DC gain 1 and there is no integral action.
    s = load_scenario(scenario_file(initial={"theta": "theta_star"},
                                    tuner={"kind": "gradient", "gamma": 1e-12},
                                    filter={"poles": [-1.0], "input": filter_input},
                                    timing={"duration": 30.0, "delta": 0.002}))
    traj = simulate(s)
    assert abs(traj.e[-1, 0]) == pytest.approx(steady, rel=1e-3)
