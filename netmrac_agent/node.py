"""``agent_<i>``: one follower as a ROS 2 node (a thin shell around :class:`AgentCore`).

Start by hand: ``python -m netmrac.agent.node --agents 3 --ros-args --params-file FILE``
(``--agents 1-10`` runs ten agent nodes in one process, whose rounds one
netmrac.agent.group_driver.GroupDriver takes as one set).

Sync mode: round k is taken when r(t_k), y_l(t_k) (first layer; both arrive ahead of time in
the leader's blocks) and every in-neighbour's y_j(t_k) have arrived (plus the out-neighbours'
e_k(t_k) with the Laplacian error form); the node then publishes its y_i(t_{k+1}) -- per round
only the coupling crosses the network. Nothing is skipped or reordered; a node that does not
hear a neighbour for ``sync.timeout`` s fails naming it and the round.
Realtime mode: a wall-clock timer at 1/Delta, aligned to the round boundaries, takes the
latest value of each input (hold; r and y_l of round k come ahead in the leader's blocks) and
records how old it was (``age_<j>``) and how many deadlines were missed. Once the ticks run,
the inputs do not wake the node: the spin loop takes them when the node's timer fires, just
before the tick (netmrac.wire.waitloop.PASSIVE), and the coupling topics are best effort
(netmrac.wire.qos.coupling_qos).
Both modes send the round-k state samples to the recorder in batches (/agent_<i>/batch,
netmrac.wire.batch) and publish /agent_<i>/state per round only while a live tool subscribes.
"""
from __future__ import annotations

import sys
import time
from typing import Sequence

from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, String

from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import ConfigError, quote, run_cli
from netmrac.model.defaults import MAX_TIMEOUT, MAX_WINDOW
from netmrac.wire import (LEADER_BLOCK, READY, START, agent_batch, agent_e,
                          agent_node, agent_state, agent_y)
from netmrac.wire.batch import BatchCodec, batch_end, batch_rounds
from netmrac.wire.codec import HEADER_BYTES, SampleCodec, stamp_ns
from netmrac.wire.node_tools import (SIM_TIME_REFUSED, InputGuard, NodeFailure, ParamDoc,
                                     check_ros_args, describe_parameters, matched,
                                     missing_matches, parameters_of, run_nodes, say,
                                     steady_timer, take_realtime_priority, wait_acked)
from netmrac.wire.qos import coupling_qos, data_qos, latched_qos
from netmrac.wire.timeline import delta_ns, round_of_stamp, stamp_of_round
from netmrac.wire.waitloop import PASSIVE

from netmrac.agent.core import AgentCore, sample_names
from netmrac.agent.group_driver import GroupDriver, diverged, grouped_stepping
from netmrac.agent.impairments import agent_links
from netmrac.agent.params import agent_config
from netmrac.graph.graph import LEADER, MAX_AGENTS
from netmrac.model.impairments import LEADER_OUTPUT, REFERENCE, Input

START_TIMEOUT = 60.0   # s to get every publisher/subscription matched
LEADER_BLOCK_KEY = Input("block", LEADER)    # the guard of /netmrac/leader_block (sync)
TICK_OFFSET_S = 1e-4  # s after a round boundary that a realtime tick is due
IDLE_FLUSH_S = 0.05   # s without a round taken before a partial batch goes to the recorder

