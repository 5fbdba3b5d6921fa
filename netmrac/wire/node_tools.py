"""Small pieces every netmrac node shares: parameters as a dict, matching checks, clean spin."""
from __future__ import annotations

import math
import os
import signal
import struct
import sys
import threading
import time
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping

from netmrac.base.errors import ConfigError, NetmracError, NodeFailure, quote
from netmrac.base.files import read_input_text
from netmrac.base.yamlfile import parse_yaml
from netmrac.graph.graph import MAX_AGENTS
from netmrac.wire.codec import _STAMP, TAIL


EXIT_GRACE = 10.0    # s the rclpy teardown of a finished node may take before it is cut short
ROS_BUILTIN_PARAMETERS = ("use_sim_time", "start_type_description_service")
CREATED_LINE = "netmrac: created"
"""Printed by :func:`run_nodes` once every node of the process exists (the launcher's sign
that the process got past DDS participant creation, where a start-up deadlock would hang)."""
FINISHED_LINE = "netmrac: finished"
"""Printed by :func:`run_nodes` once every sample of the process is delivered (acknowledged);
only rclpy's teardown remains, so a node stuck after it has done its work."""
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


def parameters_of(node, *, sim_time_refused: str) -> dict:
    """The parameters given to ``node`` (params file or ``-p``), rclpy's built-in ones left out.

    ``use_sim_time: true`` is not dropped silently: netmrac's nodes do not follow /clock (the
    leader publishes it; a sync round is its stamp), so it is refused with one ConfigError
    line saying ``sim_time_refused`` (why, and what to do instead), and a later attempt to set
    it at runtime is rejected by a parameter callback with the same reason.
    """
    from rcl_interfaces.msg import SetParametersResult

    source = f"ros-params of {node.get_name()}"
    if node.get_parameter("use_sim_time").value:
        raise ConfigError(source, "use_sim_time", f"is true, but {sim_time_refused}",
                          "false (the default)")

    def refuse_sim_time(parameters) -> SetParametersResult:
        bad = any(p.name == "use_sim_time" and p.value for p in parameters)
        return SetParametersResult(successful=not bad,
                                   reason=f"use_sim_time: {sim_time_refused}" if bad else "")

    node.add_on_set_parameters_callback(refuse_sim_time)
    return {name: p.value for name, p in node.get_parameters_by_prefix("").items()
            if name not in ROS_BUILTIN_PARAMETERS}


SIM_TIME_REFUSED = {
    "agent": "a follower's time is the round number k of the samples' stamps (t_k = k Delta), "
             "not /clock; leave it false, and give /clock consumers a replay of the bag "
             "(netmrac replay BAG --clock)",
    "leader": "the leader is the source of /clock (sync mode) and cannot follow it; leave it "
              "false",
    "recorder": "the recorder writes each sample's own stamp (simulated time) and the wall "
                "clock as receive time, and never follows /clock; leave it false",
}
"""Why each netmrac node refuses ``use_sim_time: true`` (docs/runtime-environment.md)."""


@dataclass(frozen=True)
class ParamDoc:
    """What ``ros2 param describe`` shows of one netmrac parameter (all are read-only).

    ``low``/``high``: the validator's bounds (an open bound is stated in ``description``);
    applied as a FloatingPointRange to float parameters, an IntegerRange to integer ones.
    """

    description: str
    low: float | None = None
    high: float | None = None


INT64_MAX = 2 ** 63 - 1


