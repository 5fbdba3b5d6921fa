"""The impairment layer applied by the ROS nodes equals the in-process one (seeded, sync)."""
import numpy as np
import pytest
import yaml
from runtime_helpers import write_case

from netmrac_analysis.bag_trajectory import load_run
from netmrac_graph.scenario import load_scenario
from netmrac_launch.run import LaunchOptions, launch
from netmrac_sim.network import simulate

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
    run = load_run(result.bag).trajectory
    for name in ("y", "e", "u", "theta"):
        np.testing.assert_allclose(getattr(run, name), getattr(ref, name), rtol=1e-9,
                                   atol=1e-12, err_msg=name)
    assert yaml.safe_load(scenario.text)["impairments"]["seed"] == 7
