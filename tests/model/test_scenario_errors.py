"""Bad scenario files: each is one line naming the file, the field and the problem."""
import pytest
import yaml

from netmrac.base.errors import ConfigError
from netmrac.model.scenario import load_scenario

CASES = [
    # id, changes to paper_m1, field, phrase
    ("unknown-top-key", {"tunr": {}}, "tunr", "not a known key"),
    ("typo-gamma", {"tuner": {"kind": "gradient", "gamam": 1.0}}, "tuner.gamam", "not a known key"),
    ("gamma-zero", {"tuner": {"kind": "gradient", "gamma": 0.0}}, "tuner.gamma", "> 0"),
    ("gamma-text", {"tuner": {"kind": "gradient", "gamma": "fast"}}, "tuner.gamma", "must be a number"),
    ("gamma-nan", {"tuner": {"kind": "gradient", "gamma": float("nan")}}, "tuner.gamma", "finite"),
    ("beta-negative", {"tuner": {"kind": "ht1", "gamma": 1.0, "beta": -1.0}}, "tuner.beta", "> 0"),
    ("mu-negative", {"tuner": {"kind": "ht2", "gamma": 1.0, "mu": -0.1}}, "tuner.mu", ">= 0"),
    ("tuner-kind", {"tuner": {"kind": "adam", "gamma": 1.0}}, "tuner.kind", "gradient | ht1 | ht2"),
    ("leader-unstable", {"leader": {"num": [3, 3], "den": [1, -5, 6]}}, "leader.den", "not stable"),
    ("leader-nonmonic", {"leader": {"num": [3, 3], "den": [2, 5, 6]}}, "leader.den", "not monic"),
    ("plant-nmp", {"plants": {"default": {"num": [1, -13], "den": [1, -21, 110]}}},
     "plants.default.num", "non-minimum-phase"),
    ("plant-reldeg", {"plants": {"default": {"num": [1], "den": [1, -21, 110]}}},
     "plants.default.num", "relative degree 2"),
    ("plant-nonmonic", {"plants": {"default": {"num": [1, 13], "den": [2, -21, 110]}}},
     "plants.default.den", "not monic"),
    ("plant-kp-zero", {"plants": {"default": {"num": [0, 0], "den": [1, -21, 110]}}},
     "plants.default.num", "k_p = 0"),
    ("plant-unknown-agent", {"plants": {"default": "paper", "agents": {4: {"num": [1, 2],
                                                                         "den": [1, 2, 3]}}}},
     "plants.agents.4", "does not have"),
    ("plant-missing-default", {"plants": {"agents": {}}}, "plants.default", "is missing"),
    ("dt-zero", {"timing": {"dt": 0.0, "duration": 1.0}}, "timing.dt", "> 0"),
    ("dt-huge", {"timing": {"dt": 5.0, "duration": 10.0}}, "timing.dt", "<= 0.1"),
    ("delta-not-multiple", {"timing": {"dt": 0.001, "delta": 0.0025, "duration": 1.0}},
     "timing.delta", "not a multiple of dt"),
    ("duration-negative", {"timing": {"dt": 0.001, "duration": -1.0}}, "timing.duration", "> 0"),
    ("duration-not-rounds", {"timing": {"dt": 0.001, "delta": 0.002, "duration": 1.0005}},
     "timing.duration", "whole number of rounds"),
    ("filter-unstable", {"filter": {"poles": [1.0]}}, "filter.poles[0]", "unstable"),
    ("filter-order", {"filter": {"poles": [-1.0, -2.0]}}, "filter.poles", "order 2"),
    ("filter-input", {"filter": {"poles": [-1.0], "input": "both"}}, "filter.input",
     "applied | commanded"),
    ("error-form", {"adaptation": {"error": "global"}}, "adaptation.error", "local | laplacian"),
    ("bias-text", {"adaptation": {"bias": "yes"}}, "adaptation.bias", "true or false"),
    ("reference-kind", {"reference": {"kind": "ramp", "amplitude": 1}}, "reference.kind", "step"),
    ("reference-missing", {"reference": {"kind": "sine", "amplitude": 1}},
     "reference.frequency_hz", "missing"),
    ("theta-length", {"initial": {"theta": [1, 2, 3]}}, "initial.theta", "has 3 entries"),
    ("theta-star-unmatched", {"initial": {"theta": "theta_star"}, "filter": {"poles": [-2.0]}},
     "initial.theta", "no constant gains"),
    ("graph-missing", {"graph": "nowhere.yaml"}, "graph", "does not exist"),
    ("name-missing", {"name": None}, "name", "must be text"),
]


