"""Shared fixtures: paths of the shipped configuration and a scenario factory."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config"


@pytest.fixture
def repo_root() -> Path:
    return ROOT


@pytest.fixture
def scenario_file(tmp_path):
    """Write a variant of a shipped scenario: ``scenario_file("paper_m1", tuner={...})``."""

    def make(base: str = "paper_m1", graph: str | None = None, **changes) -> Path:
        data = yaml.safe_load((CONFIG / "scenarios" / f"{base}.yaml").read_text())
        data["graph"] = str(CONFIG / "graphs" / (graph or Path(data["graph"]).name))
        for key, value in changes.items():
            if isinstance(value, dict) and isinstance(data.get(key), dict):
                data[key] = {**data[key], **value}
            else:
                data[key] = value
        path = tmp_path / f"{base}_variant_{len(list(tmp_path.iterdir()))}.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path

    return make
