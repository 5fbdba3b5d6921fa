"""Graph matrices, neighbour queries and YAML round trips (paper Section 2, Eq. 3)."""
from pathlib import Path

import numpy as np
import pytest

from netmrac.graph.generators import cyclic_graph, path_graph, star_graph
from netmrac.graph.graph import LEADER, Graph, dump_graph_yaml, graph_from_dict, read_graph, save_graph

GRAPHS_DIR = Path(__file__).resolve().parents[2] / "netmrac" / "data" / "graphs"
SHIPPED = {"star_5": "star-5", "star_3": "star-3", "cyclic_5": "cyclic-5", "path_5": "path-5",
           "random_9": "random-9-seed0", "single_1": "single-1"}


def test_star_3_matrices_by_hand():
    g = star_graph(3)
    np.testing.assert_allclose(g.laplacian, [[1, -0.25, -0.25], [-0.25, 1, -0.25], [-0.25, -0.25, 1]])
    np.testing.assert_allclose(g.leader_weights, [0.5, 0.5, 0.5])
    np.testing.assert_allclose(g.adjacency, np.eye(3) - g.laplacian)


def test_cyclic_3_matrices_by_hand():
    g = cyclic_graph(3)
    np.testing.assert_allclose(g.laplacian, [[1, -0.5, 0], [-0.5, 1, -0.5], [0, -0.5, 1]])
    np.testing.assert_allclose(g.leader_weights, [0.5, 0, 0.5])
    np.testing.assert_array_equal(g.layers, [1, 2, 1])


def test_path_3_matrices_by_hand():
    g = path_graph(3)
    np.testing.assert_allclose(g.laplacian, [[1, 0, 0], [-1, 1, 0], [0, -1, 1]])
    np.testing.assert_allclose(g.leader_weights, [1, 0, 0])


def test_single_agent_is_classic_mrac():
    g = read_graph(GRAPHS_DIR / "single_1.yaml")
    np.testing.assert_allclose(g.laplacian, [[1.0]])
    np.testing.assert_allclose(g.leader_weights, [1.0])
    assert g.layers.tolist() == [1] and g.in_neighbours(1) == [] and g.out_neighbours(1) == []


def test_neighbour_queries():
    g = star_graph(5)
    assert g.agent_ids == [1, 2, 3, 4, 5]
    assert g.in_neighbours(1) == [2, 5]
    assert g.leader_weight(1) == 0.5
    assert g.out_neighbours(1) == [2, 5]
    assert g.out_weights(1) == {2: 0.25, 5: 0.25}
    p = path_graph(4)
    assert p.leader_weight(2) == 0.0
    assert p.out_weights(2) == {3: 1.0} and p.out_neighbours(4) == []
    with pytest.raises(KeyError, match="no agent 9"):
        p.in_neighbours(9)


def test_weights_are_canonical_and_graph_is_frozen():
    g = Graph(name="two", m=2, weights={2: {1: 1}, 1: {2: 0.5, LEADER: 0.5}})
    assert list(g.weights) == [1, 2]
    assert list(g.weights[1]) == [LEADER, 2]
    assert isinstance(g.weights[2][1], float)
    with pytest.raises(AttributeError):
        g.m = 3  # type: ignore[misc]


def test_layers_dtype_is_int():
    assert path_graph(4).layers.dtype.kind == "i"
    assert path_graph(4).layers.tolist() == [1, 2, 3, 4]


@pytest.mark.parametrize("stem", sorted(SHIPPED))
def test_shipped_files_load(stem):
    g = read_graph(GRAPHS_DIR / f"{stem}.yaml")
    assert g.name == SHIPPED[stem]
    assert g.source.endswith(f"{stem}.yaml")
    assert np.all(np.linalg.eigvals(g.laplacian).real > 0)


def test_shipped_files_match_their_generator():
    assert read_graph(GRAPHS_DIR / "star_5.yaml") == star_graph(5)
    assert read_graph(GRAPHS_DIR / "path_5.yaml") == path_graph(5)


def test_round_trip_through_file(tmp_path):
    g = star_graph(5)
    save_graph(g, tmp_path / "g.yaml")
    back = read_graph(tmp_path / "g.yaml")
    assert back == g and back.source == str(tmp_path / "g.yaml")
    assert graph_from_dict(g.to_dict(), "dict") == g


def test_dump_has_one_flow_row_per_agent():
    text = dump_graph_yaml(star_graph(5))
    assert "  1: {leader: 0.5, 2: 0.25, 5: 0.25}\n" in text
    assert text.startswith("name: star-5\n")