def write(tmp_path, repo_root, changes):
    data = yaml.safe_load((repo_root / "netmrac/data/scenarios/paper_m1.yaml").read_text())
    data["graph"] = str(repo_root / "netmrac/data/graphs/single_1.yaml")
    for key, value in changes.items():
        data[key] = value
    path = tmp_path / "bad_scenario.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("changes, field, phrase", [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_bad_scenario_is_one_clear_line(tmp_path, repo_root, changes, field, phrase):
    with pytest.raises(ConfigError) as info:
        load_scenario(write(tmp_path, repo_root, changes))
    text = str(info.value)
    assert "bad_scenario.yaml" in text and f"{field}:" in text and phrase in text, text
    assert "\n" not in text


def test_malformed_yaml_and_duplicate_keys(tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text("name: x\ntuner: {kind: gradient\n")
    with pytest.raises(ConfigError, match=r"broken.yaml: is not valid YAML at line \d+"):
        load_scenario(bad)
    bad.write_text("name: x\nname: y\n")
    with pytest.raises(ConfigError, match="duplicate key 'name'"):
        load_scenario(bad)


def test_graph_option_replaces_the_scenario_graph(repo_root):
    s = load_scenario(repo_root / "netmrac/data/scenarios/default.yaml",
                      graph=repo_root / "netmrac/data/graphs/path_5.yaml")
    assert s.graph.name.startswith("path")


@pytest.mark.parametrize("pole", [-2.7e3, -2.785e3, complex(-1e3, 2.5e3), complex(-1e-3, 2.8e3)])
def test_rk4_step_accepts_poles_inside_the_stability_region(pole):
    from netmrac.model.validate import check_rk4_step, rk4_growth
    check_rk4_step([pole, pole.conjugate() if isinstance(pole, complex) else pole], 1e-3, "f",
                   "leader.den")
    assert rk4_growth(pole * 1e-3) <= 1.0


@pytest.mark.parametrize("pole", [-2.79e3, -1e6, complex(-1e3, 2.7e3), complex(-1e-3, 2.9e3)])
def test_rk4_step_refuses_a_stable_pole_it_would_make_grow_and_its_fix_works(pole):
    from netmrac.model.validate import check_rk4_step, rk4_growth
    assert rk4_growth(pole * 1e-3) > 1.0          # an independent look at the same factor
    with pytest.raises(ConfigError) as err:
        check_rk4_step([pole], 1e-3, "f", "plants.default.den")
    text = str(err.value)
    assert text.startswith("f: timing.dt: is 0.001: too coarse for the pole") and \
        "plants.default.den" in text and "\n" not in text
    suggested = float(text.split("timing.dt <= ")[1].split(" ")[0])
    check_rk4_step([pole], suggested * 0.999, "f", "plants.default.den")   # the advice works
    # unstable poles are the plant's own growth: never refused
    check_rk4_step([complex(-pole.real, pole.imag) if isinstance(pole, complex) else -pole],
                   1e-3, "f", "plants.default.den")


@pytest.mark.parametrize("den", [(1.0, 5.0, 6.0), (1.0, 3001.0, 3000.0), (1.0, 2785.0, 2784.0),
                                 (1.0, 2000.0, 2.0e6 / 2.5), (1.0, 100.0, 9.0e6)])
def test_the_check_agrees_with_the_leaders_own_rk4_matrix(den):
    # independent: the spectral radius of the step matrix the leader model integrates with
    import numpy as np
    from netmrac.leader.model import LeaderModel
    from netmrac.model.reference import Reference
    from netmrac.model.transfer import TransferFunction
    from netmrac.model.validate import check_rk4_step
    tf = TransferFunction((3.0, 3.0), den)
    radius = np.abs(np.linalg.eigvals(LeaderModel(tf, Reference("step", amplitude=1.0),
                                                  1e-3).M)).max()
    try:
        check_rk4_step(tf.poles(), 1e-3, "f", "leader.den")
        refused = False
    except ConfigError:
        refused = True
    assert refused == (radius > 1.0 + 1e-9), (den, radius)