PARAMETERS = {
    "agent_id": ParamDoc("this follower's id i (the node is agent_<i>)", 1),
    "m": ParamDoc("number of followers in the graph", 1),
    "mode": ParamDoc("sync (lockstep rounds) | realtime (wall-clock timer at 1/delta)"),
    "in_neighbours": ParamDoc("ids j of the agents this one hears (w_ij > 0, Eq. 3)"),
    "in_weights": ParamDoc("w_ij of each in-neighbour, in in_neighbours order (Eq. 3)"),
    "leader_weight": ParamDoc("w_il, the weight of the leader's output (0: not first layer)",
                              0.0, 1.0),
    "out_neighbours": ParamDoc("ids k of the agents that hear this one (Laplacian error form)"),
    "out_weights": ParamDoc("w_ki of each out-neighbour, in out_neighbours order"),
    "plant.num": ParamDoc("numerator of the simulated plant W_i(s), highest power first "
                          "(Eq. 1, Assumption 1)"),
    "plant.den": ParamDoc("monic denominator of W_i(s), highest power first"),
    "plant.x0": ParamDoc("initial plant state (controllable canonical form), n values"),
    "disturbance.input": ParamDoc("constant input disturbance v_u (Eq. 1)"),
    "disturbance.output": ParamDoc("constant output disturbance v_y (Eq. 1)"),
    "filter.poles": ParamDoc("n - 1 stable poles of the filters' Lambda (Eqs. 13-15)"),
    "filter.input": ParamDoc("applied (u + v_u, Eq. 14 as printed) | commanded (u)"),
    "tuner.kind": ParamDoc("gradient (Eq. 22) | ht1 | ht2 (Eqs. 33-35)"),
    "tuner.gamma": ParamDoc("adaptation gain gamma (Gamma = gamma I), > 0", 0.0),
    "tuner.beta": ParamDoc("high-order tuner gain beta, > 0 for ht1/ht2 (unused by gradient)",
                           0.0),
    "tuner.mu": ParamDoc("normalisation weight mu in N = 1 + mu eta'eta", 0.0),
    "adaptation.error": ParamDoc("local (g_i = e_i) | laplacian (g_i = (L_m' e)_i)"),
    "adaptation.bias": ParamDoc("true: a constant 1 in the regressor (one more gain)"),
    "initial.theta": ParamDoc("theta_i(0): 2n values (2n + 1 with adaptation.bias)"),
    "timing.dt": ParamDoc("RK4 step in s, > 0", 0.0),
    "timing.delta": ParamDoc("communication period Delta in s, a multiple of timing.dt", 0.0),
    "timing.rounds": ParamDoc("rounds K of the run (T = K delta)", 1),
    "sync.window": ParamDoc("rounds the leader may run ahead of the recorder; sets the topics' "
                            "queue depth", 1, MAX_WINDOW),
    "sync.timeout": ParamDoc("s a sync agent waits for an input before failing the run, > 0",
                             0.0, MAX_TIMEOUT),
    "impairments": ParamDoc("none, or the scenario's impairments section as JSON text"),
    "sync.y_readers": ParamDoc("subscriptions /agent_<i>/y must have before time starts, when "
                               "agents share processes (default: one per listener)", 0),
    "sync.e_readers": ParamDoc("subscriptions /agent_<i>/e must have before time starts, when "
                               "agents share processes (default: one per in-neighbour)", 0),
}
"""The descriptors ``ros2 param describe agent_<i> NAME`` shows (ranges: the validators')."""


