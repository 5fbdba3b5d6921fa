"""The Section 5 topologies (docs/paper-reproduction.md) and the ``netmrac graph`` command."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from netmrac.base.errors import ConfigError
from netmrac.graph.generators import TOPOLOGIES, make_graph, random_layered_graph
from netmrac.graph.graph import LEADER, graph_from_dict, read_graph

ROOT = Path(__file__).resolve().parents[2]
SEEDS = [0, 1, 2, 7, 42]


def assert_valid(g, m):
    """Every check of Remarks 1-2, re-done here independently of the validator."""
    assert g.m == m and g.agent_ids == list(range(1, m + 1))
    L, a_l = g.laplacian, g.leader_weights
    np.testing.assert_allclose(np.diag(L), 1.0)  # D = I
    np.testing.assert_allclose((L - np.diag(a_l)) @ np.ones(m), 0.0, atol=1e-12)  # balanced
    assert np.all(np.linalg.eigvals(L).real > 1e-9)  # Remark 1
    assert np.all(g.layers >= 1)  # reachable (Remark 2)
    assert graph_from_dict(g.to_dict(), "round trip") == g


@pytest.mark.parametrize("m", range(1, 14))
@pytest.mark.parametrize("topology", sorted(TOPOLOGIES))
def test_every_topology_passes_every_check(topology, m):
    for seed in SEEDS if topology == "random" else [0]:
        g = make_graph(topology, m, seed=seed)
        assert_valid(g, m)
        assert g.name.startswith(f"{topology}-{m}")
        assert g.source.startswith(f"<generated {topology} m={m}")


@pytest.mark.parametrize("topology", sorted(TOPOLOGIES))
def test_one_agent_hears_only_the_leader(topology):
    assert make_graph(topology, 1).weights == {1: {LEADER: 1.0}}


def test_star_small_cases():
    assert make_graph("star", 2).weights == {1: {LEADER: 0.5, 2: 0.5}, 2: {LEADER: 0.5, 1: 0.5}}
    g = make_graph("star", 7)
    assert all(g.leader_weight(i) == 0.5 for i in g.agent_ids)
    assert g.weights[1] == {LEADER: 0.5, 2: 0.25, 7: 0.25}


def test_cyclic_9_farthest_agents_are_4_5_6():
    g = make_graph("cyclic", 9)
    assert g.layers.tolist() == [1, 2, 3, 4, 5, 4, 3, 2, 1]
    assert sorted(np.argsort(g.layers)[-3:] + 1) == [4, 5, 6]
    assert g.weights[1] == {LEADER: 0.5, 2: 0.5} and g.weights[9] == {LEADER: 0.5, 8: 0.5}


@pytest.mark.parametrize("m", [1, 5, 13])
def test_path_layers(m):
    g = make_graph("path", m)
    assert g.layers.tolist() == list(range(1, m + 1))
    np.testing.assert_allclose(g.laplacian, np.eye(m) - np.eye(m, k=-1))


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("m", [1, 2, 3, 9, 13])
def test_random_layers_and_weights(m, seed):
    g = random_layered_graph(m, seed=seed)
    layers = g.layers
    assert layers.max() == min(3, m) and sorted(layers.tolist()) == layers.tolist()
    for i in g.agent_ids:
        q, row = layers[i - 1], g.weights[i]
        if q == 1:
            assert row[LEADER] == max(row.values())
        else:
            prev = [j for j in row if layers[j - 1] == q - 1]
            own = [j for j in row if layers[j - 1] == q]
            assert LEADER not in row and 1 <= len(prev) <= 2 and len(own) <= 1
            assert len(prev) + len(own) == len(row)


def test_random_is_seeded():
    assert random_layered_graph(9, seed=3) == random_layered_graph(9, seed=3)
    assert len({str(random_layered_graph(9, seed=s).weights) for s in SEEDS}) > 1
    assert random_layered_graph(9, seed=0) == read_graph(ROOT / "netmrac/data/graphs/random_9.yaml")


@pytest.mark.parametrize("call, field", [
    (lambda: make_graph("ring", 3), "topology"),
    (lambda: make_graph("star", 0), "m"),
    (lambda: make_graph("path", True), "m"),
    (lambda: make_graph("cyclic", 2.0), "m"),
    (lambda: random_layered_graph(5, seed=-1), "seed"),
    (lambda: random_layered_graph(5, layers=0), "layers"),
])
def test_bad_generator_arguments(call, field):
    with pytest.raises(ConfigError) as info:
        call()
    assert info.value.field == field


def run_cli(*args):
    return subprocess.run([sys.executable, "scripts/make_graph.py", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=60)


@pytest.mark.system
@pytest.mark.parametrize("args", [("star", "5"), ("random", "9", "--seed", "4"), ("path", "1")])
def test_cli_output_loads_back(tmp_path, args):
    out = run_cli(*args)
    assert out.returncode == 0, out.stderr
    (tmp_path / "g.yaml").write_text(out.stdout)
    seed = int(args[3]) if len(args) > 2 else 0
    assert read_graph(tmp_path / "g.yaml") == make_graph(args[0], int(args[1]), seed=seed)


@pytest.mark.system
def test_cli_writes_file(tmp_path):
    target = tmp_path / "c.yaml"
    out = run_cli("cyclic", "4", "-o", str(target))
    assert out.returncode == 0 and out.stdout == f"wrote {target}\n" and out.stderr == ""
    assert read_graph(target) == make_graph("cyclic", 4)


@pytest.mark.system
@pytest.mark.parametrize("where", ["before", "after"])
def test_cli_quiet_writes_nothing_on_stdout(tmp_path, where):
    target = tmp_path / "c.yaml"
    args = ["path", "3", "-o", str(target)]
    out = run_cli(*(["-q", *args] if where == "before" else [*args, "-q"]))
    assert out.returncode == 0 and out.stdout == "" and out.stderr == ""
    assert read_graph(target) == make_graph("path", 3)


@pytest.mark.parametrize("args, phrase", [
    (("star", "0"), "M: is 0"),
    (("ring", "3"), "invalid choice"),
    (("star", "x"), "invalid int value"),
    (("star",), "required"),
])
@pytest.mark.system
def test_cli_bad_arguments(args, phrase):
    out = run_cli(*args)
    assert out.returncode == 2 and out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert "Traceback" not in out.stderr and phrase in out.stderr
