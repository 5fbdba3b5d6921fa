"""The two couplings against an independent continuous-time network (continuous_reference.py).

``sampled`` (a round holds r, y_l, the neighbours' y_j and the two-hop term, what a ROS node
knows) must be the reference with that hold; ``continuous`` must be the reference's classical
RK4 at the same dt, converge at RK4's order to its DOP853 solution, and the sampled network
must approach it like O(Delta).
"""
from __future__ import annotations

import copy
import re

import numpy as np
import pytest
import yaml

from continuous_reference import ReferenceNetwork
from netmrac.base.errors import ConfigError, RunError
from netmrac.graph.generators import make_graph
from netmrac.graph.graph import dump_graph_yaml
from netmrac.model.scenario import build_scenario, load_scenario
from netmrac.sim.batch import simulate_batch
from netmrac.sim.network import simulate

SINES = {"kind": "sines", "components": [{"amplitude": 4.0, "frequency_hz": 0.3},
                                         {"amplitude": 2.0, "frequency_hz": 1.1, "phase": 0.4}]}
REFERENCES = {"sines": SINES, "sine": {"kind": "sine", "amplitude": 5.0, "frequency_hz": 0.5},
              "step": {"kind": "step", "amplitude": 10.0},
              "square": {"kind": "square", "amplitude": 3.0, "period": 0.4}}
GAINS = {"gamma": 1.0, "beta": 5.0, "mu": 0.05}


def scenario(topology: str, m: int, *, kind: str = "gradient", error: str = "local",
             reference="sines", dt: float = 1e-3, delta: float | None = None,
             duration: float = 0.5, coupling: str | None = "continuous", seed: int = 3,
             **sections):
    """The paper's m = 1 setting (paper_m1.yaml) on a generated graph, with changes."""
    data = copy.deepcopy(load_scenario("paper_m1").data)
    timing = {"dt": dt, "delta": delta or dt, "duration": duration}
    if coupling is not None:
        timing["coupling"] = coupling
    data.update(graph="graph.yaml", timing=timing,
                reference=REFERENCES[reference] if isinstance(reference, str) else reference,
                tuner={"kind": kind, **GAINS}, adaptation={"error": error})
    data.update(sections)
    g = make_graph(topology, m, seed)
    return build_scenario(data, yaml.safe_dump(data), f"<{topology}_{m}>", g,
                          dump_graph_yaml(g))


def reference_rk4(s, *, hold: bool):
    net = ReferenceNetwork(s)
    tm = s.timing
    return net.record(net.rk4(tm.dt, tm.delta, tm.duration, hold=hold))


def assert_equal_runs(traj, y, theta, tol):
    scale = max(1.0, np.abs(y).max())
    assert np.abs(traj.y - y).max() <= tol * scale
    assert np.abs(traj.theta - theta).max() <= tol * max(1.0, np.abs(theta).max())


# -- sampled coupling: the reference with the same hold ---------------------------------------
HELD_CASES = [(1, "star", "gradient", "local", "applied", "agent", "sine"),
              (5, "cyclic", "ht1", "laplacian", "commanded", "network", "sines"),
              (13, "cyclic", "ht2", "laplacian", "applied", "agent", "sines"),
              (13, "path", "gradient", "local", "commanded", "agent", "step"),
              (9, "random", "ht2", "local", "applied", "agent", "sine"),
              (5, "star", "ht1", "local", "applied", "agent", "square")]


def slow_but(cases: list[tuple], *fast: tuple) -> list:
    """The cases as pytest params, all marked slow but ``fast`` (the fast loop's sample)."""
    assert set(fast) <= set(cases)
    return [case if case in fast else pytest.param(*case, marks=pytest.mark.slow)
            for case in cases]


@pytest.mark.parametrize("m, topology, kind, error, filter_input, scope, reference",
                         slow_but(HELD_CASES, HELD_CASES[0], HELD_CASES[-1]))
def test_sampled_network_is_the_reference_with_a_hold(m, topology, kind, error, filter_input,
                                                      scope, reference):
    """Same equations: netmrac's sampled network = the independent ODE with the round hold."""
    s = scenario(topology, m, kind=kind, error=error, reference=reference, delta=3e-3,
                 duration=0.6, coupling="sampled",
                 filter={"poles": [-1.0], "input": filter_input},
                 adaptation={"error": error, "normalisation": scope})
    y, theta = reference_rk4(s, hold=True)
    assert_equal_runs(simulate(s), y, theta, 1e-9)


