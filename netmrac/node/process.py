"""A netmrac node process from start to exit: build the nodes, serve them, stop cleanly.

:func:`run_nodes` is the ``main`` of every node process (agent, leader, recorder): it checks
the params files and the environment, initialises rclpy, builds the nodes, serves them with
netmrac's wait-set loop (or an rclpy executor, :data:`EXECUTOR_VARIABLE`) until all are
finished, delivers what they published and exits with a code the launcher understands.
SIGINT and SIGTERM stop the process at a safe point, SIGHUP (and the launcher's death) too;
a hung teardown is cut short after :data:`EXIT_GRACE` s.
"""
from __future__ import annotations

import os
import signal
import sys
import threading
import time
from typing import Callable

from netmrac.base.errors import ConfigError, NetmracError, quote
from netmrac.node.console import CREATED_LINE, FINISHED_LINE, quiet_console_logs, say
from netmrac.node.environment import check_ros_environment
from netmrac.node.parameters import build_nodes, check_ros_args, with_params_file


EXIT_GRACE = 10.0    # s the rclpy teardown of a finished node may take before it is cut short


HANG_VARIABLE = "NETMRAC_TEST_HANG_AT_START"
"""Test hook: ``agent_2`` (or ``agent_2:1``, only on the first start attempt; several comma
separated) makes that node's process sleep forever before creating its node."""


HANG_AT_EXIT_VARIABLE = "NETMRAC_TEST_HANG_AT_EXIT"
"""Test hook: ``agent_2`` makes that process, once finished, block SIGINT and SIGTERM and sleep
forever instead of tearing down (what a teardown spinning in C with the GIL held looks like)."""


LAUNCHER_PID_VARIABLE = "NETMRAC_LAUNCHER_PID"
"""Set by the launcher's supervisor: the pid of the launcher. A node process started with it
asks the kernel for SIGHUP when the launcher dies (``PR_SET_PDEATHSIG``) and then stops like
on SIGINT, so a run never outlives its launcher (the recorder finalises the bag first)."""


_ENDING: dict[str, str] = {}


def end_reason() -> str | None:
    """Why :func:`run_nodes` is ending the process (None while it runs): ``"finished"``,
    ``"failed: <message>"``, ``"launcher died (parent-death signal)"``, ``"got SIGHUP"`` or
    ``"stopped by SIGINT or SIGTERM"``. Read by a node's ``close()`` (the recorder's end record)."""
    return _ENDING.get("reason")


_SPINNING: dict[str, bool] = {"now": False}
"""True while :func:`run_nodes` serves its nodes (the spin loop, then the final flush)."""


def _on_stop_signal(signum: int, frame: object) -> None:
    """SIGINT, SIGTERM (and SIGHUP, :func:`_on_sighup`) stop the process at a safe point.

    While the nodes are served the rclpy context is shut down, and the spin loop ends at its
    next look (ExternalShutdownException; the process then flushes and exits 130). Python's
    default -- which rclpy keeps -- raises KeyboardInterrupt between any two statements: in
    the middle of a bag write, say, leaving a record half written in a bag that is then
    closed as whole. Before that (start-up, which may hang in DDS) KeyboardInterrupt is raised
    at once; in the teardown the stop signals are ignored (the recorder closes its bag).
    """
    if not _SPINNING["now"]:
        raise KeyboardInterrupt
    import rclpy
    rclpy.try_shutdown()


def install_stop_handlers() -> None:
    """:func:`_on_stop_signal` for SIGINT and SIGTERM (after ``rclpy.init``, replacing the
    handlers it installs: they let Python raise KeyboardInterrupt anywhere)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _on_stop_signal)


def _on_sighup(signum: int, frame: object) -> None:
    """SIGHUP (the launcher's parent-death signal, or a hang-up) stops the process like SIGINT
    (:func:`_on_stop_signal`), naming why in the run's ending."""
    launcher = os.environ.get(LAUNCHER_PID_VARIABLE, "")
    # the death signal comes as the launcher's forking thread exits, which may be a moment
    # before the whole launcher is gone and this process is re-parented: wait for it briefly
    deadline = time.monotonic() + 1.0
    while launcher.isdigit() and os.getppid() == int(launcher) and time.monotonic() < deadline:
        time.sleep(0.01)
    gone = launcher.isdigit() and os.getppid() != int(launcher)
    _ENDING.setdefault("signal", "launcher died (parent-death signal)" if gone else "got SIGHUP")
    _on_stop_signal(signum, frame)


def watch_launcher() -> None:
    """Stop this process (SIGHUP, see :func:`_on_sighup`) when the launcher that started it dies.

    Only with :data:`LAUNCHER_PID_VARIABLE` set; uses ``prctl(PR_SET_PDEATHSIG, SIGHUP)``
    (Linux) and checks that the launcher did not die before the request was made. The kernel
    sends the signal when the launcher *thread* that started this process ends, so the
    launcher starts its children from its main thread.
    """
    launcher = os.environ.get(LAUNCHER_PID_VARIABLE, "")
    signal.signal(signal.SIGHUP, _on_sighup)
    if not launcher.isdigit():
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGHUP), 0, 0, 0)        # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):
        return
    if os.getppid() != int(launcher):                     # the launcher is gone already
        os.kill(os.getpid(), signal.SIGHUP)


