"""The generated straight-line round equals the numpy AgentSet round it is generated from.

Both cores take the same inputs (random r, y_l, remote y and e, as a node would hear them),
for every tuner, both error forms, both filter inputs, with and without normalisation and
bias, plants of order 1 to 3, one to three agents, one or several RK4 steps per round. Sizes
are relative to the value (at least 1; for u = theta^T eta, whose terms cancel, the size of
its terms sum |theta_k eta_k|).

* One round from the same state is the same map: every row and the next state agree to
  1e-14 (the two differ only in the order numpy's BLAS sums a dot product: a few ulp).
* Long free runs stay together: after 3000 rounds (up to 15 000 RK4 steps) every row and the
  state still agree to 1e-13 -- the rounding differences of each round, carried by the
  closed loop, do not grow.
"""
import zlib

import numpy as np
import pytest

import netmrac as nm
from netmrac.agent.group import GroupCore
from netmrac.agent.params import agent_configs
from netmrac.agent.rounds import make_core
from netmrac.agent.straight_line import StraightLineCore
from netmrac.base.errors import ConfigError

TOLERANCE = 1e-13


def random_plant(rng, order: int) -> dict:
    """A relative-degree-1 plant with a monic, minimum-phase numerator (Assumption 1), often
    unstable, and a random initial state."""
    zeros = -rng.uniform(0.5, 5.0, order - 1)
    poles = rng.uniform(-3.0, 3.0, order)
    return {"num": [float(c) for c in np.poly(zeros)] if order > 1 else [1.0],
            "den": [float(c) for c in np.poly(poles)],
            "x0": [float(v) for v in rng.normal(0.0, 0.5, order)]}


def scenario(rng, *, m, order, tuner, error, mu, bias, filter_input, substeps):
    graph = nm.make_graph("random", m, seed=int(rng.integers(1000))) if m > 2 else \
        nm.make_graph("cyclic" if m == 2 else "star", m)
    poles = [float(p) for p in -rng.uniform(0.5, 4.0, order - 1)]
    theta0 = [float(v) for v in rng.normal(0.0, 0.3, 2 * order + int(bias))]
    return nm.load_scenario("default").with_(
        graph=graph,
        plants={"agents": {i: random_plant(rng, order) for i in range(1, m + 1)}},
        filter={"poles": poles, "input": filter_input},
        tuner={"kind": tuner, "gamma": float(rng.uniform(0.5, 3.0)),
               "beta": float(rng.uniform(0.5, 3.0)), "mu": mu},
        adaptation={"error": error, "bias": bias},
        initial={"theta": theta0},
        timing={"dt": 0.001, "delta": 0.001 * substeps, "duration": 0.001 * substeps * 20})


CASES = [
    # m, order, tuner, error, mu, bias, filter input, substeps
    (1, 2, "gradient", "local", 0.0, False, "applied", 1),
    (1, 2, "ht1", "local", 0.1, False, "applied", 5),
    (1, 2, "ht2", "laplacian", 0.1, True, "commanded", 1),
    (1, 1, "ht2", "local", 0.0, False, "applied", 2),
    (1, 3, "gradient", "laplacian", 0.0, True, "commanded", 3),
    (1, 3, "ht1", "laplacian", 0.05, False, "applied", 1),
    (3, 2, "ht2", "laplacian", 0.05, False, "applied", 2),
    (3, 2, "gradient", "local", 0.0, True, "commanded", 1),
    (2, 3, "ht1", "local", 0.2, True, "applied", 1),
]


def rel_gap(a, b, scale=None) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    size = np.maximum(1.0, np.abs(b)) if scale is None else np.maximum(1.0, scale)
    return float(np.max(np.abs(a - b) / size))


def row_scale(core: GroupCore, r: float) -> np.ndarray:
    """The size of each sample field: |value|, and for u the sum of |theta_k eta_k|."""
    sig = core.set.signals(np.asarray(core.q)[None, :], np.array([r]))
    return np.abs(sig["theta"][0] * sig["eta"][0]).sum(axis=1)


IDS = [f"m{c[0]}-n{c[1]}-{c[2]}-{c[3]}-mu{c[4]}-{'bias' if c[5] else 'nobias'}-{c[6]}-x{c[7]}"
       for c in CASES]


