"""A full disk during a run: one clear line after the run is stopped, and the bag written so far
stays readable (a small tmpfs made for the test; needs root)."""
from __future__ import annotations

import os
import subprocess
import warnings

import pytest
from fault_helpers import write_case

from netmrac.analysis.bag_trajectory import read_run
from netmrac.launch.run import LaunchOptions, launch
from netmrac.model.scenario import load_scenario

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]


@pytest.fixture
def small_disk(tmp_path):
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    mount = tmp_path / "disk"
    mount.mkdir()
    made = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=640k", "netmrac-full", str(mount)],
                          capture_output=True, text=True)
    if made.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs: {made.stderr.strip()}")
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], check=False)


def test_full_disk_stops_the_run_with_one_line_and_a_readable_bag(tmp_path, small_disk, capfd):
    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=120.0))
    result = launch(scenario, LaunchOptions(out=small_disk / "runs", timeout=20.0))
    out, err = capfd.readouterr()
    assert result.code == 1, out + err
    errors = [ln for ln in err.splitlines() if ln.startswith("error: ")]
    assert errors and "No space left on device" in errors[0], err
    assert "Traceback" not in out + err
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # the bag could not be closed: "not closed"
        traj = read_run(result.bag).trajectory
    assert len(traj.t) > 100
