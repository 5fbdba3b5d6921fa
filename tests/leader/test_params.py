"""The leader's ROS parameters: what the launcher writes is valid, every bad one is one line."""
from __future__ import annotations

import pytest

from netmrac.base.errors import ConfigError
from netmrac.leader.params import leader_config, leader_parameters
from netmrac.model.scenario import load_scenario


@pytest.fixture(scope="module")
def good() -> dict:
    return leader_parameters(load_scenario("default"), ["recorder", "agent_1"])


def test_the_launchers_parameters_round_trip(good: dict) -> None:
    scenario = load_scenario("default")
    cfg = leader_config(good)
    assert cfg.mode == "sync" and list(cfg.ready_nodes) == ["recorder", "agent_1"]
    assert (cfg.tf.num, cfg.tf.den) == (scenario.leader.num, scenario.leader.den)
    assert cfg.reference == scenario.reference
    assert (cfg.dt, cfg.delta, cfg.rounds) == (scenario.timing.dt, scenario.timing.delta,
                                               scenario.timing.rounds)
    assert cfg.substeps * cfg.dt == pytest.approx(cfg.delta)


def test_sines_round_trip() -> None:
    s = load_scenario("default").with_(reference={"kind": "sines", "components": [
        {"amplitude": 1.0, "frequency_hz": 0.5}, {"amplitude": 0.2, "frequency_hz": 3.0,
                                                  "phase": 1.0}]})
    cfg = leader_config(leader_parameters(s, []))
    assert cfg.reference == s.reference


@pytest.mark.parametrize("change, field", [
    ({"mode": "fast"}, "mode"),
    ({"leader.den": [1.0, -5.0, 6.0]}, "leader"),               # unstable W_ell
    ({"leader.num": [1.0, 2.0, 3.0]}, "leader"),                # relative degree < 1
    ({"timing.delta": 0.0015}, "timing"),                       # not a multiple of dt
    ({"timing.dt": -0.001}, "timing"),
    ({"timing.rounds": -1}, "timing"),
    ({"reference.kind": "ramp"}, "reference"),
    ({"reference.kind": "sines", "reference.amplitudes": [1.0, 2.0],
      "reference.frequencies_hz": [1.0], "reference.phases": [0.0, 0.0]},
     "reference.frequencies_hz"),
    ({"sync.timeout": 0.0}, "sync.timeout"),
    ({"sync.window": 0}, "sync.window"),
    ({"tiemout": 1.0}, "tiemout"),                              # unknown key
])
def test_bad_parameters_are_one_line_config_errors(good: dict, change: dict, field: str) -> None:
    with pytest.raises(ConfigError) as err:
        leader_config({**good, **change})
    text = str(err.value)
    assert "\n" not in text and field in text, text
    assert "ros-params of leader" in text


def test_a_missing_parameter_is_named(good: dict) -> None:
    params = dict(good)
    del params["timing.dt"]
    with pytest.raises(ConfigError, match="timing.dt"):
        leader_config(params)