def spin_until(executor, done: Callable[[], bool], timeout_sec: float = 0.1) -> None:
    """Spin ``executor`` until ``done()`` (ExternalShutdownException once its context is shut
    down, e.g. by SIGHUP: see :func:`_on_sighup`)."""
    from rclpy.executors import ExternalShutdownException

    while not done():
        if not executor.context.ok():
            raise ExternalShutdownException()
        executor.spin_once(timeout_sec=timeout_sec)


def hang_if_requested(names, variable: str = HANG_VARIABLE) -> None:
    """The :data:`HANG_VARIABLE` / :data:`HANG_AT_EXIT_VARIABLE` test hooks (see there)."""
    attempt = int(os.environ.get("NETMRAC_ATTEMPT", "1") or 1)
    for item in filter(None, os.environ.get(variable, "").split(",")):
        who, _, upto = item.strip().partition(":")
        if who in names and (not upto or attempt <= int(upto)):
            if variable == HANG_AT_EXIT_VARIABLE:
                signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
            while True:
                time.sleep(3600)


EXECUTOR_VARIABLE = "NETMRAC_EXECUTOR"


EXECUTORS = ("waitset", "single", "events")
"""What serves a process's nodes: netmrac's wait-set loop (netmrac.node.waitloop, the
default), rclpy's SingleThreadedExecutor or its EventsExecutor (docs/decisions.md)."""


def executor_kind() -> str:
    """:data:`EXECUTOR_VARIABLE` checked: one of :data:`EXECUTORS` (unset or empty: waitset)."""
    text = os.environ.get(EXECUTOR_VARIABLE, "") or "waitset"
    if text not in EXECUTORS:
        raise ConfigError(EXECUTOR_VARIABLE, "", f"is {quote(text)}", " | ".join(EXECUTORS))
    return text


def run_nodes(make_nodes: Callable[[], list], args=None, *, name: str = "netmrac",
              names=()) -> None:
    """rclpy.init, build nodes, spin them single-threaded until all are finished, shut down.

    Each node has ``finished`` (bool) and may raise :class:`NodeFailure` or ConfigError from a
    callback; a message is printed on one line and the process exits non-zero. SIGINT/SIGTERM
    end rclpy's spin in several ways (KeyboardInterrupt, ExternalShutdownException, RCLError):
    all of them lead to a clean shutdown with exit code 130.
    """
    import rclpy
    import rclpy.logging
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    try:
        from rclpy._rclpy_pybind11 import RCLError
    except ImportError:  # pragma: no cover
        RCLError = RuntimeError
    code = 0
    nodes: list = []
    from netmrac.base.errors import one_line, safe_console
    
    safe_console()
    try:
        check_ros_args(args)
        executor_kind()
        check_ros_environment()
    except NetmracError as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr, flush=True)
        sys.exit(exc.exit_code)
    rclpy.init(args=quiet_console_logs(args))
    try:
        install_stop_handlers()       # SIGINT / SIGTERM stop the nodes at a safe point
        watch_launcher()              # SIGHUP / the launcher's death end the process cleanly
        hang_if_requested(names)      # test hook (HANG_VARIABLE); no-op otherwise
        nodes = build_nodes(make_nodes, args)
        say(nodes[0], f"{CREATED_LINE} {', '.join(n.get_name() for n in nodes)}")
        finished = lambda: all(n.finished for n in nodes)  # noqa: E731
        _SPINNING["now"] = True       # a stop signal now ends the loop at a safe point
        kind = executor_kind()
        if kind != "waitset":
            if kind == "single":
                executor = SingleThreadedExecutor()
            else:
                from rclpy.experimental import EventsExecutor
                executor = EventsExecutor()
            for node in nodes:
                executor.add_node(node)
            spin_until(executor, finished)
        else:
            from netmrac.node.waitloop import spin_until as spin_waitset
            # a node off the critical path may ask to be woken at most every WAKE_PERIOD_S
            period = min(getattr(n, "WAKE_PERIOD_S", 0.0) for n in nodes)
            spin_waitset(nodes, finished, rclpy.get_default_context(), min_period_s=period)
        for node in nodes:
            node.flush()
        _ENDING["reason"] = "finished"
        say(nodes[0], f"{FINISHED_LINE} {', '.join(n.get_name() for n in nodes)}")
        hang_if_requested(names, HANG_AT_EXIT_VARIABLE)     # test hook; no-op otherwise
    except NetmracError as exc:
        for node in nodes:           # deliver what was published before the failure
            try:
                node.flush()
            except Exception:  # noqa: BLE001 - reporting the failure matters more
                pass
        text = f"error: {with_params_file(exc, args)}"
        print(text, file=sys.stderr, flush=True)
        rclpy.logging.get_logger(name if not nodes else nodes[0].get_name()).error(text)
        _ENDING.setdefault("reason", f"failed: {exc}")
        code = exc.exit_code
    except (KeyboardInterrupt, ExternalShutdownException, RCLError):
        _ENDING.setdefault("reason", _ENDING.get("signal", "stopped by SIGINT or SIGTERM"))
        code = 130
    finally:
        for sig in (signal.SIGHUP, signal.SIGINT, signal.SIGTERM):   # the teardown below
            signal.signal(sig, signal.SIG_IGN)                        # is not interrupted
        _SPINNING["now"] = False
        # a hung teardown must not keep a finished node alive: exit after EXIT_GRACE s anyway
        guard = threading.Timer(EXIT_GRACE, lambda: os._exit(code))
        guard.daemon = True
        guard.start()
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
