"""``import netmrac as nm``: the public names, the paper cell, Trajectory's norms and plots, load_run."""
from __future__ import annotations

import dataclasses
import inspect
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import netmrac as nm

ROOT = Path(__file__).resolve().parents[1]
FIELDS = ("t", "r", "y_leader", "y", "e", "u", "theta")


@pytest.fixture(scope="module")
def short():
    """default.yaml (paper plants on a star of 5) for 1 s, and its trajectory."""
    scenario = nm.load_scenario("default", duration=1.0)
    return scenario, nm.simulate(scenario)


def python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


@pytest.mark.slow
def test_paper_m1_cell():
    net = nm.simulate(nm.load_scenario("paper_m1")).norms()["network"]
    assert net["l2_sampled"] == pytest.approx(77.19, abs=0.01)
    assert net["linf"] == pytest.approx(27.08, abs=0.01)


@pytest.mark.system
def test_import_loads_neither_ros_nor_matplotlib():
    out = python("import sys, netmrac as nm\n"
                 "print(sorted(m for m in ('rclpy', 'matplotlib', 'scipy', 'mcap')"
                 " if m in sys.modules))")
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


@pytest.mark.system
@pytest.mark.slow
def test_writing_plots_chooses_no_backend(tmp_path):
    """save_plots works headless and leaves matplotlib's backend unresolved and pyplot unloaded."""
    out = python(
        "import sys, netmrac as nm, matplotlib\n"
        "traj = nm.simulate(nm.load_scenario('paper_m1', duration=0.2))\n"
        f"paths = traj.save_plots({str(tmp_path)!r}, 'x_')\n"
        "print([p.name for p in paths])\n"
        "print(dict.__getitem__(matplotlib.rcParams, 'backend')"
        " is matplotlib.rcsetup._auto_backend_sentinel, 'matplotlib.pyplot' in sys.modules)")
    assert out.returncode == 0, out.stderr
    names, untouched = out.stdout.splitlines()
    assert names == str([f"x_{kind}.png" for kind in
                         ("outputs", "errors", "inputs", "gains", "norms")])
    assert untouched == "True False"
    assert all((tmp_path / f"x_{k}.png").stat().st_size > 0 for k in ("outputs", "gains"))


def test_all_names_exist_and_have_numpydoc():
    assert nm.__version__ and "__version__" in nm.__all__
    for name in nm.__all__:
        if name == "__version__":
            continue
        doc = inspect.getdoc(getattr(nm, name)) or ""
        assert "Examples\n--------" in doc, f"{name}: no Examples section"
        if inspect.isfunction(getattr(nm, name)):
            assert "Returns\n-------" in doc, f"{name}: no Returns section"
            if inspect.signature(getattr(nm, name)).parameters:
                assert "Parameters\n----------" in doc, f"{name}: no Parameters section"


