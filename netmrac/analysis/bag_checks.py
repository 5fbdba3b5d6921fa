"""What a bag says about itself, checked against what it recorded.

A bag may carry its run files (scenario and graph attachments, the ``netmrac`` run info) or
not (``ros2 bag record``, ``rosbags-convert`` drop them); ``--scenario FILE [--graph FILE]``
supplies or overrides them. Nothing is trusted: the agent topics must be those of the graph's
m agents, the stamps' round length must be the scenario's Delta, a realtime agent's input
sources (its ``age_<source>`` fields) must be its in-neighbours in the graph, and in a sync run
without impairments the e_i the agents recorded must be Eq. 3 of the recorded outputs with the
graph's weights -- a graph with the same m but other weights gives other norms. A mismatch is
one :class:`~netmrac.base.errors.ConfigError` line.
"""
from __future__ import annotations

import os
import re
import warnings
from typing import Any

import numpy as np

from netmrac.bag.reader import Bag
from netmrac.bag.run_files import GRAPH_ATTACHMENT, RUN_INFO_METADATA, SCENARIO_ATTACHMENT
from netmrac.base.errors import ConfigError, quote
from netmrac.base.yamlfile import parse_json
from netmrac.graph.graph import MAX_AGENTS, read_graph_file
from netmrac.model.defaults import MAX_ROUNDS
from netmrac.model import shipped
from netmrac.model.scenario import Scenario, load_scenario

AGENT_TOPIC = re.compile(r"^/agent_(\d+)/")
E_REL_TOL = 1e-9
"""Recorded e_i against Eq. 3 of the recorded outputs, relative to the largest |y| (sync runs
reproduce it exactly; a wrong weight moves it by the order of the outputs)."""
DAMAGED_ROUNDS = 2
AGREEING_ROUNDS = 20
"""At most DAMAGED_ROUNDS rounds where the recorded e_i is not Eq. 3, among at least
AGREEING_ROUNDS where it is: those rounds hold damaged samples, the graph is right."""
_NUMERIC_INFO = ("delta", "duration", "dt")
_SUPPLY = "--scenario FILE [--graph FILE] naming what the run ran"


_INFO_CAPS = {"rounds": MAX_ROUNDS, "m": MAX_AGENTS}


def run_info(bag: Bag) -> dict[str, Any]:
    """The ``netmrac`` run info of the bag (JSON values decoded), ``{}`` if it has none.

    Raises
    ------
    ConfigError
        A numeric entry (``delta``, ``duration``, ``dt``, ``rounds``, ``m``) that is not one.
    """
    raw = bag.metadata().get(RUN_INFO_METADATA, {})
    info = {key: _json(value) for key, value in raw.items()}
    for key in (*_NUMERIC_INFO, "rounds", "m"):
        if key not in info:
            continue
        value = info[key]
        integral, cap = key in ("rounds", "m"), _INFO_CAPS.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                np.isfinite(value) and value > 0 and (not integral or float(value).is_integer())
                and (cap is None or value <= cap)):
            raise ConfigError(str(bag.source), f"metadata {RUN_INFO_METADATA}.{key}",
                              f"is {quote(raw[key])}",
                              (f"a whole number in 1..{cap}" if integral else "a number > 0"))
    return info


class RunInfoMismatchWarning(UserWarning):
    """The scenario analysed (attached or supplied) disagrees with the recorder's run info."""


_INFO_OF_SCENARIO = {"dt": lambda s: s.timing.dt, "delta": lambda s: s.timing.delta,
                     "tuner": lambda s: s.tuner.kind, "error_form": lambda s: s.error_form,
                     "graph": lambda s: s.graph.name, "m": lambda s: s.m}
"""What the run info records, read from a scenario (``delta`` is also checked on the stamps,
``duration`` is taken from the run info, since a run may override the file's)."""


def check_run_info(source: str, scenario: Scenario, info: dict[str, Any]) -> None:
    """One warning naming every run-info entry the scenario contradicts (the norms are of the
    recorded signals and stand; gains, theta* and labels follow the scenario)."""
    differ = [f"{key} {quote(info[key])} (the scenario: {quote(of(scenario))})"
              for key, of in _INFO_OF_SCENARIO.items()
              if key in info and info[key] != of(scenario)]
    if differ:
        warnings.warn(f"{source}: the recorder's run info says {', '.join(differ)}; is "
                      f"{scenario.source} the scenario that ran?", RunInfoMismatchWarning,
                      stacklevel=3)