def cores(case):
    """The two cores of a case and its random generator (seeded by the case: repeatable)."""
    m, order, tuner, error, mu, bias, filter_input, substeps = case
    rng = np.random.default_rng(zlib.crc32(repr(case).encode()))
    s = scenario(rng, m=m, order=order, tuner=tuner, error=error, mu=mu, bias=bias,
                 filter_input=filter_input, substeps=substeps)
    ids = [1, 3] if m == 3 else list(range(1, m + 1))   # m = 3: a member and a remote neighbour
    configs = agent_configs(s, ids)
    lean, ref = StraightLineCore(configs), GroupCore(configs)
    assert (lean.ids, lean.remote_y, lean.remote_e) == (ref.ids, ref.remote_y, ref.remote_e)
    return lean, ref, rng


def rounds_gap(lean, ref, rng, rounds: int, *, same_start: bool) -> float:
    """The largest relative gap of outputs, errors, rows and states over ``rounds`` rounds of
    random inputs; with ``same_start`` each round starts both cores from numpy's state."""
    worst = 0.0
    u = ref.names.index("u")
    for k in range(rounds):
        if same_start:
            lean.q[:] = ref.q.tolist()
            lean._y = lean._outputs(lean.q)
        r = 10.0 * np.sin(0.003 * k) + rng.normal(0.0, 0.1)
        y_l = 5.0 * np.cos(0.002 * k) + rng.normal(0.0, 0.1)
        y_remote = list(rng.normal(0.0, 2.0, len(ref.remote_y)))
        e_remote = list(rng.normal(0.0, 1.0, len(ref.remote_e)))
        worst = max(worst, rel_gap(lean.outputs(), ref.outputs()),
                    rel_gap(lean.errors(y_remote, y_l), ref.errors(y_remote, y_l)))
        last = k == rounds - 1
        u_scale = row_scale(ref, r)
        a = np.asarray(lean.step(r, y_remote, y_l, e_remote, advance=not last))
        b = ref.step(r, y_remote, y_l, e_remote, advance=not last)
        worst = max(worst, rel_gap(np.delete(a, u, 1), np.delete(b, u, 1)),
                    rel_gap(a[:, u], b[:, u], u_scale), rel_gap(lean.q, ref.q))
    assert np.all(np.isfinite(ref.q)) and np.abs(ref.q).max() > 1e-3   # a live run
    return worst


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_one_round_from_the_same_state_is_the_same_map(case):
    lean, ref, rng = cores(case)
    worst = rounds_gap(lean, ref, rng, 1000, same_start=True)
    assert worst <= 1e-14, worst


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_long_free_runs_of_the_two_rounds_stay_together(case):
    lean, ref, rng = cores(case)
    worst = rounds_gap(lean, ref, rng, 3000, same_start=False)
    assert worst <= TOLERANCE, worst


def test_a_diverged_state_names_the_member():
    s = nm.load_scenario("default").with_(tuner={"gamma": 1e6})
    lean = StraightLineCore(agent_configs(s, [1, 2, 3, 4, 5]))
    for _ in range(200):
        lean.step(10.0, [], 3.0)
        if lean.diverged() is not None:
            break
    assert lean.diverged() in lean.ids
    assert not all(abs(v) < 1e8 for v in lean.q)


def test_the_node_core_is_the_straight_line_round_unless_asked(monkeypatch):
    configs = agent_configs(nm.load_scenario("default"), [2])
    assert isinstance(make_core(configs), StraightLineCore)
    monkeypatch.setenv("NETMRAC_CORE", "numpy")
    assert isinstance(make_core(configs), GroupCore)
    monkeypatch.setenv("NETMRAC_CORE", "straight")
    assert isinstance(make_core(configs), StraightLineCore)
    monkeypatch.setenv("NETMRAC_CORE", "Numpy")         # not quietly the straight line
    with pytest.raises(ConfigError,
                       match=r"NETMRAC_CORE: is 'Numpy' \(allowed: straight \| numpy\)"):
        make_core(configs)


def test_the_generated_source_has_no_numpy_and_names_its_agents():
    core = StraightLineCore(agent_configs(nm.load_scenario("default"), [2, 3]))
    assert "agents [2, 3]" in core.source.splitlines()[0]
    assert "np." not in core.source and "import" not in core.source
