"""The one round protocol of a follower process: sync lockstep and real-time ticks.

Every process of agents runs its rounds through a :class:`RoundDriver`: a lone agent is a
group of one, ``netmrac agent --agents 1-13`` a group of 13 whose coupling stays in memory.
The driver holds no ROS object. It takes what its members hear (r and y_l in the leader's
blocks, the y and e of agents outside the group) from the node shells
(:class:`netmrac.agent.node.AgentNode`), steps the group's core once per round and hands
back what goes out: y_i and e_i to their listeners, the round samples to the recorder.

Cores implement :class:`RoundCore`: :class:`netmrac.agent.straight_line.StraightLineCore`
(the generated straight-line round, used by nodes) and :class:`netmrac.agent.group.GroupCore`
(the numpy form of the same AgentSet, the reference it is tested against).

**Sync**: round k is taken once r(t_k), y_l(t_k) and every remote y_j(t_k) are in (and, with
the Laplacian error form, after e_i(t_k) went out, every remote e_k(t_k)); then y(t_{k+1})
goes out. Nothing is skipped or reordered. **Realtime**: a wall-clock tick per round takes
every round that is due with the latest value of each input (hold), and records how old each
value was (``age_<source>``) and how many deadlines were missed so far.

Runs with impaired links keep one agent per driver: the links of
:mod:`netmrac.agent.impairments` belong to one receiver and are taken here, once per round
and input, before the core sees the value.
"""
from __future__ import annotations

import time
from typing import Protocol, Sequence

from netmrac.agent.straight_line import MAX_STRAIGHT_LINE_STATES, StraightLineCore
from netmrac.model.defaults import DIVERGENCE_BOUND
from netmrac.model.impairments import LEADER_OUTPUT, REFERENCE, Input
from netmrac.base.errors import ConfigError, NodeFailure
from netmrac.wire.batch import batch_end

SAME_IN_A_GROUP = ("m", "mode", "ctrl", "dt", "delta", "rounds", "window", "timeout",
                   "impairments")
"""AgentConfig fields every agent of a stepped group must share (one set, one timeline)."""

TICK_OFFSET_S = 1e-4
"""s after its slot in the round that a real-time tick is due."""

TICK_SPREAD = 0.0
"""Real time: the fraction of a round over which the m agents' ticks are spread (agent i at
(i - 1) / m of it). 0: every agent ticks at the round boundary. Measured at m = 13 on 2 cores
(benchmarks/results/2026-12-21.md), spreading them over the whole round (1.0) missed as many
deadlines and made the neighbours' data 1.5x older (age p50 12-14 ms against 8 ms at
Delta = 10 ms): an agent ticking after its neighbours hears their round k-1 later."""


class RoundCore(Protocol):
    """What a driver steps: the plants, filters and tuners of its members.

    ``ids`` are the members (the order of every row), ``remote_y`` the agents outside the
    group whose y some member hears and ``remote_e`` (Laplacian form) those outside that
    listen to a member; ``names`` the fields of a sample row.
    """

    ids: list
    remote_y: list
    remote_e: list
    laplacian: bool
    names: list

    def outputs(self) -> Sequence[float]:
        """y_i of every member at the current round (Eq. 1)."""

    def errors(self, y_remote: Sequence[float], y_leader: float) -> Sequence[float]:
        """e_i of every member at the current round (Eq. 3)."""

    def step(self, r: float, y_remote: Sequence[float], y_leader: float,
             e_remote: Sequence[float] = (), *, advance: bool = True) -> Sequence:
        """The members' round-k sample rows; then advance to round k + 1."""

    def diverged(self) -> int | None:
        """The first member whose state is non-finite or huge, else None."""


CORE_VARIABLE = "NETMRAC_CORE"
"""Environment variable choosing an agent process's core: ``straight`` (unset or empty: the
generated straight-line round) or ``numpy`` (the simulation's AgentSet)."""
CORES = ("straight", "numpy")


