"""analyse_bag reports, their tables in text/Markdown/CSV, bag names, and the plots."""
from __future__ import annotations

import csv
import io
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from netmrac.analysis.summary import (agent_tables, analyse_bag, bag_label, comparison_rows,
                                      joined, render, unique_labels, window)
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.base.errors import ConfigError
from netmrac.graph.graph import save_graph
from netmrac.graph.generators import make_graph
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate
from netmrac.sim.plots import agent_styles, gain_names, plot_trajectory
from netmrac.sim.report import norms_report

ROOT = Path(__file__).resolve().parents[2]
KINDS = ["errors", "gains", "inputs", "norms", "outputs"]


@pytest.fixture(scope="module")
def case(tmp_path_factory: pytest.TempPathFactory):
    """A realtime-mode synthetic bag of default.yaml on cyclic_5 (0.2 s), with ages and misses."""
    scenario = load_scenario(ROOT / "netmrac/data/scenarios/default.yaml",
                             graph=ROOT / "netmrac/data/graphs/cyclic_5.yaml", duration=0.2)
    traj = simulate(scenario)
    k = len(traj.t)
    traj.extra["missed"] = np.cumsum(np.ones((k, 5)), axis=0) - 1     # one miss per round
    g = scenario.graph      # the sources each agent hears: r, (the leader,) its in-neighbours
    traj.extra["age"] = {i: {"r": np.full(k, 0.001 * i),
                             **{s: np.full(k, 0.002) for s in (["leader"] if g.leader_weight(i)
                                                               else [])
                                + [str(j) for j in g.in_neighbours(i)]}}
                         for i in traj.agent_ids}
    bag = write_bag_from_trajectory(traj, scenario, tmp_path_factory.mktemp("a") / "bag",
                                    mode="realtime")
    return scenario, traj, bag


def test_report_has_the_simulate_shape_plus_gains_and_realtime(case) -> None:
    scenario, traj, bag = case
    a = analyse_bag(bag)
    expected = norms_report(traj)
    for key in ("network", "agents", "tracking"):
        assert a.report[key] == expected[key]
    assert set(a.report) == {"network", "agents", "tracking", "meta", "theta", "realtime",
                             "complete", "rounds"}
    assert a.report["complete"] is True and a.report["rounds"] == {"recorded": 40,
                                                                   "planned": 40}
    meta = a.report["meta"]
    assert meta["graph"] == "cyclic-5" and meta["mode"] == "realtime" and meta["m"] == 5
    assert meta["layers"] == {str(i): int(q) for i, q in zip(traj.agent_ids, traj.layers)}
    assert meta["window"] == {"from": 0.0, "to": pytest.approx(0.2), "samples": 41}
    gains = a.report["theta"]["agents"]["3"]
    assert gains["final"] == traj.theta[-1, 2].tolist()
    assert gains["star"] == list(scenario.agent(3).theta_star)
    assert gains["error"] == pytest.approx(np.linalg.norm(traj.theta[-1, 2] -
                                                          scenario.agent(3).theta_star))
    rt = a.report["realtime"]
    assert rt["agents"]["2"]["missed"] == 40 and rt["network"]["missed"] == 200
    assert rt["agents"]["2"]["age_ms"]["r"] == {"median": 2.0, "p99": 2.0, "max": 2.0}
    assert rt["network"]["age_all_ms"]["max"] == pytest.approx(5.0)


def test_window_cuts_every_signal_and_counts_misses_inside_it(case) -> None:
    _, traj, bag = case
    a = analyse_bag(bag, 0.05, 0.1)
    assert a.report["meta"]["window"] == {"from": pytest.approx(0.05), "to": pytest.approx(0.1),
                                          "samples": 11}
    assert a.report["realtime"]["agents"]["1"]["missed"] == 11
    assert a.report["network"] == norms_report(window(traj, 0.05, 0.1))["network"]
    cut = a.trajectory
    assert len(cut.extra["age"][4]["r"]) == len(cut.t) == len(cut.extra["missed"]) == 11
    assert window(traj, None, None).t.tolist() == traj.t.tolist()
    with pytest.raises(ConfigError, match="no samples in the window"):
        analyse_bag(bag, 5.0, 6.0)


