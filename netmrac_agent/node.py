"""``agent_<i>``: one follower as a ROS 2 node, the transport shell of its rounds.

Start by hand: ``python -m netmrac.agent.node --agents 3 --ros-args --params-file FILE``
(``--agents 1-10`` runs ten agent nodes in one process, stepped as one set). A node holds the
follower's parameters, topics and input guards; its rounds are taken by the process's
:class:`~netmrac.agent.rounds.RoundDriver`, the same protocol for a lone agent and a group.

Sync mode: round k is taken when r(t_k), y_l(t_k) (first layer; both arrive ahead of time in
the leader's blocks) and every in-neighbour's y_j(t_k) have arrived (plus the out-neighbours'
e_k(t_k) with the Laplacian error form); the node then publishes its y_i(t_{k+1}) -- per round
only the coupling crosses the network. Nothing is skipped or reordered; a node that does not
hear a neighbour for ``sync.timeout`` s fails naming it and the round.
Realtime mode: a wall-clock timer at 1/Delta, aligned to the round boundaries, takes the
latest value of each input (hold; r and y_l of round k come ahead in the leader's blocks) and
records how old it was (``age_<j>``) and how many deadlines were missed. Once the ticks run,
the inputs do not wake the node: the spin loop takes them when the node's timer fires, just
before the tick (netmrac.node.waitloop.PASSIVE), and the coupling topics are best effort
(netmrac.wire.qos.coupling_qos).
Both modes send the round-k state samples to the recorder in batches (/agent_<i>/batch,
netmrac.wire.batch) and publish /agent_<i>/state per round only while a live tool subscribes.
"""
from __future__ import annotations

import sys
import time
from typing import Sequence

import netmrac.node.preflight  # noqa: F401,I001 - the ROS environment, before rclpy loads
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, String

from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import ConfigError, quote, run_cli
from netmrac.wire import (LEADER_BLOCK, READY, START, agent_batch, agent_e,
                          agent_node, agent_state, agent_y)
from netmrac.wire.batch import BatchCodec, batch_end, batch_rounds
from netmrac.wire.codec import HEADER_BYTES, SampleCodec, stamp_ns
from netmrac.base.errors import NodeFailure
from netmrac.node.console import say
from netmrac.node.guard import InputGuard, matched, missing_matches
from netmrac.node.parameters import (SIM_TIME_REFUSED, check_ros_args,
                                     describe_parameters, parameters_of)
from netmrac.node.process import run_nodes, wait_acked
from netmrac.node.realtime import take_realtime_priority
from netmrac.node.waitloop import steady_timer
from netmrac.wire.qos import coupling_qos, data_qos, latched_qos
from netmrac.wire.timeline import delta_ns, round_of_stamp, stamp_of_round
from netmrac.node.waitloop import PASSIVE, entities_changed

from netmrac.agent.core import sample_names
from netmrac.agent.impairments import agent_links
from netmrac.agent.rounds import RoundDriver, check_same_config, make_core, process_groups
from netmrac.agent.params import PARAMETERS, agent_config
from netmrac.graph.graph import LEADER, MAX_AGENTS
from netmrac.model.impairments import LEADER_OUTPUT, REFERENCE, Input

START_TIMEOUT = 60.0   # s to get every publisher/subscription matched
LEADER_BLOCK_KEY = Input("block", LEADER)    # the guard of /netmrac/leader_block
IDLE_FLUSH_S = 0.05   # s without a round taken before a partial batch goes to the recorder



