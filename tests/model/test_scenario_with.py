"""Scenario.with_ / replace re-run the file loader's checks; the node params share them."""
from __future__ import annotations

import numpy as np
import pytest

from netmrac.agent.params import agent_config, agent_parameters
from netmrac.base.errors import ConfigError
from netmrac.graph.generators import make_graph
from netmrac.leader.params import leader_config, leader_parameters
from netmrac.model.scenario import Timing, load_scenario, scenario_from_texts
from netmrac.model.transfer import TransferFunction


@pytest.fixture(scope="module")
def paper_m1():
    return load_scenario("paper_m1")


def test_with_graph_object_gives_paper_plants_for_every_agent(paper_m1):
    s5 = paper_m1.with_(graph=make_graph("star", 5))
    assert s5.m == 5 and s5.graph.m == 5
    assert s5.agents[-1].plant == paper_m1.agents[0].plant          # k = 9 for the last agent
    loaded = load_scenario("paper_m1", graph="star_5")
    assert (s5.agents, s5.graph, s5.timing) == (loaded.agents, loaded.graph, loaded.timing)


def test_with_merges_sections_and_the_texts_describe_the_result(paper_m1):
    s = paper_m1.with_(graph="star_5", tuner={"gamma": 2.0}, duration=2.0)
    assert (s.tuner.kind, s.tuner.gamma, s.timing.duration) == ("gradient", 2.0, 2.0)
    back = scenario_from_texts(s.text, s.graph_text)
    assert back.replace(source=s.source) == s


def test_with_nothing_is_the_same_object(paper_m1):
    assert paper_m1.with_() is paper_m1


@pytest.mark.parametrize("changes, field", [
    ({"tuner": {"gamma": -1.0}}, "tuner.gamma"),
    ({"duration": 0.0005}, "timing.duration"),
    ({"timing": {"delta": 0.0015}}, "timing.delta"),
    ({"filter": {"poles": [1.0]}}, "filter.poles[0]"),
    ({"gamam": 1.0}, "gamam"),
    ({"reference": {"kind": "sine"}}, "reference.frequency_hz"),
])
def test_a_bad_edit_is_one_config_error_naming_the_field(paper_m1, changes, field):
    with pytest.raises(ConfigError) as info:
        paper_m1.with_(**changes)
    assert info.value.field == field


def test_replace_validates(paper_m1):
    assert paper_m1.replace(graph=make_graph("star", 5)).m == 5
    assert paper_m1.replace(timing=Timing(0.001, 0.002, 1.0)).timing.rounds == 500
    with pytest.raises(ConfigError):
        paper_m1.replace(timing=Timing(0.001, 0.0015, 1.0))
    with pytest.raises(TypeError):
        paper_m1.replace(agents=())


def test_wide_dataclasses_are_keyword_only(paper_m1):
    with pytest.raises(TypeError):
        type(paper_m1)(*[None] * 16)


def test_kp_sign_is_one_property():
    assert TransferFunction((-2.0, 1.0), (1.0, 1.0, 1.0)).kp_sign == -1.0
    assert TransferFunction((2.0, 1.0), (1.0, 1.0, 1.0)).kp_sign == 1.0


def test_params_round_trip_through_the_shared_validators():
    s = load_scenario("default", duration=0.1)
    cfg = agent_config(agent_parameters(s, 2))
    assert cfg.timing == Timing(s.timing.dt, s.timing.delta, s.timing.duration)
    assert cfg.spec.kp_sign == s.agent(2).kp_sign
    lead = leader_config(leader_parameters(s, ["agent_1"]))
    assert lead.reference == s.reference and lead.rounds == s.timing.rounds


@pytest.mark.parametrize("key, value, field", [
    ("plant.x0", 0.5, "plant.x0"),
    ("in_neighbours", 3, "in_neighbours"),
    ("timing.delta", 0.0015, "timing.delta"),
    ("timing.dt", 0.5, "timing.dt"),
    ("in_weights", [0.25], "in_weights"),
    ("filter.poles", [0.5], "filter.poles[0]"),
])
def test_agent_params_are_checked_like_the_scenario(key, value, field):
    params = agent_parameters(load_scenario("default", duration=0.1), 2)
    with pytest.raises(ConfigError) as info:
        agent_config({**params, key: value})
    assert info.value.field == field


@pytest.mark.parametrize("changes, field", [
    ({"timing.dt": 0.01}, "timing.delta"),
    ({"ready_nodes": "agent_1"}, "ready_nodes"),
    ({"reference.kind": "sines", "reference.amplitudes": [1.0, 2.0, 3.0],
      "reference.frequencies_hz": [0.5]}, "reference.frequencies_hz"),
    ({"leader.num": 3.0}, "leader.num"),
])
def test_leader_params_are_checked_like_the_scenario(changes, field):
    params = leader_parameters(load_scenario("default", duration=0.1), ["agent_1"])
    with pytest.raises(ConfigError) as info:
        leader_config({**params, **changes})
    assert info.value.field == field


def test_with_tuples_and_arrays_read_like_lists(paper_m1):
    s = paper_m1.with_(filter={"poles": np.array([-1.0])}, initial={"theta": (1.0, 0, 0, 0)})
    assert s.agents[0].theta0 == (1.0, 0.0, 0.0, 0.0)
