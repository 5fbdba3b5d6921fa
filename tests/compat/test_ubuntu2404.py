"""Ubuntu 24.04's stack (Jazzy's platform): the core, plots and a ROS sync run on old versions.

``make test312`` runs this module in .venv312 with NETMRAC_UBUNTU2404=1: a venv made with
``--system-site-packages`` over .ubuntu2404, the emulated system Python 3.12 holding Noble's
numpy 1.26.4, scipy 1.11.4, matplotlib 3.6.3 and PyYAML 6.0.1 (tools/ubuntu2404_env.py). It checks
that those are the versions imported and that they come from the system, not from the venv
(pip installed netmrac[ros,test] beside them). In .venv it is one more sync test.
"""
from __future__ import annotations

import importlib.metadata
import importlib.util
import os
import sys
from pathlib import Path

import numpy as np
import pytest
from ubuntu2404 import DISTRO

import netmrac as nm

ROOT = Path(__file__).resolve().parents[2]
UBUNTU2404 = DISTRO         # Noble's numpy, scipy, matplotlib, PyYAML (tools/ubuntu2404_env.py)


@pytest.mark.skipif(os.environ.get("NETMRAC_UBUNTU2404") != "1",
                    reason="only in .venv312 (make test312 sets NETMRAC_UBUNTU2404=1)")
def test_the_stack_is_ubuntu_2404s() -> None:
    assert sys.version_info[:2] == (3, 12)
    got = {name: importlib.metadata.version(name) for name in UBUNTU2404}
    assert got == UBUNTU2404
    import matplotlib
    import numpy
    import scipy
    import yaml
    assert (numpy.__version__, scipy.__version__) == ("1.26.4", "1.11.4")
    assert sys.prefix != sys.base_prefix, "not a venv"
    cfg = (Path(sys.prefix) / "pyvenv.cfg").read_text()
    assert "include-system-site-packages = true" in cfg
    for module in (numpy, scipy, matplotlib, yaml):
        where = Path(module.__file__)
        assert where.is_relative_to(sys.base_prefix) and not where.is_relative_to(sys.prefix), \
            f"{module.__name__} from {where}: not the system's"


@pytest.mark.slow
def test_the_paper_cell_and_its_plots(tmp_path: Path) -> None:
    """The m = 1 cell of the paper (norms on np.trapz or np.trapezoid), and PNGs."""
    traj = nm.simulate(nm.load_scenario("paper_m1"))
    network = traj.norms()["network"]
    assert round(network["l2_sampled"], 2) == 77.19 and round(network["linf"], 2) == 27.08
    short = nm.simulate(nm.load_scenario("default", graph=nm.star_graph(3), duration=0.5))
    written = short.save_plots(tmp_path)
    pngs = sorted(tmp_path.glob("*.png"))
    assert pngs and all(p.stat().st_size > 1000 for p in pngs), written


@pytest.mark.ros
@pytest.mark.system
@pytest.mark.skipif(importlib.util.find_spec("rclpy") is None, reason="needs rclpy")
def test_a_ros_sync_run_equals_the_in_process_simulation(tmp_path: Path) -> None:
    """m = 3 on a star for 1 s through real nodes (sync mode) = simulate, to 1e-9."""
    from netmrac.analysis.bag_trajectory import read_run
    from netmrac.launch.run import LaunchOptions, launch
    from netmrac.sim.network import simulate

    scenario = nm.load_scenario("default", graph=nm.star_graph(3), duration=1.0)
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs"))
    assert result.code == 0, result.failures
    run = read_run(result.bag).trajectory
    ref = simulate(scenario)
    assert len(run.t) == scenario.timing.rounds + 1
    for name in ("y", "e", "u", "theta", "y_leader", "r"):
        np.testing.assert_allclose(getattr(run, name), getattr(ref, name), rtol=1e-9,
                                   atol=1e-12, err_msg=name)