def test_tables_render_as_text_markdown_and_csv(case) -> None:
    _, traj, bag = case
    a = analyse_bag(bag)
    tables = agent_tables(a.report)
    assert [title.split()[0] for title, _ in tables] == ["error", "final", "realtime:"]
    text = render(tables[0][1], "text")
    assert text.splitlines()[-1].split()[0] == "network" and "4" in text.splitlines()[2]
    md = render(tables[1][1], "md").splitlines()
    assert len({line.count("|") for line in md}) == 1        # no stray '|' in any cell
    head, rows = joined(tables)
    parsed = list(csv.reader(io.StringIO(render((head, rows), "csv"))))
    assert parsed[0] == head and [r[0] for r in parsed[1:]] == [
        "agent 1", "agent 2", "agent 3", "agent 4", "agent 5", "network"]
    e_l2 = head.index("e: l2")
    assert float(parsed[3][e_l2]) == a.report["agents"]["3"]["l2"]     # full precision
    assert parsed[-1][head.index("theta_r(T)")] == ""                 # network has no gains


def test_comparison_has_a_row_per_bag(case, tmp_path: Path) -> None:
    _, _, bag = case
    a, b = analyse_bag(bag, label="first"), analyse_bag(bag, 0.1, None, label="second")
    head, rows = comparison_rows([a, b])
    assert [r[0] for r in rows] == ["first", "second"]
    assert rows[1][head.index("T [s]")] == pytest.approx(0.1)
    assert rows[0][head.index("missed")] == 200 and rows[0][head.index("graph")] == "cyclic-5"


@pytest.mark.parametrize("path, label", [
    ("runs/default-star5-sync-1/bag", "default-star5-sync-1"),
    ("runs/default-star5-sync-1/bag/bag_0.mcap", "default-star5-sync-1"),
    ("/tmp/mybag", "mybag"),
    ("/tmp/mybag/other.mcap", "other"),
])
def test_bag_label(path: str, label: str) -> None:
    assert bag_label(path) == label


def test_unique_labels() -> None:
    assert unique_labels(["a", "b", "a", "a"]) == ["a", "b", "a-2", "a-3"]


def test_styles_colour_agents_line_style_by_layer() -> None:
    styles = agent_styles(np.array([1, 1, 2, 3, 2]))
    same_layer = {styles[0]["color"], styles[1]["color"]}
    assert len(same_layer) == 2                                     # a colour per agent
    assert styles[0]["linestyle"] == styles[1]["linestyle"] != styles[2]["linestyle"]
    assert gain_names(4) == [r"$\theta_{r,i}$", r"$\theta_{z,i}$", r"$\theta_{w,i}$",
                             r"$\theta_{y,i}$"]
    assert len(gain_names(7)) == 7 and gain_names(7)[-1] == r"$\theta_{b,i}$"


@pytest.mark.slow
def test_plots_for_13_agents(tmp_path: Path) -> None:
    graph = tmp_path / "random13.yaml"
    save_graph(make_graph("random", 13), graph)
    scenario = load_scenario(ROOT / "netmrac/data/scenarios/default.yaml", graph=graph, duration=0.3)
    traj = simulate(scenario)
    star = np.array([a.theta_star for a in scenario.agents])
    paths = plot_trajectory(traj, tmp_path / "plots", "run-a_", theta_star=star)
    assert sorted(p.name for p in paths) == [f"run-a_{k}.png" for k in KINDS]
    for path in paths:
        image = matplotlib.image.imread(path)
        assert image.shape[0] > 300 and image.shape[1] > 800