# -- continuous coupling: the reference's own RK4 ---------------------------------------------
GRAPHS = [("star", 5), ("cyclic", 5), ("path", 4), ("random", 9)]
CONTINUOUS_CASES = [(topology, m, kind, error) for topology, m in GRAPHS
                    for kind in ("gradient", "ht1", "ht2") for error in ("local", "laplacian")]


@pytest.mark.parametrize("topology, m, kind, error",
                         slow_but(CONTINUOUS_CASES, ("cyclic", 5, "ht2", "laplacian")))
def test_continuous_equals_an_independent_rk4(topology, m, kind, error):
    s = scenario(topology, m, kind=kind, error=error, duration=0.4)
    y, theta = reference_rk4(s, hold=False)
    assert_equal_runs(simulate(s), y, theta, 1e-8)


@pytest.mark.slow
@pytest.mark.parametrize("kind, error", [("ht1", "laplacian"), ("gradient", "local")])
def test_continuous_equals_an_independent_rk4_at_m13_over_2_s(kind, error):
    """The widest graph over a longer horizon, where the sampled network is visibly off."""
    s = scenario("cyclic", 13, kind=kind, error=error, duration=2.0)
    y, theta = reference_rk4(s, hold=False)
    assert_equal_runs(simulate(s), y, theta, 1e-8)


def test_continuous_records_every_delta_and_batches_alike():
    """With continuous coupling Delta only sets the output sampling; the batch agrees."""
    fine = scenario("cyclic", 5, kind="ht2", error="laplacian", duration=0.6)
    coarse = scenario("cyclic", 5, kind="ht2", error="laplacian", duration=0.6, delta=5e-3)
    a, b = simulate(fine), simulate(coarse)
    np.testing.assert_allclose(b.y, a.y[::5], rtol=1e-12, atol=1e-12)
    others = [scenario("star", 5, kind="ht2", error="laplacian", duration=0.6, delta=5e-3),
              coarse, scenario("random", 9, kind="ht2", error="laplacian", duration=0.6,
                               delta=5e-3)]
    batch = simulate_batch(others)
    for s, traj in zip(others, batch):
        alone = simulate(s)
        np.testing.assert_allclose(traj.y, alone.y, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(traj.theta, alone.theta, rtol=1e-10, atol=1e-10)


# -- convergence -----------------------------------------------------------------------------
def _error_against_dop853(make, dts, coupling):
    """max |y - y_DOP853| (relative) over the records, for each dt (dt = Delta)."""
    exact = None
    errors = []
    for dt in dts:
        s = make(dt, coupling)
        traj = simulate(s)
        if exact is None:
            net = ReferenceNetwork(s)
            exact = net.record(net.dop853(traj.t))[0]
        errors.append(np.abs(traj.y - exact).max() / np.abs(exact).max())
    return np.array(errors)


CONVERGENCE = {
    "cyclic13-laplacian": lambda dt, c: scenario("cyclic", 13, kind="gradient",
                                                 error="laplacian", dt=dt, delta=0.008,
                                                 duration=2.0, coupling=c),
    "random9-ht1": lambda dt, c: scenario("random", 9, kind="ht1", error="local", dt=dt,
                                          delta=0.008, duration=2.0, coupling=c),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CONVERGENCE))
def test_continuous_converges_at_rk4_order(case):
    errors = _error_against_dop853(CONVERGENCE[case], [8e-3, 4e-3, 2e-3], "continuous")
    ratios = errors[:-1] / errors[1:]
    assert (ratios >= 10).all(), (errors, ratios)


@pytest.mark.slow
@pytest.mark.parametrize("case, deltas", [("cyclic13-laplacian", [1e-3, 5e-4, 2.5e-4]),
                                          ("random9-ht1", [2e-3, 1e-3, 5e-4])])
