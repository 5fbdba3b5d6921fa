"""Trajectory.to_csv / to_pandas: one row per sample, columns named as everywhere else."""
from __future__ import annotations

import io
import sys

import numpy as np
import pytest

import netmrac as nm
from netmrac.model.signals import gain_names, gain_symbols, xi_names


@pytest.fixture(scope="module")
def ht1():
    return nm.simulate(nm.load_scenario("default", duration=0.2).with_(tuner={"kind": "ht1"}))


def test_csv_has_every_signal_at_full_precision(tmp_path, ht1):
    path = ht1.to_csv(tmp_path / "run.csv")
    head = path.read_text().splitlines()[0].split(",")
    assert head[:6] == ["t", "r", "y_l", "y[1]", "e[1]", "u[1]"]
    assert head[6:10] == ["theta_r[1]", "theta_z[1]", "theta_w[1]", "theta_y[1]"]
    assert head[10:14] == ["xi_r[1]", "xi_z[1]", "xi_w[1]", "xi_y[1]"]
    assert len(head) == 3 + ht1.m * (3 + 4 + 4)
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (len(ht1.t), len(head))
    np.testing.assert_array_equal(data[:, head.index("theta_y[5]")], ht1.theta[:, 4, 3])
    np.testing.assert_array_equal(data[:, head.index("y_l")], ht1.y_leader)
    np.testing.assert_array_equal(data[:, head.index("xi_r[2]")], ht1.extra["xi"][:, 1, 0])
    assert ht1.to_csv() == path.read_text()


def test_pandas_frame_matches_the_csv(ht1):
    pd = pytest.importorskip("pandas")
    frame = ht1.to_pandas()
    again = pd.read_csv(io.StringIO(ht1.to_csv()), float_precision="round_trip")   # exact
    assert list(frame.columns) == list(again.columns)
    np.testing.assert_array_equal(frame.to_numpy(), again.to_numpy())
    assert frame.attrs["scenario"] == "default" and frame.attrs["m"] == 5


def test_without_pandas_one_line_names_it(monkeypatch, ht1):
    monkeypatch.setitem(sys.modules, "pandas", None)        # import pandas -> ImportError
    with pytest.raises(ImportError) as info:
        ht1.to_pandas()
    assert "pandas" in str(info.value) and "pip install pandas" in str(info.value)
    assert "\n" not in str(info.value)


def test_one_set_of_names_for_bag_fields_tables_and_plots():
    from netmrac.agent.core import sample_names

    assert gain_names(4) == ["theta_r", "theta_z", "theta_w", "theta_y"]
    assert gain_names(7) == ["theta_r", "theta_z1", "theta_z2", "theta_w1", "theta_w2",
                             "theta_y", "theta_b"]
    assert xi_names(5) == ["xi_r", "xi_z", "xi_w", "xi_y", "xi_b"]
    assert sample_names(4, True) == ["y", "e", "u", "g"] + gain_names(4) + xi_names(4)
    assert gain_symbols(4) == [r"$\theta_{r,i}$", r"$\theta_{z,i}$", r"$\theta_{w,i}$",
                               r"$\theta_{y,i}$"]
