"""What ``netmrac launch`` prints after a run (netmrac.launch.summary), on synthetic bags."""
from __future__ import annotations

from pathlib import Path

from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.launch.summary import run_summary
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate
from netmrac.sim.report import norms_report, norms_table


def test_a_recorded_run_gives_the_norms_table_of_its_bag(tmp_path: Path) -> None:
    scenario = load_scenario("paper_m1", graph="star_3", duration=0.1)
    traj = simulate(scenario)
    bag = write_bag_from_trajectory(traj, scenario, tmp_path / "run" / "bag")
    summary = run_summary(bag, wall_s=1.5)
    assert summary.problem is None and summary.warnings == []
    assert summary.lines[0] == f"\nbag: {bag}  ({len(traj.t)} samples, wall 1.5 s)"
    assert "on star-3 (m = 3)" in summary.lines[1]
    assert summary.lines[2] == norms_table(norms_report(traj))
    assert not any(line.startswith(("realtime:", "impairment layer:")) for line in summary.lines)


def test_no_bag_is_a_problem_not_a_table(tmp_path: Path) -> None:
    (tmp_path / "bag").mkdir()
    summary = run_summary(tmp_path / "bag", wall_s=0.0)
    assert summary.lines == [] and summary.problem == f"no bag was written in {tmp_path / 'bag'}"


def test_a_bag_that_cannot_be_analysed_is_named(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    bag.mkdir()
    (bag / "bag_0.mcap").write_bytes(b"not an mcap file")
    summary = run_summary(bag, wall_s=0.0)
    assert summary.lines == []
    assert summary.problem.startswith("the bag cannot be analysed: ")
