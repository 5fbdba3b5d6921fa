"""A Python warning that reaches the console is one ``warning:`` line, on every subcommand."""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.system

CASES = Path(__file__).resolve().parents[1] / "bad_inputs" / "cases"


def test_a_bag_read_around_its_metadata_warns_in_one_line(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    shutil.copytree(CASES / "bag_ok_small", bag)
    (bag / "metadata.yaml").write_text("&a [*a]\n")          # recursive: not rosbag2 metadata
    done = subprocess.run([sys.executable, "-m", "netmrac", "analyze", str(bag), "--json"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stderr.splitlines() == [
        f"warning: {bag / 'metadata.yaml'}: is not valid YAML at line 1, column 1: an alias "
        "refers to a node that contains it (a recursive document); reading "
        f"{next(bag.glob('*.mcap')).name} alone"], done.stderr
