"""Replay a bag on its topics, like ``ros2 bag play``: on simulated time for sync runs.

    python scripts/replay.py BAG [--rate X] [--loop] [--topics T...] [--clock]
                             [--timeline auto|sim|wall] [--domain-id N]
                             [--wait-subscribers [N] [TOPIC...]] [--wait-timeout S]
                             [--discovery-time S]

Every message is published as the recorded bytes (no re-encoding), any rosbag2 bag
(:func:`netmrac.bag.open_bag`). **Timeline**: ``sim`` publishes each message at its simulation
time (``header.stamp`` of JointState, ``clock`` of ``/clock``; a message without a stamp goes
with the latest stamp before it) relative to the first stamp, divided by ``--rate``: a 10 s
sync experiment takes 10 s at rate 1 however fast it was recorded. ``wall`` uses the log times
(when the recorder received each message). ``auto`` (default) is ``sim`` for a sync run and
``wall`` for a realtime run (the run info's ``mode``; a bag without run info: ``sim`` if it
recorded ``/clock``, else ``wall``).

Each topic's publisher uses the QoS the bag recorded (``offered_qos_profiles``, any rosbag2
bag; :func:`qos_from_offered`). With ``--clock`` the player serves ``/clock``
(``rosgraph_msgs/msg/Clock``) itself from the stamps: before a message whose stamp is later
than the clock, the clock moves to that stamp, so ``use_sim_time`` nodes follow the replayed
run; the recorded ``/clock`` topic is then not replayed.

**Start**: the player first waits for discovery -- at least ``--discovery-time`` s (default 1)
and until every subscription the ROS graph shows on a replayed topic has matched its publisher
-- so a subscriber that is already running loses nothing. ``--wait-subscribers`` holds the
start until the listed topics (all replayed topics if none is listed) have N subscriptions
(default 1), at most ``--wait-timeout`` s. Before exiting, the player waits for reliable
subscribers to acknowledge the last messages.

Without ``--domain-id`` the player joins the ROS environment it was started in (like
``ros2 bag play``); with it, it reserves domain N and uses the environment of netmrac's node
processes (:func:`netmrac.launch.environment.child_environment`, localhost discovery).
Exit codes: 0 done or stopped by SIGTERM (a requested end, as a supervisor sends it), 1 no
subscribers in time, 2 bad input, 130 interrupted (SIGINT, Ctrl-C); both signals stop it
cleanly (no traceback).
"""
from __future__ import annotations

import heapq
import importlib
import math
import signal
import struct
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Iterator
from contextlib import ExitStack
from dataclasses import dataclass, field
from typing import Any


from netmrac.bag import Bag, RawMessage, open_bag
from netmrac.bag.run_files import RUN_INFO_METADATA
from netmrac.base.cli import ArgumentParser, add_verbosity_arguments, with_range
from netmrac.base.errors import ConfigError, RunError, quote, run_cli
from netmrac.base.yamlfile import check_number, parse_yaml
from netmrac.model.defaults import MAX_TIMEOUT
from netmrac.wire import CLOCK, JOINT_STATE
from netmrac.wire.codec import split_ns, stamp_ns

CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
STAMPED_TYPES = (JOINT_STATE, CLOCK_TYPE)
STAMP_END = 12          # encapsulation (4 bytes) + sec, nanosec: the bytes a stamp needs
"""Types whose serialized bytes 4..12 are a time (``header.stamp`` / ``clock``)."""
TIMELINES = ("auto", "sim", "wall")
ACK_TIMEOUT = 5.0       # s to wait for the last messages to be acknowledged
POLL = 0.05             # s between subscriber-count checks
SETTLE_S = 0.5          # s for the subscribers to match the publishers back (see below)
MAX_WAIT_COUNT = 1000  # subscribers per topic: more participants than a domain can hold
DISCOVERY_S = 1.0       # s at least for the participants on the domain to find the player
DISCOVERY_MAX_S = 10.0  # s at most for a known subscription to match a publisher
UNKNOWN_DEPTH = 1000
"""History depth when the bag has none (no profile, or depth 0 as ``ros2 bag record`` stores it:
DDS discovery does not carry the depth)."""
EXIT_TERMINATED = 0     # SIGTERM is a requested end (a supervisor's stop): a clean exit
_CDR_LE = b"\x00\x01\x00\x00"     # encapsulation: plain CDR, little endian
_TIME = struct.Struct("<iI")        # builtin_interfaces/Time: sec, nanosec
_INFINITE_SEC = 9223372036          # rmw's infinite duration as rosbag2 stores it