@pytest.mark.system
def test_norms_are_the_json_of_simulate():
    out = subprocess.run([sys.executable, "scripts/simulate.py", "paper_m1", "--duration", "1",
                          "--json"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    traj = nm.simulate(nm.load_scenario("paper_m1", duration=1.0))
    assert json.loads(json.dumps(traj.norms())) == json.loads(out.stdout)
    assert set(traj.norms()) == {"network", "agents", "tracking", "meta"}


def test_trajectory_is_keyword_only_and_frozen(short):
    _, traj = short
    with pytest.raises(TypeError):
        nm.Trajectory(traj.t, traj.r, traj.y_leader, traj.y, traj.e, traj.u, traj.theta,
                      traj.agent_ids, traj.layers)
    with pytest.raises(dataclasses.FrozenInstanceError):
        traj.t = traj.t[:1]
    copy = nm.Trajectory(**{f.name: getattr(traj, f.name) for f in dataclasses.fields(traj)})
    assert copy.scenario is traj.scenario and copy.m == 5
    assert repr(traj).startswith("<Trajectory default on star-5 (inprocess): m = 5")


def test_simulate_attaches_the_scenario_and_theta_star(short):
    scenario, traj = short
    assert traj.scenario is scenario
    assert traj.theta_star.shape == (5, 4)
    np.testing.assert_array_equal(traj.theta_star[2], scenario.agent(3).theta_star)
    window = traj.window(0.2, 0.5)
    assert window.scenario is scenario and window.t[0] == pytest.approx(0.2)


def test_simulate_batch_returns_trajectories(short):
    scenario, traj = short
    runs = nm.simulate_batch([scenario, nm.load_scenario("paper_m1", duration=1.0)])
    assert all(isinstance(run, nm.Trajectory) for run in runs)
    assert runs[0].scenario is scenario
    np.testing.assert_allclose(runs[0].y, traj.y, rtol=1e-9, atol=1e-9)


@pytest.mark.slow
def test_plot_returns_figures(short):
    from matplotlib.figure import Figure
    import matplotlib.pyplot as plt

    _, traj = short
    before = set(plt.get_fignums())
    try:
        figs = traj.plot()
        assert list(figs) == ["outputs", "errors", "inputs", "gains", "norms"]
        assert all(isinstance(f, Figure) for f in figs.values())
        assert len(figs["gains"].axes) == 4 and len(figs["errors"].axes) == 2
        assert list(traj.plot(["norms", "outputs"])) == ["outputs", "norms"]
        assert len(set(plt.get_fignums()) - before) == 7      # pyplot figures, shown inline
        with pytest.raises(nm.ConfigError, match="allowed: outputs, errors, inputs, gains, norms"):
            traj.plot("output")
    finally:
        for number in set(plt.get_fignums()) - before:
            plt.close(number)


@pytest.mark.slow
def test_save_plots_leaves_pyplot_alone(short, tmp_path):
    import matplotlib.pyplot as plt

    _, traj = short
    before = plt.get_fignums()
    paths = traj.save_plots(tmp_path / "out", "run_")
    assert [p.name for p in paths] == [f"run_{k}.png" for k in
                                       ("outputs", "errors", "inputs", "gains", "norms")]
    assert all(p.is_file() for p in paths)
    assert plt.get_fignums() == before


def test_load_run_gives_the_simulated_trajectory(short, tmp_path):
    from netmrac.analysis.synthetic import write_bag_from_trajectory

    scenario, traj = short
    bag = write_bag_from_trajectory(traj, scenario, tmp_path / "bag")
    rec = nm.load_run(bag)
    assert isinstance(rec, nm.Trajectory)
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(rec, name), getattr(traj, name), name)
    assert rec.agent_ids == traj.agent_ids
    np.testing.assert_array_equal(rec.layers, traj.layers)
    assert (rec.scenario.graph, rec.scenario.agents, rec.scenario.timing) == \
        (scenario.graph, scenario.agents, scenario.timing)
    np.testing.assert_array_equal(rec.theta_star, traj.theta_star)
    assert {k: v for k, v in rec.norms().items() if k != "meta"} == \
        {k: v for k, v in traj.norms().items() if k != "meta"}
    assert rec.meta["mode"] == "sync" and rec.meta["bag"] == str(bag)


def test_load_run_rejects_a_non_bag(tmp_path):
    (tmp_path / "notabag").mkdir()
    with pytest.raises(nm.ConfigError):
        nm.load_run(tmp_path / "notabag")


def test_graph_helpers():
    assert nm.make_graph("star", 4) == nm.star_graph(4)
    assert nm.make_graph("cyclic", 4) == nm.cyclic_graph(4)
    assert nm.make_graph("path", 4) == nm.path_graph(4)
    assert nm.make_graph("random", 8, seed=5) == nm.random_graph(8, seed=5)
    assert nm.load_graph("star_5") == nm.star_graph(5)
    assert "star_5" in nm.shipped_graphs() and "paper_m1" in nm.shipped_scenarios()
    with pytest.raises(nm.ConfigError):
        nm.random_graph(0)


def test_load_scenario_takes_a_graph_object():
    s = nm.load_scenario("paper_m1", graph=nm.path_graph(3), duration=0.5)
    assert s.m == 3 and s.graph == nm.path_graph(3) and s.timing.duration == 0.5
    assert nm.load_scenario("paper_m1", graph="star_5").m == 5
