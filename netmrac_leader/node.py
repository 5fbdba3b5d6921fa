"""``leader``: simulates W_l(s) driven by r(t) and publishes r and y_l every round.

Start by hand: ``python -m netmrac.leader.node --ros-args --params-file FILE``.
Time starts when every node named in ``ready_nodes`` has announced itself on /netmrac/ready
(each does so once all its publishers and subscriptions are matched) -- wherever it runs.
Sync mode: r and y_l are open-loop, so they go out ahead of time in blocks of rounds on
/netmrac/leader_block (netmrac.wire.batch), and a block only while its last round is <=
(recorder's last complete round) + window, so nothing outruns the recorder. /leader/r,
/leader/y and /clock (the simulation time) are published per round for live tools whenever one
subscribes. Realtime mode: a wall-clock timer at 1/Delta; the blocks go out one block ahead
of the wall clock (the agents take round k's r and y_l at their tick k).
"""
from __future__ import annotations

import time

import numpy as np

import netmrac.wire.preflight  # noqa: F401,I001 - the ROS environment, before rclpy loads
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Int64, String

from netmrac.model.defaults import MAX_TIMEOUT, MAX_WINDOW
from netmrac.wire import CLOCK, LEADER_BLOCK, LEADER_R, LEADER_Y, PROGRESS, READY, START
from netmrac.wire.batch import BatchCodec, ClockCodec, batch_end, batch_rounds
from netmrac.wire.codec import SampleCodec
from netmrac.wire.node_tools import (SIM_TIME_REFUSED, NodeFailure, ParamDoc,
                                     describe_parameters, matched, missing_matches,
                                     parameters_of, run_nodes, say, steady_timer, wait_acked)
from netmrac.wire.qos import data_qos, latched_qos
from netmrac.wire.timeline import delta_ns, stamp_of_round

from netmrac.leader.model import LeaderModel
from netmrac.leader.params import leader_config

START_TIMEOUT = 90.0
PROGRESS_EVERY = 2.0   # s between progress lines on stdout

PARAMETERS = {
    "mode": ParamDoc("sync (lockstep rounds) | realtime (wall-clock timer at 1/delta)"),
    "m": ParamDoc("number of followers"),
    "ready_nodes": ParamDoc("nodes that must announce themselves on /netmrac/ready before "
                            "time starts"),
    "leader.num": ParamDoc("numerator of the leader model W_l(s), highest power first (Eq. 2)"),
    "leader.den": ParamDoc("monic, stable denominator of W_l(s), highest power first"),
    "reference.kind": ParamDoc("step | square | sine | sines"),
    "reference.amplitude": ParamDoc("amplitude of r(t) (step, square, sine)"),
    "reference.offset": ParamDoc("constant added to r(t)"),
    "reference.start": ParamDoc("s at which a step starts, >= 0", 0.0),
    "reference.period": ParamDoc("period of a square wave in s, > 0", 0.0),
    "reference.amplitudes": ParamDoc("amplitudes of the sines components"),
    "reference.frequencies_hz": ParamDoc("frequencies in Hz of the sine(s) components"),
    "reference.phases": ParamDoc("phases in rad of the sine(s) components"),
    "timing.dt": ParamDoc("RK4 step in s, > 0", 0.0),
    "timing.delta": ParamDoc("communication period Delta in s, a multiple of timing.dt", 0.0),
    "timing.rounds": ParamDoc("rounds K of the run (T = K delta)", 1),
    "r_subscribers": ParamDoc("subscribers the leader's r must have before time starts", 0),
    "y_subscribers": ParamDoc("subscribers the leader's y_l must have before time starts", 0),
    "sync.window": ParamDoc("rounds the leader may run ahead of the recorder's progress", 1,
                            MAX_WINDOW),
    "sync.timeout": ParamDoc("s; the leader fails the run after twice this without progress, "
                             "> 0", 0.0, MAX_TIMEOUT),
}
"""The descriptors ``ros2 param describe leader NAME`` shows (ranges: the validators')."""