def test_sampled_converges_to_continuous_like_delta(case, deltas):
    """The round hold is a first-order discretisation: its error halves with Delta (= dt).

    (For the m = 13 cyclic Laplacian case it is large: 29 % of max |y| at Delta = 1 ms.)
    """
    make = CONVERGENCE[case]
    exact = simulate(make(5e-4, "continuous"))      # records every 8 ms, ~1e-10 off
    errors = []
    for delta in deltas:
        s = make(delta, "sampled").with_(timing={"delta": delta})
        traj = simulate(s)
        every = int(round(0.008 / delta))
        errors.append(np.abs(traj.y[::every] - exact.y).max() / np.abs(exact.y).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert ((ratios > 1.8) & (ratios < 2.2)).all(), (errors, ratios)


# -- divergence ---------------------------------------------------------------------------------
# The c40-like case (m = 13 cyclic, HT2, local form, sines, theta(0) = theta*; its exact
# sines are not recorded): these sines and gains diverge at 4.43 s in continuous time, while
# the sampled network at dt = Delta = 1 ms is still bounded at 4.8 s (it diverges at ~5.14 s).
C40_LIKE = {"reference": {"kind": "sines",
                          "components": [{"amplitude": 9.9, "frequency_hz": 0.14},
                                         {"amplitude": 9.9, "frequency_hz": 0.66}]},
            "tuner": {"kind": "ht2", "gamma": 2.4, "beta": 10.0, "mu": 0.01},
            "initial": {"theta": "theta_star"}}


def _divergence_time(exc: RunError) -> float:
    match = re.search(r"agent (\d+) .* at t = ([0-9.]+) s; .*, (\w+) coupling", str(exc))
    assert match, str(exc)
    return float(match.group(2))


@pytest.mark.slow
def test_a_c40_like_run_diverges_near_4_4_s_in_continuous_time():
    s = scenario("cyclic", 13, kind="ht2", duration=4.8, **C40_LIKE)
    with pytest.raises(RunError, match=r"diverged: agent \d+ .*, continuous coupling") as info:
        simulate(s)
    assert 4.2 <= _divergence_time(info.value) <= 4.7
    [batched] = simulate_batch([s], errors="return")
    assert isinstance(batched, RunError) and _divergence_time(batched) == \
        _divergence_time(info.value)
    traj = simulate(s.with_(timing={"coupling": "sampled"}))      # bounded at 1 ms rounds
    assert np.isfinite(traj.y).all()


# -- configuration ------------------------------------------------------------------------------
def test_coupling_defaults_to_sampled_and_is_validated():
    assert scenario("star", 5, coupling=None).timing.coupling == "sampled"
    with pytest.raises(ConfigError, match=r"timing.coupling: .*'held'.*sampled \| continuous"):
        scenario("star", 5, coupling="held")


def test_continuous_with_impairments_is_refused():
    with pytest.raises(ConfigError, match=r"impairments.*sampled"):
        scenario("star", 5, impairments={"drop": 0.1})


def test_launch_refuses_continuous_coupling_naming_sampled():
    from netmrac.launch.run import check_distributable
    check_distributable(scenario("star", 5, coupling="sampled"))
    with pytest.raises(ConfigError, match=r"timing.coupling: .*continuous.*\(allowed: sampled"):
        check_distributable(scenario("star", 5))


@pytest.mark.slow
def test_paper_defaults_to_continuous_and_says_so(tmp_path, capsys):
    import argparse
    import json

    from netmrac.paper import command

    def run(*argv):
        parser = argparse.ArgumentParser()
        command.add_arguments(parser)
        return command.run(parser.parse_args([*argv, "--table", "t2", "--error-form", "local",
                                              "--duration", "2", "--out", str(tmp_path)]))
    assert run() == 0
    data = json.loads((tmp_path / "paper.json").read_text())
    assert data["coupling"] == data["settings"]["timing"]["coupling"] == "continuous"
    assert data["settings"]["timing"]["duration"] == 2.0  # the run's timing, not the base's
    assert "continuous coupling" in capsys.readouterr().out
    assert "continuous coupling" in (tmp_path / "paper.md").read_text()
    assert run("--coupling", "sampled") == 0
    assert json.loads((tmp_path / "paper.json").read_text())["coupling"] == "sampled"
    with pytest.raises(ConfigError, match=r"--coupling: is continuous.*\(allowed: --coupling "
                                          r"sampled"):
        run("--coupling", "continuous", "--ros")
    with pytest.raises(ConfigError, match=r"--coupling: is continuous.*sampled network only"):
        run("--coupling", "continuous", "--impairments")