def describe_parameters(node, docs: Mapping[str, ParamDoc]) -> None:
    """Give every declared netmrac parameter of ``node`` its descriptor from ``docs``.

    Each becomes read-only (it defines the run; the node reads it once) with a description
    and, where the validator has bounds, a range. Called after validation, so every value is
    inside its range.
    """
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.parameter import Parameter

    for name, param in node.get_parameters_by_prefix("").items():
        if name in ROS_BUILTIN_PARAMETERS:
            continue
        doc = docs.get(name, ParamDoc("(not a netmrac parameter)"))
        declared = node.describe_parameter(name)      # rclpy's own object: not changed
        descriptor = ParameterDescriptor(type=declared.type, description=doc.description,
                                         read_only=True)
        if doc.low is not None or doc.high is not None:
            if param.type_ == Parameter.Type.DOUBLE:
                descriptor.floating_point_range = [FloatingPointRange(
                    from_value=float(-sys.float_info.max if doc.low is None else doc.low),
                    to_value=float(sys.float_info.max if doc.high is None else doc.high),
                    step=0.0)]
            elif param.type_ == Parameter.Type.INTEGER:
                descriptor.integer_range = [IntegerRange(
                    from_value=-INT64_MAX if doc.low is None else int(doc.low),
                    to_value=INT64_MAX if doc.high is None else int(doc.high), step=1)]
        node.set_descriptor(name, descriptor)


RT_PRIORITY_VARIABLE = "NETMRAC_RT_PRIORITY"
"""An agent process's real-time priority (SCHED_FIFO), set by ``launch --rt-priority``."""
MAX_RT_PRIORITY = 99


def take_realtime_priority(node) -> None:
    """Realtime mode: run this (the spin loop's) thread at the SCHED_FIFO priority of
    RT_PRIORITY_VARIABLE, so a tick preempts the other processes on its core; without the
    right (CAP_SYS_NICE), one warning line and normal scheduling."""
    text = os.environ.get(RT_PRIORITY_VARIABLE, "")
    if not text:
        return
    try:
        priority = int(text)
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (ValueError, OSError) as exc:
        say(node, f"warning: {node.get_name()}: no real-time priority {text!r} "
                  f"({getattr(exc, 'strerror', None) or exc}); the ticks run at normal priority",
            level="warning")
        return
    say(node, f"{node.get_name()}: real-time priority {priority} (SCHED_FIFO)")


def steady_timer(node, period_s: float, callback: Callable[[], None]):
    """``node.create_timer`` on the steady clock: a protocol timer (matching, watchdog,
    start-up, realtime ticks) never follows /clock, whatever ``use_sim_time`` says."""
    from rclpy.clock import Clock, ClockType

    from netmrac.wire.waitloop import entities_changed

    timer = node.create_timer(period_s, callback, clock=Clock(clock_type=ClockType.STEADY_TIME))
    entities_changed()
    return timer


def say(node, text: str, *, level: str = "info") -> None:
    """A human message: one line on stdout (what the launcher and a user see) and the same
    text through the node's logger, so the ROS log directory holds it too (run_nodes turns
    the logger's own console output off, so the line is not shown twice)."""
    print(text, flush=True, file=sys.stderr if level == "error" else sys.stdout)
    getattr(node.get_logger(), level)(text)


# -- guarded inputs ------------------------------------------------------------------------
UNNAMED_GRACE_S = 3.0
"""s a publisher may stay nameless (its node's discovery data not yet in) before it counts
as foreign."""
UNKNOWN_NAMES = ("_NODE_NAME_UNKNOWN_", "_NODE_NAMESPACE_UNKNOWN_")


