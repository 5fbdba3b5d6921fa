"""Scenario.save writes the one scenario format and the graph beside it; loading gives it back.

``load_scenario(s.save(p)) == s`` for every shipped scenario and for scenarios changed with
``with_`` in every section (impairments, plants per agent, references of every kind, initial
gains, the graph); ``--set`` goes through the same validators (netmrac.model.overrides).
"""
from __future__ import annotations

import os

import numpy as np
import pytest

import netmrac as nm
from netmrac.base.errors import ConfigError
from netmrac.model.overrides import apply_settings, parse_setting

SINES = {"kind": "sines", "offset": 0.5, "components": [
    {"amplitude": 9.9, "frequency_hz": 0.14, "phase": 0.0},
    {"amplitude": 9.9, "frequency_hz": 0.66, "phase": 1.0}]}
CHANGES = {
    "gains": {"tuner": {"kind": "ht2", "gamma": 2.4, "beta": 10.0, "mu": 0.01}},
    "step": {"reference": {"kind": "step", "amplitude": 2.0, "offset": 1.0, "start": 0.5}},
    "square": {"reference": {"kind": "square", "amplitude": 3.0, "period": 4.0, "offset": 0.0}},
    "sine": {"reference": {"kind": "sine", "amplitude": 2.0, "frequency_hz": 0.5,
                           "phase": 0.3, "offset": 0.1}},
    "sines": {"reference": SINES},
    "plants per agent": {"plants": {"default": "paper", "agents": {
        2: {"num": [1, 5], "den": [1, -3, 2], "x0": [0.1, -0.2], "input_disturbance": 1.5,
            "output_disturbance": -0.25}}}},
    "impairments": {"impairments": {"seed": 7, "drop": 0.1, "delay": 2, "random_delay": 1,
                                    "links": {"2<-leader": {"drop": 0.5}, "3<-leader": {"delay": 1}},
                                    "silent": [{"agent": 4, "from": 0.5},
                                               {"link": "5<-leader", "from": 0.2}]}},
    "initial and bias": {"adaptation": {"bias": True, "error": "laplacian"},
                         "initial": {"theta": [1.0, 0.5, -0.5, 0.25, 0.0],
                                     "plant_state": [0.2, 0.1]}},
    "timing": {"timing": {"dt": 0.0005, "delta": 0.002, "duration": 1.5}},
    "filter": {"filter": {"poles": [-2.0], "input": "commanded"},
               "disturbance": {"input": 1.0, "output": 0.0}},
}


@pytest.mark.parametrize("name", nm.shipped_scenarios())
def test_every_shipped_scenario_round_trips(tmp_path, name):
    s = nm.load_scenario(name)
    path = s.save(tmp_path / f"{name}.yaml")
    assert path == tmp_path / f"{name}.yaml" and (tmp_path / f"{name}.graph.yaml").is_file()
    again = nm.load_scenario(path)
    assert again == s and again.graph == s.graph and again.agents == s.agents
    assert again.source == str(path)


@pytest.mark.parametrize("what", list(CHANGES))
def test_a_scenario_changed_in_python_round_trips(tmp_path, what):
    s = nm.load_scenario("default", duration=1.0).with_(**CHANGES[what])
    assert s.source.endswith("(changed in Python)")
    again = nm.load_scenario(s.save(tmp_path / "changed.yaml"))
    assert again == s
    assert (again.reference, again.impairments, again.agents, again.timing, again.tuner) == \
        (s.reference, s.impairments, s.agents, s.timing, s.tuner)
    # and it is what runs: the same trajectory
    short = s.with_(duration=0.05)
    np.testing.assert_array_equal(nm.simulate(short).y,
                                  nm.simulate(nm.load_scenario(short.save(tmp_path / "s.yaml"))).y)


def test_a_generated_graph_is_written_beside_and_a_changed_scenario_differs(tmp_path):
    s = nm.load_scenario("paper_m1").with_(graph=nm.random_graph(7, seed=3),
                                            tuner={"gamma": 2.0})
    again = nm.load_scenario(s.save(tmp_path / "r7.yaml", graph_file="graph.yaml"))
    assert again == s and again.graph == nm.random_graph(7, seed=3)
    assert (tmp_path / "graph.yaml").read_text() == s.graph_text
    assert again != s.with_(tuner={"gamma": 2.5}) and again != s.with_(graph=nm.cyclic_graph(7))


