"""Lossy, delayed links: the Link model, the scenario section, and the simulation hook."""
import numpy as np
import pytest

from netmrac.agent.straight_line import StraightLineCore
from netmrac.agent.impairments import (Impairments, Link, LinkImpairment, NetworkLinks,
                                       agent_links)
from netmrac.base.errors import ConfigError
from netmrac.model.scenario import load_scenario, parse_impairments
from netmrac.sim.network import simulate


def taken(link: Link, values) -> list[float]:
    return [link.take(k, v) for k, v in enumerate(values)]


def test_a_trivial_link_is_the_identity():
    link = Link(LinkImpairment(), seed=3, receiver=2, sender=1)
    assert link.identity
    assert taken(link, [5.0, 6.0, 7.0]) == [5.0, 6.0, 7.0]


def test_a_fixed_delay_shifts_and_holds_the_round_0_value_first():
    link = Link(LinkImpairment(delay=2), seed=0, receiver=2, sender=1)
    assert taken(link, [10.0, 11.0, 12.0, 13.0, 14.0]) == [10.0, 10.0, 10.0, 11.0, 12.0]


@pytest.mark.parametrize("imp", [LinkImpairment(drop=0.3), LinkImpairment(random_delay=4),
                                 LinkImpairment(drop=0.5, delay=3, random_delay=6)])
def test_take_follows_the_schedule_the_simulation_uses(imp):
    values = np.arange(3000, dtype=float) * 0.5
    one = Link(imp, seed=7, receiver=4, sender=2)
    bulk = Link(imp, seed=7, receiver=4, sender=2)
    assert taken(one, values) == list(values[bulk.source_rounds(values.size)])


def test_the_freshest_arrival_is_used_and_never_an_older_one():
    link = Link(LinkImpairment(drop=0.2, random_delay=8), seed=1, receiver=3, sender="leader")
    src = link.source_rounds(5000)
    assert (np.diff(src) >= 0).all() and (src <= np.arange(5000)).all()
    assert (np.arange(5000) - src).max() >= 8          # losses make the age exceed the delay


def test_links_are_seeded_per_receiver_sender_channel():
    imp = LinkImpairment(drop=0.5)
    a = Link(imp, 1, 3, 2).source_rounds(400)
    assert np.array_equal(a, Link(imp, 1, 3, 2).source_rounds(400))
    for other in (Link(imp, 2, 3, 2), Link(imp, 1, 2, 3), Link(imp, 1, 3, 2, channel="e")):
        assert not np.array_equal(a, other.source_rounds(400))


def test_a_silent_link_holds_its_last_value_forever():
    link = Link(LinkImpairment(), seed=0, receiver=2, sender=1, silent_round=3)
    assert taken(link, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]) == [0.0, 1.0, 2.0, 2.0, 2.0, 2.0]


def test_rounds_must_be_taken_in_order():
    link = Link(LinkImpairment(delay=1), seed=0, receiver=2, sender=1)
    link.take(0, 1.0)
    with pytest.raises(ValueError, match="round 2 taken, expected round 1"):
        link.take(2, 1.0)


# -- scenario section ------------------------------------------------------------------------

SECTION = {"seed": 4, "drop": 0.1, "delay": 2, "random_delay": 1,
           "links": {"1<-leader": {"drop": 0.5}, "2<-1": {"delay": 0}},
           "silent": [{"agent": 3, "from": 0.5}, {"link": "1<-2", "from": 0.25}]}


def test_the_section_is_parsed_and_round_trips(scenario_file):
    s = load_scenario(scenario_file("default", impairments=SECTION))
    imp = s.impairments
    assert isinstance(imp, Impairments) and imp.seed == 4
    assert imp.link(1, "leader") == LinkImpairment(0.5, 2, 1)      # override inherits defaults
    assert imp.link(2, 1) == LinkImpairment(0.1, 0, 1)
    assert imp.link(3, 2) == imp.default
    assert imp.silent_from(5, 3) == 0.5 and imp.silent_from(1, 2) == 0.25
    assert imp.silent_from(3, 2) is None
    again = load_scenario(scenario_file("default", impairments=imp.to_dict()))
    assert again.impairments == imp
    # a node re-reads the section from its parameters without the graph
    assert parse_impairments(imp.to_dict(), "ros-params", None, s.error_form, s.timing) == imp
    assert load_scenario(scenario_file("default")).impairments == "none"


@pytest.mark.parametrize("section, field", [
    ({"drop": 1.5}, "impairments.drop"),
    ({"delay": -1}, "impairments.delay"),
    ({"delay": 1.5}, "impairments.delay"),
    ({"seed": "x"}, "impairments.seed"),
    ({"dorp": 0.1}, "impairments.dorp"),
    ({"links": {"1<-3": {"drop": 0.1}}}, "impairments.links.1<-3"),     # 1 does not hear 3
    ({"links": {"9<-1": {"drop": 0.1}}}, "impairments.links.9<-1"),
    ({"links": {"1-2": {"drop": 0.1}}}, "impairments.links.1-2"),
    ({"links": {"2<-1": {"jitter": 1}}}, "impairments.links.2<-1.jitter"),
    ({"silent": [{"agent": 7, "from": 1.0}]}, "impairments.silent[0].agent"),
    ({"silent": [{"agent": 2, "link": "2<-1", "from": 1.0}]}, "impairments.silent[0].agent"),
    ({"silent": [{"agent": 2, "from": -1.0}]}, "impairments.silent[0].from"),
    ({"delay": 100000}, "impairments.delay"),
])
def test_bad_sections_are_one_line_errors_naming_the_field(scenario_file, section, field):
    path = scenario_file("default", impairments=section)
    with pytest.raises(ConfigError) as err:
        load_scenario(path)
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"{path}: {field}:")