class Terminated(Exception):
    """SIGTERM arrived: stop replaying, shut ROS down, exit with :data:`EXIT_TERMINATED`."""


@dataclass
class ReplayOptions:
    """How to replay: speed factor, repetition, topic selection, clock, timeline, start.

    ``wait_subscribers`` is ``None`` (do not wait), ``[]`` (every replayed topic) or the topics
    that must each have ``wait_count`` subscriptions before the start.
    """

    rate: float = 1.0
    loop: bool = False
    topics: list[str] | None = None
    clock: bool = False
    wait_subscribers: list[str] | None = None
    wait_timeout: float = 30.0
    timeline: str = "auto"
    wait_count: int = 1
    discovery_time: float = DISCOVERY_S
    progress: bool = True      # a stderr progress line (messages, rate) after 2 s; not with -q


def qos_from_offered(text: str, source: str = "offered_qos_profiles"):
    """The QoS profile to replay a topic with, from the profiles a bag recorded for it.

    ``text`` is rosbag2's YAML list (policy names as Jazzy writes them, or the integers of older
    bags). One profile, or several equal ones, is used as recorded (history, depth,
    reliability, durability, deadline, lifespan, liveliness and its lease). Differing profiles
    (several publishers, a merged bag) are adapted as ``ros2 bag play`` does: reliable only if
    all are, transient-local only if all are, keep-last with the largest depth. ``unknown``
    policies become the system default, ``best_available`` the strongest; an unknown depth
    (0, or no profile at all) is :data:`UNKNOWN_DEPTH`.

    Raises
    ------
    ConfigError
        Not YAML, not a list of profiles, or a policy value no ROS 2 release has.
    """
    from rclpy.qos import QoSProfile

    try:
        profiles = parse_yaml(text, source) if text else None
    except ConfigError as exc:
        raise ConfigError(source, "", exc.problem, "rosbag2 offered_qos_profiles") from None
    if not profiles:
        return QoSProfile(depth=UNKNOWN_DEPTH)
    if not isinstance(profiles, list) or not all(isinstance(p, dict) for p in profiles):
        raise ConfigError(source, "", "is not a list of QoS profiles",
                          "rosbag2 offered_qos_profiles")
    parsed = [_profile(p, source) for p in profiles]
    if all(p == parsed[0] for p in parsed):
        return QoSProfile(**parsed[0])
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy

    reliable = all(p["reliability"] == ReliabilityPolicy.RELIABLE for p in parsed)
    durable = all(p["durability"] == DurabilityPolicy.TRANSIENT_LOCAL for p in parsed)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=max(p["depth"] for p in parsed),
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if durable else DurabilityPolicy.VOLATILE)


