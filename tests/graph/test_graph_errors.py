"""Every rejection of a graph file is one ConfigError line naming file, field and problem."""
import numpy as np
import pytest

from netmrac.base.errors import ConfigError
from netmrac.graph.graph import _check_balanced, read_graph

GOOD_ROWS = "  1: {leader: 0.5, 2: 0.5}\n  2: {leader: 0.5, 1: 0.5}\n"


def doc(rows=GOOD_ROWS, agents="2", extra=""):
    return f"name: bad\nagents: {agents}\n{extra}weights:\n{rows}"


# (case id, file text, field in the message, key phrase)
CASES = [
    ("malformed-yaml", "name: x\nagents: [2\nweights: {}\n", "", "is not valid YAML at line 3"),
    ("duplicate-agent", doc(GOOD_ROWS + "  2: {leader: 1.0}\n"), "",
     "line 6, column 3: duplicate key 2"),
    ("duplicate-neighbour", doc("  1: {leader: 0.5, 2: 0.25, 2: 0.25}\n  2: {leader: 1.0}\n"),
     "", "line 4, column 29: duplicate key 2"),
    ("not-a-mapping", "- name: x\n- agents: 2\n", "(top level)", "must be a mapping, got list"),
    ("empty-file", "", "(top level)", "must be a mapping, got nothing"),
    ("unknown-key", doc(extra="wieghts: {}\n"), "wieghts", "is not a known key"),
    ("missing-weights", "name: bad\nagents: 2\n", "weights", "is missing"),
    ("missing-name", doc().replace("name: bad\n", ""), "name", "is missing"),
    ("empty-name", doc().replace("name: bad", "name: ''"), "name", "is ''"),
    ("agents-zero", doc(agents="0"), "agents", "is 0"),
    ("agents-bool", doc(agents="true"), "agents", "is True"),
    ("agents-text", doc(agents="two"), "agents", "is 'two'"),
    ("weights-list", doc(rows="  - 1\n"), "weights", "is a list"),
    ("id-out-of-range", doc(GOOD_ROWS + "  3: {leader: 1.0}\n"), "weights.3", "not an agent id"),
    ("id-not-int", doc("  1: {leader: 1.0}\n  two: {leader: 1.0}\n"), "weights.two",
     "not an agent id"),
    ("agent-missing", doc("  1: {leader: 1.0}\n", agents="3"), "weights", "no row for agent(s) 2, 3"),
    ("row-not-mapping", doc("  1: 0.5\n  2: {leader: 1.0}\n"), "weights.1", "is 0.5"),
    ("unknown-neighbour", doc("  1: {leader: 0.5, 7: 0.5}\n  2: {leader: 1.0}\n"), "weights.1.7",
     "unknown neighbour 7"),
    ("leader-typo", doc("  1: {Leader: 1.0}\n  2: {leader: 1.0}\n"), "weights.1.Leader",
     "unknown neighbour 'Leader'"),
    ("self-loop", doc("  1: {leader: 0.5, 1: 0.5}\n  2: {leader: 1.0}\n"), "weights.1.1", "self-loop: agent 1"),
    ("weight-text", doc("  1: {leader: half, 2: 0.5}\n  2: {leader: 1.0}\n"), "weights.1.leader",
     "not a finite number"),
    ("weight-nan", doc("  1: {leader: .nan}\n  2: {leader: 1.0}\n"), "weights.1.leader",
     "not a finite number"),
    ("weight-bool", doc("  1: {leader: true}\n  2: {leader: 1.0}\n"), "weights.1.leader",
     "not a finite number"),
    ("weight-zero", doc("  1: {leader: 1.0, 2: 0}\n  2: {leader: 1.0}\n"), "weights.1.2",
     "not positive"),
    ("weight-negative", doc("  1: {leader: 1.5, 2: -0.5}\n  2: {leader: 1.0}\n"), "weights.1.2",
     "not positive"),
    ("row-sum", doc("  1: {leader: 0.5, 2: 0.25}\n  2: {leader: 1.0}\n"), "weights.1",
     "weights sum to 0.75, not 1"),
    ("empty-row", doc("  1: {}\n  2: {leader: 1.0}\n"), "weights.1", "weights sum to 0, not 1"),
    ("unreachable", doc("  1: {leader: 1.0}\n  2: {3: 1.0}\n  3: {2: 1.0}\n", agents="3"),
     "weights", "agent(s) 2, 3 not reachable from the leader"),
    ("eigenvalue", doc("  1: {leader: 1.0e-12, 2: 0.999999999999}\n  2: {1: 1.0}\n"), "weights",
     "without positive real part"),
]


@pytest.mark.parametrize("text, field, phrase", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_graph_file(tmp_path, text, field, phrase):
    path = tmp_path / "bad_graph.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        read_graph(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and "\n" not in message
    assert info.value.field == field and (not field or f": {field}: " in message)
    assert phrase in message and "(allowed: " in message


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="nope.yaml: graph file does not exist"):
        read_graph(tmp_path / "nope.yaml")


def test_unbalanced_matrices_are_rejected():
    # Unreachable from a file (D = I makes balance follow from row sums): check the guard itself.
    laplacian = np.array([[1.0, -0.25], [-0.5, 1.0]])
    with pytest.raises(ConfigError, match=r"g\.yaml: weights: not balanced: \(\(L_m - A_l\) 1\)_1"):
        _check_balanced("g.yaml", laplacian, np.array([0.5, 0.5]))
    _check_balanced("g.yaml", laplacian, np.array([0.75, 0.5]))
