"""Communication graph of the leader and the m followers (paper, Section 2, "Communication Network").

A graph file is YAML::

    name: star-5            # free text, required
    agents: 5               # m >= 1; agent ids are 1..m
    weights:                # for each agent i: the weight w_ij it gives each in-neighbour j
      1: {leader: 0.5, 2: 0.25, 5: 0.25}     # j is an agent id or "leader"
      2: {leader: 0.5, 1: 0.25, 3: 0.25}
      ...
    description: optional free text

Agent i computes e_i = w_i y_i - sum_j w_ij y_j (Eq. 3), with y_leader = y_l. Every agent must have
a row; a missing pair means w_ij = 0. Loading rejects, each with one :class:`ConfigError` line:
malformed YAML, duplicate keys, unknown/missing top-level keys, ``agents`` not an integer >= 1,
row ids outside 1..m, unknown neighbours, self-loops, weights not finite or <= 0, rows not summing
to 1 (D = I), an unbalanced network ((L_m - A_l) 1 != 0, Remark 2), agents the leader cannot reach
(Remark 2) and an L_m with an eigenvalue whose real part is not positive (Remark 1).

"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from numbers import Integral, Real
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import yaml

from netmrac.base.errors import ConfigError, quote
from netmrac.base.files import check_output_file, write_file
from netmrac.base.text import check_free_text, check_name
from netmrac.base.yamlfile import Fields, read_yaml

LEADER = "leader"
TOLERANCE = 1e-9  # on row sums, on balance, and the least real part allowed for eig(L_m)
MAX_AGENTS = 1000
"""Most followers of one graph (the paper's largest network has 13): checked before any row,
matrix or node is made, so ``agents: 1000000000`` is one line, not minutes and a MemoryError."""

Neighbour = int | str


class ReadOnlyDict(dict):
    """A dict that cannot be changed after it is made: a Graph's validated weights (a change
    would run unchecked). Reads, copies (``dict(w)``), pickling and ``==`` work as for a dict."""

    def _refuse(self, *args, **kwargs):
        raise TypeError("a Graph's weights are read-only (they were validated): build a new "
                        "Graph(name=..., m=..., weights=...) from a changed copy, dict(row)")

    __setitem__ = __delitem__ = __ior__ = _refuse
    clear = pop = popitem = setdefault = update = _refuse

    def __reduce__(self):
        return (type(self), (dict(self),))

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self

_KEYS = ("name", "agents", "weights", "description")


@dataclass(frozen=True)
class Graph:
    """A validated communication graph; constructing one runs every check.

    Parameters
    ----------
    name : str
        Free text, e.g. ``"star-5"``.
    m : int
        Number of followers; their ids are 1..m.
    weights : dict[int, dict[int | str, float]]
        ``weights[i][j] = w_ij`` > 0, the weight agent i gives in-neighbour j (an id or
        :data:`LEADER`). Stored canonically: rows by id, leader first, as read-only mappings
        (:class:`ReadOnlyDict`: a change after the checks would run unchecked).
    source : str
        Where the graph came from (file name or ``"<generated ...>"``); used in error messages,
        ignored by ``==``.
    description : str
        Optional free text.

    Examples
    --------
    >>> g = Graph(name="two", m=2, weights={1: {"leader": 1.0}, 2: {1: 1.0}})
    >>> g.layers.tolist(), g.laplacian.tolist()
    ([1, 2], [[1.0, 0.0], [-1.0, 1.0]])
    """

    name: str
    m: int
    weights: dict[int, dict[Neighbour, float]]
    source: str = field(default="<graph>", compare=False)
    description: str = ""

    def __post_init__(self) -> None:
        _check_text(self.source, "name", self.name, required=True)
        _check_text(self.source, "description", self.description, required=False)
        check_agent_count(self.m, self.source, "agents")
        object.__setattr__(self, "m", int(self.m))
        object.__setattr__(self, "weights", _checked_weights(self.source, self.m, self.weights))
        _check_network(self)

    @property
    def agent_ids(self) -> list[int]:
        """Follower ids 1..m."""
        return list(range(1, self.m + 1))

    @property
    def adjacency(self) -> np.ndarray:
        """A_m (m x m): entry (i, j) is w_ij between followers."""
        a = np.zeros((self.m, self.m))
        for i, row in self.weights.items():
            for j, w in row.items():
                if j != LEADER:
                    a[i - 1, j - 1] = w
        return a

    @property
    def laplacian(self) -> np.ndarray:
        """Laplacian-like L_m = D - A_m with D = I (Section 2)."""
        return np.eye(self.m) - self.adjacency

    @property
    def leader_weights(self) -> np.ndarray:
        """diag(A_l): w_il per agent, zero for agents that do not hear the leader."""
        return np.array([self.leader_weight(i) for i in self.agent_ids])

    @property
    def layers(self) -> np.ndarray:
        """Layer q_i of each agent (index i - 1): hop distance from the leader, first layer = 1."""
        return _hop_distances(self.m, self.weights)

    def leader_weight(self, i: int) -> float:
        """w_il, 0.0 if agent i does not hear the leader."""
        return self._row(i).get(LEADER, 0.0)

    def in_neighbours(self, i: int) -> list[int]:
        """Agents j (not the leader) whose output agent i measures (w_ij > 0), sorted."""
        return sorted(j for j in self._row(i) if j != LEADER)

    def out_weights(self, i: int) -> dict[int, float]:
        """``{k: w_ki}`` for every agent k that listens to agent i, sorted by k."""
        self._row(i)
        return {k: row[i] for k, row in self.weights.items() if i in row}

    def out_neighbours(self, i: int) -> list[int]:
        """Agents k that list i as in-neighbour, sorted."""
        return list(self.out_weights(i))

    def to_dict(self) -> dict[str, Any]:
        """The YAML mapping of this graph (``description`` only if non-empty)."""
        data: dict[str, Any] = {"name": self.name}
        if self.description:
            data["description"] = self.description
        data["agents"] = self.m
        data["weights"] = {i: dict(row) for i, row in self.weights.items()}
        return data

    def _row(self, i: int) -> dict[Neighbour, float]:
        try:
            return self.weights[i]
        except KeyError:
            raise KeyError(f"{self.name}: no agent {i!r} (ids are 1..{self.m})") from None


# ---------------------------------------------------------------------------------------------
# checks


def check_agent_count(m: Any, source: str, field: str) -> int:
    """A number of followers m: an integer in 1..MAX_AGENTS (checked before allocating)."""
    if isinstance(m, bool) or not isinstance(m, Integral) or m < 1:
        raise ConfigError(source, field, f"is {quote(m)}", f"an integer >= 1 (at most {MAX_AGENTS})")
    if m > MAX_AGENTS:
        raise ConfigError(source, field, f"is {quote(m)}, more than the cap of {MAX_AGENTS} "
                          "agents", f"an integer in 1..{MAX_AGENTS} (MAX_AGENTS)")
    return int(m)


def _check_text(source: str, name: str, value: Any, required: bool) -> None:
    """A graph's name: one line of printable text; its description: free text."""
    if required:
        check_name(value, source, name)
    else:
        check_free_text(value, source, name)


