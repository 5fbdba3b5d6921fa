"""An agent's ROS parameters: written by the launcher from scenario + graph, read by the node.

Every parameter a follower needs is explicit (no hidden scenario file), so a user can start
``agent_<i>`` by hand from a params file. Layout (ROS params file, per-node section)::

    agent_3:
      ros__parameters:
        agent_id: 3          m: 5               mode: sync
        in_neighbours: [2, 4]      in_weights: [0.25, 0.25]     leader_weight: 0.5
        out_neighbours: [2, 4]     out_weights: [0.25, 0.25]    # used by error: laplacian
        plant.num: [1.0, 5.0]      plant.den: [1.0, -5.0, 6.0]  plant.x0: [0.0, 0.0]
        disturbance.input: 5.0     disturbance.output: 0.5
        filter.poles: [-1.0]       filter.input: applied
        tuner.kind: gradient       tuner.gamma: 0.95  tuner.beta: 1.0  tuner.mu: 0.0
        adaptation.error: local    adaptation.bias: false
        initial.theta: [0.0, 0.0, 0.0, 0.0]
        timing.dt: 0.001           timing.delta: 0.001          timing.rounds: 10000
        sync.window: 64            sync.timeout: 10.0
        impairments: none          # or the scenario's impairments section as JSON text
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Mapping

from netmrac.base.errors import ConfigError
from netmrac.model.defaults import (DEFAULT_TIMEOUT, DEFAULT_WINDOW, ERROR_FORMS, FILTER_INPUTS,
                                    MAX_GAIN, MAX_SIGNAL, MAX_TIMEOUT,
                                    MAX_WINDOW, MODES)
from netmrac.model.impairments import Impairments
from netmrac.graph.graph import MAX_AGENTS
from netmrac.model.params import Param, ParamReader, shared_parameters
from netmrac.model.scenario import AgentSpec, parse_impairments
from netmrac.model.validate import (check_timeout, check_window,
                                    TimedConfig, Timing, check_bool, check_filter_order,
                                    check_filter_poles,
                                    check_gains, check_id_list, check_plant_state, check_rk4_step,
                                    check_signal, check_timing, check_transfer_function,
                                    check_tuner, check_weights)

from netmrac.agent.dynamics import ControllerParams


# ROS params files cannot hold an empty array: the optional lists of PARAMETERS are left out
# when empty.


@dataclass(frozen=True, kw_only=True)
class AgentConfig(TimedConfig):
    """Everything agent ``agent_id`` is configured with (validated by :func:`agent_config`).

    Attributes
    ----------
    agent_id, m : int
        This agent's id and the number of agents.
    mode : str
        ``sync`` or ``realtime``.
    in_weights : dict of int to float
        w_ij of every in-neighbour j (Eq. 3).
    leader_weight : float
        w_il (0 when the agent does not hear the leader).
    out_weights : dict of int to float
        w_ki of every agent k that hears this one (used with ``error: laplacian``).
    spec : AgentSpec
        The simulated plant, its initial state, the disturbances and the initial gains (the
        scenario's agent spec; theta_star is not known to a node: None).
    ctrl : ControllerParams
        Filters, tuner and error form.
    timing : Timing
        dt, Delta and T = rounds * Delta.
    window : int
        Rounds the leader may run ahead of the recorder (sync mode).
    timeout : float
        s a sync node waits for a neighbour before failing the run.
    impairments : Impairments or "none"
    y_readers, e_readers : int or None
        Subscriptions /agent_<i>/y (/e) must have before time starts, when agents of one
        process are stepped together (netmrac.agent.rounds); None: one per listener.
    """

    agent_id: int
    m: int
    mode: str
    in_weights: dict[int, float]
    leader_weight: float
    out_weights: dict[int, float]
    spec: AgentSpec
    ctrl: ControllerParams
    timing: Timing
    window: int
    timeout: float
    impairments: Impairments | str = "none"
    y_readers: int | None = None
    e_readers: int | None = None


def agent_parameters(scenario, agent_id: int, *, mode: str = "sync",
                     window: int = DEFAULT_WINDOW, timeout: float = DEFAULT_TIMEOUT,
                     readers: tuple[int, int] | None = None) -> dict:
    """The flat ``ros__parameters`` mapping of ``agent_<agent_id>`` for ``scenario``.

    ``readers``: (y, e) subscriptions the agent's topics get when agents are grouped into
    processes (:func:`netmrac.agent.rounds.topic_readers`); None: one per listener.
    """
    g, spec, t, tm = scenario.graph, scenario.agent(agent_id), scenario.tuner, scenario.timing
    ins = g.in_neighbours(agent_id)
    outs = g.out_weights(agent_id)
    return {
        "agent_id": agent_id, "m": g.m, "mode": mode,
        "in_neighbours": ins, "in_weights": [float(g.weights[agent_id][j]) for j in ins],
        "leader_weight": float(g.leader_weight(agent_id)),
        "out_neighbours": sorted(outs), "out_weights": [float(outs[k]) for k in sorted(outs)],
        "plant.num": list(spec.plant.num), "plant.den": list(spec.plant.den),
        "plant.x0": [float(v) for v in spec.x0],
        "disturbance.input": spec.input_disturbance, "disturbance.output": spec.output_disturbance,
        "filter.poles": [float(p) for p in scenario.filter_poles],
        "filter.input": scenario.filter_input,
        "tuner.kind": t.kind, "tuner.gamma": t.gamma, "tuner.beta": t.beta, "tuner.mu": t.mu,
        "adaptation.error": scenario.error_form, "adaptation.bias": scenario.bias,
        "initial.theta": [float(v) for v in spec.theta0],
        "timing.dt": tm.dt, "timing.delta": tm.delta, "timing.rounds": tm.rounds,
        "sync.window": window, "sync.timeout": timeout,
        "impairments": "none" if scenario.impairments == "none"
        else json.dumps(scenario.impairments.to_dict()),
    } | ({} if readers is None else {"sync.y_readers": readers[0],
                                      "sync.e_readers": readers[1]})


def agent_configs(scenario, ids) -> list[AgentConfig]:
    """The validated configurations of agents ``ids`` of ``scenario``, through the same ROS
    parameters their nodes get (what a core of those agents is built from)."""
    return [agent_config(agent_parameters(scenario, i)) for i in ids]


def without_empty_lists(params: dict) -> dict:
    """The parameters as a ROS params file can hold them (no empty arrays)."""
    return {k: v for k, v in params.items() if not (isinstance(v, list) and not v)}


PARAMETERS: dict[str, Param] = {
    "agent_id": Param("this agent's id i (the node is agent_<i>)", 1, MAX_AGENTS),
    "m": Param("number of agents in the graph", 1, MAX_AGENTS),
    "in_neighbours": Param("ids j of the agents this one hears (w_ij > 0, Eq. 3)",
                           optional=True),
    "in_weights": Param("w_ij of each in-neighbour, in in_neighbours order (Eq. 3)",
                        optional=True),
    "leader_weight": Param("w_il, the weight of the leader's output (0: not first layer)",
                           0.0, 1.0),
    "out_neighbours": Param("ids k of the agents that hear this one (Laplacian error form)",
                            optional=True),
    "out_weights": Param("w_ki of each out-neighbour, in out_neighbours order", optional=True),
    "plant.num": Param("numerator of the simulated plant W_i(s), highest power first "
                       "(Eq. 1, Assumption 1)"),
    "plant.den": Param("monic denominator of W_i(s), highest power first"),
    "plant.x0": Param("initial plant state (controllable canonical form), n values"),
    "disturbance.input": Param("constant input disturbance v_u (Eq. 1)", -MAX_SIGNAL,
                               MAX_SIGNAL),
    "disturbance.output": Param("constant output disturbance v_y (Eq. 1)", -MAX_SIGNAL,
                                MAX_SIGNAL),
    "filter.poles": Param("n - 1 stable poles of the filters' Lambda (Eqs. 13-15)",
                          optional=True),
    "filter.input": Param("applied (u + v_u, Eq. 14 as printed) | commanded (u)"),
    "tuner.kind": Param("gradient (Eq. 22) | ht1 | ht2 (Eqs. 33-35)"),
    "tuner.gamma": Param("adaptation gain gamma (Gamma = gamma I), > 0", 0.0, MAX_GAIN,
                         low_open=True),
    "tuner.beta": Param("high-order tuner gain beta, > 0 for ht1/ht2 (unused by gradient)",
                        0.0, MAX_GAIN),
    "tuner.mu": Param("normalisation weight mu in N = 1 + mu eta'eta", 0.0, MAX_GAIN),
    "adaptation.error": Param("local (g_i = e_i) | laplacian (g_i = (L_m' e)_i)"),
    "adaptation.bias": Param("true: a constant 1 in the regressor (one more gain)"),
    "initial.theta": Param("theta_i(0): 2n values (2n + 1 with adaptation.bias)"),
    **shared_parameters(),    # mode, timing.dt, timing.delta, timing.rounds
    "sync.window": Param("rounds the leader may run ahead of the recorder; sets the topics' "
                         "queue depth", 1, MAX_WINDOW),
    "sync.timeout": Param("s a sync agent waits for an input before failing the run, > 0",
                          0.0, MAX_TIMEOUT, low_open=True),
    "impairments": Param("none, or the scenario's impairments section as JSON text"),
    "sync.y_readers": Param("subscriptions /agent_<i>/y must have before time starts, when "
                            "agents share processes (default: one per listener)", 0,
                            MAX_AGENTS - 1, optional=True),
    "sync.e_readers": Param("subscriptions /agent_<i>/e must have before time starts, when "
                            "agents share processes (default: one per in-neighbour)", 0,
                            MAX_AGENTS - 1, optional=True),
}
"""Every parameter of ``agent_<i>``, declared once: the keys a params file may hold, what
``ros2 param describe agent_<i> NAME`` shows, the bounds :func:`agent_config` enforces."""


def agent_config(params: Mapping[str, Any], source: str = "ros-params", *,
                 node_id: int | None = None) -> AgentConfig:
    """Validate an agent's parameters (as read from ROS) into an :class:`AgentConfig`.

    ``node_id``: the id of the node reading them (``agent_id`` must equal it).

    The checks are the scenario loader's (:mod:`netmrac.model.validate`), so a params file
    written by hand is held to the rules of a scenario file.
    """
    rd = ParamReader(params, source, PARAMETERS, doc="netmrac.agent/params.py")
    get, num, integer, choice, items = rd.get, rd.num, rd.integer, rd.choice, rd.list

    agent_id, m = integer("agent_id"), integer("m")
    if node_id is not None and agent_id != node_id:
        raise ConfigError(source, "agent_id", f"is {agent_id}", f"{node_id} (the node's own id)")
    if agent_id > m:
        raise ConfigError(source, "agent_id", f"is {agent_id} but m = {m}", f"1..{m}")
    ins = check_id_list(items("in_neighbours"), source, "in_neighbours", m, exclude=agent_id)
    outs = check_id_list(items("out_neighbours"), source, "out_neighbours", m, exclude=agent_id)
    leader_w = num("leader_weight")
    in_weights = check_weights(ins, items("in_weights"), source, "in_weights",
                               ids_field="in_neighbours", leader_weight=leader_w)
    out_weights = check_weights(outs, items("out_weights"), source, "out_weights",
                                ids_field="out_neighbours")
    plant = check_transfer_function(items("plant.num"), items("plant.den"), source, "plant")
    x0 = check_plant_state(items("plant.x0"), plant.order, source, "plant.x0")
    tuner = check_tuner(get("tuner.kind"), get("tuner.gamma"), get("tuner.beta"),
                        get("tuner.mu"), source)
    bias = check_bool(get("adaptation.bias"), source, "adaptation.bias")
    poles = check_filter_poles(items("filter.poles"), source, "filter.poles")
    check_filter_order(poles, plant.order, source, "filter.poles")
    ctrl = ControllerParams(filter_poles=poles, filter_input=choice("filter.input", FILTER_INPUTS),
                            tuner=tuner.kind, gamma=tuner.gamma, beta=tuner.beta, mu=tuner.mu,
                            error_form=choice("adaptation.error", ERROR_FORMS),
                            norm_scope="agent", bias=bias)
    theta0 = check_gains(items("initial.theta"), plant.order, bias, source, "initial.theta")
    spec = AgentSpec(
        id=agent_id, plant=plant, x0=tuple(x0), theta0=tuple(theta0), theta_star=None,
        input_disturbance=check_signal(get("disturbance.input"), source, "disturbance.input"),
        output_disturbance=check_signal(get("disturbance.output"), source, "disturbance.output"))
    timing = check_timing(get("timing.dt"), get("timing.delta"), source=source,
                          rounds=get("timing.rounds"))
    check_rk4_step(plant.poles(), timing.dt, source, "plant.den")
    check_rk4_step(poles, timing.dt, source, "filter.poles")
    return AgentConfig(agent_id=agent_id, m=m, mode=choice("mode", MODES),
                       in_weights=in_weights, leader_weight=leader_w, out_weights=out_weights,
                       spec=spec, ctrl=ctrl, timing=timing,
                       window=check_window(integer("sync.window"), source, "sync.window"),
                       timeout=check_timeout(get("sync.timeout"), source, "sync.timeout"),
                       impairments=_impairments(params.get("impairments", "none"), source,
                                                ctrl.error_form, timing),
                       y_readers=_readers(integer, params, "sync.y_readers", m, source),
                       e_readers=_readers(integer, params, "sync.e_readers", m, source))


def _readers(integer, params, key: str, m: int, source: str) -> int | None:
    """An optional count of subscriptions, 0..m - 1 (absent: None, one per listener)."""
    if key not in params:
        return None
    value = integer(key, 0)
    if value >= m:
        raise ConfigError(source, key, f"is {value}", f"0..{m - 1} (at most one per other "
                          "agent), or leave it out")
    return value


def _impairments(raw: Any, source: str, error_form: str, timing: Timing):
    """The ``impairments`` parameter: ``none`` or the scenario section as JSON text."""
    if raw == "none":
        return "none"
    try:
        section = json.loads(raw) if isinstance(raw, str) else None
    except ValueError:
        section = None
    if not isinstance(section, dict):
        raise ConfigError(source, "impairments", f"is {raw!r}",
                          "none, or the scenario's impairments section as JSON text")
    return parse_impairments(section, source, None, error_form, timing)
