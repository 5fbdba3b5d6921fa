"""A lean single-threaded spin loop for netmrac nodes: one wait set, drain every ready input.

rclpy's executors rebuild their wait set and run a generator per callback; on these 2-core
machines that overhead dominates a lockstep round (docs/decisions.md). This loop keeps the
entities of its nodes in plain lists (looked up again only every :data:`REFRESH_S` or when a
netmrac timer is created, :func:`entities_changed`), re-adds them to one wait set per wake-up
(rcl's wait sets forget what was not ready), asks the wait set which entries are ready by
index, takes every queued message of a ready subscription (raw or typed, as it was created)
and calls its callback, and calls due timers. It uses rclpy's own wait-set binding (the calls
``rclpy.executors`` makes), so it is tied to the pinned rclpy version; set
``NETMRAC_EXECUTOR=single`` (or ``events``) to fall back to rclpy's SingleThreadedExecutor
(or its EventsExecutor).
"""
from __future__ import annotations

import time
from typing import Callable

from rclpy.executors import ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

MAX_WAIT_NS = 100_000_000     # wake at least every 100 ms to notice a shutdown
REFRESH_S = 0.5               # how often the subscriptions, timers, services are looked up again
SERVICE_PERIOD_S = 0.05       # how often the parameter services join the wait set
PASSIVE = "netmrac_passive"
"""A subscription with this attribute set true does not wake the loop: it is drained when a
timer of its node fires, before the timer's callback (a real-time node takes its held inputs
at its tick; in a group, only the ticking node's inputs are taken)."""

_CHANGED = [False]


def entities_changed() -> None:
    """Tell a running loop that a node created or cancelled a timer or marked a subscription
    :data:`PASSIVE`: it looks its entities up again before its next wait."""
    _CHANGED[0] = True


def spin_until(nodes: list, done: Callable[[], bool], context, *,
               min_period_s: float = 0.0) -> None:
    """Serve ``nodes`` until ``done()``; raise ExternalShutdownException on shutdown.

    ``done()`` is asked before the first wait and after every wake-up that ran a callback.
    ``min_period_s`` > 0 lets at least that long pass between two wake-ups, so that a node off
    the critical path (the recorder) takes its messages in batches instead of one by one (it then drains every
    ready subscription; otherwise each wake-up takes one message per ready subscription).

    The parameter services (``ros2 param``; seven per node) join the wait set at most every
    :data:`SERVICE_PERIOD_S` -- they nearly double the cost of a wait
    (``benchmarks/bench_node_path.py``); a request then waits at most about
    :data:`MAX_WAIT_NS`. A subscription marked :data:`PASSIVE` is left out of the wait set and
    drained when a timer of its node fires, just before the timer's callback.
    """
    monotonic, sleep = time.monotonic, time.sleep
    ok = context.ok
    wait_sets: dict[tuple, object] = {}
    subs: list = []          # (handle, take, msg_type, raw, callback)
    timers: list = []        # (timer, handle, passive subscriptions of its node)
    services: list = []      # (service, handle)
    refresh_at = services_at = woke = 0.0
    drain = min_period_s > 0
    if done():
        return
    while True:
        now = monotonic()
        if now >= refresh_at or _CHANGED[0]:
            _CHANGED[0] = False
            refresh_at = now + REFRESH_S
            subs, timers = [], []
            for n in nodes:
                passive = []          # this node's inputs that its timers take
                for s in n.subscriptions:
                    entry = (s.handle, s.handle.take_message, s.msg_type, s.raw, s.callback)
                    (passive if getattr(s, PASSIVE, False) else subs).append(entry)
                timers += [(t, t.handle, passive) for t in n.timers if not t.is_canceled()]
            services = [(s, s.handle) for n in nodes for s in n.services]
            sub_handles = [entry[0] for entry in subs]
            timer_handles = [entry[1] for entry in timers]
        with_services = bool(services) and now >= services_at
        shape = (len(subs), len(timers), len(services) if with_services else 0)
        wait_set = wait_sets.get(shape)
        if wait_set is None:
            wait_set = wait_sets[shape] = _rclpy.WaitSet(shape[0], 0, shape[1], 0, shape[2], 0,
                                                         context.handle)
        if min_period_s and now - woke < min_period_s:
            sleep(min_period_s - (now - woke))
        wait_set.clear_entities()
        add = wait_set.add_subscription
        for handle in sub_handles:
            add(handle)
        add = wait_set.add_timer
        for handle in timer_handles:
            add(handle)
        if with_services:
            services_at = now + SERVICE_PERIOD_S
            add = wait_set.add_service
            for _, handle in services:
                add(handle)
        wait_set.wait(MAX_WAIT_NS)
        woke = monotonic()
        if not ok():
            raise ExternalShutdownException()
        ready = wait_set.is_ready
        ran = False
        for index, (t, handle, passive) in enumerate(timers):
            if ready("timer", index) and handle.is_timer_ready():
                for _, take, msg_type, raw, callback in passive:     # held inputs
                    while (taken := take(msg_type, raw)) is not None:
                        callback(taken[0])
                handle.call_timer()
                t.callback()
                ran = True
        if with_services:
            for index, (srv, handle) in enumerate(services):
                if ready("service", index):
                    request, header = handle.service_take_request(srv.srv_type.Request)
                    if header is not None:
                        srv.send_response(srv.callback(request, srv.srv_type.Response()),
                                          header)
        for index, (_, take, msg_type, raw, callback) in enumerate(subs):
            # one message per ready subscription and wake-up: the wait set is level
            # triggered, so a queue with more wakes the next wait at once, and in lockstep a
            # ready queue mostly holds one message (draining it would cost a take that
            # finds nothing, every round)
            if ready("subscription", index):
                taken = take(msg_type, raw)
                while taken is not None:
                    callback(taken[0])
                    ran = True
                    taken = take(msg_type, raw) if drain else None
        if ran and done():
            return