def make_core(configs: Sequence) -> RoundCore:
    """The core of the agents ``configs``: the straight-line round, or the numpy form for a
    set too large to generate (or with ``NETMRAC_CORE=numpy``)."""
    import os

    from netmrac.agent.group import GroupCore
    from netmrac.base.errors import quote

    choice = os.environ.get(CORE_VARIABLE, "") or "straight"
    if choice not in CORES:
        raise ConfigError(CORE_VARIABLE, "", f"is {quote(choice)}", " | ".join(CORES))
    states = sum(_state_count(c) for c in configs)
    if choice == "numpy" or states > MAX_STRAIGHT_LINE_STATES:
        return GroupCore(configs)
    return StraightLineCore(configs)


def _state_count(cfg) -> int:
    n, nf = cfg.spec.plant.order, len(cfg.ctrl.filter_poles)
    p = 2 * n + int(cfg.ctrl.bias)
    return n + 2 * nf + p * (1 if cfg.ctrl.tuner == "gradient" else 2)


def grouped_stepping(mode: str, impairments, hosted: int) -> bool:
    """Whether ``hosted`` agents of one process are stepped as one set: more than one agent
    and no impaired links (``impairments`` is "none"), in either mode."""
    return hosted > 1 and mode in ("sync", "realtime") and \
        (impairments is None or impairments == "none")


def process_groups(ids: Sequence[int], mode: str, impairments) -> list[list[int]]:
    """The drivers of a process hosting ``ids``: one group of all, or one per agent."""
    ids = sorted(ids)
    return [ids] if grouped_stepping(mode, impairments, len(ids)) else [[i] for i in ids]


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


def check_same_config(members: Sequence) -> None:
    """ConfigError unless the members of one group share what a set and a timeline need."""
    first = members[0].cfg
    for node in members[1:]:
        for name in SAME_IN_A_GROUP:
            if getattr(node.cfg, name) != getattr(first, name):
                raise ConfigError(f"ros-params of {node.get_name()}", _param(name),
                                  f"differs from {members[0].get_name()}'s",
                                  "the same value for every agent of one process "
                                  "(or one process per agent)")