class LeaderNode(Node):
    def __init__(self):
        super().__init__("leader", automatically_declare_parameters_from_overrides=True)
        params = parameters_of(self, sim_time_refused=SIM_TIME_REFUSED["leader"])
        self.cfg = cfg = leader_config(params)
        describe_parameters(self, PARAMETERS)
        self.model = LeaderModel(cfg.tf, cfg.reference, cfg.dt)
        self.delta_ns = delta_ns(cfg.delta)
        self.finished = False
        qos = data_qos(cfg.window)
        self.pub_r = self.create_publisher(JointState, LEADER_R, qos)
        self.pub_y = self.create_publisher(JointState, LEADER_Y, qos)
        self.pub_clock = self.create_publisher(Clock, CLOCK, qos)
        self.pub_start = self.create_publisher(Float64, START, latched_qos(1))
        self.pub_block = self.create_publisher(JointState, LEADER_BLOCK, qos)
        self.codec_block = BatchCodec("leader", ["r", "y"])
        self.batch = batch_rounds(cfg.window)
        self.block: list[list[float]] = []     # rounds computed and not yet sent in a block
        self.coming: list[tuple[float, float]] = []   # (r, y_l) of the next rounds, last first
        self.codec_r = SampleCodec("leader", ["r"])
        self.codec_y = SampleCodec("leader", ["y"])
        self.codec_clock = ClockCodec()
        self.ready: set[str] = set()
        self.create_subscription(String, READY, self._on_ready, latched_qos())
        self.sync = cfg.mode == "sync"
        self.progress = -1
        self.subs = []
        if self.sync:
            self.subs.append(self.create_subscription(Int64, PROGRESS, self._on_progress,
                                                      latched_qos(10)))
        # who needs r needs the blocks (every agent and the recorder)
        self.expected = [(self.pub_block, cfg.r_subscribers)]
        self.next_round = 0
        self.started = False
        self.created = time.monotonic()
        self.last_change = time.monotonic()
        self.last_print = 0.0
        self.t_start = None
        self.timer = steady_timer(self, 0.02, self._check_start)

    def _on_ready(self, msg):
        self.ready.add(msg.data)

    def _on_progress(self, msg):
        if msg.data > self.progress:
            self.progress = msg.data
            self.last_change = time.monotonic()
            self._publish_allowed()

    def _check_start(self):
        if self.started:
            self._watch()
            return
        waiting = [n for n in self.cfg.ready_nodes if n not in self.ready]
        if waiting or not matched(self.expected, self.subs):
            if time.monotonic() - self.created > START_TIMEOUT:
                what = waiting and f"no ready message from {', '.join(waiting)}"
                raise NodeFailure(f"leader: run did not start within {START_TIMEOUT:.0f} s: "
                                  f"{what or ', '.join(missing_matches(self.expected, self.subs))}")
            return
        self.started = True
        self.t_start = time.monotonic()
        self.last_change = self.t_start
        say(self, f"READY leader: all {len(self.cfg.ready_nodes)} nodes matched, time starts")
        self.timer.cancel()
        if self.sync:
            self._publish_allowed()
            self.timer = steady_timer(self, 0.5, self._watch)
        else:
            self.pub_start.publish(Float64(data=time.time() - (time.monotonic() - self.t_start)))
            self.timer = steady_timer(self, self.cfg.delta, self._publish_due)
            self._publish_due()

    def _publish_round(self, live: tuple = (True, True, False)):
        """Compute round k, publish r, y_l, /clock per round as ``live`` says, queue it for a
        block (sent once the block is whole)."""
        if self.next_round > self.cfg.rounds:
            self.finished = True
            return
        k = self.next_round
        stamp = stamp_of_round(k, self.delta_ns)
        if not self.coming:          # r and y_l of the rest of this block, computed at once
            end = batch_end(k, self.batch, self.cfg.rounds)
            ys = self.model.outputs_every(end + 1 - k, self.cfg.substeps,
                                          past_last=end < self.cfg.rounds)
            rs = self.cfg.reference(np.arange(k, end + 1) * self.cfg.delta)
            self.coming = list(zip(rs.tolist(), ys.tolist()))[::-1]
        r, y = self.coming.pop()
        if live[0]:
            self.pub_r.publish(self.codec_r.encode(stamp, [r]))
        if live[1]:
            self.pub_y.publish(self.codec_y.encode(stamp, [y]))
        if live[2]:
            self.pub_clock.publish(self.codec_clock.encode(stamp))
        self.block.append([r, y])
        if k == batch_end(k, self.batch, self.cfg.rounds):
            self.pub_block.publish(self.codec_block.encode(
                stamp_of_round(k + 1 - len(self.block), self.delta_ns), self.block))
            self.block = []
        self.next_round += 1
        now = time.monotonic()
        if now - self.last_print > PROGRESS_EVERY:
            self.last_print = now
            rate = k / max(now - self.t_start, 1e-9)
            say(self, f"progress: round {k}/{self.cfg.rounds} ({rate:.0f} rounds/s)")

    def _publish_due(self):
        """Realtime: send every block that starts within one block of the wall clock's round
        (r and y_l are open-loop: an agent has round k's values at its tick k)."""
        due = int((time.monotonic() - self.t_start) / self.cfg.delta)
        live = tuple(pub.get_subscription_count() > 0
                     for pub in (self.pub_r, self.pub_y, self.pub_clock))
        while not self.finished and self.next_round <= due + self.batch:
            self._publish_round(live[:2] + (False,))

    def _publish_allowed(self):
        """Sync: send every whole block that ends within the window of the recorder's progress
        (the per-round topics only when a live tool listens)."""
        allowed = self.progress + self.cfg.window
        live = tuple(pub.get_subscription_count() > 0
                     for pub in (self.pub_r, self.pub_y, self.pub_clock))
        while self.next_round <= self.cfg.rounds and \
                batch_end(self.next_round, self.batch, self.cfg.rounds) <= allowed:
            self._publish_round(live)
        if self.progress >= self.cfg.rounds:
            self.finished = True

    def _watch(self):
        # twice the nodes' timeout: the recorder or an agent names the silent topic first
        if self.sync and time.monotonic() - self.last_change > 2 * self.cfg.timeout:
            raise NodeFailure(f"leader: the recorder reported no progress for "
                              f"{2 * self.cfg.timeout:g} s (last complete round {self.progress})")

    def flush(self):
        wait_acked([self.pub_block, self.pub_r, self.pub_y, self.pub_clock])
        if self.t_start is not None:
            wall = time.monotonic() - self.t_start
            say(self, f"leader: {self.cfg.rounds} rounds in {wall:.2f} s "
                f"({self.cfg.rounds / max(wall, 1e-9):.0f} rounds/s)")

    def close(self):
        pass


def main(argv=None) -> None:
    run_nodes(lambda: [LeaderNode()], args=argv, names=["leader"])


if __name__ == "__main__":
    main()
