"""One table per node (netmrac.model.params.Param): known keys, bounds and descriptors from it.

For the agent, the leader and the recorder: the parameters the launcher writes are the table's
(the optional ones may be missing), and every bound the table declares -- what
``ros2 param describe`` shows as the parameter's range -- is one its validator enforces: a
value just outside is one ConfigError line naming the key.
"""
from __future__ import annotations

import math

import pytest

import netmrac as nm
from netmrac.agent.params import PARAMETERS as AGENT, agent_config, agent_parameters
from netmrac.bag.recorder_params import PARAMETERS as RECORDER, recorder_config
from netmrac.base.errors import ConfigError
from netmrac.leader.params import PARAMETERS as LEADER, leader_config, leader_parameters
from netmrac.wire import run_topics


def _scenario():
    return nm.load_scenario("default").with_(adaptation={"error": "laplacian"})


def _agent():
    return agent_parameters(_scenario(), 2, readers=(1, 1))


def _leader():
    s = _scenario()
    return leader_parameters(s, [f"agent_{i}" for i in s.graph.agent_ids] + ["recorder"])


def _recorder():
    s = _scenario()
    return {"bag.path": "/tmp/netmrac-table-test/bag", "topics": run_topics(s.m, True),
            "timing.delta": s.timing.delta, "timing.rounds": s.timing.rounds, "mode": "sync",
            "sync.window": 64, "sync.timeout": 10.0, "run.scenario_file": "",
            "run.graph_file": "", "run.info_json": "{}", "run.id": "1", "run.stop_file": ""}


NODES = {"agent": (AGENT, _agent, agent_config), "leader": (LEADER, _leader, leader_config),
         "recorder": (RECORDER, _recorder, recorder_config)}


@pytest.mark.parametrize("node", sorted(NODES))
def test_what_a_node_is_given_is_what_its_table_declares(node):
    table, make, read = NODES[node]
    params = make()
    read(params)                                        # the launcher's parameters are valid
    assert set(params) <= set(table), sorted(set(params) - set(table))
    required = {key for key, p in table.items() if not p.optional}
    assert required <= set(params), sorted(required - set(params))
    assert all(p.description and not p.description.startswith("(") for p in table.values())


def _outside(param, value) -> list:
    """Values just outside the declared bounds, of the parameter's own type."""
    integer = isinstance(value, int) and not isinstance(value, bool)
    out = []
    if param.low is not None:
        out.append(param.low if param.low_open else
                   (int(param.low) - 1 if integer else math.nextafter(param.low, -math.inf)))
    if param.high is not None:
        out.append(int(param.high) + 1 if integer else math.nextafter(param.high, math.inf))
    return out


CASES = [(node, key) for node, (table, _, _) in sorted(NODES.items())
         for key, p in table.items() if p.low is not None or p.high is not None]


@pytest.mark.parametrize("node, key", CASES, ids=[f"{n}-{k}" for n, k in CASES])
def test_every_declared_bound_is_enforced(node, key):
    table, make, read = NODES[node]
    params = make()
    value = params.get(key, 0)
    for bad in _outside(table[key], value):
        changed = dict(params, **{key: bad})
        with pytest.raises(ConfigError, match=rf"\b{key.replace('.', r'[.]')}\b"):
            read(changed)
