"""Run folders: named <scenario>-<graph>-<mode>-<time> from the graph that actually ran, and
self-contained (scenario.yaml names the graph.yaml beside it)."""
from __future__ import annotations

import json
from types import SimpleNamespace

import yaml

from netmrac.launch.run import LaunchOptions, _make_run_dir, run_folder_name
from netmrac.model.scenario import load_scenario

STAMP = "20250101-120000"


def test_the_graph_part_is_the_graph_used():
    assert run_folder_name("paper-m1", "single-1", "sync", STAMP) == \
        "paper-m1-single-1-sync-20250101-120000"
    assert run_folder_name("default-star5", "path-5", "realtime", STAMP) == \
        "default-star5-path-5-realtime-20250101-120000"
    # a scenario whose name already ends with its graph's is not repeated
    assert run_folder_name("default-star5", "star-5", "sync", STAMP) == \
        "default-star5-sync-20250101-120000"
    assert run_folder_name("paper-impaired-cyclic5", "cyclic-5", "sync", STAMP) == \
        "paper-impaired-cyclic5-sync-20250101-120000"
    assert run_folder_name("paper-m1", "1", "sync", STAMP) == "paper-m1-1-sync-20250101-120000"


def test_copies_and_unsafe_names():
    assert run_folder_name("a", "b", "sync", STAMP, copy=2) == "a-b-sync-20250101-120000-2"
    name = run_folder_name("../../x", "/etc/passwd", "sync", STAMP)
    assert name == "x-etc_passwd-sync-20250101-120000" and "/" not in name


def test_runs_in_the_same_second_get_a_suffix(tmp_path, monkeypatch):
    from netmrac.launch import run

    monkeypatch.setattr(run.time, "strftime", lambda fmt: STAMP)
    scenario = load_scenario("default", graph="path_5", duration=0.1)
    opts = LaunchOptions(out=tmp_path / "runs")
    made = [_make_run_dir(scenario, opts).name for _ in range(3)]
    assert made == ["default-path-5-sync-20250101-120000",
                    "default-path-5-sync-20250101-120000-2",
                    "default-path-5-sync-20250101-120000-3"]
    plain = _make_run_dir(SimpleNamespace(name="paper-m1", graph=SimpleNamespace(name="star-3")),
                          opts)
    assert plain.name == "paper-m1-star-3-sync-20250101-120000"


def test_the_run_folders_scenario_names_the_graph_beside_it(tmp_path):
    """scenario.yaml of a run folder loads from there (e.g. analyze --scenario for a bag that
    rosbags-convert stripped), with the graph that ran; the file's comments are kept."""
    s = load_scenario("default", graph="path_5")
    text = s.text_beside("graph.yaml")
    assert "graph: graph.yaml\n" in text and text.count("\n") == s.text.count("\n")
    assert text.startswith("# ")
    (tmp_path / "scenario.yaml").write_text(text)
    (tmp_path / "graph.yaml").write_text(s.graph_text)
    again = load_scenario(tmp_path / "scenario.yaml")
    assert again.graph.name == s.graph.name and again.m == 5 and again.timing == s.timing
    assert {**again.data, "graph": None} == {**s.data, "graph": None}


def test_the_run_folders_scenario_is_what_ran_after_overrides(tmp_path):
    """--duration changes the scenario, not its file: the file written is then dumped from
    what ran (the duration of the run, not the file's)."""
    s = load_scenario("default", duration=0.2)
    text = s.text_beside("graph.yaml")
    assert yaml.safe_load(text) == {**s.data, "graph": "graph.yaml"}
    assert yaml.safe_load(text)["timing"]["duration"] == 0.2


def test_a_graph_line_that_cannot_be_replaced_gives_a_dumped_file():
    s = load_scenario("default")
    flow = s.replace(text="{" + ", ".join(f"{k}: {json.dumps(v)}" for k, v in s.data.items())
                     + "}")
    text = flow.text_beside("graph.yaml")
    assert yaml.safe_load(text) == {**s.data, "graph": "graph.yaml"}
