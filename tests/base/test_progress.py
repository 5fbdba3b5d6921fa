"""Progress of long work: rounds or bags done with a rate, on stderr; off with -q/None."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import netmrac as nm
from netmrac.base.errors import ConfigError
from netmrac.base.progress import Progress, progress_callback

ROOT = Path(__file__).resolve().parents[2]


def test_a_line_says_the_share_the_time_and_the_rate(capsys):
    progress = Progress("simulate")
    progress(0, 1000)
    progress(1000, 1000)
    progress(1000, 1000)                     # said once
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and err[-1].startswith("simulate  100% (1000/1000 rounds, ")
    assert err[-1].endswith(" rounds/s)")
    Progress("x", quiet=True)(5, 5)
    Progress("x", delay=60.0)(5, 5)          # quick work stays silent
    assert capsys.readouterr().err == ""


def test_the_api_takes_auto_a_callable_or_none(capsys):
    s = nm.load_scenario("paper_m1", duration=1.5)
    seen = []
    nm.simulate(s, progress=lambda done, total: seen.append((done, total)))
    assert seen[0] == (0, 1500) and seen[-1] == (1500, 1500) and len(seen) >= 3
    batch = []
    nm.simulate_batch([s, s.with_(tuner={"gamma": 2.0})], progress=lambda d, t: batch.append(t))
    assert batch and set(batch) == {3000}
    nm.simulate(s, progress=None)
    nm.simulate(s)                           # "auto": under 2 s, nothing
    assert capsys.readouterr().err == ""
    assert progress_callback(None, "x") is None and progress_callback("auto", "x").delay == 2.0
    with pytest.raises(ConfigError, match="progress"):
        nm.simulate(s, progress="loud")


@pytest.mark.system
def test_set_on_the_command_line_is_with_(tmp_path):
    out = subprocess.run([sys.executable, "-m", "netmrac", "-q", "simulate", "default",
                          "--duration", "0.2", "--set", "tuner.kind=ht1",
                          "--set", "tuner.gamma=2.0", "--json"], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0 and out.stderr == "", out.stderr
    want = nm.simulate(nm.load_scenario("default", duration=0.2).with_(
        tuner={"kind": "ht1", "gamma": 2.0})).norms()
    assert json.loads(out.stdout)["network"] == pytest.approx(want["network"])
    bad = subprocess.run([sys.executable, "-m", "netmrac", "simulate", "default", "--set",
                          "tuner.gamam=2"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stderr == (
        "error: --set 'tuner.gamam=2': tuner.gamam: is not a known key "
        "(allowed: kind, gamma, beta, mu)\n")
