"""Small pieces every netmrac node shares: parameters as a dict, matching checks, clean spin."""
from __future__ import annotations

import os
import sys
import time
from typing import Callable, Iterable

from netmrac_graph.errors import NetmracError


ROS_BUILTIN_PARAMETERS = ("use_sim_time", "start_type_description_service")


def parameters_of(node) -> dict:
    """The parameters given to ``node`` by its params file (rclpy's built-in ones left out)."""
    return {name: p.value for name, p in node.get_parameters_by_prefix("").items()
            if name not in ROS_BUILTIN_PARAMETERS}


def matched(publishers: Iterable[tuple[object, int]], subscriptions: Iterable[object]) -> bool:
    """Each publisher has at least its expected subscribers and each subscription a publisher."""
    return all(p.get_subscription_count() >= n for p, n in publishers) and all(
        s.get_publisher_count() >= 1 for s in subscriptions)


def missing_matches(publishers, subscriptions) -> list[str]:
    """Topic names still waiting for a match (for the start-up timeout message)."""
    out = [f"{p.topic_name} ({p.get_subscription_count()}/{n} subscribers)"
           for p, n in publishers if p.get_subscription_count() < n]
    return out + [f"{s.topic_name} (no publisher)" for s in subscriptions
                  if s.get_publisher_count() < 1]


class NodeFailure(NetmracError):
    """A node ends the run: timeout, divergence, bad parameters. Exit code 3."""

    exit_code = 3


def spin_until(executor, done: Callable[[], bool], timeout_sec: float = 0.1) -> None:
    """Spin ``executor`` until ``done()``."""
    while not done():
        executor.spin_once(timeout_sec=timeout_sec)


def run_nodes(make_nodes: Callable[[], list], args=None, *, name: str = "netmrac") -> None:
    """rclpy.init, build nodes, spin them single-threaded until all are finished, shut down.

    Each node has ``finished`` (bool) and may raise :class:`NodeFailure` or ConfigError from a
    callback; a message is printed on one line and the process exits non-zero. SIGINT/SIGTERM
    end rclpy's spin in several ways (KeyboardInterrupt, ExternalShutdownException, RCLError):
    all of them lead to a clean shutdown with exit code 130.
    """
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    try:
        from rclpy._rclpy_pybind11 import RCLError
    except ImportError:  # pragma: no cover
        RCLError = RuntimeError
    code = 0
    nodes: list = []
    rclpy.init(args=args)
    try:
        nodes = make_nodes()
        finished = lambda: all(n.finished for n in nodes)  # noqa: E731
        if os.environ.get("NETMRAC_EXECUTOR") == "single":
            executor = SingleThreadedExecutor()
            for node in nodes:
                executor.add_node(node)
            spin_until(executor, finished)
        else:
            from .waitloop import spin_until as spin_waitset
            spin_waitset(nodes, finished, rclpy.get_default_context())
        for node in nodes:
            node.flush()
    except NetmracError as exc:
        for node in nodes:           # deliver what was published before the failure
            try:
                node.flush()
            except Exception:  # noqa: BLE001 - reporting the failure matters more
                pass
        print(f"error: {exc}", file=sys.stderr, flush=True)
        code = exc.exit_code
    except (KeyboardInterrupt, ExternalShutdownException, RCLError):
        code = 130
    finally:
        for node in nodes:
            try:
                node.close()
                node.destroy_node()
            except Exception:  # noqa: BLE001 - shutting down anyway
                pass
        rclpy.try_shutdown()
    sys.exit(code)


def wait_acked(publishers, timeout_s: float = 2.0) -> None:
    """Give reliable publishers time to deliver their last samples before the node exits."""
    from rclpy.duration import Duration

    deadline = time.monotonic() + timeout_s
    for pub in publishers:
        left = max(0.0, deadline - time.monotonic())
        pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9)))
