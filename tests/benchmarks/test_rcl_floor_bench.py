"""benchmarks/bench_rcl_floor.py still builds and measures: the C (rcl) floor agent compiles
against the venv's ros-jazzy wheels, and both floors run a lossless, in-order exchange."""
from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.system]

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc builds the C floor agent")
def test_both_floors_build_and_exchange_every_round(tmp_path: Path) -> None:
    import bench_rcl_floor as bench

    binary = bench.build(tmp_path)
    for kind in ("c", "rclpy"):
        # m = 3 on the star: every agent hears both others; the agents check that every
        # neighbour's rounds arrive complete and in order, or exit non-zero (a ConfigError)
        row = bench.run_case(kind, binary, 3, 300, 0.0, tmp_path)
        assert row["rounds_per_s"] > 0 and row["cpu_ms"] > 0, row
        assert row["dgram_out"] >= 2 * 3 * 0.9, row     # 6 samples per round at least
    assert row["kind"] == "rclpy"
