"""Read a netmrac bag into the :class:`~netmrac.sim.trajectory.Trajectory` a simulation returns.

The scenario and graph come from the bag itself (attachments), so a netmrac bag alone is enough;
for bags without them (``ros2 bag record``, ``rosbags-convert``) they are supplied as files, and
either way checked against the recording (:mod:`netmrac.analysis.bag_checks`). Only
the topics a trajectory needs are decoded: ``/leader/r``, ``/leader/y`` and every
``/agent_<i>/state`` (which carries y, e, u, the gains and, in realtime runs, the input ages).
"""
from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from netmrac.bag import JointStateColumns
from netmrac.bag.end_record import read_end_record
from netmrac.bag.reader import Bag, open_bag
from netmrac.analysis import bag_checks as checks
from netmrac.agent.coupling import consensus_error
from netmrac.base.errors import ConfigError
from netmrac.model.scenario import Scenario, scenario_from_texts
from netmrac.model.metadata import run_metadata
from netmrac.sim.trajectory import Trajectory
from netmrac.wire import LEADER_R, LEADER_Y, agent_state
from netmrac.wire.timeline import delta_ns, round_of_stamp

_NETMRAC_BAG = "a bag recorded by a netmrac run"


class IncompleteRunWarning(UserWarning):
    """Some topics have fewer samples than others (a run that stopped early)."""


@dataclass
class RecordedRun:
    """A bag read back: its trajectory, the scenario it ran and the recorder's run info.

    Attributes
    ----------
    trajectory : Trajectory
        Samples at the rounds every topic holds. ``extra`` has ``xi`` (K, m, p) when the tuner
        has one and, for realtime runs, ``age`` ({agent id: {source: (K,) s}}) and
        ``missed`` (K, m): cumulative missed deadlines.
    scenario : Scenario
        Rebuilt from the bag's attachments or the supplied files, with the recorded duration.
    run_info : dict
        The ``netmrac`` metadata record, JSON values decoded (``{}`` if the bag has none).
    rounds : dict
        ``{"complete", "recorded", "planned"}``: the last round every topic holds and the last
        round of the plan (run info, else the scenario's duration).
    """

    trajectory: Trajectory
    scenario: Scenario
    run_info: dict[str, Any]
    rounds: dict[str, Any] = field(default_factory=dict)