def scenario_texts(bag: Bag, scenario: str | os.PathLike[str] | None,
                   graph: str | os.PathLike[str] | None) -> tuple[str, str, str]:
    """``(scenario_text, graph_text, graph_origin)`` for the run of ``bag``.

    ``scenario`` (a file or shipped name, with its own graph unless ``graph`` is given)
    replaces the attached scenario; ``graph`` alone replaces the attached graph.
    ``graph_origin`` names where the graph came from, for messages.

    Raises
    ------
    ConfigError
        A bad supplied file, an attachment that is not UTF-8 text, or a bag without run files
        and nothing supplied.
    """
    source = str(bag.source)
    if scenario is not None:
        loaded = load_scenario(scenario, graph=graph)
        origin = str(shipped.graph_path(graph)) if graph is not None else (
            f"the graph of {loaded.source}")
        return loaded.text, loaded.graph_text, origin
    attached = bag.attachments()
    texts = {}
    for name in (SCENARIO_ATTACHMENT, GRAPH_ATTACHMENT):
        if name in attached:
            try:
                texts[name] = attached[name].decode("utf-8")
            except UnicodeDecodeError:
                raise ConfigError(source, f"attachment {name}", "is not UTF-8 text",
                                  _SUPPLY) from None
    if graph is not None:
        path = shipped.graph_path(graph)
        _, texts[GRAPH_ATTACHMENT] = read_graph_file(path)   # a bad file: one line naming it
        origin = str(path)
    else:
        origin = f"{source}: attachment {GRAPH_ATTACHMENT}"
    missing = [n for n in (SCENARIO_ATTACHMENT, GRAPH_ATTACHMENT) if n not in texts]
    if missing:
        raise ConfigError(source, "", f"lacks the run files {', '.join(missing)} (a bag "
                          "recorded by another tool or rewritten by rosbags-convert carries "
                          "no attachments)", _SUPPLY)
    return texts[SCENARIO_ATTACHMENT], texts[GRAPH_ATTACHMENT], origin


def check_agent_topics(bag: Bag, scenario: Scenario, origin: str) -> list[int]:
    """The agents 1..m of the scenario's graph, after checking the bag's agent topics.

    Raises
    ------
    ConfigError
        A topic of an agent the graph does not have, or an agent without a state topic.
    """
    m, name = scenario.m, scenario.graph.name
    for topic in bag.topics:
        match = AGENT_TOPIC.match(topic)
        if match and not 1 <= int(match.group(1)) <= m:
            raise ConfigError(str(bag.source), topic, f"belongs to no agent of graph {name} "
                              f"(m = {m}, from {origin})",
                              f"topics of agents 1..{m}, or the run's graph (--graph FILE)")
    silent = [i for i in range(1, m + 1) if f"/agent_{i}/state" not in bag.topics]
    if silent:
        listed = ", ".join(f"/agent_{i}/state" for i in silent)
        raise ConfigError(str(bag.source), listed, f"is not in the bag, but graph {name} "
                          f"(from {origin}) has m = {m} agents",
                          "a bag with the state topic of every agent, or the run's graph")
    return list(range(1, m + 1))


