#!/usr/bin/env python3
"""Where an agent's round goes in Python: the hot per-round path of one node, without DDS.

Builds one real ``AgentNode`` (agent 5 of the m = 13 star, Delta = dt = 1 ms, in a reserved
ROS domain, nothing subscribed) and feeds it round after round the bytes its subscriptions
would take: the leader's blocks and the two neighbours' y samples. Prints the CPU time, per round:

* ``core.step`` alone (the mathematics: Eqs. 13-22 and one RK4 step), the generated
  straight-line core the node uses and the numpy FollowerSet it is generated from, hot and
  cold (each call after a sweep over 32 MB, as when other processes ran on the core between
  two rounds: in a run with a process per agent every round starts cold);
* the same round of all 13 agents as one set (a process of ``--group 13``);
* the node's whole path (guards, inbox, the step, y publish, batches to the recorder) and the
  same path with the step stubbed out;
* one wake-up of the spin loop's wait set (netmrac.wire.waitloop) with and without the seven
  parameter services of a node.

A sync run costs several times this per agent and round (docs/performance.md): the rest is
the cross-process path (UDP, Fast DDS threads, wake-ups on 2 cores), which this leaves out.

Usage: ``.venv/bin/python benchmarks/bench_node_path.py [--rounds N]``
"""
from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

import netmrac as nm
from netmrac.agent.params import agent_configs, agent_parameters, without_empty_lists
from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import run_cli
from netmrac.graph.generators import make_graph
from netmrac.launch.domains import reserve_domain
from netmrac.launch.environment import child_environment
from netmrac.wire.batch import BatchCodec, batch_rounds
from netmrac.wire.codec import SampleCodec
from netmrac.wire.timeline import delta_ns, stamp_of_round

AGENT = 5


def per_call_us(fn, n: int) -> float:
    """CPU time of one call (process time: a wait that yields the core costs nothing)."""
    t0 = time.process_time()
    for _ in range(n):
        fn()
    return (time.process_time() - t0) / n * 1e6