def _is_id(value: Any, m: int) -> bool:
    return isinstance(value, Integral) and not isinstance(value, bool) and 1 <= value <= m


def _checked_weights(source: str, m: int, weights: Any) -> dict[int, dict[Neighbour, float]]:
    """Check ids, neighbours, weight values and row sums; return the canonical weights."""
    if not isinstance(weights, Mapping):
        raise ConfigError(source, "weights", f"is a {type(weights).__name__}",
                          "a mapping {agent id: row}")
    for i in weights:
        if not _is_id(i, m):
            raise ConfigError(source, f"weights.{i}", "is not an agent id", f"integers 1..{m}")
    missing = [i for i in range(1, m + 1) if i not in weights]
    if missing:
        raise ConfigError(source, "weights", f"has no row for agent(s) {_ids(missing)}",
                          f"one row for every agent 1..{m}")
    out: dict[int, dict[Neighbour, float]] = {}
    for i in range(1, m + 1):
        row, where = weights[i], f"weights.{i}"
        if not isinstance(row, Mapping):
            raise ConfigError(source, where, f"is {row!r}", "a mapping {neighbour: weight}")
        for j, w in row.items():
            if j != LEADER and not _is_id(j, m):
                raise ConfigError(source, f"{where}.{j}", f"unknown neighbour {j!r}",
                                  f"'{LEADER}' or an agent id 1..{m}")
            if j == i:
                raise ConfigError(source, f"{where}.{j}", f"self-loop: agent {i} hears itself",
                                  f"neighbours other than agent {i}")
            if isinstance(w, bool) or not isinstance(w, Real) or abs(w) > 1.7976931348623157e308 \
                    or not math.isfinite(w):
                raise ConfigError(source, f"{where}.{j}", f"weight {quote(w)} is not a finite number",
                                  "a number > 0")
            if w <= 0:
                raise ConfigError(source, f"{where}.{j}", f"weight {w!r} is not positive",
                                  "a number > 0; leave out a neighbour that is not heard")
        total = math.fsum(float(w) for w in row.values())
        if abs(total - 1.0) > TOLERANCE:
            raise ConfigError(source, where, f"weights sum to {total:.12g}, not 1",
                              "in-weights, leader included, summing to 1: D = I, Section 2")
        ordered = sorted(row, key=lambda j: (j != LEADER, j if j != LEADER else 0))
        out[i] = ReadOnlyDict({(j if j == LEADER else int(j)): float(row[j]) for j in ordered})
    return ReadOnlyDict(out)


