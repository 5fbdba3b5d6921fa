"""``recorder``: every netmrac topic of a run, one message per round and topic, into a bag.

Start by hand: ``python -m netmrac.bag.recorder --ros-args --params-file FILE`` with
parameters ``bag.path``, ``topics`` (names), ``timing.delta``, ``timing.rounds``, ``mode``,
``run.scenario_file``, ``run.graph_file``, ``run.info_json``, ``sync.window``, ``sync.timeout``.

The rounds arrive in batches (docs/bag-format.md, "Transport"; netmrac.wire.batch): the
leader's blocks on /netmrac/leader_block give /leader/r, /leader/y and /clock, each agent's
batches on /agent_<i>/batch give /agent_<i>/state, /agent_<i>/y and /agent_<i>/e. The recorder
writes every round of them as the sample the node would have published (the same
SampleCodec bytes and stamps), so the bag holds one message per round and topic.

Sync mode: it publishes on /netmrac/progress the last round it holds completely (from every
source); the leader stays within ``sync.window`` rounds of it, so the run can never outrun
the recorder. If a round stays incomplete for ``sync.timeout`` s it names the missing topics
and fails (after closing the bag).
"""
from __future__ import annotations

import json
import os
import re
import stat
import time
from pathlib import Path

import numpy as np
import netmrac.node.preflight  # noqa: F401,I001 - the ROS environment, before rclpy loads
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Int64, String

from netmrac.base.errors import ConfigError, quote
from netmrac.base.files import (make_dir, move_aside, read_input_text, remove_own_file,
                                write_file)
from netmrac.base.yamlfile import parse_json
from netmrac.wire import (CLOCK, JOINT_STATE, LEADER_BLOCK, LEADER_R, LEADER_Y, PROGRESS, READY,
                          START, agent_batch, agent_e, agent_state, agent_y,
                          is_coupling_topic)
from netmrac.wire.batch import ClockCodec, read_batch
from netmrac.wire.codec import SampleCodec
from netmrac.wire.timeline import delta_ns, round_of_stamp, stamp_of_round
from netmrac.base.errors import NodeFailure
from netmrac.node.console import say
from netmrac.node.guard import matched
from netmrac.node.parameters import SIM_TIME_REFUSED, describe_parameters, parameters_of
from netmrac.node.process import end_reason, run_nodes, wait_acked
from netmrac.node.waitloop import steady_timer
from netmrac.wire.qos import coupling_qos, data_qos, latched_qos

from netmrac.bag.end_record import write_end_record
from netmrac.bag.recorder_params import PARAMETERS, SOURCE, recorder_config
from netmrac.bag.run_files import write_run_files
from netmrac.bag.writer import BagWriter, offered_qos_yaml_of

CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
START_TIMEOUT = 90.0

PATH_PARAMETERS = ("bag.path", "run.scenario_file", "run.graph_file", "run.stop_file")