class AgentNode(Node):
    """One follower: its parameters, its topics, the guards of what it hears.

    The process's :class:`~netmrac.agent.rounds.RoundDriver` takes the rounds; the node moves
    what they need and produce in and out: ``send_y``/``send_e`` publish a member's coupling,
    ``record``/``send_batch`` its state samples (batches to the recorder, ``/agent_<i>/state``
    while a live tool subscribes). The driver's lead node (the lowest id of a stepped group,
    or the agent alone) holds the subscriptions to the group's remote inputs, the leader's
    blocks and the timers.
    """

    def __init__(self, agent_id: int, hosted: Sequence[int] = ()):
        super().__init__(agent_node(agent_id), automatically_declare_parameters_from_overrides=True)
        params = parameters_of(self, sim_time_refused=SIM_TIME_REFUSED["agent"])
        cfg = agent_config(params, f"ros-params of {self.get_name()}", node_id=agent_id)
        describe_parameters(self, PARAMETERS)
        self.cfg = cfg
        # the agents stepped with this one (netmrac.agent.rounds): what they send each other
        # never crosses the network
        group = next(g for g in process_groups(hosted or [agent_id], cfg.mode, cfg.impairments)
                     if agent_id in g)
        self.co_hosted = frozenset(group) if len(group) > 1 else frozenset()
        self.is_lead = agent_id == group[0]
        self.driver: RoundDriver | None = None
        laplacian = cfg.ctrl.error_form == "laplacian"
        self.hears_leader = cfg.leader_weight > 0
        self.in_neighbours = sorted(cfg.in_weights)
        self.out_neighbours = sorted(cfg.out_weights) if laplacian else []
        # the inputs whose age a real-time sample records, in its order: r, y_l (first
        # layer), every in-neighbour's y
        self.outputs_heard = [REFERENCE] + ([LEADER_OUTPUT] if self.hears_leader else []) + \
            [Input("y", j) for j in self.in_neighbours]
        self.delta_ns = delta_ns(cfg.delta)
        self.realtime = cfg.mode == "realtime"
        self.started = False
        qos = data_qos(cfg.window)
        self.coupling_qos = coupling_qos(cfg.window, cfg.mode)   # y and e: best effort in realtime
        name = self.get_name()
        n = cfg.spec.plant.order
        p = 2 * n + int(cfg.ctrl.bias)
        fields = sample_names(p, cfg.ctrl.tuner != "gradient")
        if self.realtime:
            sources = [key.source_name for key in self.outputs_heard]
            fields += [f"age_{j}" for j in sources] + ["missed"]
            if cfg.impairments != "none":       # per-link losses of the impairment layer
                fields += [f"drops_{j}" for j in sources[1:]]
        self.codec_y = SampleCodec(name, ["y"])
        self.codec_e = SampleCodec(name, ["e"])
        self.codec_state = SampleCodec(name, fields)
        self.codec_batch = BatchCodec(name, fields)
        self.batch_size = batch_rounds(cfg.window)
        self.batch: list = []                  # state samples not yet sent to the recorder
        # publishers and how many subscribers each must have before time starts: the
        # coupling goes to the agents that listen, the batches to the recorder
        listeners = [k for k, w in cfg.out_weights.items() if w > 0 and k not in self.co_hosted]
        y_readers = len(listeners) if cfg.y_readers is None else cfg.y_readers
        self.pub_y = self.create_publisher(JointState, agent_y(agent_id), self.coupling_qos)
        self.pub_state = self.create_publisher(JointState, agent_state(agent_id), qos)
        self.pub_batch = self.create_publisher(JointState, agent_batch(agent_id), qos)
        self._publish_y = self.pub_y.handle.publish_raw     # raw bytes, no type dispatch
        self.live_state = False            # a live tool subscribes to /agent_<i>/state
        self.expected = [(self.pub_y, y_readers), (self.pub_batch, 1)]
        self.pub_e = None
        if laplacian:
            self.pub_e = self.create_publisher(JointState, agent_e(agent_id), self.coupling_qos)
            e_readers = len(set(cfg.in_weights) - self.co_hosted) if cfg.e_readers is None \
                else cfg.e_readers
            self.expected.append((self.pub_e, e_readers))
        self.pub_ready = self.create_publisher(String, READY, latched_qos())
        self.input_guards: dict[Input, InputGuard] = {}   # who may publish each input, how
        self.block_guards: dict[int, InputGuard] = {}
        self.subs: list = []
        self.created = time.monotonic()
        self.match_timer = steady_timer(self, 0.02, self._check_matched)

    @property
    def finished(self) -> bool:
        return self.driver is not None and self.driver.finished

    def serve(self, driver: RoundDriver) -> None:
        """Become the lead of ``driver``: subscribe to its remote inputs (one subscription
        per input and process), the leader's blocks, the start (realtime); run its timers."""
        self.driver = driver
        for slot, key in enumerate(driver.input_keys):
            self.subs.append(self._subscribe(key, slot))
        self.input_guards[LEADER_BLOCK_KEY] = self._block_guard(self.batch_size)
        self.subs.append(self.create_subscription(JointState, LEADER_BLOCK,
                                                  self._on_leader_block, data_qos(self.cfg.window),
                                                  raw=True))
        if self.realtime:
            self.create_subscription(Float64, START, self._on_start, latched_qos(1))
        self.tick_timer = None
        self.watchdog = steady_timer(self, 0.5, self._watch)
        self.idle_timer = steady_timer(self, IDLE_FLUSH_S,
                                       lambda: driver.flush_idle(IDLE_FLUSH_S))

    def _topic(self, key: Input) -> str:
        if key.sender == LEADER:
            return LEADER_BLOCK
        return agent_y(key.sender) if key.channel == "y" else agent_e(key.sender)

    def _subscribe(self, key: Input, slot: int):
        """Subscribe to an agent's y or e (``key``), checked by the guard of its sender, into
        the driver's input ``slot``."""
        topic, sender = self._topic(key), agent_node(key.sender)
        template = SampleCodec(sender, [key.channel]).encode(0, [0.0])
        guard = self.input_guards[key] = InputGuard(self.get_name(), topic, sender, template, 1)
        sample, put, dns = guard.sample, self.driver.put, self.delta_ns
        half = dns // 2

        def on_input(data):
            stamp, values = sample(data)   # the sender's layout, a valid stamp, finite values
            put(slot, (stamp + half) // dns, values[0])
        return self.create_subscription(JointState, topic, on_input, self.coupling_qos,
                                        raw=True)

    # -- start-up -------------------------------------------------------------------------
    def _check_matched(self):
        if self.started:
            return
        if not matched(self.expected, self.subs):    # the watchdog checks the publishers
            if time.monotonic() - self.created > START_TIMEOUT:
                raise NodeFailure(f"{self.get_name()}: not matched within {START_TIMEOUT:.0f} s: "
                                  + ", ".join(missing_matches(self.expected, self.subs)))
            return
        self.check_publishers()
        self.started = True
        self.match_timer.cancel()
        self.pub_ready.publish(String(data=self.get_name()))
        say(self, f"READY {self.get_name()}")
        if self.driver is not None and self.is_lead:
            self.driver.last_progress = time.monotonic()

    # -- inputs ---------------------------------------------------------------------------
    def check_publishers(self) -> None:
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
        """r and y_l of a block of rounds (netmrac.wire.batch), sent ahead of time."""
        if len(data) < HEADER_BYTES:         # no stamp to choose the block's guard by
            self._block_guard(self.batch_size).reject(f"{len(data)} bytes, no header")
        rounds = self.cfg.rounds
        k0 = round_of_stamp(stamp_ns(data), self.delta_ns)
        if not 0 <= k0 <= rounds:
            self._block_guard(self.batch_size).reject(
                f"a block from round {k0}, outside the run's rounds 0..{rounds}")
        values = self._block_guard(batch_end(k0, self.batch_size, rounds) + 1 - k0) \
            .check(data)                     # [r, y_l] of each round, one after the other
        self.driver.put_block(k0, zip(values[0::2], values[1::2]))

    # -- what the driver sends ------------------------------------------------------------
    def has_y_listeners(self) -> bool:
        return self.pub_y.get_subscription_count() > 0

    def has_e_listeners(self) -> bool:
        return self.pub_e is not None and self.pub_e.get_subscription_count() > 0

    def send_y(self, stamp: int, y: float) -> None:
        self._publish_y(self.codec_y.encode(stamp, (y,)))

    def send_e(self, stamp: int, e: float) -> None:
        self.pub_e.publish(self.codec_e.encode(stamp, (e,)))

    def start_batch(self) -> None:
        """A batch begins: is a live tool subscribed to /agent_<i>/state?"""
        self.live_state = self.pub_state.get_subscription_count() > 0

    def record(self, stamp: int, row) -> None:
        """Queue a round's state sample for the recorder (and a live tool)."""
        if self.live_state:
            self.pub_state.publish(self.codec_state.encode(stamp, row))
        self.batch.append(row)

    def send_batch(self, k: int) -> None:
        """Send the queued samples, the last of which is round ``k``."""
        if self.batch:
            first = k + 1 - len(self.batch)
            self.pub_batch.publish(self.codec_batch.encode(
                stamp_of_round(first, self.delta_ns), self.batch))
            self.batch = []

    def say(self, text: str) -> None:
        say(self, text)

    # -- realtime -------------------------------------------------------------------------
    def _on_start(self, msg):
        """Realtime: every node counts rounds from the leader's wall-clock start, so a node
        that was late (or starved) catches up instead of running behind its neighbours."""
        if self.tick_timer is not None:
            return
        driver = self.driver
        wait = driver.start(time.monotonic() - (time.time() - msg.data))
        # the ticks fire at this process's slot of the round boundaries: a timer started at a
        # random phase would take every round near the next boundary, and any jitter would
        # make it a miss
        time.sleep(wait)
        self.tick_timer = steady_timer(self, self.cfg.delta, driver.tick)
        # the held inputs no longer wake the node: the spin loop takes them when a timer of
        # this node fires, before its callback -- one wake-up per round, not one per input
        for sub in self.subs:
            setattr(sub, PASSIVE, True)
        entities_changed()
        driver.tick()

    # -- watchdog and shutdown ------------------------------------------------------------------
    def _watch(self):
        for node in self.driver.members:
            if not node.finished:
                node.check_publishers()
        self.driver.watch(self._topic)

    def flush(self):
        """Send what the recorder has not got yet (also after a failure), wait for the acks."""
        if self.driver is not None:
            self.send_batch(self.driver.round if self.finished else self.driver.round - 1)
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
    """The agent nodes of one process and their drivers: one for a stepped group, one per
    agent otherwise (netmrac.agent.rounds.process_groups)."""
    nodes = {i: AgentNode(i, hosted=ids) for i in ids}
    first = nodes[ids[0]].cfg
    for group in process_groups(ids, first.mode, first.impairments):
        members = [nodes[i] for i in group]
        check_same_config(members)
        lead = members[0]
        links = None if lead.cfg.impairments == "none" else agent_links(
            lead.cfg.impairments, lead.cfg.agent_id, in_neighbours=lead.in_neighbours,
            hears_leader=lead.hears_leader, out_neighbours=lead.out_neighbours,
            delta=lead.cfg.delta)
        driver = RoundDriver(members, make_core([n.cfg for n in members]), links=links,
                             start_timeout=START_TIMEOUT)
        for node in members:
            node.driver = driver
        lead.serve(driver)
    if first.mode == "realtime":
        take_realtime_priority(nodes[ids[0]])
    return list(nodes.values())


if __name__ == "__main__":
    run_cli(main)