def _check_network(graph: Graph) -> None:
    """Remarks 1-2 on the matrices: balance, reachability from the leader, eig(L_m)."""
    _check_balanced(graph.source, graph.laplacian, graph.leader_weights)
    unreachable = [i for i, q in zip(graph.agent_ids, graph.layers) if q == 0]
    if unreachable:
        raise ConfigError(graph.source, "weights",
                          f"agent(s) {_ids(unreachable)} not reachable from the leader",
                          "a directed path leader -> i for every agent, Remark 2")
    eig = np.linalg.eigvals(graph.laplacian)
    worst = eig[np.argmin(eig.real)]
    if worst.real <= TOLERANCE:
        raise ConfigError(graph.source, "weights",
                          f"L_m has eigenvalue {worst:.6g} without positive real part",
                          f"eigenvalues with real part > {TOLERANCE:g}, Remark 1")


def _check_balanced(source: str, laplacian: np.ndarray, leader_weights: np.ndarray) -> None:
    """Remark 2: (L_m - A_l) 1 = 0. With D = I it follows from the row sums; kept as a guard."""
    residual = laplacian.sum(axis=1) - leader_weights
    bad = np.flatnonzero(np.abs(residual) > TOLERANCE)
    if bad.size:
        i = int(bad[0])
        raise ConfigError(source, "weights",
                          f"not balanced: ((L_m - A_l) 1)_{i + 1} = {residual[i]:.12g}",
                          "(L_m - A_l) 1 = 0, Remark 2")


def _hop_distances(m: int, weights: Mapping[int, Mapping[Neighbour, float]]) -> np.ndarray:
    """Breadth-first hop distance from the leader along j -> i edges; 0 = unreachable."""
    listeners: dict[Neighbour, list[int]] = {}
    for i, row in weights.items():
        for j in row:
            listeners.setdefault(j, []).append(i)
    dist = np.zeros(m, dtype=int)
    queue: deque[tuple[Neighbour, int]] = deque([(LEADER, 0)])
    while queue:
        j, d = queue.popleft()
        for i in listeners.get(j, []):
            if dist[i - 1] == 0:
                dist[i - 1] = d + 1
                queue.append((i, d + 1))
    return dist


def _ids(ids: list[int]) -> str:
    return ", ".join(map(str, ids))


# ---------------------------------------------------------------------------------------------
# YAML (strict parsing: netmrac.base.yamlfile rejects syntax errors and duplicate keys)


def graph_from_dict(data: Any, source: str) -> Graph:
    """Check the top level of a parsed graph file and build the (validated) :class:`Graph`."""
    top = Fields(data, source, "", _KEYS)
    return Graph(name=top.raw("name"), m=top.raw("agents"), weights=top.raw("weights"),
                 source=source, description=top.raw("description", ""))


def load_graph(path: str | Path) -> Graph:
    """Read, parse and validate a graph file."""
    return read_graph_file(path)[0]


def read_graph_file(path: str | Path) -> tuple[Graph, str]:
    """:func:`load_graph` and the file's text (what a scenario and a bag carry), read once."""
    data, text = read_yaml(path, "graph")
    return graph_from_dict(data, str(path)), text


def dump_graph_yaml(graph: Graph) -> str:
    """The graph as YAML in the documented format, one flow-style row per agent."""
    return yaml.safe_dump(graph.to_dict(), sort_keys=False, default_flow_style=None, width=100)


def save_graph(graph: Graph, path: str | Path) -> None:
    """Write :func:`dump_graph_yaml` to ``path``.

    Parameters
    ----------
    graph : Graph
        The graph to save.
    path : str or Path
        The file, in an existing folder; an existing file is replaced (written anew and
        renamed into place). A symbolic link is refused: nothing is written through one.

    Returns
    -------
    None

    Raises
    ------
    ConfigError
        The file cannot be written.

    Examples
    --------
    >>> import netmrac as nm
    >>> nm.save_graph(nm.path_graph(3), "path_3.yaml")          # doctest: +SKIP
    >>> nm.load_graph("path_3.yaml") == nm.path_graph(3)        # doctest: +SKIP
    True
    """
    if not isinstance(graph, Graph):
        raise ConfigError("save_graph", "graph", f"is {quote(graph)}",
                          "a Graph (load_graph, make_graph, star_graph, ...)")
    check_output_file(path, "save_graph path")    # a link is refused, as for graph -o
    try:
        write_file(path, dump_graph_yaml(graph))
    except OSError as exc:
        raise ConfigError(str(path), "", f"cannot write file: {exc.strerror or exc}",
                          "a writable path") from None
