"""The leader's ROS parameters, written by the launcher and read by ``leader`` (same layout idea
as :mod:`netmrac.agent.params`)::

    leader:
      ros__parameters:
        mode: sync            m: 5          ready_nodes: [agent_1, ..., recorder]
        leader.num: [3.0, 3.0]              leader.den: [1.0, 5.0, 6.0]
        reference.kind: step  reference.amplitude: 10.0  reference.offset: 0.0
        reference.start: 0.0  reference.period: 1.0
        reference.amplitudes: []  reference.frequencies_hz: []  reference.phases: []
        timing.dt: 0.001      timing.delta: 0.001        timing.rounds: 10000
        r_subscribers: 6      y_subscribers: 6
        sync.window: 64       sync.timeout: 10.0
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from netmrac.model.defaults import (DEFAULT_TIMEOUT, DEFAULT_WINDOW,
                                    MAX_SIGNAL, MAX_TIMEOUT, MAX_WINDOW, MODES)
from netmrac.graph.graph import MAX_AGENTS
from netmrac.model.params import Param, ParamReader, shared_parameters
from netmrac.model.reference import Reference
from netmrac.model.transfer import TransferFunction
from netmrac.model.validate import (NODE_NAME, check_timeout, check_window,
                                    TimedConfig, Timing, check_name_list, check_reference,
                                    check_reference_sampling, check_rk4_step, check_timing,
                                    check_transfer_function)
from netmrac.base.errors import ConfigError
from netmrac.base.yamlfile import check_numbers


@dataclass(frozen=True, kw_only=True)
class LeaderConfig(TimedConfig):
    """Everything the leader is configured with (validated by :func:`leader_config`).

    Attributes
    ----------
    mode : str
        ``sync`` or ``realtime``.
    tf : TransferFunction
        W_ell(s), stable, relative degree 1 (Eq. 2).
    reference : Reference
        r(t).
    timing : Timing
        dt, Delta and T = rounds * Delta.
    ready_nodes : tuple of str
        Nodes that must report ready before time starts.
    r_subscribers, y_subscribers : int
        Subscribers /leader/r and /leader/y wait for.
    window : int
        Rounds the leader may run ahead of the recorder (sync mode).
    timeout : float
        s without progress before the leader fails the run (twice this).
    """

    mode: str
    tf: TransferFunction
    reference: Reference
    timing: Timing
    ready_nodes: tuple[str, ...]
    r_subscribers: int
    y_subscribers: int
    window: int
    timeout: float


def leader_parameters(scenario, ready_nodes: list[str], *, mode: str = "sync",
                      window: int = DEFAULT_WINDOW, timeout: float = DEFAULT_TIMEOUT,
                      recorder: bool = True, agent_readers: int | None = None) -> dict:
    """The leader's ros__parameters; ``agent_readers``: the agent subscriptions to its blocks
    (default m: one per agent; a stepped group of agents subscribes once)."""
    ref, tm, g = scenario.reference, scenario.timing, scenario.graph
    first_layer = sum(1 for i in g.agent_ids if g.leader_weight(i) > 0)
    return {
        "mode": mode, "ready_nodes": list(ready_nodes),
        "leader.num": list(scenario.leader.num), "leader.den": list(scenario.leader.den),
        "reference.kind": ref.kind, "reference.amplitude": ref.amplitude,
        "reference.offset": ref.offset, "reference.start": ref.start,
        "reference.period": ref.period,
        "reference.amplitudes": [c.amplitude for c in ref.components] or [0.0],
        "reference.frequencies_hz": [c.frequency_hz for c in ref.components] or [0.0],
        "reference.phases": [c.phase for c in ref.components] or [0.0],
        "timing.dt": tm.dt, "timing.delta": tm.delta, "timing.rounds": tm.rounds,
        "r_subscribers": (g.m if agent_readers is None else agent_readers) + int(recorder), "y_subscribers": first_layer + int(recorder),
        "sync.window": window, "sync.timeout": timeout,
    }


PARAMETERS: dict[str, Param] = {
    "ready_nodes": Param("nodes that must announce themselves on /netmrac/ready before "
                         "time starts"),
    "leader.num": Param("numerator of the leader model W_l(s), highest power first (Eq. 2)"),
    "leader.den": Param("monic, stable denominator of W_l(s), highest power first"),
    "reference.kind": Param("step | square | sine | sines"),
    "reference.amplitude": Param("amplitude of r(t) (step, square, sine)", -MAX_SIGNAL,
                                 MAX_SIGNAL),
    "reference.offset": Param("constant added to r(t)", -MAX_SIGNAL, MAX_SIGNAL),
    "reference.start": Param("s at which a step starts, >= 0", 0.0),
    "reference.period": Param("period of a square wave in s, > 0", 0.0, low_open=True),
    "reference.amplitudes": Param("amplitudes of the sines components"),
    "reference.frequencies_hz": Param("frequencies in Hz of the sine(s) components"),
    "reference.phases": Param("phases in rad of the sine(s) components"),
    **shared_parameters(),    # mode, timing.dt, timing.delta, timing.rounds
    "r_subscribers": Param("subscribers the leader's r must have before time starts", 0,
                           MAX_AGENTS + 1),
    "y_subscribers": Param("subscribers the leader's y_l must have before time starts", 0,
                           MAX_AGENTS + 1),
    "sync.window": Param("rounds the leader may run ahead of the recorder's progress", 1,
                         MAX_WINDOW),
    "sync.timeout": Param("s; the leader fails the run after twice this without progress, "
                          "> 0", 0.0, MAX_TIMEOUT, low_open=True),
}
"""Every parameter of ``leader``, declared once: the keys a params file may hold, what
``ros2 param describe leader NAME`` shows, the bounds :func:`leader_config` enforces."""


def leader_config(params: Mapping[str, Any], source: str = "ros-params of leader") -> LeaderConfig:
    """Validate the leader's parameters (as read from ROS) into a :class:`LeaderConfig`.

    The checks are the scenario loader's (:mod:`netmrac.model.validate`): Delta a multiple of
    dt with dt <= Delta, whole rounds, W_ell stable (Assumption 1), the reference as in a
    scenario file (for ``sine``/``sines`` one frequency and one phase per amplitude).
    """
    rd = ParamReader(params, source, PARAMETERS, doc="netmrac.leader/params.py")
    get, integer = rd.get, rd.integer
    mode = rd.choice("mode", MODES)
    tf = check_transfer_function(rd.list("leader.num"), rd.list("leader.den"), source, "leader",
                                 leader=True)
    lists = {key: check_numbers(rd.list(f"reference.{key}"), source, f"reference.{key}",
                                min_len=0) for key in ("amplitudes", "frequencies_hz", "phases")}
    for key in ("frequencies_hz", "phases"):
        if len(lists[key]) != len(lists["amplitudes"]):
            raise ConfigError(source, f"reference.{key}", f"has {len(lists[key])} entries but "
                              f"reference.amplitudes has {len(lists['amplitudes'])}",
                              "one frequency and one phase per amplitude")
    kind = get("reference.kind")
    plural = {"amplitude": "amplitudes", "frequency_hz": "frequencies_hz", "phase": "phases"}
    ref = check_reference(
        kind, source, amplitude=get("reference.amplitude"), offset=get("reference.offset"),
        start=get("reference.start"), period=rd.num("reference.period"),
        components=list(zip(lists["amplitudes"], lists["frequencies_hz"], lists["phases"]))
        if kind in ("sine", "sines") else None,
        component_field=lambda k, key: f"reference.{plural[key]}[{k}]")
    timing = check_timing(get("timing.dt"), get("timing.delta"), source=source,
                          rounds=get("timing.rounds"))
    check_rk4_step(tf.poles(), timing.dt, source, "leader.den")
    check_reference_sampling(ref, timing.dt, source,
                             component_field=lambda k, key: f"reference.{plural[key]}[{k}]")
    return LeaderConfig(mode=mode, tf=tf, reference=ref, timing=timing,
                        ready_nodes=check_name_list(rd.list("ready_nodes"), source, "ready_nodes",
                                                    allowed="node names", pattern=NODE_NAME),
                        r_subscribers=integer("r_subscribers"),
                        y_subscribers=integer("y_subscribers"),
                        window=check_window(integer("sync.window"), source, "sync.window"),
                        timeout=check_timeout(get("sync.timeout"), source, "sync.timeout"))