def _profile(raw: dict, source: str) -> dict[str, Any]:
    """The QoSProfile keyword arguments of one recorded profile."""
    from rclpy.duration import Duration
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, ReliabilityPolicy

    strongest = {"reliability": "RELIABLE", "durability": "TRANSIENT_LOCAL",
                 "liveliness": "AUTOMATIC"}
    out: dict[str, Any] = {}
    for key, policy in (("history", HistoryPolicy), ("reliability", ReliabilityPolicy),
                        ("durability", DurabilityPolicy), ("liveliness", LivelinessPolicy)):
        value = raw.get(key, "system_default")
        try:
            member = policy(value) if isinstance(value, int) and not isinstance(value, bool) \
                else policy[str(value).upper()]
        except (KeyError, ValueError):
            raise ConfigError(source, key, f"is {value!r}",
                              ", ".join(m.lower() for m in policy.__members__)) from None
        if member.name == "UNKNOWN":
            member = policy.SYSTEM_DEFAULT
        elif member.name == "BEST_AVAILABLE":
            member = policy[strongest[key]]
        out[key] = member
    if out["history"] == HistoryPolicy.SYSTEM_DEFAULT:
        out["history"] = HistoryPolicy.KEEP_LAST
    depth = raw.get("depth", 0)
    if isinstance(depth, bool) or not isinstance(depth, int) or depth < 0:
        raise ConfigError(source, "depth", f"is {depth!r}", "a whole number >= 0")
    out["depth"] = depth or UNKNOWN_DEPTH
    for key in ("deadline", "lifespan", "liveliness_lease_duration"):
        span = raw.get(key)
        if isinstance(span, dict):
            sec, nsec = span.get("sec", 0), span.get("nsec", 0)
            if not all(isinstance(v, int) and v >= 0 for v in (sec, nsec)):
                raise ConfigError(source, key, f"is {span!r}", "{sec: s >= 0, nsec: ns >= 0}")
            if 0 < sec < _INFINITE_SEC or (sec == 0 and nsec > 0):
                out[key] = Duration(seconds=sec, nanoseconds=nsec)
    out["avoid_ros_namespace_conventions"] = bool(raw.get("avoid_ros_namespace_conventions",
                                                          False))
    return out


def message_class(msg_type: str) -> type:
    """The rclpy message class of ``pkg/msg/Type``."""
    package, _, name = msg_type.rpartition("/msg/")
    try:
        return getattr(importlib.import_module(f"{package}.msg"), name)
    except (ImportError, AttributeError, ValueError):
        raise ConfigError(msg_type, "", "is not an installed ROS message type",
                          "a type of the ROS 2 packages in this environment") from None


@dataclass
class ReplayPlan:
    """What to publish, checked before ROS starts: topics, types, QoS, timeline, start topics."""

    bag: Bag
    opts: ReplayOptions
    topics: list[str]
    types: dict[str, type]
    qos: dict[str, Any]
    clock_qos: Any = None
    timeline: str = "wall"
    wait_topics: list[str] = field(default_factory=list)

    @property
    def message_count(self) -> int:
        return sum(self.bag.topics[t].message_count for t in self.topics)


def plan_replay(bag_path: str | Bag, opts: ReplayOptions) -> ReplayPlan:
    """Open the bag and resolve the replayed topics, their message classes, QoS and timeline.

    Raises
    ------
    ConfigError
        Not a bag, an unknown topic, nothing left to replay, an unknown type, a bad QoS, a
        ``sim`` timeline without stamped messages, or a waited-for topic that is not replayed.
    """
    bag = open_bag(bag_path, require_netmrac=False)
    names = list(dict.fromkeys(opts.topics)) if opts.topics else list(bag.topics)
    unknown = [t for t in names if t not in bag.topics]
    if unknown:
        raise ConfigError(str(bag.source), ", ".join(unknown), "is not a topic of this bag",
                          ", ".join(sorted(bag.topics)))
    if opts.clock:
        names = [t for t in names if t != CLOCK]        # the player serves /clock itself
    if not names:
        raise ConfigError("--topics", "", "selects no topic to replay",
                          "topics of the bag other than /clock (served by --clock)")
    clock_qos = None
    if opts.clock:
        recorded = bag.topics.get(CLOCK)
        clock_qos = qos_from_offered(recorded.offered_qos_profiles if recorded else "")
    replayed = names + ([CLOCK] if opts.clock else [])
    wait = [] if opts.wait_subscribers is None else (list(opts.wait_subscribers) or replayed)
    stray = [t for t in wait if t not in replayed]
    if stray:
        raise ConfigError("--wait-subscribers", ", ".join(stray), "is not a replayed topic",
                          ", ".join(replayed))
    return ReplayPlan(
        bag, opts, names, {t: message_class(bag.topics[t].msg_type) for t in names},
        {t: qos_from_offered(bag.topics[t].offered_qos_profiles, f"{bag.source}: {t}")
         for t in names}, clock_qos, _timeline(bag, names, opts.timeline), wait)


