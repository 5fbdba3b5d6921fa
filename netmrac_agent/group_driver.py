"""The rounds of a process that hosts several agents, taken as one set (GroupCore).

``netmrac agent --agents 1-13`` runs one node per agent (names, parameters, topics and input
guards stay per agent), but their rounds are taken here, in sync and in realtime mode: the
group's own coupling stays in memory (:class:`~netmrac.agent.group.GroupCore`), and only
what crosses the group's border goes over DDS: y_i to listeners in other processes (and to
live tools), e_i to in-neighbours in other processes (Laplacian form), r and y_l in the
leader's blocks -- one subscription per remote input and process. Every member still sends
its state batches to the recorder, so the bag is the same. Runs with impaired links keep
one core per node (the links of netmrac.agent.impairments are per agent and per input).
"""
from __future__ import annotations

import time

from netmrac.base.errors import ConfigError
from netmrac.wire import agent_node
from netmrac.wire.node_tools import NodeFailure, say, steady_timer
from netmrac.wire.timeline import stamp_of_round

from netmrac.agent.group import GroupCore
from netmrac.model.defaults import DIVERGENCE_BOUND
from netmrac.model.impairments import LEADER_OUTPUT, REFERENCE, Input

SAME_IN_A_GROUP = ("m", "mode", "ctrl", "dt", "delta", "rounds", "window", "timeout",
                   "impairments")
"""AgentConfig fields every agent of a stepped group must share (one set, one timeline)."""


def grouped_stepping(mode: str, impairments, hosted: int) -> bool:
    """Whether ``hosted`` agents of one process are stepped as one set: more than one agent
    and no impaired links (``impairments`` is "none"), in either mode."""
    return hosted > 1 and mode in ("sync", "realtime") and \
        (impairments is None or impairments == "none")


def topic_readers(agent_id: int, readers: list[int], groups: list[list[int]], mode: str,
                  impairments) -> int:
    """Subscriptions to a topic of ``agent_id`` that the agents ``readers`` hold: one per
    stepped group they are in (none in ``agent_id``'s own), else one per agent."""
    host = {i: n for n, ids in enumerate(groups) for i in ids}
    stepped = [grouped_stepping(mode, impairments, len(ids)) for ids in groups]
    own = host[agent_id]
    single = [k for k in readers if not stepped[host[k]]]
    grouped = {host[k] for k in readers if stepped[host[k]]} - {own}
    return len(single) + len(grouped)


def leader_block_readers(groups: list[list[int]], mode: str, impairments) -> int:
    """Agent subscriptions to the leader's blocks: one per stepped group, else one per agent."""
    return sum(1 if grouped_stepping(mode, impairments, len(ids)) else len(ids)
               for ids in groups)


def diverged(name: str, k: int, delta: float, cfg=None) -> NodeFailure:
    """The one-line failure of an agent whose state left the finite range at round k; with
    its ``cfg`` (AgentConfig) it says what was tried and what the docs say about the tuner."""
    from netmrac.model.advice import config_advice, tuner_note

    advice = config_advice(cfg) if cfg is not None else tuner_note("")
    return NodeFailure(f"{name}: diverged (non-finite or > {DIVERGENCE_BOUND:g} state) at "
                       f"t = {k * delta:.4g} s (round {k}); {advice}")


