"""A group of agents stepped as one set (one process, netmrac.agent.group) equals the network."""
import numpy as np
import pytest

from netmrac.agent.group import GroupCore
from netmrac.agent.params import agent_config, agent_configs, agent_parameters
from netmrac.agent.straight_line import StraightLineCore
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import leader_outputs, simulate

# graph, tuner, error form, the processes (groups of agent ids; a lone id is a group of one)
CASES = [("cyclic_5.yaml", "ht1", "laplacian", [[1, 2, 3], [4], [5]]),
         ("path_5.yaml", "ht2", "laplacian", [[1, 3, 5], [2, 4]]),
         ("star_5.yaml", "gradient", "local", [[2, 3, 4, 5], [1]]),
         ("random_9.yaml", "ht2", "local", [[1, 2, 3, 4, 5, 6, 7, 8, 9]]),
         ("random_9.yaml", "ht1", "laplacian", [[9, 1, 5], [2, 3, 4], [6, 7, 8]])]


CORES = {"straight_line": StraightLineCore, "numpy": GroupCore}


def group_core(s, ids, kind="numpy"):
    return CORES[kind](agent_configs(s, ids))


@pytest.mark.slow
@pytest.mark.parametrize("core", sorted(CORES))
@pytest.mark.parametrize("graph, kind, error, processes", CASES,
                         ids=[f"{c[0][:-5]}-{c[1]}-{c[2]}-{len(c[3])}" for c in CASES])
def test_groups_and_lone_agents_reproduce_the_network(scenario_file, graph, kind, error,
                                                      processes, core):
    """Processes exchange only what crosses between them (remote y and e), as the nodes do;
    a process of one agent is a group of one."""
    s = load_scenario(scenario_file("default", graph=graph, tuner={"kind": kind, "gamma": 2.0,
                                                                   "beta": 3.0, "mu": 0.05},
                                    adaptation={"error": error}, timing={"duration": 1.0}))
    traj = simulate(s)
    groups = [group_core(s, ids, core) for ids in processes]
    m = s.m
    y_rows, e_rows, u_rows, g_rows, theta_rows = [], [], [], [], []
    for k in range(s.timing.rounds + 1):
        y = {}
        for g in groups:
            y.update(zip(g.ids, g.outputs()))
        y_l = traj.y_leader[k]
        e = {}
        for g in groups:
            e.update(zip(g.ids, g.errors([y[j] for j in g.remote_y], y_l)))
        last = k == s.timing.rounds
        rows = {}
        for g in groups:
            block = g.step(traj.r[k], [y[j] for j in g.remote_y], y_l,
                           [e[j] for j in g.remote_e], advance=not last)
            rows.update(zip(g.ids, block))
        y_rows.append([rows[i][0] for i in range(1, m + 1)])
        e_rows.append([rows[i][1] for i in range(1, m + 1)])
        u_rows.append([rows[i][2] for i in range(1, m + 1)])
        g_rows.append([rows[i][3] for i in range(1, m + 1)])
        theta_rows.append([rows[i][4:4 + traj.theta.shape[2]] for i in range(1, m + 1)])
    np.testing.assert_allclose(np.array(y_rows), traj.y, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(np.array(e_rows), traj.e, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(np.array(u_rows), traj.u, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(np.array(theta_rows), traj.theta, rtol=1e-10, atol=1e-10)
    # g = e (local) or L_m^T e = e - A_m^T e (Eq. 22), from the simulated errors
    g = traj.e - traj.e @ s.graph.adjacency if error == "laplacian" else traj.e
    np.testing.assert_allclose(np.array(g_rows), g, rtol=1e-10, atol=1e-10)


def test_a_group_knows_what_crosses_its_border(scenario_file):
    s = load_scenario(scenario_file("default", graph="path_5.yaml",
                                    adaptation={"error": "laplacian"}))
    W = s.graph.adjacency               # W[i-1, j-1] = w_ij: agent i hears agent j
    ids = [1, 2]
    g = group_core(s, ids)
    heard = sorted({j + 1 for i in ids for j in np.flatnonzero(W[i - 1])} - set(ids))
    listeners = sorted({k + 1 for i in ids for k in np.flatnonzero(W[:, i - 1])} - set(ids))
    assert g.remote_y == heard and g.remote_e == listeners
    assert heard or listeners            # the case crosses the group's border


def test_a_diverging_group_names_its_member(scenario_file):
    s = load_scenario(scenario_file("default", graph="star_5.yaml", tuner={"gamma": 1e6},
                                    timing={"duration": 2.0}))
    g = group_core(s, [1, 2, 3, 4, 5])
    y_l = leader_outputs(s)[1]
    for k in range(s.timing.rounds):
        g.step(1.0, [], y_l[k])
        if g.diverged() is not None:
            break
    assert g.diverged() in {1, 2, 3, 4, 5}


def test_a_topic_has_one_reader_per_stepped_process_and_one_per_lone_agent():
    from netmrac.agent.rounds import leader_block_readers, topic_readers
    groups = [[1, 2, 3], [4, 5, 6], [7]]
    # agent 1's readers 2, 3 (its own process), 4, 5 (one process), 7 (alone)
    assert topic_readers(1, [2, 3, 4, 5, 7], groups, "sync", "none") == 2
    assert topic_readers(1, [2, 3, 4, 5, 7], groups, "realtime", "none") == 2
    # impaired links keep one core, one subscription per agent
    assert topic_readers(1, [2, 3, 4, 5, 7], groups, "sync", object()) == 5
    assert leader_block_readers(groups, "sync", "none") == 3
    assert leader_block_readers(groups, "realtime", object()) == 7


@pytest.mark.parametrize("value, fix", [(-1, "an integer >= 0"), (5, "0..4"),
                                        (True, "an integer >= 0")])
def test_reader_counts_are_checked(scenario_file, value, fix):
    from netmrac.base.errors import ConfigError
    s = load_scenario(scenario_file("default", graph="star_5.yaml"))
    params = agent_parameters(s, 2, readers=(1, 0))
    assert agent_config(params).y_readers == 1
    params["sync.y_readers"] = value
    with pytest.raises(ConfigError, match=r"sync\.y_readers.*" + fix):
        agent_config(params)


def test_agents_of_one_process_must_share_their_timeline_and_controller(scenario_file):
    """A hand-written params file whose agents of one process differ in a shared field is
    refused in one line naming the node and the parameter (before any stepping)."""
    from types import SimpleNamespace

    from netmrac.agent.rounds import check_same_config
    from netmrac.base.errors import ConfigError
    s = load_scenario(scenario_file("default", graph="star_5.yaml"))
    params = [agent_parameters(s, i) for i in (1, 2)]
    params[1]["sync.timeout"] = 3.0
    nodes = [SimpleNamespace(cfg=agent_config(p), get_name=lambda i=i: f"agent_{i}")
             for i, p in zip((1, 2), params)]
    with pytest.raises(ConfigError, match=r"ros-params of agent_2: sync\.timeout: differs from "
                                          r"agent_1's.*the same value for every agent"):
        check_same_config(nodes)