def recorded_mode(bag: Bag) -> str | None:
    """``sync`` or ``realtime`` from the bag's run info, ``None`` if it has none."""
    mode = bag.metadata().get(RUN_INFO_METADATA, {}).get("mode")
    return mode if mode in ("sync", "realtime") else None


def _timeline(bag: Bag, topics: list[str], asked: str) -> str:
    """``sim`` or ``wall`` for ``--timeline asked`` (see the module docstring)."""
    stamped = any(bag.topics[t].msg_type in STAMPED_TYPES for t in topics)
    if asked == "auto":
        mode = recorded_mode(bag)
        sim = mode == "sync" if mode is not None else CLOCK in bag.topics
        return "sim" if sim and stamped else "wall"
    if asked == "sim" and not stamped:
        raise ConfigError("--timeline", "", "is sim, but no replayed topic carries stamps",
                          f"wall, or topics of type {' or '.join(STAMPED_TYPES)}")
    return asked


def _stamp_of(message: RawMessage) -> int | None:
    """The header stamp (ns) of a stamped type, else None; a stamped type too short to hold
    one is a ConfigError naming the topic."""
    if message.msg_type not in STAMPED_TYPES:
        return None
    if len(message.data) < STAMP_END:
        raise ConfigError(message.topic, "", f"a {message.msg_type} message of "
                          f"{len(message.data)} bytes holds no stamp",
                          "a bag whose messages are what their topic's type says")
    sec, nanosec = int.from_bytes(message.data[4:8], "little", signed=True), \
        int.from_bytes(message.data[8:12], "little")
    if nanosec >= 1_000_000_000:
        raise ConfigError(message.topic, "", f"a message stamped {sec} s {nanosec} ns: nanosec "
                          "is not below 10^9", "valid ROS times (nanosec in 0..999999999)")
    return stamp_ns(message.data)


def stamp_lag(messages: Iterable[RawMessage]) -> int:
    """How far (ns) a stamp trails the newest one stored before it: the recorder logs an
    agent's samples up to its window of rounds after the leader's (one pass, nothing kept)."""
    latest = lag = 0
    for message in messages:
        stamp = _stamp_of(message)
        if stamp is not None:
            latest, lag = max(latest, stamp), max(lag, latest - stamp)
    return lag


def in_stamp_order(messages: Iterable[RawMessage], lag: int
                   ) -> Iterator[tuple[int | None, RawMessage, int | None]]:
    """Sim timeline: (time ns, message, stamp) in stamp order, from storage order.

    A reorder buffer: a message leaves once its stamp is below the newest stamp minus ``lag``
    (:func:`stamp_lag` of the same messages), since nothing stored later is earlier than that.
    A message without a stamp keeps its place: the newest stamp before it (None at first).
    Equal stamps keep their storage order.
    """
    buffer: list[tuple[int, int, RawMessage, int | None]] = []
    latest = -1
    for seq, message in enumerate(messages):
        stamp = _stamp_of(message)
        if stamp is not None:
            latest = max(latest, stamp)
        heapq.heappush(buffer, (latest if stamp is None else stamp, seq, message, stamp))
        while buffer[0][0] < latest - lag:
            at, _, ready, ready_stamp = heapq.heappop(buffer)
            yield (at if at >= 0 else None), ready, ready_stamp
    while buffer:
        at, _, ready, ready_stamp = heapq.heappop(buffer)
        yield (at if at >= 0 else None), ready, ready_stamp


