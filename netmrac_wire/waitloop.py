"""A lean single-threaded spin loop for netmrac nodes: one wait set, drain every ready input.

rclpy's executors rebuild their wait set and run a generator per callback; on these 2-core
machines that overhead dominates a lockstep round (docs/lockstep-study.md: ~3x the CPU per
message). This loop waits on all subscriptions and timers of the given nodes, then takes every
queued message of each ready subscription (raw or typed, as the subscription was created) and
calls its callback, and calls due timers. It uses rclpy's own wait-set binding (the calls
``rclpy.executors`` makes), so it is tied to the pinned rclpy version; set
``NETMRAC_EXECUTOR=single`` to fall back to the SingleThreadedExecutor.
"""
from __future__ import annotations

from typing import Callable

from rclpy.executors import ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

MAX_WAIT_NS = 100_000_000     # wake at least every 100 ms to notice a shutdown


def spin_until(nodes: list, done: Callable[[], bool], context) -> None:
    """Serve ``nodes`` until ``done()``; raise ExternalShutdownException on shutdown."""
    shape = None
    wait_set = None
    while not done():
        subs = [s for n in nodes for s in n.subscriptions]
        timers = [t for n in nodes for t in n.timers if not t.is_canceled()]
        if shape != (len(subs), len(timers)):
            shape = (len(subs), len(timers))
            wait_set = _rclpy.WaitSet(len(subs), 0, len(timers), 0, 0, 0, context.handle)
        wait_set.clear_entities()
        for s in subs:
            wait_set.add_subscription(s.handle)
        for t in timers:
            wait_set.add_timer(t.handle)
        wait_set.wait(MAX_WAIT_NS)
        if not context.ok():
            raise ExternalShutdownException()
        ready_timers = wait_set.get_ready_entities("timer")
        for t in timers:
            if t.handle.pointer in ready_timers and t.handle.is_timer_ready():
                t.handle.call_timer()
                t.callback()
        ready_subs = wait_set.get_ready_entities("subscription")
        for s in subs:
            if s.handle.pointer in ready_subs:
                take = s.handle.take_message
                while (taken := take(s.msg_type, s.raw)) is not None:
                    s.callback(taken[0])