class RecorderNode(Node):
    # the recorder is not on the rounds' critical path (the leader runs up to a window of rounds
    # ahead of its progress), so it takes its messages in batches: one wake-up per round or so
    # instead of one per message
    WAKE_PERIOD_S = 0.002

    def __init__(self):
        super().__init__("recorder", automatically_declare_parameters_from_overrides=True)
        cfg = recorder_config(parameters_of(self, sim_time_refused=SIM_TIME_REFUSED["recorder"]))
        describe_parameters(self, PARAMETERS)
        _check_absolute(cfg)
        # the run files first: a bad path is one line before anything is created
        scenario = _run_file(cfg.scenario_file, "run.scenario_file", "scenario")
        graph = _run_file(cfg.graph_file, "run.graph_file", "graph")
        self.topics = list(cfg.topics)
        self.delta_ns = delta_ns(cfg.delta)
        self.rounds = cfg.rounds
        self.mode = cfg.mode
        self.sync = cfg.mode == "sync"
        self.window = cfg.window
        self.timeout = cfg.timeout
        self.marker, earlier = _claim_bag_dir(cfg.bag_path, cfg.run_id)
        if earlier:
            say(self, earlier)
        self.stop_file = cfg.stop_file
        self.writer = BagWriter(cfg.bag_path)
        write_run_files(self.writer, scenario, graph, cfg.run_info)
        qos = data_qos(self.window)
        self.subs = []
        self.channels = {}       # registered at start, with the publishers' offered QoS
        # one subscription per source: the leader's blocks, each agent's batches
        self.sources = batch_sources(self.topics)
        self.last = {source: -1 for source in self.sources}    # last round held per source
        for source in self.sources:
            self.subs.append(self.create_subscription(
                JointState, source, lambda data, t=source: self._on_batch(t, data), qos,
                raw=True))
        self.codecs: dict[tuple, SampleCodec] = {}
        self.clock_codec = ClockCodec()
        # log times (docs/bag-format.md): sync = the round's simulated time (its stamp),
        # realtime = its wall-clock time, from the leader's start on /netmrac/start
        self.start_wall_ns: int | None = None
        if not self.sync:
            self.sub_start = self.create_subscription(Float64, START, self._on_start,
                                                      latched_qos(1))
        self.pub_progress = self.create_publisher(Int64, PROGRESS, latched_qos(10))
        self.pub_ready = self.create_publisher(String, READY, latched_qos())
        self.complete = -1
        self.reported = -1
        self.finished = False
        self.time_started = False      # the leader's first round has arrived
        self.started = False
        self.created = time.monotonic()
        self.last_message = time.monotonic()
        self.timer = steady_timer(self, 0.02, self._check_start)

    def _check_start(self):
        if self.started:
            self._watch()
            return
        if not matched([], self.subs):
            if time.monotonic() - self.created > START_TIMEOUT:
                missing = [s.topic_name for s in self.subs if s.get_publisher_count() < 1]
                raise NodeFailure(f"recorder: no publisher within {START_TIMEOUT:.0f} s on "
                                  + ", ".join(missing))
            return
        self.started = True
        self._register_topics()
        self.timer.cancel()
        self.timer = steady_timer(self, 0.5, self._watch)
        self.pub_ready.publish(String(data="recorder"))
        say(self, "READY recorder")
        self.last_message = time.monotonic()

    def _register_topics(self) -> None:
        """One channel per recorded topic, with the QoS its publishers really offer.

        The per-round topics reach the recorder in batches (docs/bag-format.md, "Transport"),
        but their publishers exist: their offered profiles are read from the ROS graph. DDS
        discovery does not carry history and depth (rmw reports them as unknown, 0); those
        come from the profile netmrac's publishers are made with
        (:func:`netmrac.wire.qos.data_qos`, :func:`~netmrac.wire.qos.coupling_qos`), which
        is also the whole profile of a topic whose publisher discovery has not reported yet.
        """
        for topic in self.topics:
            declared = coupling_qos(self.window, self.mode) if is_coupling_topic(topic) \
                else data_qos(self.window)
            msg_type = CLOCK_TYPE if topic == CLOCK else JOINT_STATE
            offered = []
            for info in self.get_publishers_info_by_topic(topic):
                profile = info.qos_profile
                if profile.history.name not in ("KEEP_LAST", "KEEP_ALL"):
                    profile.history, profile.depth = declared.history, declared.depth
                offered.append(profile)
            self.channels[topic] = self.writer.add_topic(
                topic, msg_type, offered_qos_yaml_of(offered or [declared]))

    def _codec(self, frame_id: str, names) -> SampleCodec:
        key = (frame_id, tuple(names))
        if key not in self.codecs:
            self.codecs[key] = SampleCodec(frame_id, list(names))
        return self.codecs[key]

    def _on_start(self, msg) -> None:
        """Realtime: the leader's wall-clock start; round k is due at start + t_k."""
        if self.start_wall_ns is None and np.isfinite(msg.data) and msg.data > 0:
            self.start_wall_ns = int(round(msg.data * 1e9))

    def _log_times(self, stamps: np.ndarray, per_round: int, now: int):
        """One log time per message of a batch (``per_round`` topics per round): the stamp
        t_k in sync mode, the round's wall time (start + t_k) in realtime mode (the receive
        time until the start is known)."""
        if self.sync:
            base = stamps
        elif self.start_wall_ns is not None:
            base = stamps + self.start_wall_ns
        else:
            return now
        return np.repeat(base.astype(np.int64), per_round).tolist()

    def _on_batch(self, source: str, data: bytes):
        """Write every round of a batch as the per-round samples of its topics."""
        try:
            frame_id, names, stamp, rows = read_batch(data)
        except ValueError as exc:
            raise NodeFailure(f"recorder: {source}: {exc}") from None
        k0 = round_of_stamp(stamp, self.delta_ns)
        if k0 != self.last[source] + 1:
            why = "a batch was lost or repeated"
            if self.mode == "realtime" and k0 > self.last[source] + 1:
                # nothing paces a real-time run; seen only far beyond capacity (m = 13, a
                # process per agent, Delta = 1 ms on 2 cores: docs/performance.md)
                why = (f"rounds {self.last[source] + 1}..{k0 - 1} never arrived: nothing paces "
                       "a real-time run, and this machine cannot take Delta = "
                       f"{self.delta_ns / 1e6:g} ms with this many processes (try a larger "
                       "Delta or --group)")
            raise NodeFailure(f"recorder: {source}: rounds {k0}..{k0 + len(rows) - 1} after "
                              f"round {self.last[source]} ({why})")
        now = time.time_ns()
        stamps = stamp_of_round(np.arange(k0, k0 + len(rows), dtype=np.int64), self.delta_ns)
        if source == LEADER_BLOCK:
            columns = [(LEADER_R, self._codec(frame_id, ["r"]).encode_rows(stamps, rows[:, 0:1])),
                       (LEADER_Y, self._codec(frame_id, ["y"]).encode_rows(stamps, rows[:, 1:2]))]
            if CLOCK in self.channels:
                columns.append((CLOCK, [self.clock_codec.encode(int(t)) for t in stamps]))
            self.time_started = True
        else:
            topics = self.sources[source]
            y_at = names.index("y")
            columns = [(topics[0], self._codec(frame_id, ["y"]).encode_rows(
                           stamps, rows[:, y_at:y_at + 1])),
                       (topics[1], self._codec(frame_id, names).encode_rows(stamps, rows))]
            if topics[2] in self.channels:
                e_at = names.index("e")
                columns.append((topics[2], self._codec(frame_id, ["e"]).encode_rows(
                    stamps, rows[:, e_at:e_at + 1])))
        # round by round, the topics of a round together (as they were published)
        channel_ids = [self.channels[topic] for topic, _ in columns] * len(rows)
        payloads = [p for per_round in zip(*(col for _, col in columns)) for p in per_round]
        try:
            self.writer.write_many(channel_ids, payloads,
                                   self._log_times(stamps, len(columns), now))
        except OSError as exc:       # e.g. a full disk: one line; the chunks written stay readable
            raise NodeFailure(f"recorder: cannot write the bag {self.writer.bag_dir}: "
                              f"{exc.strerror or exc}") from None
        self.last_message = time.monotonic()
        self.last[source] = k0 + len(rows) - 1
        if not self.sync:
            if all(v >= self.rounds for v in self.last.values()):
                self.finished = True
            return
        complete = min(self.last.values())
        if complete > self.complete:
            self.complete = complete
            self.finished = complete >= self.rounds
            # the sources' batches end together, so this is about once a batch
            self.reported = complete
            self.pub_progress.publish(Int64(data=complete))

    def _watch(self):
        if self.finished or not self.sync:
            return
        # before time starts (other hosts may still be starting) the start-up limit applies
        limit = self.timeout if self.time_started else START_TIMEOUT
        if time.monotonic() - self.last_message > limit:
            k = self.complete + 1
            missing = [f"{source} (for {', '.join(t for t in self.sources[source] if t in self.channels)})"
                       for source, last in self.last.items() if last < k]
            raise NodeFailure(f"recorder: round {k} incomplete for {limit:g} s: nothing "
                              f"on {', '.join(missing)}")

    def flush(self):
        """Tell the leader the final round -- and make sure it heard it before exiting."""
        self.pub_progress.publish(Int64(data=self.complete))
        wait_acked([self.pub_progress], timeout_s=5.0)

    def close(self):
        last = self.complete if self.sync else max(self.last.values(), default=-1)
        record = write_end_record(self.writer, _end_reason(self.stop_file), last, self.rounds)
        self.writer.close()
        remove_own_file(self.marker)
        say(self, f"recorder: {self.writer.message_count} messages in {self.writer.bag_dir}"
            + ("" if record.complete else f"; ended early at round {last} of {self.rounds}: "
               f"{record.reason}"))