class Player:
    """Publishers of a :class:`ReplayPlan` on ``node``, and the timed replay loop."""

    def __init__(self, node, plan: ReplayPlan):
        self.node, self.plan, self.bag, self.opts = node, plan, plan.bag, plan.opts
        self.topics = plan.topics
        self.publishers = {t: node.create_publisher(plan.types[t], t, plan.qos[t])
                           for t in plan.topics}
        self.clock_pub = None
        if plan.clock_qos is not None:
            from rosgraph_msgs.msg import Clock

            self.clock_pub = node.create_publisher(Clock, CLOCK, plan.clock_qos)
        self.created = time.monotonic()
        self.published = 0
        self.progress = None       # progress(done, total) in messages, every 200 of them
        self.lag: int | None = None        # see prepare()

    def all_publishers(self) -> list:
        return list(self.publishers.values()) + ([self.clock_pub] if self.clock_pub else [])

    def wait_for_subscribers(self) -> None:
        """Block until every waited-for topic has ``wait_count`` subscriptions, or fail."""
        need, deadline = self.opts.wait_count, time.monotonic() + self.opts.wait_timeout
        waited = [p for p in self.all_publishers() if p.topic_name in self.plan.wait_topics]
        while True:
            missing = [f"{p.topic_name} ({p.get_subscription_count()}/{need})"
                       for p in waited if p.get_subscription_count() < need]
            if not missing:
                return
            if time.monotonic() > deadline:
                raise RunError(f"replay: not {need} subscriber(s) within "
                               f"{self.opts.wait_timeout:g} s on {', '.join(missing)}")
            time.sleep(POLL)

    def wait_for_discovery(self) -> None:
        """Let discovery finish: at least ``discovery_time`` s after the publishers were made,
        and until every subscription the ROS graph shows on a replayed topic has matched its
        publisher (at most :data:`DISCOVERY_MAX_S`)."""
        publishers = self.all_publishers()
        least = self.created + self.opts.discovery_time
        most = self.created + max(DISCOVERY_MAX_S, self.opts.discovery_time)
        while time.monotonic() < most:
            pending = [p for p in publishers
                       if p.get_subscription_count() < self.node.count_subscribers(p.topic_name)]
            if not pending and time.monotonic() >= least:
                break
            time.sleep(POLL)
        if any(p.get_subscription_count() for p in publishers):
            # a writer sees a subscription before that reader has matched the writer; a
            # sample sent in between is lost to a volatile reader, so let discovery settle
            time.sleep(SETTLE_S)

    def prepare(self) -> None:
        """Sim timeline: read the bag once for the reorder buffer's lag (before timing starts)."""
        if self.lag is None:
            self.lag = stamp_lag(self._messages()) if self.plan.timeline == "sim" else 0

    def play(self) -> None:
        """Replay once, or until interrupted with ``loop``."""
        self.prepare()
        while True:
            self._play_once(self.lag)
            if not self.opts.loop:
                return

    def _play_once(self, lag: int) -> None:
        clock_ns = -1
        origin: int | None = None     # timeline value (ns) of the first timed message
        start_wall = 0.0
        scale = 1e-9 / self.opts.rate
        timed = in_stamp_order(self._messages(), lag) if self.plan.timeline == "sim" else (
            (message.log_time_ns, message, _stamp_of(message)) for message in self._messages())
        for at, (topic, _type, _log_time, data), stamp in timed:
            if at is not None:
                if origin is None:
                    origin, start_wall = at, time.monotonic()
                delay = start_wall + (at - origin) * scale - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            if self.clock_pub is not None and stamp is not None and stamp > clock_ns:
                clock_ns = stamp
                self.clock_pub.publish(_CDR_LE + _TIME.pack(*split_ns(stamp)))
            try:
                self.publishers[topic].publish(data)
            except Terminated:
                raise
            except Exception:  # noqa: BLE001 - rclpy's RCLError for bytes rmw refuses
                raise ConfigError(str(self.bag.source), topic, f"message {self.published + 1} "
                                  f"of the replay ({len(data)} bytes) cannot be published: "
                                  f"not a CDR {_type}", "a bag whose messages are what their "
                                  "topic's type says") from None
            self.published += 1
            if self.progress is not None and self.published % 200 == 0:
                total = self.plan.message_count
                self.progress(min(self.published % total or total, total), total)

    def _messages(self) -> Iterator[RawMessage]:
        for message in self.bag.messages(self.topics):
            data = message.data
            yield message if isinstance(data, bytes) else message._replace(data=bytes(data))

    def wait_acked(self, timeout_s: float = ACK_TIMEOUT) -> None:
        """Let reliable subscribers acknowledge the last messages before the process ends."""
        from netmrac.node.process import wait_acked

        wait_acked(self.all_publishers(), timeout_s)


