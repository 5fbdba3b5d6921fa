"""The Python API's bad inputs (``api.yaml``): one ConfigError line each, like the CLI.

Each snippet runs in this process with ``nm``, ``np``, a short scenario ``s``, its trajectory
``traj``, a fresh folder ``tmp`` and a ``victim`` file outside it; it must raise
:class:`netmrac.ConfigError` (no other exception, no result), with a one-line message that
holds ``(allowed: ...)``, every expected phrase and at most LINE characters. The victim must
be unchanged afterwards (no write through a link).
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml

import netmrac as nm

HERE = Path(__file__).resolve().parent
CASES = yaml.safe_load((HERE / "api.yaml").read_text())
LINE = 400
VICTIM = "their file\n"


@pytest.fixture(scope="module")
def short():
    s = nm.load_scenario("paper_m1", duration=0.5)
    return s, nm.simulate(s)


def test_api_cases_are_consistent():
    names = [c["case"] for c in CASES]
    assert len(names) == len(set(names)) and len(names) >= 30
    for case in CASES:
        assert set(case) <= {"case", "code", "expect", "note"} and case["expect"], case


@pytest.mark.parametrize("case", CASES, ids=[c["case"] for c in CASES])
def test_api_bad_input_is_one_config_error_line(case, short, tmp_path):
    s, traj = short
    out = tmp_path / "out"
    out.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text(VICTIM)
    names = {"nm": nm, "np": np, "s": s, "traj": traj, "tmp": out, "victim": victim}
    with pytest.raises(nm.ConfigError) as caught:
        exec(compile(textwrap.dedent(case["code"]), case["case"], "exec"), names)  # noqa: S102
    text = str(caught.value)
    assert "\n" not in text and "(allowed: " in text and len(text) <= LINE, text
    for phrase in case["expect"]:
        assert phrase in text, f"{phrase!r} not in {text!r}"
    assert victim.read_text() == VICTIM