def cold_per_call_us(fn, n: int, sweep_mb: int = 32) -> float:
    """CPU time of one call of ``fn`` made after a sweep over ``sweep_mb`` MB (caches cold);
    the sweep itself is not counted."""
    memory = np.ones(sweep_mb * (1 << 20) // 8)
    lines = memory[::8]                  # one float per 64-byte cache line
    total = 0
    for _ in range(n):
        lines += 1.0
        t0 = time.thread_time_ns()
        fn()
        total += time.thread_time_ns() - t0
    return total / n / 1e3


def main() -> int:
    parser = ArgumentParser(prog="bench_node_path.py", description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=4000)
    args = parser.parse_args()
    n = args.rounds
    scenario = nm.load_scenario("default").with_(
        graph=make_graph("star", 13),
        timing={"dt": 0.001, "delta": 0.001, "duration": (n + 10) * 0.001})
    with tempfile.TemporaryDirectory(prefix="netmrac-bench-") as tmp, reserve_domain() as domain:
        os.environ.update(child_environment(domain.domain_id, log_dir=Path(tmp) / "ros-log"))
        params = Path(tmp) / "agent.yaml"
        params.write_text(yaml.safe_dump({f"agent_{AGENT}": {"ros__parameters": without_empty_lists(
            agent_parameters(scenario, AGENT))}}))
        import rclpy
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        from netmrac.agent.group import GroupCore
        from netmrac.agent.node import hosted_nodes
        from netmrac.agent.straight_line import StraightLineCore

        rclpy.init(args=["bench", "--ros-args", "--params-file", str(params)])
        try:
            configs = agent_configs(scenario, [AGENT])
            core, numpy_core = StraightLineCore(configs), GroupCore(configs)
            y_nb = [0.1] * len(core.remote_y)
            print(f"agent {AGENT} of the m = 13 star: hears {core.remote_y} and the leader, "
                  f"{core.set.nq} states, {n} rounds")
            step_us = per_call_us(lambda: core.step(0.5, y_nb, 0.3), n)
            cold_step_us = cold_per_call_us(lambda: core.step(0.5, y_nb, 0.3), n // 4)
            numpy_us = per_call_us(lambda: numpy_core.step(0.5, y_nb, 0.3), n)
            cold_numpy_us = cold_per_call_us(lambda: numpy_core.step(0.5, y_nb, 0.3), n // 4)
            # the same round for all 13 agents of one process (--group 13)
            group = StraightLineCore(agent_configs(scenario, scenario.graph.agent_ids))
            group_us = per_call_us(lambda: group.step(0.5, [], 0.3), n)

            (node,) = hosted_nodes([AGENT])
            node.started = True
            driver = node.driver
            dns, size = delta_ns(scenario.timing.delta), batch_rounds(node.cfg.window)
            leader = BatchCodec("leader", ["r", "y"])
            codecs = [SampleCodec(f"agent_{j}", ["y"]) for j in driver.core.remote_y]
            inputs = {s.topic_name: s.callback for s in node.subs}
            on_block = inputs["/netmrac/leader_block"]
            on_y = [inputs[f"/agent_{j}/y"] for j in driver.core.remote_y]
            feed = []
            for k in range(n):
                if k % size == 0:
                    rows = min(size, driver.rounds + 1 - k)
                    feed.append((on_block, leader.encode(stamp_of_round(k, dns),
                                                         [[0.5, 0.3]] * rows)))
                feed += [(cb, c.encode(stamp_of_round(k, dns), [0.1]))
                         for cb, c in zip(on_y, codecs)]

            def play():
                for callback, data in feed:
                    callback(data)

            path_us = per_call_us(play, 1) / n
            sample = core.step(0.5, y_nb, 0.3, advance=False)
            driver.core.step = lambda *_, advance=True, **__: sample
            driver.round, driver.finished = 0, False
            driver.ahead.clear(), driver.y_in.clear()
            stub_us = per_call_us(play, 1) / n

            subs = [s.handle for s in node.subscriptions]
            for t in node.timers:          # a due timer would end every wait at once
                t.cancel()
            timers = [node.create_timer(3600.0, lambda: None).handle for _ in range(2)]
            services = [s.handle for s in node.services]

            def waits(with_services: bool):
                ws = _rclpy.WaitSet(len(subs), 0, len(timers), 0,
                                    len(services) if with_services else 0, 0,
                                    node.context.handle)

                def wake():
                    ws.clear_entities()
                    for h in subs:
                        ws.add_subscription(h)
                    for h in timers:
                        ws.add_timer(h)
                    if with_services:
                        for h in services:
                            ws.add_service(h)
                    ws.wait(0)
                    for i in range(len(subs)):
                        ws.is_ready("subscription", i)
                    for i in range(len(timers)):
                        ws.is_ready("timer", i)
                return per_call_us(wake, n)
            wait_plain, wait_services = waits(False), waits(True)
            node.destroy_node()
        finally:
            rclpy.shutdown()
    rows = [("core.step, straight line (the node's)", step_us),
            ("  with cold caches (after a 32 MB sweep)", cold_step_us),
            ("core.step, numpy FollowerSet (the reference)", numpy_us),
            ("  with cold caches (after a 32 MB sweep)", cold_numpy_us),
            ("straight-line step, all 13 agents of a process", group_us),
            ("  per agent", group_us / 13),
            ("node path per round, with the step", path_us),
            ("node path per round, step stubbed", stub_us),
            (f"one wake-up, {len(subs)} subscriptions + {len(timers)} timers", wait_plain),
            (f"  the same + {len(services)} parameter services", wait_services)]
    for label, us in rows:
        print(f"{label:50s} {us:8.1f} us")
    assert np.isfinite([us for _, us in rows]).all()
    return 0


if __name__ == "__main__":
    run_cli(main)