def replay(plan: ReplayPlan, ros_args: list[str] | None = None, out=sys.stdout,
           verbosity: int = 0) -> int:
    """Start rclpy, replay ``plan``, shut down; return the number of messages published.

    ``verbosity`` as ``-q``/``-v``: -1 prints only ``READY replay`` and the result line, 1
    also each topic (type, messages, QoS) on stderr.

    rclpy's own signal handlers are not installed (they would invalidate the context under a
    running publish); SIGINT raises ``KeyboardInterrupt`` and SIGTERM :class:`Terminated`
    (see :func:`run`), after which ROS is shut down normally.
    """
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    opts = plan.opts
    rclpy.init(args=ros_args, signal_handler_options=SignalHandlerOptions.NO)
    node = player = None
    try:
        node = rclpy.create_node("netmrac_replay")
        player = Player(node, plan)
        if opts.progress:
            from netmrac.base.progress import Progress

            player.progress = Progress("replay", unit="messages", delay=2.0)
        player.prepare()
        timeline = ("simulated time (header stamps)" if plan.timeline == "sim"
                    else "recorded wall-clock times")
        if verbosity >= 0:
            print(f"replay: {plan.bag.source}: {plan.message_count} messages on "
                  f"{len(plan.topics)} topics, rate {opts.rate:g} on {timeline}"
                  f"{', loop' if opts.loop else ''}{', serving /clock' if opts.clock else ''}",
                  file=out, flush=True)
        if verbosity > 0:
            for topic in plan.topics:
                info = plan.bag.topics[topic]
                qos = plan.qos.get(topic)
                policies = ", ".join(
                    str(getattr(getattr(qos, name, None), "name", "?")).lower()
                    for name in ("reliability", "durability"))
                print(f"replay: {topic}: {info.msg_type}, {info.message_count} messages, "
                      f"{policies}, depth {getattr(qos, 'depth', '?')}", file=sys.stderr,
                      flush=True)
        if plan.wait_topics:
            if verbosity >= 0:
                print(f"replay: waiting for {opts.wait_count} subscriber(s) on "
                      f"{', '.join(plan.wait_topics)}", file=out, flush=True)
            player.wait_for_subscribers()
        player.wait_for_discovery()
        t0 = time.monotonic()
        print("READY replay", file=out, flush=True)
        player.play()
        player.wait_acked()
        print(f"replay: published {player.published} messages in "
              f"{time.monotonic() - t0:.2f} s", file=out, flush=True)
        return player.published
    except (KeyboardInterrupt, Terminated) as stop:
        why = "SIGTERM" if isinstance(stop, Terminated) else "SIGINT"
        done = player.published if player is not None else 0
        print(f"replay: stopped by {why} after {done} of {plan.message_count} messages",
              file=sys.stderr, flush=True)
        raise
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


MIN_RATE, MAX_RATE = 1e-3, 1e3
"""Bounds of ``--rate``: slower would turn a minute into a day of waiting, faster is "at once"."""


