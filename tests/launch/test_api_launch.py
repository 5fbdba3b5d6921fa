"""nm.launch from Python: a scenario changed with with_ runs as real ROS processes and comes back
as the Trajectory nm.simulate gives (sync mode: to 1e-9); the run folder keeps what it needs."""
from __future__ import annotations

import json
import os

import numpy as np
import pytest

import netmrac as nm
from netmrac.bag.reader import read_joint_state_columns

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]


def test_a_scenario_changed_in_python_runs_through_ros(tmp_path, capsys):
    s = nm.load_scenario("default", duration=0.2).with_(
        graph=nm.cyclic_graph(4), tuner={"kind": "ht1", "gamma": 2.0, "beta": 5.0})
    seen = []
    traj = nm.launch(s, out=tmp_path / "runs", group=2,
                     progress=lambda k, total: seen.append((k, total)))
    ref = nm.simulate(s)
    for name in ("y", "e", "u", "theta", "y_leader", "r"):
        np.testing.assert_allclose(getattr(traj, name), getattr(ref, name), rtol=1e-9,
                                   atol=1e-12, err_msg=name)
    run_dir = traj.run_dir
    assert run_dir.parent == tmp_path / "runs"
    assert os.readlink(tmp_path / "runs" / "latest") == run_dir.name
    assert nm.load_scenario(run_dir / "scenario.yaml") == s
    record = json.loads((run_dir / "summary.json").read_text())
    assert record["status"] == "finished" and record["ended"]["reason"] == "finished"
    assert record["ended"]["complete"] is True and record["m"] == 4
    assert record["norms"]["network"] == pytest.approx(ref.norms()["network"], rel=1e-9)
    assert "| network |" in (run_dir / "summary.md").read_text()
    logs = sorted(p.name for p in (run_dir / "logs" / "ros").glob("*.log"))
    assert logs and all(name.startswith(("recorder_", "leader_", "agents_1-2_", "agents_3-4_"))
                        for name in logs), logs
    # sync: every message is logged at its round's simulated time
    cols = read_joint_state_columns(run_dir / "bag", ["/leader/r", "/agent_3/state"])
    for col in cols.values():
        assert (col.log_time_ns == col.stamp_ns).all()
    assert seen and all(total == s.timing.rounds for _, total in seen)
    assert "progress:" not in capsys.readouterr().out


def test_a_diverging_run_raises_naming_the_run_folder(tmp_path):
    s = nm.load_scenario("paper_m1", duration=0.5).with_(tuner={"gamma": 1e5})
    with pytest.raises(nm.RunError) as info:
        nm.launch(s, out=tmp_path / "runs", progress=None)
    message = str(info.value)
    assert "agent_1" in message and "diverged" in message and str(tmp_path / "runs") in message
    record = json.loads(next((tmp_path / "runs").glob("*/summary.json")).read_text())
    assert record["status"] == "failed" and record["exit_code"] == 1