def _check_absolute(cfg) -> None:
    """Every path parameter is absolute: a recorder started by hand from another directory
    must not put the bag somewhere else (netmrac launch writes absolute paths)."""
    values = {"bag.path": str(cfg.bag_path), "run.scenario_file": cfg.scenario_file,
              "run.graph_file": cfg.graph_file, "run.stop_file": cfg.stop_file}
    for key in PATH_PARAMETERS:
        if values[key] and not os.path.isabs(values[key]):
            raise ConfigError(SOURCE, key, f"is the relative path {quote(values[key])}",
                              "an absolute path (a params file does not know the directory "
                              "the node is started from)")


def _run_file(path: str, key: str, what: str) -> str:
    """The text of a run file to attach ('' when not given); a bad path is one line."""
    if not path:
        return ""
    try:
        return read_input_text(path, what)
    except ConfigError as exc:
        raise ConfigError(SOURCE, key, f"{path}: {exc.problem}",
                          f"a readable {what} file") from None


MARKER_SUFFIX = ".netmrac-recording"
"""``<parent>/.<bag name>.netmrac-recording`` holds the run id of the recording in progress."""


def _claim_bag_dir(bag: Path, run_id: str) -> tuple[Path, str]:
    """Make sure the bag goes into a new or empty directory; an earlier attempt of this run is
    moved aside, never deleted.

    Recorded data is never deleted or truncated (docs/reliability.md, "Restarting the
    recorder"). A directory holding files is taken only when the marker
    :data:`MARKER_SUFFIX` beside it holds this run's id (``run.id``): it is then an attempt
    of this run that did not close its bag (killed, or restarted by the launcher), and it is
    renamed, whole and unchanged, to ``<bag>.attempt-<n>`` beside it, said in one line. Any
    other directory with files is refused with one line and nothing is changed. The recording
    is then marked (before the first byte of the bag). Returns the marker (removed once the
    bag is closed) and the line about an attempt moved aside ('' if none).
    """
    src = SOURCE
    marker = bag.parent / f".{bag.name}{MARKER_SUFFIX}"
    earlier = ""
    if os.path.lexists(bag):
        if bag.is_symlink() or not bag.is_dir():
            raise ConfigError(src, "bag.path", f"{bag} exists and is not a directory",
                              "a new or empty directory for the bag")
        files = sorted(bag.iterdir())
        ours = bool(files) and bool(run_id) and _marker_run_id(marker) == run_id
        if files and not ours:
            names = ", ".join(f.name for f in files[:3]) + (", ..." if len(files) > 3 else "")
            raise ConfigError(src, "bag.path", f"{bag} already holds {len(files)} file(s) "
                              f"({quote(names)}) that are not an unfinished recording of this "
                              "run (run.id); nothing was deleted or changed",
                              "a new or empty directory for the bag")
        if files:                    # this run's own unfinished attempt: kept, moved aside
            size = sum(f.lstat().st_size for f in files)
            try:
                aside = move_aside(bag)
            except OSError as exc:
                raise ConfigError(src, "bag.path", f"{bag} holds an unfinished recording of "
                                  f"this run that cannot be moved aside ({exc.strerror or exc})"
                                  "; nothing was changed", "a bag directory whose parent is "
                                  "writable") from None
            earlier = (f"recorder: {bag} held an unfinished recording of this run ({len(files)} "
                       f"file(s), {size} bytes): moved unchanged to {aside}; recording anew")
    try:
        make_dir(bag.parent, user_named=True)
        try:
            st = os.lstat(marker)
        except FileNotFoundError:
            st = None
        if st is not None and (not stat.S_ISREG(st.st_mode) or st.st_uid != os.geteuid()
                               or st.st_nlink != 1):
            raise ConfigError(src, "bag.path", f"{marker} exists and is not this user's "
                              "marker file; nothing was changed",
                              "a bag directory whose parent holds no such file")
        write_file(marker, json.dumps({"run_id": run_id or f"{os.getpid()}-{time.time_ns()}",
                                       "pid": os.getpid()}) + "\n")
    except OSError as exc:
        raise ConfigError(src, "bag.path", f"cannot write into {bag.parent}: "
                          f"{exc.strerror or exc}", "a writable directory for the bag") from None
    return marker, earlier