class GroupDriver:
    """Takes the rounds of the agent nodes ``members`` (one process) as one set.

    The members' input callbacks hand their values to :meth:`put` and :meth:`put_block`.
    Sync: a round is taken once r, y_l and every remote input of the round are there.
    Realtime: one wall-clock timer for the group takes every round that is due, with the
    latest remote values (hold) and the group's own values of the round; ``age_<j>`` of an
    agent of the group is the age of the round itself.
    """

    def __init__(self, members: list, start_timeout: float):
        self.members = members = sorted(members, key=lambda node: node.cfg.agent_id)
        # the lowest id holds the process's leader-block subscription, the remote inputs and
        # the timers of all members (AgentNode.is_lead)
        self.lead = members[0]
        first = members[0].cfg
        for node in members[1:]:
            for name in SAME_IN_A_GROUP:
                if getattr(node.cfg, name) != getattr(first, name):
                    raise ConfigError(f"ros-params of {node.get_name()}", _param(name),
                                      f"differs from {members[0].get_name()}'s",
                                      "the same value for every agent of one process "
                                      "(or one process per agent)")
        self.core = GroupCore([node.cfg for node in members])
        self.delta, self.delta_ns, self.rounds = first.delta, members[0].delta_ns, first.rounds
        self.timeout, self.start_timeout = first.timeout, start_timeout
        self.y_keys = [Input("y", j) for j in self.core.remote_y]
        self.e_keys = [Input("e", k) for k in self.core.remote_e]
        self.needed = frozenset([REFERENCE, LEADER_OUTPUT, *self.y_keys])
        self.batch_size = members[0].batch_size
        self.inbox: dict[int, dict[Input, float]] = {}
        self.e_sent = -1
        self.y0_sent = False
        self.finished = False
        self.last_progress = time.monotonic()
        self.y_out: list = []               # (row, node) of the members whose y is heard
        self.e_out: list = []
        self.realtime = first.mode == "realtime"
        self.latest: dict[Input, tuple[int, float]] = {}   # realtime: (round, value) held
        self.ahead: dict[int, tuple[float, float]] = {}    # realtime: r, y_l of coming rounds
        self.t0_wall: float | None = None
        self.tick_timer = None
        self.missed = 0
        for node in members:
            node.driver = self
        # one subscription per remote input and process, on the first member (whose timer
        # takes them in realtime mode: netmrac.wire.waitloop.PASSIVE)
        lead = self.lead
        lead.subs += [lead._subscribe(key) for key in self.y_keys + self.e_keys]

    # -- inputs ---------------------------------------------------------------------------
    def put(self, k: int, key: Input, value: float) -> None:
        """A remote y_j(t_k) or e_j(t_k), checked by the member that subscribes to it."""
        if self.realtime:
            self.latest[key] = (k, value)
            return
        if k < self.core.round:
            return           # a duplicate of a round already taken (cannot happen with DDS)
        self._send_y0()
        self.inbox.setdefault(k, {})[key] = value
        self._advance()

    def put_block(self, k0: int, rows) -> None:
        """r and y_l of the rounds k0, k0 + 1, ... (the leader's block, checked)."""
        if self.realtime:      # held until the tick of their round
            self.ahead.update(enumerate(rows, start=k0))
            return
        self._send_y0()
        for k, (r, y_l) in enumerate(rows, start=k0):
            if k >= self.core.round:
                box = self.inbox.setdefault(k, {})
                box[REFERENCE] = r
                box[LEADER_OUTPUT] = y_l
        self._advance()

    # -- rounds ---------------------------------------------------------------------------
    def _listened(self) -> None:
        """Which members' y and e have subscribers: listeners in other processes (matched
        before time started) and live tools (looked at once per batch)."""
        self.y_out = [(n, node) for n, node in enumerate(self.members)
                      if node.pub_y.get_subscription_count() > 0]
        self.e_out = [(n, node) for n, node in enumerate(self.members)
                      if node.pub_e is not None and node.pub_e.get_subscription_count() > 0]

    def _send_y0(self) -> None:
        if not self.y0_sent:
            # y(t_0) goes out once time has started (as a node alone does: AgentNode._send_y0)
            self.y0_sent = True
            self._listened()
            self._publish_y(0)

    def _publish_y(self, k: int) -> None:
        if self.y_out:
            y = self.core.outputs()
            stamp = stamp_of_round(k, self.delta_ns)
            for n, node in self.y_out:
                node.pub_y.publish(node.codec_y.encode(stamp, [float(y[n])]))

    def _advance(self) -> None:
        core, inbox = self.core, self.inbox
        while not self.finished:
            k = core.round
            box = inbox.get(k)
            if box is None or not self.needed <= box.keys():
                return
            y_remote = [box[key] for key in self.y_keys]
            y_l = box[LEADER_OUTPUT]
            stamp = stamp_of_round(k, self.delta_ns)
            if core.laplacian:
                if self.e_sent < k:
                    e = core.errors(y_remote, y_l)
                    for n, node in self.e_out:
                        node.pub_e.publish(node.codec_e.encode(stamp, [float(e[n])]))
                    self.e_sent = k
                if not all(key in box for key in self.e_keys):
                    return
            last = k >= self.rounds
            rows = core.step(box[REFERENCE], y_remote, y_l, [box[key] for key in self.e_keys],
                             advance=not last)
            del inbox[k]
            now = time.monotonic()
            self.last_progress = now
            for node, row in zip(self.members, rows.tolist()):
                node.last_progress = now
                node._record(k, stamp, row)
            if last:
                self._finish()
                return
            self._next_round(k + 1)
            self._publish_y(k + 1)

    def _finish(self, deadlines: bool = False) -> None:
        for node in self.members:
            node._check_publishers()    # an intruder gone before the watchdog looked
            node.finished = True
            if deadlines:
                say(node, f"{node.get_name()}: missed {self.missed} of {self.rounds + 1} "
                          "deadlines")
        self.finished = True

    def _next_round(self, k: int) -> None:
        """Round k is next: fail on a diverged state; look up the listeners at a new batch."""
        bad = self.core.diverged()
        if bad is not None:
            raise diverged(agent_node(bad), k, self.delta, self.members[0].cfg)
        if k % self.batch_size == 0:
            self._listened()

    # -- realtime -------------------------------------------------------------------------
    def start(self, t0_wall: float, tick_offset_s: float) -> None:
        """Realtime: tick at the round boundaries t0 + k Delta (+ ``tick_offset_s``), as a node
        alone does (AgentNode._on_start); the remote inputs are taken at the ticks."""
        from netmrac.wire.waitloop import PASSIVE     # rclpy: only in a running node

        if self.tick_timer is not None:
            return
        self.t0_wall = t0_wall
        phase = (time.monotonic() - t0_wall) % self.delta
        time.sleep(self.delta - phase + tick_offset_s)
        lead = self.lead
        self.tick_timer = steady_timer(lead, self.delta, self._tick)
        for sub in lead.subs:
            setattr(sub, PASSIVE, True)
        # per member: the inputs whose age it records (AgentNode._sources order)
        self.age_keys = [node.outputs_heard for node in self.members]
        self._listened()
        self._tick()

    def _tick(self) -> None:
        """Take every round that is due by the wall clock; a round taken late is a miss."""
        due = int((time.monotonic() - self.t0_wall) / self.delta)
        while not self.finished and self.core.round <= due:
            late = self.core.round < due
            self._realtime_round()
            self.missed += int(late)

    def _realtime_round(self) -> None:
        core, latest = self.core, self.latest
        k = core.round
        now = time.monotonic()
        if k in self.ahead:              # round k's r and y_l from the leader's block
            r, y_l = self.ahead.pop(k)
            latest[REFERENCE] = (k, r)
            latest[LEADER_OUTPUT] = (k, y_l)
        held = {key: latest.get(key, (0, 0.0)) for key in
                (REFERENCE, LEADER_OUTPUT, *self.y_keys, *self.e_keys)}
        y_remote = [held[key][1] for key in self.y_keys]
        y_l = held[LEADER_OUTPUT][1]
        stamp = stamp_of_round(k, self.delta_ns)
        if self.e_out:
            e = core.errors(y_remote, y_l)
            for n, node in self.e_out:
                node.pub_e.publish(node.codec_e.encode(stamp, [float(e[n])]))
        self._publish_y(k)
        last = k >= self.rounds
        rows = core.step(held[REFERENCE][1], y_remote, y_l, [held[key][1] for key in self.e_keys],
                         advance=not last)
        # age: wall time since the sample's round began; the group's own values are round k's
        t0, delta = self.t0_wall, self.delta
        age = {key: now - (t0 + kk * delta) for key, (kk, _) in held.items()}
        own = now - (t0 + k * delta)
        for node, row, keys in zip(self.members, rows.tolist(), self.age_keys):
            node.last_progress = now      # a batch goes out when whole, not at the idle flush
            node._record(k, stamp, row + [age.get(key, own) for key in keys] + [self.missed])
        if last:
            self._finish(deadlines=True)
            return
        self._next_round(k + 1)

    # -- watchdog -------------------------------------------------------------------------
    def watch(self) -> None:
        """Fail naming the round and the silent topics after ``sync.timeout`` s without one."""
        if self.finished or self.realtime or not all(node.started for node in self.members):
            return
        limit = self.timeout if self.inbox or self.core.round else self.start_timeout
        if time.monotonic() - self.last_progress > limit:
            k = self.core.round
            box = self.inbox.get(k, {})
            topic = self.lead._topic
            missing = list(dict.fromkeys(topic(key) for key in [*self.needed, *self.e_keys]
                                         if key not in box))
            names = ", ".join(node.get_name() for node in self.members)
            raise NodeFailure(f"{names}: round {k}: nothing heard on {', '.join(missing)} "
                              f"for {limit:g} s")


def _param(field: str) -> str:
    """The ROS parameter behind an AgentConfig field (for the error line)."""
    return {"ctrl": "filter/tuner/adaptation", "dt": "timing.dt", "delta": "timing.delta",
            "rounds": "timing.rounds", "window": "sync.window",
            "timeout": "sync.timeout"}.get(field, field)