def _positive_rate(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (value > 0 and math.isfinite(value)):
        raise ConfigError("--rate", "", f"is {quote(text)}",
                          f"a number in {MIN_RATE:g}..{MAX_RATE:g} (2 = twice as fast)")
    if not MIN_RATE <= value <= MAX_RATE:
        raise ConfigError("--rate", "", f"is {value:g}, outside {MIN_RATE:g}..{MAX_RATE:g}",
                          f"a number in {MIN_RATE:g}..{MAX_RATE:g} (2 = twice as fast)")
    return value


with_range(_positive_rate, f"{MIN_RATE:g}..{MAX_RATE:g}")


def _seconds(option: str, *, low_open: bool) -> Callable[[str], float]:
    """An argparse type: a time in s, > 0 (or >= 0), at most MAX_TIMEOUT (a day)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise ConfigError(option, "", f"is {quote(text)}", "a number of seconds") from None
        return check_number(value, option, "", low=0.0, low_open=low_open, high=MAX_TIMEOUT)
    return with_range(parse, f"{'>' if low_open else '>='} 0, at most {MAX_TIMEOUT:g}")


def check_replay_options(args) -> None:
    """Reject bad replay options with one ConfigError line each, before the bag is opened."""
    from netmrac.launch.domains import max_domain_id
    from netmrac.launch.fastdds import DEFAULT_MAX_PARTICIPANTS

    for option, value, low_open in (("--wait-timeout", args.wait_timeout, True),
                                    ("--discovery-time", args.discovery_time, False)):
        check_number(value, option, "", low=0.0, low_open=low_open, high=MAX_TIMEOUT)
    top = max_domain_id(DEFAULT_MAX_PARTICIPANTS)
    if args.domain_id is not None:
        if not 0 <= args.domain_id <= top:
            raise ConfigError("--domain-id", "", f"is {args.domain_id}", f"an integer in "
                              f"0..{top} (Fast DDS's port formula, as for netmrac launch)")
    else:                   # the player joins the environment's domain: check it the same way
        from netmrac.node.environment import check_ros_environment

        check_ros_environment(max_domain_id=top)


def _main(argv: list[str] | None) -> int:
    from rclpy.utilities import remove_ros_args

    argv = sys.argv if argv is None else argv
    parser = ArgumentParser(prog="replay.py", description=__doc__.splitlines()[0],
                            epilog=_EPILOG)
    add_arguments(parser)
    add_verbosity_arguments(parser)
    return run(parser.parse_args(remove_ros_args(argv)[1:]), ros_args=argv)


_EPILOG = ("Exit codes: 0 done or stopped by SIGTERM, 1 no subscribers in time, 2 bad input, "
           "130 stopped by SIGINT (Ctrl-C); both signals shut ROS down cleanly.")


def add_arguments(parser) -> None:
    """The replay options (``scripts/replay.py``, ``netmrac replay``)."""
    parser.add_argument("bag", help="rosbag2 bag: directory, .mcap or .db3 file")
    from netmrac.launch.domains import max_domain_id
    from netmrac.launch.fastdds import DEFAULT_MAX_PARTICIPANTS

    parser.add_argument("--rate", type=_positive_rate, default=1.0, metavar="X",
                        help=f"speed factor of the timeline, {_positive_rate.range} (2 = twice "
                        "as fast; default 1)")
    parser.add_argument("--loop", action="store_true", help="start again at the end, until ^C")
    parser.add_argument("--topics", nargs="+", metavar="T",
                        help="replay only these topics of the bag (default: every topic)")
    parser.add_argument("--clock", action="store_true",
                        help="serve /clock from the messages' simulation time (use_sim_time)")
    parser.add_argument("--timeline", choices=TIMELINES, default="auto",
                        help="sim: at the messages' header stamps; wall: at the recorded log "
                        "times; auto (default): sim for a sync run, wall for a realtime run")
    parser.add_argument("--domain-id", type=int, metavar="N",
                        help=f"replay into ROS domain N, 0..{max_domain_id(DEFAULT_MAX_PARTICIPANTS)}"
                        " (reserved, localhost discovery; default: this environment's "
                        "ROS_DOMAIN_ID and discovery)")
    parser.add_argument("--wait-subscribers", nargs="*", metavar="N|TOPIC",
                        help="start once these topics (default: every replayed topic) have N "
                        f"subscribers each, N in 0..{MAX_WAIT_COUNT} (default 1; 0: do not wait)")
    parser.add_argument("--wait-timeout", type=_seconds("--wait-timeout", low_open=True),
                        default=30.0, metavar="S",
                        help="s to wait for them before failing, > 0, at most "
                        f"{MAX_TIMEOUT:g} (default 30)")
    parser.add_argument("--discovery-time", type=_seconds("--discovery-time", low_open=False),
                        default=DISCOVERY_S, metavar="S",
                        help=f"s at least to let discovery find the subscribers already "
                        f"running, >= 0, at most {MAX_TIMEOUT:g} (default {DISCOVERY_S:g})")
    if parser.epilog is None:
        parser.epilog = _EPILOG


def _wait_request(words: list[str] | None) -> tuple[list[str] | None, int]:
    """``--wait-subscribers`` words: a count N and topic names (absolute)."""
    if words is None:
        return None, 1
    count, topics = 1, []
    for word in words:
        try:
            number = int(word)
        except ValueError:
            topics.append(word if word.startswith("/") else f"/{word}")
            continue
        if not 0 <= number <= MAX_WAIT_COUNT:
            raise ConfigError("--wait-subscribers", "", f"is {quote(word)}",
                              f"N in 0..{MAX_WAIT_COUNT} subscribers and/or topic names")
        count = number
    if count == 0 and not topics:
        return None, 1                         # `--wait-subscribers 0`: do not wait
    return topics, max(count, 1)


def run(args, ros_args: list[str] | None = None) -> int:
    """Replay as the parsed ``args`` say; ``ros_args``: the command line for ``rclpy.init``.

    Returns 0, or :data:`EXIT_TERMINATED` after SIGTERM; SIGINT propagates as
    ``KeyboardInterrupt`` (exit code 130 from :func:`netmrac.base.errors.run_cli`).
    """
    check_replay_options(args)
    wait, count = _wait_request(args.wait_subscribers)
    opts = ReplayOptions(args.rate, args.loop, args.topics, args.clock, wait, args.wait_timeout,
                         args.timeline, count, args.discovery_time,
                         progress=getattr(args, "verbosity", 0) >= 0)
    plan = plan_replay(args.bag, opts)

    def terminate(signum, frame) -> None:
        raise Terminated()

    previous = signal.signal(signal.SIGTERM, terminate)
    try:
        with ExitStack() as stack:
            if args.domain_id is not None:
                _enter_domain(stack, args.domain_id)
            replay(plan, ros_args=ros_args, verbosity=getattr(args, "verbosity", 0))
    except Terminated:
        return EXIT_TERMINATED
    finally:
        signal.signal(signal.SIGTERM, previous)
    return 0


def _enter_domain(stack: ExitStack, domain_id: int) -> None:
    """Reserve ``domain_id`` and set this process's environment as netmrac's nodes have it."""
    import os

    from netmrac.launch.domains import reserve_domain
    from netmrac.launch.environment import child_environment

    reservation = stack.enter_context(reserve_domain(domain_id))
    log_dir = stack.enter_context(tempfile.TemporaryDirectory(prefix="netmrac-replay-"))
    env = child_environment(reservation.domain_id, log_dir=log_dir)
    os.environ.clear()
    os.environ.update(env)


def main(argv: list[str] | None = None) -> None:
    """Entry point (``scripts/replay.py``, ``ros2 run netmrac replay``)."""
    run_cli(lambda: _main(argv))


if __name__ == "__main__":
    main()