def _marker_run_id(marker: Path) -> str | None:
    """The run id in a recording marker (None: no marker, or not one of ours)."""
    try:
        fd = os.open(marker, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError:
        return None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        return str(parse_json(os.read(fd, 4096).decode("utf-8"), str(marker))
                   .get("run_id")) or None
    except (OSError, ValueError, AttributeError, ConfigError):
        return None
    finally:
        os.close(fd)


def _end_reason(stop_file: str) -> str:
    """Why the recording ends: the process's own ending, or what the launcher wrote down."""
    reason = end_reason() or "stopped"
    if reason.startswith(("finished", "failed")) or not stop_file:
        return reason
    try:
        note = read_input_text(stop_file, "stop note", max_bytes=4096).strip()
    except ConfigError:
        return reason
    return note.splitlines()[0] if note else reason


def batch_sources(topics) -> dict[str, tuple[str, ...]]:
    """Batch topic -> the bag topics it gives: the leader's block (/leader/r, /leader/y,
    /clock), each agent's batch (/agent_<i>/y, /agent_<i>/state, /agent_<i>/e)."""
    sources: dict[str, tuple[str, ...]] = {}
    for topic in topics:
        match = re.fullmatch(r"/agent_(\d+)/(y|state|e)", topic)
        if topic in (LEADER_R, LEADER_Y, CLOCK):
            sources[LEADER_BLOCK] = (LEADER_R, LEADER_Y, CLOCK)
        elif match:
            i = int(match.group(1))
            sources[agent_batch(i)] = (agent_y(i), agent_state(i), agent_e(i))
        else:
            raise ConfigError(SOURCE, "topics", f"holds {quote(topic)}",
                              "/leader/r, /leader/y, /clock, /agent_<i>/{y,state,e}")
    return sources


def main(argv=None) -> None:
    run_nodes(lambda: [RecorderNode()], args=argv, names=["recorder"])


if __name__ == "__main__":
    main()