@pytest.mark.parametrize("start", [1e308, 1e12])
def test_a_silence_after_any_possible_run_never_starts(scenario_file, start):
    # from / Delta beyond MAX_ROUNDS (1e308 would not even convert to a round number): the
    # link is as if no silence were given, and the run equals the one without it
    s = load_scenario(scenario_file("default", timing=SHORT,
                                    impairments={"seed": 1, "silent": [{"agent": 3,
                                                                        "from": start}]}))
    assert NetworkLinks.for_scenario(s).empty
    links = agent_links(s.impairments, 2, in_neighbours=[3], hears_leader=True,
                        out_neighbours=[], delta=s.timing.delta)
    assert all(link.silent_round is None for link in links.values())
    base = simulate(load_scenario(scenario_file("default", timing=SHORT)))
    assert np.array_equal(simulate(s).y, base.y)


def test_error_links_exist_only_with_the_laplacian_form(scenario_file):
    # on path-5 agent 3 listens to 2, so 2 hears e_3 -- with the Laplacian form only
    section = {"links": {"2<-3": {"drop": 0.2}}}
    with pytest.raises(ConfigError, match="impairments.links.2<-3"):
        load_scenario(scenario_file("default", graph="path_5.yaml", impairments=section))
    s = load_scenario(scenario_file("default", graph="path_5.yaml", impairments=section,
                                    adaptation={"error": "laplacian"}))
    assert s.impairments.link(2, 3).drop == 0.2


# -- in the simulation -----------------------------------------------------------------------

SHORT = {"duration": 2.0, "delta": 0.005}


@pytest.mark.slow
@pytest.mark.parametrize("error", ["local", "laplacian"])
def test_trivial_impairments_leave_the_run_bit_identical(scenario_file, error):
    base = simulate(load_scenario(scenario_file("default", timing=SHORT,
                                                adaptation={"error": error})))
    for section in ({"seed": 1}, {"seed": 1, "drop": 0.0, "delay": 0, "random_delay": 0}):
        s = load_scenario(scenario_file("default", timing=SHORT, adaptation={"error": error},
                                        impairments=section))
        assert NetworkLinks.for_scenario(s).empty
        traj = simulate(s)
        for name in ("y", "e", "u", "theta"):
            assert np.array_equal(getattr(traj, name), getattr(base, name))


@pytest.mark.slow
@pytest.mark.parametrize("error", ["local", "laplacian"])
def test_a_seeded_impaired_run_is_reproducible(scenario_file, error):
    path = scenario_file("default", timing=SHORT, adaptation={"error": error},
                         impairments={**SECTION, "seed": 9})
    first, second = simulate(load_scenario(path)), simulate(load_scenario(path))
    assert np.array_equal(first.y, second.y)
    clean = simulate(load_scenario(scenario_file("default", timing=SHORT,
                                                 adaptation={"error": error})))
    assert np.abs(first.y - clean.y).max() > 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("error", ["local", "laplacian"])
def test_node_cores_taking_inputs_through_links_reproduce_the_simulation(scenario_file, error):
    """The API a ROS node uses (agent_links + Link.take before its core's step) gives
    simulate()."""
    s = load_scenario(scenario_file("default", timing={"duration": 1.0},
                                    adaptation={"error": error},
                                    impairments={"seed": 2, "drop": 0.3, "delay": 1,
                                                 "random_delay": 3,
                                                 "silent": [{"agent": 2, "from": 0.5}]}))
    traj = simulate(s)
    cores = {i: StraightLineCore.from_scenario(s, [i]) for i in s.graph.agent_ids}
    hears_leader = {i: s.graph.leader_weight(i) > 0 for i in cores}
    links = {i: agent_links(s.impairments, i, in_neighbours=c.remote_y,
                            hears_leader=hears_leader[i], out_neighbours=c.remote_e,
                            delta=s.timing.delta) for i, c in cores.items()}
    for k in range(s.timing.rounds + 1):
        y = {i: c.outputs()[0] for i, c in cores.items()}
        heard = {i: [links[i][("y", j)].take(k, y[j]) for j in c.remote_y]
                 for i, c in cores.items()}
        y_l = {i: links[i][("y", "leader")].take(k, traj.y_leader[k]) if hears_leader[i]
               else 0.0 for i in cores}
        e = {i: c.errors(heard[i], y_l[i])[0] for i, c in cores.items()}
        e_out = {i: [links[i][("e", j)].take(k, e[j]) for j in c.remote_e]
                 for i, c in cores.items()}
        samples = {i: c.step(traj.r[k], heard[i], y_l[i], e_out[i],
                             advance=k < s.timing.rounds)[0] for i, c in cores.items()}
        np.testing.assert_allclose([samples[i][0] for i in sorted(samples)], traj.y[k],
                                   rtol=1e-12, atol=1e-12)
