"""Divergence messages name what was tried and what the docs say about the tuner -- and what
they say is true (each note of netmrac.model.advice is measured here)."""
from __future__ import annotations

import pytest

import netmrac as nm
from netmrac.model.advice import TUNER_NOTES, divergence_advice

HT2_T2 = {"kind": "ht2", "gamma": 2.4, "beta": 10.0, "mu": 0.01}


def diverges(s) -> str | None:
    try:
        nm.simulate(s)
    except nm.RunError as error:
        return str(error)
    return None


def test_the_message_says_what_was_tried_and_names_a_changed_scenario():
    s = nm.load_scenario("default", graph=nm.cyclic_graph(7), duration=2.0).with_(tuner=HT2_T2)
    message = diverges(s)
    assert message is not None and "\n" not in message
    assert message.startswith(f"{nm.load_scenario('default').source} (changed in Python): "
                              "the run diverged: agent ")
    assert "tried: tuner ht2 (gamma = 2.4, beta = 10, mu = 0.01), dt = 0.001 s, " \
           "delta = 0.005 s, sampled coupling, local error" in message
    assert TUNER_NOTES["ht2"] in message and "docs/paper-reproduction.md" in message
    assert "lower tuner.gamma" not in message


def test_the_gradient_text_names_only_gamma():
    text = divergence_advice("gradient", 1e4, 1.0, 0.0, 1e-3, 1e-3)
    assert "tuner gradient (gamma = 10000)" in text and "beta" not in text.split(";")[0]


@pytest.mark.slow
def test_ht2_on_cyclic_7_is_not_cured_by_a_smaller_dt_or_gamma():
    base = nm.load_scenario("default", graph=nm.cyclic_graph(7), duration=2.5)
    assert diverges(base.with_(tuner=HT2_T2))
    assert diverges(base.with_(tuner={**HT2_T2, "gamma": 0.24}))
    assert diverges(base.with_(tuner=HT2_T2, timing={"dt": 1e-4, "delta": 1e-3}))
    assert diverges(base.with_(tuner={"kind": "ht2", "gamma": 100.0, "beta": 100.0,
                                      "mu": 0.01})) is None


@pytest.mark.slow
@pytest.mark.parametrize("tuner", [{"gamma": 1e4},
                                   {"kind": "ht1", "gamma": 10.0, "beta": 100.0, "mu": 0.1}])
def test_gradient_and_ht1_divergences_are_rk4_steps_that_a_smaller_dt_cures(tuner):
    base = nm.load_scenario("paper_m1", duration=2.0)
    assert diverges(base.with_(tuner=tuner))
    assert diverges(base.with_(tuner=tuner, timing={"dt": 1e-4})) is None