class RoundDriver:
    """Takes the rounds of the agent shells ``members`` (one process) with one core.

    Parameters
    ----------
    members : list of AgentNode
        The shells, sorted by agent id; ``members[0]`` (the lead) holds the subscriptions to
        the remote inputs and the timers. A shell offers ``cfg``, ``get_name()``,
        ``send_y(stamp, y)``, ``send_e(stamp, e)``, ``has_y_listeners()``,
        ``has_e_listeners()``, ``record(stamp, row)``, ``start_batch()``,
        ``send_batch(k)``, ``check_publishers()``, ``say(text)`` and ``outputs_heard``
        (the inputs whose age its real-time samples record, sample order).
    core : RoundCore
    links : dict of Input to Link, optional
        The impaired links of a lone member (netmrac.agent.impairments), keyed by input.
    start_timeout : float
        s a sync driver may wait for its first round before failing.
    """

    def __init__(self, members: list, core: RoundCore, *, links=None,
                 start_timeout: float):
        self.members = members
        self.lead = members[0]
        cfg = members[0].cfg
        self.core = core
        self.rounds, self.delta = cfg.rounds, cfg.delta
        self.delta_ns = members[0].delta_ns
        self.timeout, self.start_timeout = cfg.timeout, start_timeout
        self.batch_size = members[0].batch_size
        self.realtime = cfg.mode == "realtime"
        self.laplacian = core.laplacian
        self.y_keys = [Input("y", j) for j in core.remote_y]
        self.e_keys = [Input("e", k) for k in core.remote_e]
        self.ny, self.ne = len(self.y_keys), len(self.e_keys)
        self.links = links
        self.round = 0
        self.finished = False
        self.started_time = False        # the leader's first block has arrived
        self.last_progress = time.monotonic()
        # sync: per round the values heard so far, then how many ([v_0, .., v_n-1, count])
        self.y_in: dict[int, list] = {}
        self.e_in: dict[int, list] = {}
        self.ahead: dict[int, tuple[float, float]] = {}   # r, y_l of coming rounds
        self.e_sent = -1
        self._heard: tuple | None = None  # (k, y_remote, y_l) taken through the links
        self._batch_end = batch_end(0, self.batch_size, self.rounds)
        self.y_out: list = []             # (row, member) of the members whose y is heard
        self.e_out: list = []
        # realtime
        self.latest_y: list = [(0, 0.0)] * self.ny        # (round, value) held
        self.latest_e: list = [(0, 0.0)] * self.ne
        self.latest_leader = (0, 0.0, 0.0)                # round, r, y_l
        self.t0_wall: float | None = None
        self.phase_s = 0.0
        self.missed = 0
        self.tick_timer = None
        self._age_plan: list = []
        self._link_rounds: dict = {}      # realtime, links: round of each value pushed
        self._link_drops: dict = {}       # realtime, links: messages each link lost so far

    # -- what the members hear -----------------------------------------------------------
    @property
    def input_keys(self) -> list[Input]:
        """The remote inputs, in slot order: the y of ``remote_y``, then the e of
        ``remote_e`` (:meth:`put` takes ``slot`` in this order)."""
        return self.y_keys + self.e_keys

    def put(self, slot: int, k: int, value: float) -> None:
        """A remote y_j(t_k) (slot < ny) or e_j(t_k), checked by the shell that took it."""
        if slot < self.ny:
            boxes, n, latest = self.y_in, self.ny, self.latest_y
        else:
            slot -= self.ny
            boxes, n, latest = self.e_in, self.ne, self.latest_e
        if self.realtime:
            latest[slot] = (k, value)
            return
        if not self.started_time:
            self._send_y0()
        if k < self.round:
            return            # a repeat of a round already taken (cannot happen with DDS)
        box = boxes.get(k)
        if box is None:
            box = boxes[k] = [None] * n + [0]
        if box[slot] is None:
            box[slot] = value
            box[n] += 1
        if k == self.round:
            self._advance()

    def put_block(self, k0: int, rows) -> None:
        """r and y_l of the rounds k0, k0 + 1, ... (the leader's block, checked)."""
        ahead = self.ahead
        for k, row in enumerate(rows, start=k0):
            if k >= self.round:
                ahead[k] = row
        if not self.realtime:
            self._send_y0()
            self._advance()

    # -- sync -----------------------------------------------------------------------------
    def _send_y0(self) -> None:
        if not self.started_time:
            # y(t_0) goes out once time has started (the leader's first block arrives only
            # after every node is ready): a writer can see a subscriber before that reader
            # has matched the writer, and a sample sent in between is lost to it
            self.started_time = True
            self._new_batch()
            self._publish_y(0)

    def _new_batch(self) -> None:
        """At a batch boundary: who listens to the members' y and e now (listeners in other
        processes, matched before time started, and live tools), and their state topics."""
        self.y_out = [(n, node) for n, node in enumerate(self.members) if node.has_y_listeners()]
        self.e_out = [(n, node) for n, node in enumerate(self.members) if node.has_e_listeners()]
        for node in self.members:
            node.start_batch()

    def _publish_y(self, k: int) -> None:
        if self.y_out:
            y = self.core.outputs()
            stamp = k * self.delta_ns
            for n, node in self.y_out:
                node.send_y(stamp, y[n])

    def _publish_e(self, k: int, e) -> None:
        stamp = k * self.delta_ns
        for n, node in self.e_out:
            node.send_e(stamp, e[n])

    def _hear(self, k: int, y_remote, y_leader):
        """Round k's y values as the lone member hears them through its links (once)."""
        if self._heard is None or self._heard[0] != k:
            links = self.links
            y_remote = [links[key].take(k, v) for key, v in zip(self.y_keys, y_remote)]
            if LEADER_OUTPUT in links:
                y_leader = links[LEADER_OUTPUT].take(k, y_leader)
            self._heard = (k, y_remote, y_leader)
        return self._heard[1], self._heard[2]

    def _advance(self) -> None:
        core, ny, ne = self.core, self.ny, self.ne
        while not self.finished:
            k = self.round
            lead = self.ahead.get(k)
            if lead is None:
                return
            y_remote = ()
            if ny:
                box = self.y_in.get(k)
                if box is None or box[ny] < ny:
                    return
                y_remote = box[:ny]
            r, y_l = lead
            if self.links is not None:
                y_remote, y_l = self._hear(k, y_remote, y_l)
            e_remote = ()
            if self.laplacian:
                if self.e_sent < k:
                    self._publish_e(k, core.errors(y_remote, y_l))
                    self.e_sent = k
                if ne:
                    box = self.e_in.get(k)
                    if box is None or box[ne] < ne:
                        return
                    e_remote = box[:ne]
                    if self.links is not None:
                        e_remote = [self.links[key].take(k, v)
                                    for key, v in zip(self.e_keys, e_remote)]
            last = k >= self.rounds
            rows = core.step(r, y_remote, y_l, e_remote, advance=not last)
            del self.ahead[k]
            self.y_in.pop(k, None)
            self.e_in.pop(k, None)
            self.last_progress = time.monotonic()
            stamp = k * self.delta_ns
            for node, row in zip(self.members, rows):
                node.record(stamp, row)
            if last:
                self._end_batch(k)
                self._finish()
                return
            self._next_round(k + 1)
            # the listeners' next round waits for y(t_{k+1}); the recorder's batch does not
            self._publish_y(k + 1)
            if k == self._batch_end:
                self._end_batch(k)

    def _end_batch(self, k: int) -> None:
        """Round k ends a batch: send every member's batch; at the next one, look again who
        listens."""
        for node in self.members:
            node.send_batch(k)
        self._batch_end = batch_end(k + 1, self.batch_size, self.rounds)
        if k < self.rounds:
            self._new_batch()

    def _next_round(self, k: int) -> None:
        """Round k is next: fail on a diverged state."""
        self.round = k
        bad = self.core.diverged()
        if bad is not None:
            raise diverged(_agent_name(bad), k, self.delta, self.members[0].cfg)

    def _finish(self) -> None:
        for node in self.members:
            node.check_publishers()     # an intruder gone before the watchdog looked
            if self.realtime:
                node.say(f"{node.get_name()}: missed {self.missed} of {self.rounds + 1} "
                         "deadlines")
        self.finished = True

    # -- realtime -------------------------------------------------------------------------
    def start(self, t0_wall: float) -> float:
        """Realtime: count rounds from the leader's wall-clock start ``t0_wall`` (monotonic
        clock). Returns the s until this process's first tick.

        The lead member with id i ticks at t0 + (k + TICK_SPREAD (i - 1) / m) Delta +
        :data:`TICK_OFFSET_S` (:data:`TICK_SPREAD`: 0, every agent at the boundary).
        """
        cfg = self.lead.cfg
        self.t0_wall = t0_wall
        self.phase_s = TICK_SPREAD * (cfg.agent_id - 1) / cfg.m * self.delta + TICK_OFFSET_S
        # per member: the source of each age field (AgentNode.outputs_heard order): a remote
        # slot, the leader's block, or the group's own round
        slot = {key: n for n, key in enumerate(self.y_keys)}
        # (indices into the send rounds of _realtime_round: [remote y.., y_l, r, own])
        self._age_plan = [[-2 if key == REFERENCE else -3 if key == LEADER_OUTPUT else
                           slot.get(key, -1) for key in node.outputs_heard]
                          for node in self.members]
        self._new_batch()
        elapsed = time.monotonic() - t0_wall - self.phase_s
        return self.delta - elapsed % self.delta if elapsed > 0 else -elapsed

    def tick(self) -> None:
        """Take every round that is due by the wall clock; a round taken late is a miss."""
        due = int((time.monotonic() - self.t0_wall - self.phase_s) // self.delta)
        while not self.finished and self.round <= due:
            late = self.round < due
            self._realtime_round()
            self.missed += int(late)

    def _realtime_round(self) -> None:
        core = self.core
        k = self.round
        now = time.monotonic()
        if k in self.ahead:              # round k's r and y_l from the leader's block
            r, y_l = self.ahead.pop(k)
            self.latest_leader = (k, r, y_l)
        k_leader, r, y_l = self.latest_leader
        y_remote = [v for _, v in self.latest_y]
        e_remote = [v for _, v in self.latest_e]
        # the round each value was sent at: [remote y.., y_l, r, own] (indexed by _age_plan)
        sent = [kk for kk, _ in self.latest_y] + [k_leader, k_leader, k]
        drops: list = []
        if self.links is not None:       # the latest values go through the impaired links
            y_remote, y_l, drops = self._realtime_links(k, y_remote, y_l, sent)
            e_remote = [self.links[key].take(k, v) for key, v in zip(self.e_keys, e_remote)]
        stamp = k * self.delta_ns
        if self.e_out:
            self._publish_e(k, core.errors(y_remote, y_l))
        self._publish_y(k)
        last = k >= self.rounds
        rows = core.step(r, y_remote, y_l, e_remote, advance=not last)
        # age: wall time since the sample's round began (every node counts rounds from the
        # leader's start, and nobody publishes round kk before it is due, so age >= 0)
        since = now - self.t0_wall
        delta = self.delta
        ages = [since - kk * delta for kk in sent]
        extra = [self.missed] + drops
        for node, row, plan in zip(self.members, rows, self._age_plan):
            node.record(stamp, [*row, *[ages[n] for n in plan], *extra])
        self.last_progress = now          # a batch goes out when whole, not at the idle flush
        if k == self._batch_end:
            self._end_batch(k)
        if last:
            self._finish()
            return
        self._next_round(k + 1)

    def _realtime_links(self, k, y_remote, y_leader, sent):
        """The lone member's held values through its links: the values, and the losses so
        far (``drops_<source>`` fields); ``sent`` (the send round of each value, for its age)
        is updated in place."""
        node = self.lead
        values = dict(zip(self.y_keys, y_remote))
        values[LEADER_OUTPUT] = y_leader
        where = {key: n for n, key in enumerate(self.y_keys)}
        where[LEADER_OUTPUT] = self.ny
        drops = []
        for key in node.outputs_heard[1:]:             # every input but r, in sample order
            link = self.links[key]
            pushed = self._link_rounds.setdefault(key, [])
            pushed.append(sent[where[key]])
            values[key] = link.take(k, values[key])
            sent[where[key]] = pushed[link.last_source]
            self._link_drops[key] = self._link_drops.get(key, 0) + int(link.lost(k))
            drops.append(self._link_drops[key])
        return [values[key] for key in self.y_keys], values[LEADER_OUTPUT], drops

    # -- watchdog -------------------------------------------------------------------------
    def watch(self, topic_of) -> None:
        """Sync: fail naming the round and the silent topics after ``sync.timeout`` s without
        a round (``topic_of(key)`` names an input's topic)."""
        if self.finished or self.realtime or not all(n.started for n in self.members):
            return
        waiting = self.started_time or self.round or self.y_in or self.e_in
        limit = self.timeout if waiting else self.start_timeout
        if time.monotonic() - self.last_progress <= limit:
            return
        k = self.round
        missing = []
        if k not in self.ahead:
            missing.append(REFERENCE)
        ybox = self.y_in.get(k) or [None] * self.ny
        missing += [key for n, key in enumerate(self.y_keys) if ybox[n] is None]
        if self.laplacian:
            ebox = self.e_in.get(k) or [None] * self.ne
            missing += [key for n, key in enumerate(self.e_keys) if ebox[n] is None]
        topics = list(dict.fromkeys(topic_of(key) for key in missing))
        names = ", ".join(node.get_name() for node in self.members)
        raise NodeFailure(f"{names}: round {k}: nothing heard on {', '.join(topics)} "
                          f"for {limit:g} s")

    def flush_idle(self, idle_s: float) -> None:
        """Stalled (a neighbour is silent or has failed, the run is stopping): the recorder
        gets every round taken so far, so the bag shows who stopped where."""
        if not self.finished and time.monotonic() - self.last_progress > idle_s:
            for node in self.members:
                node.send_batch(self.round - 1)


def _agent_name(agent_id: int) -> str:
    from netmrac.wire import agent_node
    return agent_node(agent_id)


def _param(field: str) -> str:
    """The ROS parameter behind an AgentConfig field (for the error line)."""
    return {"ctrl": "filter/tuner/adaptation", "dt": "timing.dt", "delta": "timing.delta",
            "rounds": "timing.rounds", "window": "sync.window",
            "timeout": "sync.timeout"}.get(field, field)