class InputGuard:
    """The checks of one input topic: who must publish it and what its samples look like.

    Every netmrac sample is a JointState whose ``header.frame_id`` is the sending node.
    ``template`` is the sender's sample as its SampleCodec (or BatchCodec) encodes it, with
    ``n_values`` values; a genuine sample is that template with another stamp and values:
    :meth:`check` compares the bytes around them (encapsulation, frame_id, names, closing
    empty arrays) and the length, checks that the stamp is a valid time and the values
    finite, and returns the values. :meth:`check_publishers` compares the publishers matched on the topic (node name +
    namespace, from the ROS graph) with the one expected node. Both raise NodeFailure naming
    the topic and the intruder: a run with an input it cannot trust ends (docs/security.md).
    """

    def __init__(self, node_name: str, topic: str, sender: str, template: bytes,
                 n_values: int = 1):
        self.node_name, self.topic, self.sender = node_name, topic, sender
        self.head = b"\x00\x01\x00\x00"                          # plain CDR, little-endian
        self.size = len(template)
        self.values_at = self.size - TAIL - 8 * n_values
        self.middle = bytes(template[12:self.values_at])
        self.tail = bytes(template[-TAIL:])
        # the whole sample in one unpack: encapsulation, stamp, the fixed middle (frame_id,
        # names, the position count), the values, the closing empty arrays
        self.layout = struct.Struct(f"<4siI{self.values_at - 12}s{n_values}d{TAIL}s")
        self.n_values = n_values
        self.unnamed_since: float | None = None

    def check(self, data) -> tuple[float, ...]:
        """The values of ``data``; NodeFailure unless it is a well-formed sample of the sender."""
        return self.sample(data)[1]

    def sample(self, data) -> tuple[int, tuple[float, ...]]:
        """(header.stamp in ns, values) of ``data``; NodeFailure unless it is a well-formed
        sample of the sender."""
        if len(data) == self.size:
            fields = self.layout.unpack(data)
            head, sec, nsec, middle = fields[:4]
            values = fields[4:-1]
            if head == self.head and middle == self.middle and fields[-1] == self.tail:
                if sec >= 0 and nsec < 1_000_000_000 and all(map(math.isfinite, values)):
                    return sec * 1_000_000_000 + nsec, values
                self.reject(f"a stamp of {sec} s {nsec} ns" if sec < 0 or nsec >= 1_000_000_000
                            else f"non-finite values {values}")
        self.reject(_sample_problem(bytes(data), self.sender))

    def reject(self, problem: str):
        """End the run: a sample of this topic cannot be trusted (``problem`` says why)."""
        raise NodeFailure(f"{self.node_name}: {self.topic}: rejected a sample: {problem} "
                          f"(only well-formed samples of /{self.sender} are accepted); the run "
                          "cannot trust this input (docs/security.md)")

    def check_publishers(self, node) -> None:
        """Raise NodeFailure unless the sender's one publisher is all that writes the topic.

        A node of another name is an intruder; so is a second publisher under the sender's
        name (a node that forges it): a run has one node of each name, with one publisher
        per topic, so two of them cannot both be genuine -- unless all but one belong to a
        process that is gone (:func:`stale_publisher`): a sender killed and started again
        by the launcher stays in DDS discovery until its lease runs out (about 20 s), and
        that dead participant is no forger.
        """
        foreign, unnamed, named = [], False, 0
        infos = list(node.get_publishers_info_by_topic(self.topic))
        own = [i for i in infos if i.node_namespace.rstrip("/") + "/" + i.node_name
               == "/" + self.sender]
        if len(own) > 1:                   # a restarted sender's previous life is not a forger
            stale = {id(i) for i in own if stale_publisher(node, i)}
            infos = [i for i in infos if id(i) not in stale]
        for info in infos:
            if info.node_name in UNKNOWN_NAMES or info.node_namespace in UNKNOWN_NAMES:
                unnamed = True
                continue
            full = info.node_namespace.rstrip("/") + "/" + info.node_name
            if full != "/" + self.sender:
                foreign.append(full)
            else:
                named += 1
        if named > 1:
            foreign.append(f"{named} publishers that call themselves /{self.sender} (a run has "
                           "one; the others forge its name)")
        now = time.monotonic()
        if not unnamed:
            self.unnamed_since = None
        elif self.unnamed_since is None:
            self.unnamed_since = now
        elif now - self.unnamed_since > UNNAMED_GRACE_S:
            foreign.append(f"a participant that names no ROS node (for {UNNAMED_GRACE_S:g} s)")
        if foreign:
            raise NodeFailure(f"{self.node_name}: {self.topic}: published by "
                              f"{', '.join(sorted(foreign))}; only /{self.sender} may publish "
                              "it, the run cannot trust this input (docs/security.md)")


FASTDDS_VENDOR = (1, 15)
"""The RTPS vendor id of eProsima Fast DDS, the first two bytes of its GUIDs (and of rmw's
endpoint GIDs)."""


def _guid_process(gid) -> tuple[tuple[int, int], int] | None:
    """(host id, low 16 bits of the process id) of a Fast DDS endpoint GID, or None.

    Fast DDS makes a participant's GUID prefix as vendor id (2 bytes), host id (2), process
    id (2, little-endian: the pid's low 16 bits), a random number (2), participant id (4).
    """
    raw = list(gid or ())
    if len(raw) < 12 or tuple(raw[:2]) != FASTDDS_VENDOR:
        return None
    return (raw[2], raw[3]), raw[4] | raw[5] << 8