class AgentNode(Node):
    """One follower: subscribes to r, y_l (first layer) and its in-neighbours' y only."""

    def __init__(self, agent_id: int, hosted: Sequence[int] = ()):
        super().__init__(agent_node(agent_id), automatically_declare_parameters_from_overrides=True)
        params = parameters_of(self, sim_time_refused=SIM_TIME_REFUSED["agent"])
        cfg = agent_config(params, f"ros-params of {self.get_name()}", node_id=agent_id)
        describe_parameters(self, PARAMETERS)
        self.cfg, self.core = cfg, AgentCore(cfg)
        # co-hosted agents (netmrac.agent.group_driver): a process of several agents steps
        # them as one set, so what they send each other never crosses the network
        grouped = grouped_stepping(cfg.mode, cfg.impairments, len(hosted))
        self.co_hosted = frozenset(hosted) if grouped else frozenset()
        self.driver = None                 # the GroupDriver that takes this agent's rounds
        # the inputs, once (a round looks them up): r, y_l (first layer) and every
        # in-neighbour's y in the state sample's order; e_k of every agent k that listens to
        # this one (Laplacian error form); the y values a round takes through its links
        leader_y = [LEADER_OUTPUT] if self.core.hears_leader else []
        self.neighbour_y = [(j, Input("y", j)) for j in self.core.in_neighbours]
        self.outputs_heard = [REFERENCE] + leader_y + [key for _, key in self.neighbour_y]
        self.errors_heard = [Input("e", k) for k in self.core.out_neighbours]
        self.y_heard = [key for _, key in self.neighbour_y] + leader_y
        self.delta_ns = delta_ns(cfg.delta)
        self.rounds = cfg.rounds
        self.realtime = cfg.mode == "realtime"
        self.finished = False
        qos = data_qos(cfg.window)
        self.coupling_qos = coupling_qos(cfg.window, cfg.mode)   # y and e: best effort in realtime
        name = self.get_name()
        p = self.core.set.p
        fields = sample_names(p, self.core.set.has_xi)
        if self.realtime:
            fields += [f"age_{j}" for j in self._sources()] + ["missed"]
            if cfg.impairments != "none":       # per-link losses of the impairment layer
                fields += [f"drops_{j}" for j in self._sources()[1:]]
        self.codec_y = SampleCodec(name, ["y"])
        self.codec_e = SampleCodec(name, ["e"])
        self.codec_state = SampleCodec(name, fields)
        self.codec_batch = BatchCodec(name, fields)
        self.batch_size = batch_rounds(cfg.window)
        self.batch: list[list[float]] = []     # state samples not yet sent to the recorder
        # publishers and how many subscribers each must have before time starts: the
        # coupling goes to the agents that listen, the batches to the recorder
        listeners = [k for k, w in cfg.out_weights.items() if w > 0 and k not in self.co_hosted]
        y_readers = len(listeners) if cfg.y_readers is None else cfg.y_readers
        self.pub_y = self.create_publisher(JointState, agent_y(agent_id), self.coupling_qos)
        self.pub_state = self.create_publisher(JointState, agent_state(agent_id), qos)
        self.pub_batch = self.create_publisher(JointState, agent_batch(agent_id), qos)
        self.live_state = False            # a live tool subscribes to /agent_<i>/state
        self.expected = [(self.pub_y, y_readers), (self.pub_batch, 1)]
        self.pub_e = None
        if self.core.laplacian:
            self.pub_e = self.create_publisher(JointState, agent_e(agent_id), self.coupling_qos)
            e_readers = len(set(cfg.in_weights) - self.co_hosted) if cfg.e_readers is None \
                else cfg.e_readers
            self.expected.append((self.pub_e, e_readers))
        self.pub_ready = self.create_publisher(String, READY, latched_qos())
        if self.realtime:
            self.create_subscription(Float64, START, self._on_start, latched_qos(1))
        # subscriptions: exactly what the control law needs
        self.input_guards: dict[Input, InputGuard] = {}   # who may publish each input, how
        heard = self.outputs_heard + self.errors_heard
        heard = [key for key in heard if key.sender != LEADER]    # in the leader's blocks
        if self.co_hosted:                  # the driver subscribes once per remote input
            heard = []
        self.subs = [self._subscribe(key) for key in heard]
        self.block_guards: dict[int, InputGuard] = {}
        if self.is_lead:                    # one per process
            self.input_guards[LEADER_BLOCK_KEY] = self._block_guard(self.batch_size)
            self.subs.append(self.create_subscription(JointState, LEADER_BLOCK,
                                                      self._on_leader_block, qos, raw=True))
        self.inbox: dict[int, dict[Input, float]] = {}
        # what a round needs before it can be taken: r, y_l (first layer), the neighbours' y
        self.needed_keys = frozenset(self.outputs_heard)
        # the impairment layer (netmrac.agent.impairments): what the agent hears of its inputs,
        # the same seeded links the in-process simulation applies
        self.links = None if cfg.impairments == "none" else agent_links(
            cfg.impairments, agent_id, in_neighbours=self.core.in_neighbours,
            hears_leader=self.core.hears_leader, out_neighbours=self.core.out_neighbours,
            delta=cfg.delta)
        self.heard: dict[int, dict] = {}
        self.link_rounds: dict = {}       # realtime: round of each value pushed into a link
        self.link_drops: dict = {}        # realtime: messages each link lost so far
        self.latest: dict = {}
        self.ahead: dict[int, tuple[float, float]] = {}   # realtime: r, y_l of coming rounds
        self.e_sent = -1
        self.y0_sent = False
        self.started = False
        self.created = time.monotonic()
        self.last_progress = time.monotonic()
        self.missed = 0
        self.t0_wall = None
        self.match_timer = steady_timer(self, 0.02, self._check_matched)
        self.tick_timer = None
        if self.is_lead:      # in a group, one node's timers serve all (one wake-up, not K)
            self.watchdog = steady_timer(self, 0.5, self._watch)
            self.idle_timer = steady_timer(self, IDLE_FLUSH_S, self._flush_if_idle)

    def _topic(self, key: Input) -> str:
        if key.sender == LEADER:
            return LEADER_BLOCK
        return agent_y(key.sender) if key.channel == "y" else agent_e(key.sender)

    def _sources(self):
        return [key.source_name for key in self.outputs_heard]

    def _subscribe(self, key):
        """Subscribe to an agent's y or e (``key``), with the guard of its sender."""
        topic, sender = self._topic(key), agent_node(key.sender)
        template = SampleCodec(sender, [key.channel]).encode(0, [0.0])
        self.input_guards[key] = InputGuard(self.get_name(), topic, sender, template, 1)
        return self.create_subscription(JointState, topic,
                                        lambda data, key=key: self._on_input(key, data),
                                        self.coupling_qos, raw=True)

    # -- start-up -------------------------------------------------------------------------
    def _check_matched(self):
        if self.started:
            return
        if not matched(self.expected, self.subs):    # the watchdog checks the publishers
            if time.monotonic() - self.created > START_TIMEOUT:
                raise NodeFailure(f"{self.get_name()}: not matched within {START_TIMEOUT:.0f} s: "
                                  + ", ".join(missing_matches(self.expected, self.subs)))
            return
        self._check_publishers()
        self.started = True
        self.match_timer.cancel()
        self.pub_ready.publish(String(data=self.get_name()))
        say(self, f"READY {self.get_name()}")
        self.last_progress = time.monotonic()

    # -- inputs ---------------------------------------------------------------------------
    def _check_publishers(self):
        """Only the expected node publishes each input (docs/security.md)."""
        for guard in self.input_guards.values():
            guard.check_publishers(self)

    def _block_guard(self, n: int) -> InputGuard:
        """The checks of a leader block of ``n`` rounds (the last block may be shorter)."""
        if n not in self.block_guards:
            template = BatchCodec("leader", ["r", "y"]).encode(0, [[0.0, 0.0]] * n)
            self.block_guards[n] = InputGuard(self.get_name(), LEADER_BLOCK, "leader",
                                              template, 2 * n)
        return self.block_guards[n]

    def _on_leader_block(self, data):
        """Sync: r and y_l of a block of rounds (netmrac.wire.batch), sent ahead of time."""
        if len(data) < HEADER_BYTES:         # no stamp to choose the block's guard by
            self._block_guard(self.batch_size).reject(f"{len(data)} bytes, no header")
        k0 = round_of_stamp(stamp_ns(data), self.delta_ns)
        if not 0 <= k0 <= self.rounds:
            self._block_guard(self.batch_size).reject(
                f"a block from round {k0}, outside the run's rounds 0..{self.rounds}")
        values = self._block_guard(batch_end(k0, self.batch_size, self.rounds) + 1 - k0) \
            .check(data)                     # [r, y_l] of each round, one after the other
        rows = zip(values[0::2], values[1::2])
        if self.driver is not None:
            self.driver.put_block(k0, rows)
            return
        if self.realtime:      # held until the tick of their round
            self.ahead.update(enumerate(rows, start=k0))
            return
        self._send_y0()
        for k, (r, y_l) in enumerate(rows, start=k0):
            if k < self.core.round:
                continue
            box = self.inbox.setdefault(k, {})
            box[REFERENCE] = r
            if self.core.hears_leader:
                box[LEADER_OUTPUT] = y_l
        self._advance_sync()

    def _send_y0(self):
        if not self.y0_sent:
            # y(t_0) goes out once time has started (the leader's first round arrives only
            # after every node is ready): a writer can see a subscriber before that reader
            # has matched the writer, and a sample sent in between is lost to it
            self.y0_sent = True
            self.pub_y.publish(self.codec_y.encode(0, [self.core.output()]))

    def _record(self, k: int, stamp: int, values: list[float]) -> None:
        """Queue round k's state sample for the recorder; send the batch once it is whole."""
        if not self.batch:
            self.live_state = self.pub_state.get_subscription_count() > 0
        if self.live_state:
            self.pub_state.publish(self.codec_state.encode(stamp, values))
        self.batch.append(values)
        if k == batch_end(k, self.batch_size, self.rounds):
            self._send_batch(k)

    def _flush_if_idle(self):
        """Stalled (a neighbour is silent or has failed, the run is stopping): the recorder
        gets every round taken so far, so the bag shows who stopped where."""
        now = time.monotonic()
        for node in self.driver.members if self.driver is not None else [self]:
            if node.batch and not node.finished and now - node.last_progress > IDLE_FLUSH_S:
                node._send_batch(node.next_round - 1)

    def _send_batch(self, k: int) -> None:
        """Send the queued samples, the last of which is round ``k``."""
        if self.batch:
            first = k + 1 - len(self.batch)
            self.pub_batch.publish(self.codec_batch.encode(
                stamp_of_round(first, self.delta_ns), self.batch))
            self.batch = []

    def _on_input(self, key, data):
        # the sender's layout, a valid stamp and a finite value
        value = self.input_guards[key].check(data)[0]
        k = round_of_stamp(stamp_ns(data), self.delta_ns)
        if self.driver is not None:
            self.driver.put(k, key, value)
            return
        if self.realtime:
            self.latest[key] = (k, value)
            return
        if k < self.core.round:
            return            # a duplicate of a round already taken (cannot happen with DDS)
        self._send_y0()
        self.inbox.setdefault(k, {})[key] = value
        self._advance_sync()

    def _needed(self, box) -> bool:
        return self.needed_keys <= box.keys()

    def _advance_sync(self):
        while not self.finished:
            k = self.core.round
            box = self.inbox.get(k)
            if box is None or not self._needed(box):
                return
            heard = self.heard.setdefault(k, {})
            if "y" not in heard:          # each link is taken once per round, in order
                heard["y"] = self._hear(k, box, self.y_heard)
            y_nb = {j: heard["y"][key] for j, key in self.neighbour_y}
            y_l = heard["y"].get(LEADER_OUTPUT, 0.0)
            if self.pub_e is not None:
                if self.e_sent < k:
                    e = self.core.error(y_nb, y_l)
                    self.pub_e.publish(self.codec_e.encode(stamp_of_round(k, self.delta_ns),
                                                           [e]))
                    self.e_sent = k
                if not all(key in box for key in self.errors_heard):
                    return
            e_heard = self._hear(k, box, self.errors_heard)
            e_out = {key.sender: value for key, value in e_heard.items()}
            del self.heard[k]
            last = k >= self.rounds
            sample = self.core.step(box[REFERENCE], y_nb, y_l, e_out, advance=not last)
            del self.inbox[k]
            self._record(k, stamp_of_round(k, self.delta_ns), sample.values())
            self.last_progress = time.monotonic()
            if last:
                self._check_publishers()      # an intruder gone before the watchdog looked
                self.finished = True
                return
            self._check_finite(k + 1)
            self.pub_y.publish(self.codec_y.encode(stamp_of_round(k + 1, self.delta_ns),
                                                   [self.core.output()]))

    def _hear(self, k: int, box: dict, keys: list[Input]) -> dict[Input, float]:
        """Round k's values of ``keys`` as the agent hears them (through its links, if any)."""
        if self.links is None:
            return {key: box[key] for key in keys}
        return {key: self.links[key].take(k, box[key]) for key in keys}

    def _check_finite(self, k):
        if not self.core.finite():
            raise diverged(self.get_name(), k, self.cfg.delta)

    @property
    def is_lead(self) -> bool:
        """Alone, or the lowest id of a stepped group (netmrac.agent.group_driver)."""
        return not self.co_hosted or self.cfg.agent_id == min(self.co_hosted)

    @property
    def next_round(self) -> int:
        """The round this agent takes next (its group's, when a GroupDriver steps it)."""
        return self.core.round if self.driver is None else self.driver.core.round

    # -- realtime -------------------------------------------------------------------------
    def _on_start(self, msg):
        """Realtime: every node counts rounds from the leader's wall-clock start, so a node
        that was late (or starved) catches up instead of running behind its neighbours."""
        if self.driver is not None:         # one timer for the group
            if self is self.driver.lead:
                self.driver.start(time.monotonic() - (time.time() - msg.data), TICK_OFFSET_S)
            return
        if self.tick_timer is None:
            self.t0_wall = time.monotonic() - (time.time() - msg.data)
            # the ticks fire just after the round boundaries t0 + k Delta: a timer started
            # at a random phase would take every round near the next boundary, and any jitter
            # would make it a miss
            phase = (time.monotonic() - self.t0_wall) % self.cfg.delta
            time.sleep(self.cfg.delta - phase + TICK_OFFSET_S)
            self.tick_timer = steady_timer(self, self.cfg.delta, self._tick)
            # the held inputs no longer wake the node: the spin loop takes them when a timer
            # of this node fires, before its callback -- one wake-up per round, not one per input
            for sub in self.subs:
                setattr(sub, PASSIVE, True)
            self._tick()

    def _tick(self):
        """Take every round that is due by the wall clock; a round taken late is a miss."""
        due = int((time.monotonic() - self.t0_wall) / self.cfg.delta)
        while not self.finished and self.core.round <= due:
            late = self.core.round < due
            self._realtime_round()
            self.missed += int(late)

    def _realtime_round(self):
        k = self.core.round
        now = time.monotonic()
        if k in self.ahead:              # round k's r and y_l from the leader's block
            r, y_l = self.ahead.pop(k)
            self.latest[REFERENCE] = (k, r)
            self.latest[LEADER_OUTPUT] = (k, y_l)
        ages, vals, drops = [], {}, []
        for key in self.outputs_heard:
            kk, v = self.latest.get(key, (0, 0.0))
            link = None if self.links is None or key == REFERENCE else self.links[key]
            if link is not None:      # the latest value goes through the impaired link
                self.link_rounds.setdefault(key, []).append(kk)
                v = link.take(k, v)
                kk = self.link_rounds[key][link.last_source]
                self.link_drops[key] = self.link_drops.get(key, 0) + int(link.lost(k))
                drops.append(self.link_drops[key])
            vals[key] = v
            # age: wall time since the sample's round began (every node counts rounds from the
            # leader's start, and nobody publishes round kk before it is due, so age >= 0)
            ages.append(now - (self.t0_wall + kk * self.cfg.delta))
        y_nb = {j: vals[key] for j, key in self.neighbour_y}
        last = k >= self.rounds
        y_l = vals.get(LEADER_OUTPUT, 0.0)
        e_out = {}
        stamp = stamp_of_round(k, self.delta_ns)
        if self.pub_e is not None:
            self.pub_e.publish(self.codec_e.encode(stamp, [self.core.error(y_nb, y_l)]))
            e_out = {j: self.latest.get(Input("e", j), (0, 0.0))[1]
                     for j in self.core.out_neighbours}
            if self.links is not None:
                e_out = {j: self.links[Input("e", j)].take(k, v) for j, v in e_out.items()}
        self.pub_y.publish(self.codec_y.encode(stamp, [self.core.output()]))
        sample = self.core.step(vals[REFERENCE], y_nb, y_l, e_out, advance=not last)
        self._record(k, stamp, sample.values() + ages + [self.missed] + drops)
        self.last_progress = now          # a batch goes out when whole, not at the idle flush
        if last:
            self._check_publishers()
            self.finished = True
            say(self, f"{self.get_name()}: missed {self.missed} of {self.rounds + 1} deadlines")
            return
        self._check_finite(k + 1)

    # -- watchdog and shutdown ------------------------------------------------------------------
    def _watch(self):
        if self.driver is not None:        # the lead node watches its group
            for node in self.driver.members:
                if not node.finished:
                    node._check_publishers()
            self.driver.watch()
            return
        if not self.finished:
            self._check_publishers()
        if not self.started or self.finished or self.realtime:
            return
        # before time starts (other hosts may still be starting) the start-up limit applies
        limit = self.cfg.timeout if self.inbox or self.core.round else START_TIMEOUT
        if time.monotonic() - self.last_progress > limit:
            k = self.core.round
            box = self.inbox.get(k, {})
            missing = list(dict.fromkeys(  # r and y_l share the leader's block topic
                self._topic(key) for key in self.outputs_heard + self.errors_heard
                if key not in box))
            raise NodeFailure(f"{self.get_name()}: round {k}: nothing heard on "
                              f"{', '.join(missing)} for {limit:g} s")

    def flush(self):
        """Send what the recorder has not got yet (also after a failure), wait for the acks."""
        self._send_batch(self.next_round if self.finished else self.next_round - 1)
        wait_acked([self.pub_y, self.pub_batch, self.pub_state]
                   + ([self.pub_e] if self.pub_e else []))

    def close(self):
        pass