def check_delta(source: str, stamps_ns: np.ndarray, delta_ns: int, origin: str) -> None:
    """The round length of the stamps (``/leader/r``) must be the scenario's Delta.

    Raises
    ------
    ConfigError
        Stamps off the grid k Delta, or consecutive rounds further apart or closer than Delta.
    """
    stamps = np.unique(np.asarray(stamps_ns, dtype=np.int64))
    if stamps.size < 2:
        return
    tol = max(1, delta_ns // 10**6)
    off_grid = np.abs(stamps - np.rint(stamps / delta_ns).astype(np.int64) * delta_ns)
    step = int(np.min(np.diff(stamps)))
    if off_grid.max() > tol or abs(step - delta_ns) > tol:
        raise ConfigError(source, "delta", f"is {delta_ns / 1e9:g} s in {origin}, but the "
                          f"recorded stamps of /leader/r are {step / 1e9:g} s apart",
                          "the scenario the run used (--scenario FILE)")


STATE_FIELDS = ("y", "e", "u", ("theta_r", "theta_0"))
"""Fields every agent state sample has (``/agent_<i>/state``; more follow: g, the other gains,
...); a tuple names alternatives (the first gain: ``theta_r``, ``theta_0`` in bags of netmrac
0.2 and older, netmrac.model.signals)."""


FINITE_FIELDS = re.compile(r"^(y|e|u|r|theta_\w+|xi_\w+)$")
"""Fields whose values a run records finite (``g`` is NaN where the error form has none yet,
an ``age_`` where nothing was heard yet)."""


def check_samples(source: str, topic: str, col, fields: tuple[str, ...] = ()) -> None:
    """Every sample of ``topic`` is one a netmrac run could have recorded, or one line naming
    the first that is not: its fields hold ``fields`` (at least one value), the values of the
    signals (:data:`FINITE_FIELDS`; a leader topic's first) are finite (a run stops where it
    diverges, so NaN or inf is damage, never a result), and its
    stamps never go back in storage order (each topic is written round by round; a stamp
    before its predecessor's is a damaged or edited bag, which would shift values between
    rounds). The stamps' nanoseconds are checked when the bag is decoded.
    """
    allowed = "a bag whose samples are what a netmrac run records"
    names = [f if isinstance(f, str) else " or ".join(f) for f in fields]
    missing = [name for f, name in zip(fields, names)
               if not set((f,) if isinstance(f, str) else f) & set(col.names)]
    if missing or not col.names:
        have = ", ".join(col.names) or "no fields"
        raise ConfigError(source, topic, f"its samples lack the field(s) "
                          f"{', '.join(missing) or 'any value'} (they have {quote(have)})",
                          f"{allowed}: {', '.join(names) or 'one value'}, ...")
    values = np.asarray(col.values, dtype=np.float64)
    signal = [j for j, n in enumerate(col.names) if FINITE_FIELDS.match(n)] or [0]
    bad = np.zeros(values.shape, bool)
    bad[:, signal] = ~np.isfinite(values[:, signal])
    if bad.any():
        row, j = (int(x[0]) for x in np.nonzero(bad))
        raise ConfigError(source, topic, f"message {row + 1} (stamp {_stamp(col.stamp_ns[row])})"
                          f" holds {values[row, j]} in field {quote(col.names[j])}",
                          f"{allowed}: finite values")
    stamps = np.asarray(col.stamp_ns, dtype=np.int64)
    back = np.flatnonzero(stamps[1:] < stamps[:-1])
    if back.size:
        row = int(back[0]) + 1
        raise ConfigError(source, topic, f"message {row + 1} has the stamp "
                          f"{_stamp(stamps[row])}, before message {row}'s "
                          f"{_stamp(stamps[row - 1])}: its stamps are out of order",
                          f"{allowed}: stamps in the order of the rounds")


def _stamp(ns) -> str:
    return f"t = {int(ns) / 1e9:.9g} s"


def check_sources(origin: str, scenario: Scenario, sources: dict[int, list[str]]) -> None:
    """A realtime agent's ``age_<source>`` fields name what it heard: r, the leader, its
    in-neighbours. They must be those of the graph.

    Raises
    ------
    ConfigError
        An agent whose recorded input sources differ from the graph's.
    """
    g = scenario.graph
    for i, recorded in sources.items():
        expected = ["r"] + (["leader"] if g.leader_weight(i) > 0 else []) + [
            str(j) for j in g.in_neighbours(i)]
        if sorted(recorded) != sorted(expected):
            raise ConfigError(origin, f"agent {i}", f"hears {', '.join(expected)} in graph "
                              f"{g.name}, but the run recorded its inputs from "
                              f"{', '.join(recorded)}", "the graph the run used (--graph FILE)")


def check_consensus_error(origin: str, graph_name: str, t: np.ndarray, agents: list[int],
                          y: np.ndarray, recorded_e: np.ndarray, e: np.ndarray, *,
                          source: str | None = None) -> None:
    """The e_i the agents recorded must be Eq. 3 of the recorded outputs with these weights.

    Call for sync runs without impairments only (elsewhere the agents use held or lost values).

    Raises
    ------
    ConfigError
        The largest difference exceeds :data:`E_REL_TOL` times the largest |y|: the graph is
        not the one the run used.
    """
    diff = np.abs(recorded_e - e)
    if not np.isfinite(diff).any():
        return
    worst = float(np.nanmax(diff))
    scale = max(1.0, float(np.nanmax(np.abs(y))))
    if worst > E_REL_TOL * scale:
        # a wrong graph shows wherever the outputs differ; one or two rounds that disagree
        # among many that agree are damaged samples of those rounds (a value, a stamp)
        per_round = np.abs(recorded_e - e) > E_REL_TOL * np.maximum(
            1.0, np.abs(y).max(axis=1, initial=0.0))[:, None]
        wrong = np.flatnonzero(per_round.any(axis=1))
        if len(wrong) <= DAMAGED_ROUNDS and len(t) - len(wrong) >= AGREEING_ROUNDS:
            k = int(wrong[0])
            who = [agents[c] for c in np.flatnonzero(per_round[k])]
            states = ", ".join(f"/agent_{i}/state" for i in who[:3]) + (
                ", ..." if len(who) > 3 else "")
            raise ConfigError(source or origin, "", f"round {k} (t = {t[k]:.6g} s) of {states} "
                              "holds a damaged sample: e there is not Eq. 3 of the recorded "
                              f"outputs, as it is in the other {len(t) - len(wrong)} rounds "
                              "(the graph is right)", "a bag whose samples are what the run "
                              "recorded")
        k, col = np.unravel_index(int(np.nanargmax(diff)), diff.shape)
        raise ConfigError(origin, "weights", f"of graph {graph_name} do not match the run: e_"
                          f"{agents[col]} by Eq. 3 of the recorded outputs differs from the "
                          f"recorded e_{agents[col]} by {worst:.3g} at t = {t[k]:.6g} s",
                          "the graph the run used (--graph FILE)")


def coverage(last_round: int, planned: int) -> dict[str, Any]:
    """``{"complete", "recorded", "planned"}``: the last round every topic holds vs the plan."""
    return {"complete": last_round >= planned, "recorded": int(last_round),
            "planned": int(planned)}


def _json(text: str) -> Any:
    """A run-info value decoded from JSON; the text itself if it is not sound JSON."""
    try:
        return parse_json(text, "run info") if isinstance(text, str) else text
    except ConfigError:
        return text