def _own_host(node) -> tuple[int, int] | None:
    """The host id in this process's own participant GUID (from its /rosout publisher)."""
    host = getattr(node, "_netmrac_host_id", ...)
    if host is ...:
        host = None
        for info in node.get_publishers_info_by_topic("/rosout"):
            if info.node_name == node.get_name() and \
                    info.node_namespace == node.get_namespace():
                found = _guid_process(getattr(info, "endpoint_gid", None))
                host = found[0] if found else None
                break
        if host is not None:
            try:
                node._netmrac_host_id = host
            except AttributeError:          # a node that takes no attributes: look again
                pass
    return host


def _live_pids_low16() -> set[int]:
    """The low 16 bits of every live (not zombie) process id on this machine."""
    live = set()
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", "rb") as fh:
                state = fh.read(512).rsplit(b")", 1)[1].split()[0]
        except (OSError, IndexError):
            continue                        # gone meanwhile
        if state not in (b"Z", b"X"):
            live.add(int(name) & 0xFFFF)
    return live


def stale_publisher(node, info) -> bool:
    """Whether the publisher ``info`` belongs to a participant whose process is gone.

    Only provable on this machine: the endpoint GID's host id must be this process's own
    and no live process may have the pid it names (its low 16 bits, so a live process that
    happens to share them keeps the publisher counted: a false alarm at worst, never a
    forger let through). A publisher on another host is never taken for stale.
    """
    found = _guid_process(getattr(info, "endpoint_gid", None))
    if found is None:
        return False
    host = _own_host(node)
    if host is None or found[0] != host:
        return False
    return found[1] not in _live_pids_low16()


def _sample_problem(data: bytes, sender: str) -> str:
    """What is wrong with a sample that is not the sender's layout (for the message)."""
    try:
        from rclpy.serialization import deserialize_message
        from sensor_msgs.msg import JointState

        msg = deserialize_message(data, JointState)
    except Exception:  # noqa: BLE001 - any failure means: not a JointState in CDR
        return f"{len(data)} bytes that are not a CDR JointState"
    if msg.header.frame_id != sender:
        return f"frame_id {quote(msg.header.frame_id)} (expected {sender!r})"
    return f"names {quote(list(msg.name))}, {len(msg.position)} positions, " \
           f"{len(msg.velocity)} velocities, {len(msg.effort)} efforts ({len(data)} bytes)"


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


MAX_PARAM_LIST = 4 * MAX_AGENTS + 16
"""Longest array in a ROS params file: a recorder's topics for MAX_AGENTS agents fit."""

PARAMS_FORMAT = ("a ROS 2 params file: <node name>: {ros__parameters: {name: value, ...}}, "
                 "arrays of one type")


def params_files(argv) -> list[str]:
    """The ``--params-file FILE`` arguments after ``--ros-args`` in ``argv``."""
    argv = list(sys.argv if argv is None else argv)
    files, ros = [], False
    for k, arg in enumerate(argv):
        if arg == "--ros-args":
            ros = True
        elif arg == "--" and ros:
            ros = False
        elif ros and arg == "--params-file" and k + 1 < len(argv):
            files.append(argv[k + 1])
    return files