def test_save_keeps_the_files_comments_and_replaces_links_without_following_them(tmp_path):
    s = nm.load_scenario("default")
    outside = tmp_path / "outside.yaml"
    outside.write_text("keep me\n")
    (tmp_path / "run").mkdir()
    os.symlink(outside, tmp_path / "run" / "s.yaml")        # a planted link at the target
    path = s.save(tmp_path / "run" / "s.yaml")
    assert outside.read_text() == "keep me\n" and not path.is_symlink()
    assert path.read_text().startswith("# ") and "graph: s.graph.yaml\n" in path.read_text()


@pytest.mark.parametrize("graph_file", ["../g.yaml", "", "s.yaml"])
def test_a_bad_graph_file_name_is_one_line(tmp_path, graph_file):
    with pytest.raises(ConfigError, match="graph_file"):
        nm.load_scenario("default").save(tmp_path / "s.yaml", graph_file=graph_file)


def test_a_changed_scenario_is_named_as_such_in_its_errors():
    s = nm.load_scenario("paper_m1")
    with pytest.raises(ConfigError) as info:
        s.with_(tuner={"gamma": 1.0}).with_(tuner={"gamma": -1.0})
    assert info.value.source == f"{s.source} (changed in Python)"


# -- --set ----------------------------------------------------------------------------------

@pytest.mark.parametrize("text, path, value", [
    ("tuner.gamma=2.0", ["tuner", "gamma"], 2.0),
    ("tuner.kind=ht2", ["tuner", "kind"], "ht2"),
    ("plants.agents.3.num=[1, 5]", ["plants", "agents", 3, "num"], [1, 5]),
    ("impairments.links.3<-2.drop=0.5", ["impairments", "links", "3<-2", "drop"], 0.5),
    ("reference={kind: sine, amplitude: 2, frequency_hz: 0.5}", ["reference"],
     {"kind": "sine", "amplitude": 2, "frequency_hz": 0.5}),
])
def test_settings_parse(text, path, value):
    assert parse_setting(text) == (path, value)


def test_settings_change_what_with_would():
    s = nm.load_scenario("default", duration=0.5)
    set_ = apply_settings(s, ["tuner.gamma=2.0", "tuner.kind=ht1", "timing.dt=5e-4",
                              "impairments.drop=0.1", "plants.agents.2.num=[1, 5]",
                              "plants.agents.2.den=[1, -3, 2]",
                              "reference={kind: sine, amplitude: 2, frequency_hz: 0.5}"])
    same = s.with_(tuner={"gamma": 2.0, "kind": "ht1"}, timing={"dt": 5e-4},
                   impairments={"drop": 0.1},
                   plants={"default": "paper", "agents": {2: {"num": [1, 5], "den": [1, -3, 2]}}})
    assert set_.replace(reference=same.reference) == same
    ref = set_.reference
    assert (ref.kind, ref.components[0].amplitude, ref.components[0].frequency_hz) == \
        ("sine", 2.0, 0.5)
    assert set_.source.endswith("(changed with --set)")


@pytest.mark.parametrize("text, field, words", [
    ("tuner.gamam=2", "tuner.gamam", "allowed: kind, gamma, beta, mu"),
    ("tuner.gamma=-1", "tuner.gamma", "a number > 0"),
    ("tuner.kind=adam", "tuner.kind", "gradient | ht1 | ht2"),
    ("tunr.gamma=1", "tunr", "tuner"),
    ("graph=star_5", "graph", "--graph"),
    ("tuner.gamma", "", "KEY=VALUE"),
    ("tuner.gamma=", "tuner.gamma", "has no value"),
    ("name.x=1", "name", "not a mapping"),
    ("timing.dt=[1", "", "not valid YAML"),
])
def test_a_bad_setting_is_one_line_naming_it(text, field, words):
    with pytest.raises(ConfigError) as info:
        apply_settings(nm.load_scenario("paper_m1"), [text])
    message = str(info.value)
    assert info.value.source.startswith("--set ") and text.split("=")[0] in info.value.source
    assert info.value.field == field and words in message and "\n" not in message