def parse_ids(text: str) -> list[int]:
    """'3' -> [3]; '1-4' -> [1, 2, 3, 4]; '1,3,5-6' -> [1, 3, 5, 6]."""
    ids: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        try:
            low, high = int(lo), int(hi or lo)
        except ValueError:
            raise ConfigError("--agents", "", f"is {quote(text)}",
                              "ids like 3, 1-4 or 1,3,5-6") from None
        if not 1 <= low <= high <= MAX_AGENTS:         # checked before any list is built
            raise ConfigError("--agents", "", f"is {quote(text)}",
                              f"agent ids in 1..{MAX_AGENTS}, ranges low-high")
        ids += range(low, high + 1)
        if len(ids) > MAX_AGENTS:
            raise ConfigError("--agents", "", f"names more than {MAX_AGENTS} agents",
                              f"at most {MAX_AGENTS} agents (MAX_AGENTS)")
    seen: set[int] = set()
    for i in ids:
        if i in seen:
            raise ConfigError("--agents", "", f"names agent {i} more than once",
                              "each agent id once")
        seen.add(i)
    return ids


def main(argv=None) -> None:
    argv = sys.argv if argv is None else argv
    from rclpy.utilities import remove_ros_args

    check_ros_args(argv)      # a bad params file: one line naming it, exit 2
    parser = ArgumentParser(prog="netmrac agent", description="agent_<i>: followers as ROS 2 "
                            "nodes, configured by a params file (--ros-args --params-file FILE)")
    parser.add_argument("--agents", required=True, metavar="IDS",
                        help=f"agent ids hosted by this process, each in 1..{MAX_AGENTS}: 3, "
                        "1-4 or 1,3,5-6")
    args = parser.parse_args(remove_ros_args(argv)[1:])
    ids = parse_ids(args.agents)
    run_nodes(lambda: hosted_nodes(ids), args=argv, names=[agent_node(i) for i in ids])


def hosted_nodes(ids: list[int]) -> list[AgentNode]:
    """The agent nodes of one process; a sync group is stepped by one GroupDriver."""
    nodes = [AgentNode(i, hosted=ids) for i in ids]
    if nodes[0].co_hosted:
        GroupDriver(nodes, START_TIMEOUT)
    if nodes[0].realtime:
        take_realtime_priority(nodes[0])
    return nodes


if __name__ == "__main__":
    run_cli(main)
