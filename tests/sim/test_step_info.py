"""Trajectory.step_info: python-control's step_info definitions, on the leader's own response.

W_l(s) = 3(s + 1)/(s^2 + 5s + 6) (paper_m1's leader), r = 10 step: y_l(t) = 10 (1/2 + 3/2
e^{-2t} - 2 e^{-3t}) by partial fractions, peak at t = ln 2 with y = 6.25 (25 % overshoot).
The rise and settling times are the roots of y_l(t) = level, found here with brentq; python-
control's own step_info (when installed) gives the same numbers on the same samples.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import netmrac as nm
from netmrac.sim.metrics import KEYS, step_metrics


def leader(t):
    return 10.0 * (0.5 + 1.5 * np.exp(-2 * t) - 2.0 * np.exp(-3 * t))


@pytest.fixture(scope="module")
def traj():
    return nm.simulate(nm.load_scenario("paper_m1", duration=8.0))


def test_the_leaders_step_response_has_its_analytic_metrics(traj):
    info = traj.step_info()["leader"]
    dt = traj.scenario.timing.delta
    final = 5.0
    assert info["SteadyStateValue"] == pytest.approx(final, abs=1e-5)
    assert info["Overshoot"] == pytest.approx(25.0, abs=1e-3)
    assert info["Peak"] == pytest.approx(6.25, abs=1e-4)
    assert abs(info["PeakTime"] - math.log(2.0)) <= dt
    t10 = brentq(lambda t: leader(t) - 0.1 * final, 0.0, math.log(2.0))
    t90 = brentq(lambda t: leader(t) - 0.9 * final, 0.0, math.log(2.0))
    assert abs(info["RiseTime"] - (t90 - t10)) <= 2 * dt
    # settles when it last leaves the 2 % band: on the way down from the peak, y = 1.02 final
    ts = brentq(lambda t: leader(t) - 1.02 * final, math.log(2.0), 8.0)
    assert abs(info["SettlingTime"] - ts) <= 2 * dt
    assert info["Undershoot"] == 0.0
    # from the 90 % rise on the response only rises to the peak and decays to the final value:
    # its least value is the first sample at or above 0.9 final
    assert 0.9 * final <= info["SettlingMin"] <= 0.9 * final + 10 * dt
    assert info["SettlingMax"] == info["Peak"]


def test_python_controls_step_info_gives_the_same_numbers(traj):
    ct = pytest.importorskip("control")
    ours = traj.step_info()
    theirs = ct.step_info(traj.y_leader, traj.t)
    assert set(theirs) == set(KEYS)
    for key in KEYS:
        assert ours["leader"][key] == pytest.approx(theirs[key], rel=1e-12, abs=1e-12), key
    # the follower against the leader's final value
    theirs = ct.step_info(traj.y[:, 0], traj.t, yfinal=traj.y_leader[-1])
    for key in KEYS:
        assert ours["1"][key] == pytest.approx(theirs[key], rel=1e-12, abs=1e-12), key
    # and the transfer function itself (python-control simulates it)
    sys_info = ct.step_info(ct.tf([3, 3], [1, 5, 6]))
    assert ours["leader"]["Overshoot"] == pytest.approx(sys_info["Overshoot"], abs=0.01)
    assert ours["leader"]["PeakTime"] == pytest.approx(sys_info["PeakTime"], abs=0.02)


def test_thresholds_and_undefined_levels():
    t = np.linspace(0.0, 1.0, 101)
    ramp = step_metrics(t, t, 1.0, rise_limits=(0.2, 0.8), settling_threshold=0.05)
    assert ramp["RiseTime"] == pytest.approx(0.6) and ramp["SettlingTime"] == pytest.approx(0.95)
    never = step_metrics(t, 0.5 * t, 1.0)
    assert math.isnan(never["RiseTime"]) and math.isnan(never["SettlingTime"])
    zero = step_metrics(t, t, 0.0)
    assert math.isnan(zero["Overshoot"]) and zero["Peak"] == math.inf
    down = step_metrics(t, -t, -1.0)          # a negative final value: signs follow it
    assert down["RiseTime"] == pytest.approx(0.8) and down["Overshoot"] == 0.0
    dip = step_metrics(t, np.where(t < 0.1, -0.2, 1.0), 1.0)
    assert dip["Undershoot"] == pytest.approx(20.0)


def test_the_step_start_is_time_zero():
    s = nm.load_scenario("paper_m1", duration=10.0)
    late = s.with_(reference={"start": 1.0}, duration=11.0)
    base, shifted = nm.simulate(s).step_info()["leader"], nm.simulate(late).step_info()["leader"]
    for key in ("RiseTime", "PeakTime", "Overshoot", "Peak"):
        assert shifted[key] == pytest.approx(base[key], abs=2e-3), key