def load_run(path: str | os.PathLike[str] | Bag, scenario: str | os.PathLike[str] | None = None,
             graph: str | os.PathLike[str] | None = None) -> RecordedRun:
    """Read bag ``path``: samples aligned on the rounds every topic has, plus its scenario.

    Any rosbag2 bag with the netmrac topics will do (:func:`netmrac.bag.open_bag`).
    ``scenario`` (a scenario file, with its graph) and ``graph`` (a graph file) supply what
    the bag lacks and override what it carries; either way they are checked against the
    recording (:mod:`netmrac.analysis.bag_checks`).

    Raises
    ------
    ConfigError
        If ``path`` is not a bag with netmrac topics, has no run files and none are supplied,
        lacks the leader topics or a round common to all topics, or if the scenario and graph
        do not match the recording: agent topics beyond the graph's m or missing, another
        round length Delta, other input sources (realtime) or, in a sync run, recorded e_i
        that Eq. 3 with the graph's weights does not reproduce.

    Warns
    -----
    TruncatedBagWarning
        The file is cut off; the messages before the damage are used.
    IncompleteRunWarning
        Topics hold different numbers of rounds, or the last round every topic holds is
        before the planned one (or after it); the rounds all of them have are used.
    """
    bag = open_bag(path)
    source = str(bag.source)
    info = checks.run_info(bag)
    scenario_text, graph_text, graph_origin = checks.scenario_texts(bag, scenario, graph)
    scenario = _scenario(scenario_text, graph_text, info, source)
    if scenario is not None:
        checks.check_run_info(source, scenario, info)
    for needed in (LEADER_R, LEADER_Y):
        if needed not in bag.topics:
            raise ConfigError(source, needed, "is not in the bag", _NETMRAC_BAG)
    agents = checks.check_agent_topics(bag, scenario, graph_origin)
    delta = scenario.timing.delta
    period_ns = delta_ns(delta)

    topics = [LEADER_R, LEADER_Y] + [agent_state(i) for i in agents]
    columns = bag.joint_state_columns(topics)
    for topic in topics:                # every sample one a run could have recorded
        checks.check_samples(source, topic, columns[topic],
                             checks.STATE_FIELDS if topic.endswith("/state") else ())
    checks.check_delta(source, columns[LEADER_R].stamp_ns, period_ns,
                       f"the scenario ({scenario.source})")
    series = {topic: _by_round(columns[topic], period_ns) for topic in topics}
    rounds = series[LEADER_R][0]
    for k, _ in series.values():
        rounds = np.intersect1d(rounds, k, assume_unique=True)
    longest = max(len(k) for k, _ in series.values())
    if not len(rounds):
        raise ConfigError(source, "", "holds no round that every topic has",
                          "a bag with at least one complete round")
    if len(rounds) < longest:
        warnings.warn(f"{source}: topics hold different numbers of rounds; analysing the "
                      f"{len(rounds)} rounds all of them have (up to t = "
                      f"{rounds[-1] * delta:.6g} s)", IncompleteRunWarning, stacklevel=2)
    planned = int(info.get("rounds", scenario.timing.rounds))
    done = checks.coverage(int(rounds[-1]), planned)
    ending = read_end_record(bag)          # why the recorder says the run ended, if it says
    if ending is not None and ending.early and rounds[-1] >= planned:
        warnings.warn(f"{source}: the recorder says the run ended early, at round "
                      f"{ending.round} of {ending.planned_rounds}: {ending.reason}",
                      IncompleteRunWarning, stacklevel=2)
    if rounds[-1] != planned:
        what = ("the run is incomplete: its last complete round is" if rounds[-1] < planned
                else "the bag holds rounds beyond the plan, up to")
        why = f" ({ending.reason})" if ending is not None and ending.early else ""
        warnings.warn(f"{source}: {what} {int(rounds[-1])} (t = {rounds[-1] * delta:.6g} s) of "
                      f"the {planned} planned (t = {planned * delta:.6g} s){why}",
                      IncompleteRunWarning, stacklevel=2)

    def pick(topic: str) -> np.ndarray:
        k, values = series[topic]
        return values[np.searchsorted(k, rounds)]

    states = {i: _Fields(columns[agent_state(i)].names, pick(agent_state(i))) for i in agents}
    first = states[agents[0]]
    theta = np.stack([s.group("theta_") for s in states.values()], axis=1)
    extra: dict[str, Any] = {}
    if first.has_group("xi_"):
        extra["xi"] = np.stack([s.group("xi_") for s in states.values()], axis=1)
    if first.has_group("age_"):
        extra["age"] = {i: s.named_group("age_") for i, s in states.items()}
        extra["missed"] = np.stack([s["missed"] for s in states.values()], axis=1)
    if first.has_group("drops_"):
        extra["drops"] = {i: s.named_group("drops_") for i, s in states.items()}
    layers = scenario.graph.layers
    mode = str(info.get("mode", "realtime" if first.has_group("age_") else "sync"))
    meta = {**run_metadata(scenario, mode), **info, "bag": source}
    if "age" in extra:
        checks.check_sources(graph_origin, scenario, {i: list(a) for i, a in extra["age"].items()})
    y = np.stack([s["y"] for s in states.values()], axis=1)
    y_l = pick(LEADER_Y)[:, 0]
    heard_e = np.stack([s["e"] for s in states.values()], axis=1)
    # e of Eq. 3 from the recorded outputs, as the simulation computes it; the nodes' own e
    # (what they heard, through impaired links) stays available as extra["heard_e"]
    e = consensus_error(scenario.graph.adjacency, scenario.graph.leader_weights, y, y_l)
    extra["heard_e"] = heard_e
    if mode == "sync" and scenario.impairments == "none":
        checks.check_consensus_error(graph_origin, scenario.graph.name, rounds * delta, agents,
                                     y, heard_e, e, source=source)
    traj = Trajectory(t=rounds * delta, r=pick(LEADER_R)[:, 0], y_leader=y_l, y=y, e=e,
                      u=np.stack([s["u"] for s in states.values()], axis=1),
                      theta=theta, agent_ids=tuple(agents), layers=layers, meta=meta,
                      extra=extra, scenario=scenario)
    return RecordedRun(traj, scenario, info, done)


class _Fields:
    """The sampled values of one agent's state topic, by field name."""

    def __init__(self, names: tuple[str, ...], values: np.ndarray):
        self.names, self.values = names, values
        self.index = {n: j for j, n in enumerate(names)}

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[:, self.index[name]]

    def has_group(self, prefix: str) -> bool:
        return any(n.startswith(prefix) for n in self.names)

    def group(self, prefix: str) -> np.ndarray:
        """Columns ``<prefix>0``, ``<prefix>1``, ... as a (K, count) array."""
        return self.values[:, [j for n, j in self.index.items() if n.startswith(prefix)]]

    def named_group(self, prefix: str) -> dict[str, np.ndarray]:
        """Columns ``<prefix><name>`` by ``<name>`` (the age of each input source)."""
        return {n[len(prefix):]: self[n] for n in self.names if n.startswith(prefix)}


def _by_round(col: JointStateColumns, period_ns: int) -> tuple[np.ndarray, np.ndarray]:
    """Round numbers k = stamp / Delta (sorted, first sample of a round kept) and their values."""
    k = round_of_stamp(col.stamp_ns, period_ns)
    if len(k) > 1 and not np.all(k[1:] > k[:-1]):
        order = np.argsort(k, kind="stable")
        k, values = k[order], col.values[order]
        keep = np.ones(k.size, bool)
        keep[1:] = k[1:] != k[:-1]
        return k[keep], values[keep]
    return k, col.values


def _scenario(scenario_text: str, graph_text: str, info: dict[str, Any],
              source: str) -> Scenario | None:
    """The scenario of the bag with the recorded duration (runs may override the file's)."""
    if not (scenario_text and graph_text):
        return None
    scenario = scenario_from_texts(scenario_text, graph_text, source)
    if "duration" in info and float(info["duration"]) != scenario.timing.duration:
        scenario = scenario.with_(duration=float(info["duration"]))
    return scenario

