"""Read a netmrac bag into the same :class:`~netmrac_sim.trajectory.Trajectory` a simulation returns.

The scenario and graph come from the bag itself (attachments), so a bag alone is enough.
"""
from __future__ import annotations

import json
import re
import warnings
from dataclasses import dataclass

import numpy as np

from netmrac_bag.reader import open_bag
from netmrac_bag.run_files import read_run_files
from netmrac_graph.errors import ConfigError
from netmrac_graph.scenario import Scenario, scenario_from_texts
from netmrac_sim.trajectory import Trajectory
from netmrac_wire import LEADER_R, LEADER_Y, agent_state

STATE = re.compile(r"^/agent_(\d+)/state$")


class IncompleteRunWarning(UserWarning):
    """Some topics have fewer samples than others (a run that stopped early)."""


@dataclass
class RecordedRun:
    trajectory: Trajectory
    scenario: Scenario | None
    run_info: dict


def load_run(path) -> RecordedRun:
    """Read bag ``path``: samples aligned on the rounds every topic has, plus its scenario."""
    bag = open_bag(path)
    columns = bag.joint_state_columns()
    scenario_text, graph_text, info_raw = read_run_files(bag)
    info = {k: _json(v) for k, v in info_raw.items()}
    scenario = None
    if scenario_text and graph_text:
        scenario = scenario_from_texts(scenario_text, graph_text, str(path))
        if "duration" in info:
            scenario = scenario.replace(timing=scenario.timing.__class__(
                scenario.timing.dt, scenario.timing.delta, float(info["duration"])))
    agents = sorted(int(STATE.match(t).group(1)) for t in columns if STATE.match(t))
    for needed in (LEADER_R, LEADER_Y):
        if needed not in columns:
            raise ConfigError(str(path), needed, "is not in the bag", "a bag recorded by netmrac")
    if not agents:
        raise ConfigError(str(path), "/agent_<i>/state", "no agent state topic in the bag",
                          "a bag recorded by netmrac")
    delta = float(info.get("delta", scenario.timing.delta if scenario else 0.0))
    if delta <= 0:
        raise ConfigError(str(path), "metadata netmrac.delta", "is missing",
                          "a bag recorded by netmrac")
    delta_ns = int(round(delta * 1e9))

    def by_round(col):
        k = (col.stamp_ns + delta_ns // 2) // delta_ns
        order = np.argsort(k, kind="stable")
        k, vals = k[order], col.values[order]
        keep = np.ones(k.size, bool)
        keep[1:] = k[1:] != k[:-1]       # realtime runs: first sample of a round
        return k[keep], vals[keep]

    series = {LEADER_R: by_round(columns[LEADER_R]), LEADER_Y: by_round(columns[LEADER_Y])}
    for i in agents:
        series[agent_state(i)] = by_round(columns[agent_state(i)])
    common = None
    for k, _ in series.values():
        common = set(k.tolist()) if common is None else common & set(k.tolist())
    rounds = np.array(sorted(common), dtype=np.int64)
    longest = max(len(k) for k, _ in series.values())
    if len(rounds) < longest:
        warnings.warn(f"{path}: topics hold different numbers of rounds; analysing the "
                      f"{len(rounds)} rounds all of them have (up to t = "
                      f"{rounds[-1] * delta if len(rounds) else 0:.4g} s)", IncompleteRunWarning,
                      stacklevel=2)
    if not len(rounds):
        raise ConfigError(str(path), "", "holds no round that every topic has",
                          "a bag with at least one complete round")

    def pick(topic):
        k, vals = series[topic]
        return vals[np.searchsorted(k, rounds)]

    states = [pick(agent_state(i)) for i in agents]
    names = columns[agent_state(agents[0])].names
    col = {n: j for j, n in enumerate(names)}
    thetas = [n for n in names if n.startswith("theta_")]
    xis = [n for n in names if n.startswith("xi_")]
    ages = [n for n in names if n.startswith("age_")]

    def stack(field):
        return np.stack([s[:, col[field]] for s in states], axis=1)

    theta = np.stack([np.stack([s[:, col[n]] for n in thetas], axis=1) for s in states], axis=1)
    extra = {}
    if xis:
        extra["xi"] = np.stack([np.stack([s[:, col[n]] for n in xis], axis=1) for s in states],
                               axis=1)
    if ages:
        extra["age"] = {i: {n[4:]: s[:, col[n]] for n in ages}
                        for i, s in zip(agents, states)}
        extra["missed"] = stack("missed")
    layers = scenario.graph.layers if scenario else np.ones(len(agents), int)
    meta = {**info, "bag": str(path)}
    traj = Trajectory(rounds * delta, pick(LEADER_R)[:, 0], pick(LEADER_Y)[:, 0], stack("y"),
                      stack("e"), stack("u"), theta, tuple(agents), layers, meta, extra)
    return RecordedRun(traj, scenario, info)


def _json(text: str):
    try:
        return json.loads(text)
    except (TypeError, ValueError):
        return text