def check_ros_args(argv) -> None:
    """Reject a missing, unparsable or non-ROS params file with one ConfigError line.

    rcl would raise RCLInvalidROSArgsError with a traceback; this names the file, the line
    (through netmrac's strict YAML reader, which also rejects duplicate keys) and what a params
    file must look like. Also runs rcl's own parser, whose extra rules (one type per array) are
    reported the same way.
    """
    from netmrac.base.yamlfile import read_yaml

    argv = list(sys.argv if argv is None else argv)
    for path in params_files(argv):
        data, _ = read_yaml(path, "ROS params")
        if not isinstance(data, dict) or not all(
                isinstance(sec, dict) and isinstance(sec.get("ros__parameters"), dict)
                for sec in data.values()):
            raise ConfigError(path, "(top level)", "is not a ROS 2 params file", PARAMS_FORMAT)
        for node, section in data.items():
            for key, value in section["ros__parameters"].items():
                if isinstance(value, list) and len(value) > MAX_PARAM_LIST:
                    raise ConfigError(path, f"{node}.{key}", f"has {len(value)} entries",
                                      f"at most {MAX_PARAM_LIST} (rcl's parser takes minutes "
                                      "over a longer array)")
    from rclpy.utilities import remove_ros_args
    try:
        remove_ros_args(argv)
    except Exception as exc:  # noqa: BLE001 - RCLInvalidROSArgsError and friends
        text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        text = text.split(", at /")[0].replace("Failed to parse ROS arguments: ", "")
        where = ", ".join(params_files(argv)) or "--ros-args"
        raise ConfigError(where, "", f"rejected by ROS: {text}", PARAMS_FORMAT) from None


def _with_params_file(exc: NetmracError, argv) -> str:
    """The message of ``exc``, prefixed with the params file(s) when it is about ROS params."""
    text = str(exc)
    if isinstance(exc, ConfigError) and exc.source.startswith("ros-params"):
        files = params_files(argv)
        if files:
            text = f"{', '.join(files)}: {text}"
    return text


def _build_nodes(make_nodes: Callable[[], list], argv) -> list:
    """``make_nodes()``; rclpy's refusal of a parameter it cannot type becomes one line.

    A params file entry that is an empty list or null has no ROS type, and rclpy's automatic
    declaration raises a bare ValueError for it (without naming it): name it here.
    """
    try:
        return make_nodes()
    except ValueError as exc:
        if "PARAMETER_NOT_SET" not in str(exc):
            raise
        raise ConfigError("ros-params", _untyped_parameter(argv) or "(a parameter)",
                          "is an empty list or null, which a ROS params file cannot type",
                          "values, or leave it out (an optional list left out is empty)") \
            from None


def _untyped_parameter(argv) -> str | None:
    """The first ``ros__parameters`` key of the params files in ``argv`` that is [] or null."""
    for path in params_files(argv):
        try:
            data = parse_yaml(read_input_text(path, "params"), path)
        except NetmracError:
            continue
        for section in (data or {}).values() if isinstance(data, dict) else ():
            params = section.get("ros__parameters", {}) if isinstance(section, dict) else {}
            for key, value in (params.items() if isinstance(params, dict) else ()):
                if value is None or value == []:
                    return str(key)
    return None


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
"""What serves a process's nodes: netmrac's wait-set loop (netmrac.wire.waitloop, the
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
    from netmrac.wire.environment import check_ros_environment

    safe_console()
    try:
        check_ros_args(args)
        executor_kind()
        check_ros_environment()
    except NetmracError as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr, flush=True)
        sys.exit(exc.exit_code)
    rclpy.init(args=_quiet_console_logs(args))
    try:
        install_stop_handlers()       # SIGINT / SIGTERM stop the nodes at a safe point
        watch_launcher()              # SIGHUP / the launcher's death end the process cleanly
        hang_if_requested(names)      # test hook (HANG_VARIABLE); no-op otherwise
        nodes = _build_nodes(make_nodes, args)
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
            from netmrac.wire.waitloop import spin_until as spin_waitset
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
        text = f"error: {_with_params_file(exc, args)}"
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


def _quiet_console_logs(args) -> list[str]:
    """``args`` with the ROS loggers' console output off (``--disable-stdout-logs``) unless the
    user asked for it (``--enable-stdout-logs``): every netmrac message is printed once by
    :func:`say` and goes through the logger to the ROS log directory and /rosout."""
    args = list(sys.argv if args is None else args)
    if "--enable-stdout-logs" in args:
        return args
    return args + ["--ros-args", "--disable-stdout-logs"]


def wait_acked(publishers, timeout_s: float = 2.0) -> None:
    """Give reliable publishers time to deliver their last samples before the node exits."""
    from rclpy.duration import Duration

    deadline = time.monotonic() + timeout_s
    for pub in publishers:
        left = max(0.0, deadline - time.monotonic())
        pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9)))
