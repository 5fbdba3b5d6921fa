"""The impairment layer applied by the ROS nodes equals the in-process one (seeded, sync)."""
import numpy as np
import pytest
import yaml
from runtime_helpers import write_case

from netmrac.analysis.bag_trajectory import read_run
from netmrac.model.scenario import load_scenario
from netmrac.launch.run import LaunchOptions, launch
from netmrac.sim.network import simulate

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]

IMPAIRMENTS = {"seed": 7, "drop": 0.2, "delay": 1, "random_delay": 2,
               "links": {"2<-1": {"drop": 0.5}}, "silent": [{"agent": 3, "from": 0.1}]}


@pytest.mark.parametrize("error", ["local", "laplacian"])
def test_impaired_sync_run_equals_in_process(tmp_path, error):
    path = write_case(tmp_path, "cyclic", 3, error=error, duration=0.25,
                      impairments=IMPAIRMENTS)
    scenario = load_scenario(path)
    ref = simulate(scenario)
    plain = simulate(load_scenario(write_case(tmp_path, "cyclic", 3, error=error,
                                              duration=0.25)))
    assert not np.allclose(ref.y, plain.y)          # the impairments do change the run
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs"))
    assert result.code == 0
    run = read_run(result.bag).trajectory
    for name in ("y", "e", "u", "theta"):
        np.testing.assert_allclose(getattr(run, name), getattr(ref, name), rtol=1e-9,
                                   atol=1e-12, err_msg=name)
    assert yaml.safe_load(scenario.text)["impairments"]["seed"] == 7


def test_realtime_run_with_lossy_delayed_links_reports_drops_and_ages(tmp_path):
    """Realtime, 20 % drop and 20 ms delay on every link: completes, reports losses and ages."""
    path = write_case(tmp_path, "star", 3, duration=1.0, delta=0.01,
                      impairments={"seed": 3, "drop": 0.2, "delay": 2})
    scenario = load_scenario(path)
    result = launch(scenario, LaunchOptions(mode="realtime", out=tmp_path / "runs"))
    assert result.code == 0
    traj = read_run(result.bag).trajectory
    drops = traj.extra["drops"]
    assert set(drops) == {1, 2, 3} and set(drops[1]) == {"leader", "2", "3"}
    total = sum(int(v[-1]) for per in drops.values() for v in per.values())
    sent = 9 * len(traj.t)                          # 3 agents x 3 links x rounds
    assert 0.1 * sent < total < 0.3 * sent          # about 20 % lost
    ages = np.concatenate([traj.extra["age"][i]["2"] for i in (1, 3)])
    assert np.median(ages) >= 2 * scenario.timing.delta - 1e-9   # at least the delay
