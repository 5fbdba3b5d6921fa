"""simulate_batch: many scenarios stacked into one AgentSet give what simulate gives."""
import dataclasses

import numpy as np
import pytest

from netmrac.base.errors import RunError
from netmrac.model.scenario import load_scenario
from netmrac.sim.batch import group_key, simulate_batch
from netmrac.sim.network import simulate

SHORT = {"dt": 0.001, "delta": 0.002, "duration": 0.6}   # HT2 + Laplacian diverges later


def relative_difference(a, b) -> float:
    return max(float(np.abs(getattr(a, k) - getattr(b, k)).max() /
                     max(np.abs(getattr(b, k)).max(), 1e-300))
               for k in ("y", "e", "u", "theta"))


@pytest.fixture
def mixed(scenario_file):
    """Different graphs, tuners, error forms and one impaired scenario (several groups)."""
    specs = [("star_3.yaml", "gradient", "local", None),
             ("cyclic_5.yaml", "gradient", "local", None),
             ("path_5.yaml", "gradient", "laplacian", None),
             ("star_5.yaml", "ht1", "local", None),
             ("random_9.yaml", "ht2", "laplacian", None),
             ("path_5.yaml", "ht2", "laplacian", None),
             ("cyclic_5.yaml", "gradient", "local", {"seed": 3, "drop": 0.2, "delay": 2}),
             ("random_9.yaml", "gradient", "laplacian", {"seed": 3, "random_delay": 3})]
    out = []
    for graph, kind, error, imp in specs:
        changes = dict(graph=graph, timing=SHORT, adaptation={"error": error},
                       tuner={"kind": kind, "gamma": 2.0, "beta": 5.0, "mu": 0.02})
        if imp:
            changes["impairments"] = imp
        out.append(load_scenario(scenario_file("default", **changes)))
    return out


@pytest.mark.slow
def test_batch_equals_simulate_per_scenario(mixed):
    batched = simulate_batch(mixed)
    assert len({group_key(s) for s in mixed}) < len(mixed)        # something was stacked
    for s, traj in zip(mixed, batched):
        assert relative_difference(traj, simulate(s)) < 1e-9
        assert traj.meta == simulate(s).meta


def test_gradient_scenarios_share_a_group_whatever_beta_and_mu(mixed):
    a = mixed[1]
    b = a.replace(tuner=dataclasses.replace(a.tuner, beta=7.0, mu=0.3))
    assert group_key(a) == group_key(b)
    c = mixed[3]
    assert group_key(c) != group_key(c.replace(tuner=dataclasses.replace(c.tuner, mu=0.3)))


@pytest.mark.slow
def test_a_diverging_scenario_is_retired_without_disturbing_the_others(mixed, scenario_file):
    bad = load_scenario(scenario_file("default", graph="cyclic_5.yaml", timing=SHORT,
                                      tuner={"kind": "gradient", "gamma": 1e6}))
    assert group_key(bad)[1:] == group_key(mixed[1])[1:]
    scenarios = [mixed[0], bad, mixed[1]]
    with pytest.raises(RunError) as single:
        simulate(bad)
    results = simulate_batch(scenarios, errors="return")
    assert isinstance(results[1], RunError)
    assert str(results[1]).split(" at t = ")[0] == str(single.value).split(" at t = ")[0]
    for k in (0, 2):
        assert relative_difference(results[k], simulate(scenarios[k])) < 1e-9
    with pytest.raises(RunError):
        simulate_batch(scenarios)


def test_summarise_and_progress(mixed):
    calls = []
    peaks = simulate_batch(mixed[:2], summarise=lambda t: float(np.abs(t.e).max()),
                           progress=lambda done, total: calls.append((done, total)))
    assert peaks == pytest.approx([float(np.abs(simulate(s).e).max()) for s in mixed[:2]],
                                  rel=1e-9)
    assert calls[-1][0] == calls[-1][1] == mixed[0].timing.rounds
