"""What a run folder keeps (summary.json, summary.md), the <out>/latest link and nm.launch's
checks -- on synthetic bags, without ROS (the ROS run is tests/launch/test_api_launch.py)."""
from __future__ import annotations

import json
import os

import pytest

import netmrac as nm
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.base.errors import ConfigError, RunError
from netmrac.launch import session
from netmrac.launch.run import LATEST, LaunchOptions, LaunchResult, point_latest


def fake_launch(tmp_path, scenario, code=0, failures=()):
    """A launch() that 'runs' by writing the simulated trajectory as the recorder would."""
    def launch(sc, opts):
        run_dir = opts.out / "fake-run"
        bag = write_bag_from_trajectory(nm.simulate(sc), sc, run_dir / "bag")
        point_latest(run_dir)
        return LaunchResult(code, run_dir, bag, 42, list(failures), 1.25)
    return launch


def test_the_run_folder_keeps_the_printed_tables_status_and_reason(tmp_path, monkeypatch):
    s = nm.load_scenario("default", duration=0.2).with_(tuner={"gamma": 2.0})
    monkeypatch.setattr(session, "launch", fake_launch(tmp_path, s))
    outcome = session.launch_and_keep(s, LaunchOptions(out=tmp_path / "runs"))
    run_dir = tmp_path / "runs" / "fake-run"
    record = json.loads((run_dir / "summary.json").read_text())
    assert record["status"] == "finished" and record["exit_code"] == 0
    assert record["ended"]["reason"] == "finished" and record["ended"]["complete"] is True
    assert record["scenario_source"].endswith("(changed in Python)")
    assert record["norms"]["network"] == pytest.approx(nm.simulate(s).norms()["network"])
    assert record["printed"] == "\n".join(outcome.summary.lines).strip("\n")
    assert set(record["step_info"]) == {"1", "2", "3", "4", "5", "leader"}
    md = (run_dir / "summary.md").read_text()
    assert "status: **finished**" in md and "| agent 1 |" in md and "| network |" in md
    assert "## Step response" in md
    assert outcome.trajectory.run_dir == run_dir


def test_a_failed_run_says_why_and_nm_launch_raises_naming_the_folder(tmp_path, monkeypatch):
    s = nm.load_scenario("default", duration=0.2)
    monkeypatch.setattr(session, "launch",
                        fake_launch(tmp_path, s, code=1, failures=[("agent_3", 3)]))
    with pytest.raises(RunError) as info:
        nm.launch(s, out=tmp_path / "runs", progress=None)
    assert "agent_3" in str(info.value) and "fake-run" in str(info.value)
    record = json.loads((tmp_path / "runs" / "fake-run" / "summary.json").read_text())
    assert record["status"] == "failed" and record["ended"]["failures"] == ["agent_3"]


def test_nm_launch_returns_the_recorded_trajectory(tmp_path, monkeypatch):
    s = nm.load_scenario("paper_m1", duration=0.1)
    monkeypatch.setattr(session, "launch", fake_launch(tmp_path, s))
    traj = nm.launch(s, out=tmp_path / "runs")
    assert (traj.y == nm.simulate(s).y).all() and traj.run_dir.name == "fake-run"
    assert (tmp_path / "runs" / LATEST).resolve() == traj.run_dir.resolve()


@pytest.mark.parametrize("options, field", [({"group": -1}, "group"), ({"group": 1.5}, "group"),
                                            ({"discovery": "lan"}, "discovery"),
                                            ({"progress": 3}, "progress")])
def test_nm_launch_checks_its_options_before_anything_runs(tmp_path, options, field):
    with pytest.raises(ConfigError) as info:
        nm.launch("paper_m1", out=tmp_path / "runs", **options)
    assert info.value.field == field and not (tmp_path / "runs").exists()
    with pytest.raises(ConfigError, match="scenario"):
        nm.launch(3, out=tmp_path / "runs")


def test_latest_replaces_a_planted_link_and_leaves_a_real_folder_alone(tmp_path):
    out = tmp_path / "runs"
    (out / "run-1").mkdir(parents=True)
    victim = tmp_path / "victim"
    victim.mkdir()
    (victim / "keep").write_text("x")
    os.symlink(victim, out / LATEST)                 # planted: latest -> somewhere else
    point_latest(out / "run-1")
    assert os.readlink(out / LATEST) == "run-1" and (victim / "keep").read_text() == "x"
    assert sorted(p.name for p in victim.iterdir()) == ["keep"]
    (out / "run-2").mkdir()
    point_latest(out / "run-2")
    assert os.readlink(out / LATEST) == "run-2"
    os.unlink(out / LATEST)
    (out / LATEST).mkdir()                           # a user's own folder named latest
    point_latest(out / "run-2")
    assert (out / LATEST).is_dir() and not (out / LATEST).is_symlink()
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]


def test_nm_launch_is_the_function_after_the_subpackage_is_imported():
    import netmrac.launch.run  # noqa: F401
    from netmrac.launch import api  # noqa: F401

    assert nm.launch is api.launch                       # one function, re-exported
    assert "Examples" in nm.launch.__doc__


def test_analyze_reads_a_bag_once_when_latest_names_it_again(tmp_path):
    """``netmrac analyze runs/*/bag`` also matches ``runs/latest/bag``: analysed once."""
    from netmrac.cli.analyze import _distinct

    (tmp_path / "runs" / "run-1" / "bag").mkdir(parents=True)
    (tmp_path / "runs" / "run-2" / "bag").mkdir(parents=True)
    point_latest(tmp_path / "runs" / "run-2")
    bags = sorted(str(p) for p in (tmp_path / "runs").glob("*/bag"))
    assert len(bags) == 3
    assert _distinct(bags) == [str(tmp_path / "runs" / n / "bag") for n in ("run-1", "run-2")]


def test_the_facade_re_exports_one_function_per_public_name():
    """Each public name of ``netmrac`` is the function of its layer, with its docstring."""
    import netmrac.analysis.bag_trajectory
    import netmrac.model.scenario
    import netmrac.model.shipped
    import netmrac.sim.batch
    import netmrac.sim.network

    home = {"load_scenario": netmrac.model.scenario, "load_graph": netmrac.model.shipped,
            "simulate": netmrac.sim.network, "simulate_batch": netmrac.sim.batch,
            "load_run": netmrac.analysis.bag_trajectory}
    for name, module in home.items():
        assert getattr(nm, name) is getattr(module, name), name
        assert "Parameters" in getattr(nm, name).__doc__, name
