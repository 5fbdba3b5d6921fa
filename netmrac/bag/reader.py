"""Reading rosbag2 bags: netmrac's own MCAP bags (damaged ones included) and any other rosbag2 bag.

A bag in one MCAP file -- what netmrac's recorder writes, and what ``ros2 bag record`` or
``rosbags-convert`` write to MCAP -- is read by netmrac's own fast path (:class:`McapBag`): a
finished file is indexed from its MCAP summary (read with ``mcap``'s seeking reader); a file
without a valid summary -- cut off by a crash -- is indexed by scanning it. Either way, messages
are read by one linear scan (:mod:`netmrac.bag._mcap_scan`) that stops at the first damaged
record, after which a :class:`TruncatedBagWarning` tells how far the data went; ``metadata.yaml``
is not needed. Every other rosbag2 bag -- sqlite3 storage (``.db3``), a split bag of several
files, compressed files -- is read with the ``rosbags`` library (:class:`RosbagsBag`); such bags
carry no attachments or metadata records. ROS 1 bags are refused with the command that converts
them. :func:`open_bag` picks the reader; both offer the same :class:`Bag` interface.
"""
from __future__ import annotations

import contextlib
import mmap
import os
import stat
import struct
import warnings
from collections.abc import Callable, Collection, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple, TypeVar

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel

from netmrac.bag import _mcap_scan as scan
from netmrac.bag.errors import BagContentWarning, TruncatedBagWarning, warn
from netmrac.bag.joint_state import JOINT_STATE_TYPE, JointStateColumns, decode_joint_states
from netmrac.base.errors import ConfigError, quote
from netmrac.base.files import file_kind, open_input_file, read_input_bytes
from netmrac.base.yamlfile import parse_yaml

NETMRAC_TOPIC_PREFIXES = ("/leader/", "/agent_")
_EXPECTED = "a rosbag2 bag: a directory (MCAP or sqlite3 storage), an .mcap or a .db3 file"
_ROS1_MAGIC = b"#ROSBAG"
_Record = TypeVar("_Record")

__all__ = [
    "NETMRAC_TOPIC_PREFIXES",
    "Bag",
    "McapBag",
    "RawMessage",
    "RosbagsBag",
    "TopicInfo",
    "is_netmrac_topic",
    "open_bag",
    "read_attachments",
    "read_joint_state_columns",
    "read_metadata",
    "read_raw",
    "read_topics",
]


@dataclass(frozen=True)
class TopicInfo:
    """One topic (MCAP channel) of a bag."""

    topic: str
    msg_type: str
    message_count: int
    offered_qos_profiles: str
    type_description_hash: str
    channel_id: int


class RawMessage(NamedTuple):
    """One message as stored: topic, type, receive time and the serialized CDR bytes."""

    topic: str
    msg_type: str
    log_time_ns: int
    data: bytes


class _Progress:
    """Messages seen by a scan so far, for the truncation warning."""

    __slots__ = ("count", "last_log_ns")

    def __init__(self) -> None:
        self.count, self.last_log_ns = 0, -1


class Bag:
    """An opened bag: its topics, and the reading that both storages offer.

    Create with :func:`open_bag`, which returns a :class:`McapBag` (netmrac's own fast MCAP
    reader) or a :class:`RosbagsBag` (any other rosbag2 bag, read with ``rosbags``). A ``Bag``
    holds no open file; each read of messages scans the storage anew (metadata and attachments
    are read once).

    Attributes
    ----------
    source : Path
        The path the bag was opened from (directory or file).
    storage : str
        ``"mcap"`` for netmrac's reader, else ``"rosbag2 <storage id>"`` (e.g. ``sqlite3``).
    topics : dict of str to TopicInfo
        The bag's topics, in the storage's order.
    damage
        Where a damaged MCAP file stopped being readable, else ``None``.
    """

    storage = ""

    def __init__(self, source: Path):
        self.source = source
        self.damage: scan.Damage | None = None
        self.topics: dict[str, TopicInfo] = {}

    # -- reading -------------------------------------------------------------------------------

    def messages(self, topics: Iterable[str] | None = None) -> Iterator[RawMessage]:
        """Iterate over the messages of ``topics`` (default: all), in storage order."""
        selected = {t.channel_id: t for t in self._select(topics)}  # checked before iterating
        return (RawMessage(selected[channel].topic, selected[channel].msg_type, log_time, data)
                for channel, log_time, data in self._scan_messages(selected))

    def joint_state_columns(self,
                            topics: Iterable[str] | None = None) -> dict[str, JointStateColumns]:
        """Decode JointState ``topics`` (default: every JointState topic) into columns."""
        selected = self._select(topics, JOINT_STATE_TYPE) if topics is not None else [
            t for t in self.topics.values() if t.msg_type == JOINT_STATE_TYPE]
        sinks: dict[int, tuple[list[int], list[bytes]]] = {t.channel_id: ([], []) for t in selected}
        for channel_id, log_time, data in self._scan_messages(sinks):
            times, payloads = sinks[channel_id]
            times.append(log_time)
            payloads.append(data)
        return {t.topic: decode_joint_states(*sinks[t.channel_id], f"{self.source}: {t.topic}")
                for t in selected}

    def metadata(self) -> dict[str, dict[str, str]]:
        """MCAP metadata records by name (none outside MCAP storage)."""
        return {}

    def attachments(self) -> dict[str, bytes]:
        """MCAP attachments by name (none outside MCAP storage)."""
        return {}

    @property
    def message_count(self) -> int:
        """Complete messages in the bag."""
        return sum(t.message_count for t in self.topics.values())

    # -- internals -----------------------------------------------------------------------------

    def _select(self, topics: Iterable[str] | None, msg_type: str | None = None) -> list[TopicInfo]:
        if topics is None:
            return list(self.topics.values())
        if isinstance(topics, str):
            topics = [topics]
        selected = []
        for name in topics:
            info = self.topics.get(name)
            if info is None:
                raise ConfigError(str(self.source), name, "is not a topic of this bag",
                                  allowed=", ".join(sorted(self.topics)))
            if msg_type is not None and info.msg_type != msg_type:
                raise ConfigError(str(self.source), name, f"carries {info.msg_type}",
                                  allowed=f"a {msg_type} topic")
            selected.append(info)
        return selected

    def _scan_messages(self, channel_ids: Collection[int]) -> Iterator[tuple[int, int, bytes]]:
        """``(channel id, log time, data)`` of the messages on ``channel_ids``, in order."""
        raise NotImplementedError


class McapBag(Bag):
    """A bag in one MCAP file, read by netmrac's own scanner (damaged files included)."""

    storage = "mcap"

    def __init__(self, source: Path, mcap_path: Path):
        super().__init__(source)
        self.mcap_path = mcap_path
        self._reported_damage: set[int] = set()
        self._metadata: dict[str, dict[str, str]] | None = None
        self._attachments: dict[str, bytes] | None = None
        self.topics = self._index()

    def metadata(self) -> dict[str, dict[str, str]]:
        """MCAP metadata records by name (a later record of the same name wins)."""
        if self._metadata is None:
            self._metadata = {m.name: dict(m.metadata)
                              for m in self._top_level(scan.OP_METADATA, scan.parse_metadata)}
        return {name: dict(record) for name, record in self._metadata.items()}

    def attachments(self) -> dict[str, bytes]:
        """MCAP attachments by name (a later attachment of the same name wins)."""
        if self._attachments is None:
            self._attachments = {
                a.name: bytes(a.data)
                for a in self._top_level(scan.OP_ATTACHMENT, scan.parse_attachment)}
        return dict(self._attachments)

    @contextlib.contextmanager
    def _data(self) -> Iterator[scan.Buffer]:
        """The whole MCAP file, memory-mapped (a regular file only: never a FIFO or device)."""
        with open_input_file(self.mcap_path, "bag") as f:
            if os.fstat(f.fileno()).st_size == 0:
                yield b""
                return
            with mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as data:
                yield data

    def _index(self) -> dict[str, TopicInfo]:
        """Topics with message counts: from the summary if the file is finished, else by a scan."""
        with self._data() as data:
            if scan.has_valid_ends(data) and not scan.McapScan(data).oversized_chunk():
                topics = self._index_from_summary()
                if topics is not None:
                    return topics
            return self._index_by_scan(data)

    def _index_from_summary(self) -> dict[str, TopicInfo] | None:
        try:
            with open_input_file(self.mcap_path, "bag") as f:
                summary = make_reader(f).get_summary()
        except (McapError, struct.error, ValueError, EOFError):
            return None
        if summary is None or summary.statistics is None:
            return None
        counts = summary.statistics.channel_message_counts
        types = {sid: s.name for sid, s in summary.schemas.items()}
        return {c.topic: _topic_info(c, types.get(c.schema_id, ""), counts.get(c.id, 0))
                for c in summary.channels.values()}

    def _index_by_scan(self, data: scan.Buffer) -> dict[str, TopicInfo]:
        types: dict[int, str] = {}
        channels: dict[int, Channel] = {}
        counts: dict[int, int] = {}
        progress = _Progress()
        walk = scan.McapScan(data)
        for opcode, buf, start, end in walk.records():
            if opcode == scan.OP_MESSAGE:
                channel_id, log_time = scan.message_head(buf, start)
                counts[channel_id] = counts.get(channel_id, 0) + 1
                progress.count, progress.last_log_ns = progress.count + 1, log_time
            elif opcode in (scan.OP_SCHEMA, scan.OP_CHANNEL):
                try:
                    if opcode == scan.OP_SCHEMA:
                        schema = scan.parse_schema(bytes(buf[start:end]))
                        types[schema.id] = schema.name
                    else:
                        channel = scan.parse_channel(bytes(buf[start:end]))
                        channels[channel.id] = channel
                except (McapError, struct.error, UnicodeDecodeError):
                    walk.damage = scan.Damage(start, "a schema or channel record is malformed")
                    break
        if walk.damage is None and not scan.has_valid_ends(data):
            walk.damage = scan.Damage(len(data), "the summary after the complete data is cut off")
        self.damage = walk.damage
        if walk.damage is not None:
            self._warn_damage(walk.damage, len(data), progress)
        return {c.topic: _topic_info(c, types.get(c.schema_id, ""), counts.get(c.id, 0))
                for c in channels.values()}

    def _scan_messages(self, channel_ids: Collection[int]) -> Iterator[tuple[int, int, bytes]]:
        """``(channel id, log time, data)`` of the messages on ``channel_ids``, in file order."""
        progress = _Progress()
        data_offset = scan.MESSAGE_DATA_OFFSET
        message_head = scan.message_head
        with self._data() as data:
            walk = scan.McapScan(data)
            for opcode, buf, start, end in walk.records():
                if opcode == scan.OP_MESSAGE:
                    channel_id, log_time = message_head(buf, start)
                    progress.count += 1
                    progress.last_log_ns = log_time
                    if channel_id in channel_ids:
                        yield channel_id, log_time, buf[start + data_offset:end]
            if walk.damage is not None:
                self._warn_damage(walk.damage, len(data), progress)

    def _top_level(self, opcode: int, parse: Callable[[bytes], _Record]) -> list[_Record]:
        """Parse every top-level record with ``opcode`` (metadata, attachments)."""
        found: list[_Record] = []
        with self._data() as data:
            walk = scan.McapScan(data)
            for op, buf, start, end in walk.records(expand_chunks=False):
                if op == opcode:
                    try:
                        found.append(parse(bytes(buf[start:end])))
                    except (McapError, struct.error, UnicodeDecodeError):
                        walk.damage = scan.Damage(start - 9, "a malformed metadata/attachment")
                        break
            if walk.damage is not None:
                self._warn_damage(walk.damage, len(data), None)
        return found

    def _warn_damage(self, damage: scan.Damage, size: int, progress: _Progress | None) -> None:
        """Warn once per damage location."""
        if damage.offset in self._reported_damage:
            return
        self._reported_damage.add(damage.offset)
        text = f"{self.mcap_path}: {damage.reason} at byte {damage.offset} of {size}"
        if progress is None:
            text += "; reading stopped there"
        elif progress.count:
            text += (f"; reading stopped there after {progress.count} complete messages, the last "
                     f"logged at {progress.last_log_ns} ns ({progress.last_log_ns / 1e9:.6f} s)")
        else:
            text += "; reading stopped there, before any complete message"
        warn(TruncatedBagWarning(text))


def _topic_info(channel: Channel, msg_type: str, count: int) -> TopicInfo:
    return TopicInfo(
        topic=channel.topic,
        msg_type=msg_type,
        message_count=count,
        offered_qos_profiles=channel.metadata.get("offered_qos_profiles", ""),
        type_description_hash=channel.metadata.get("topic_type_hash", ""),
        channel_id=channel.id,
    )


class RosbagsBag(Bag):
    """Any other rosbag2 bag (sqlite3, split or compressed files), read with ``rosbags``.

    Several connections of one topic (a merged bag, several publishers) form one topic whose
    ``offered_qos_profiles`` lists all their profiles. Messages come in log-time order.
    """

    def __init__(self, source: Path, storage_id: str):
        super().__init__(source)
        self.storage = f"rosbag2 {storage_id}"
        groups: dict[str, list] = {}
        with self._reader() as reader:
            for connection in reader.connections:
                groups.setdefault(connection.topic, []).append(connection)
        for channel_id, (topic, connections) in enumerate(groups.items(), start=1):
            types = sorted({c.msgtype for c in connections})
            if len(types) > 1:
                raise ConfigError(str(source), topic, f"carries several types ({', '.join(types)})",
                                  allowed="one message type per topic")
            profiles = [q for c in connections for q in getattr(c.ext, "offered_qos_profiles", [])]
            self.topics[topic] = TopicInfo(
                topic=topic, msg_type=types[0],
                message_count=sum(c.msgcount for c in connections),
                offered_qos_profiles=_qos_profiles_yaml(profiles),
                type_description_hash=connections[0].digest or "", channel_id=channel_id)

    @contextlib.contextmanager
    def _reader(self) -> Iterator[Any]:
        """An opened ``rosbags.rosbag2.Reader``; whatever it rejects is one ConfigError."""
        from rosbags.rosbag2 import Reader

        try:
            reader = Reader(self.source)
            reader.open()
        except Exception as exc:     # a third-party reader at the edge: any failure is bad input
            raise _unreadable(self.source, exc) from None
        try:
            yield reader
        finally:
            with contextlib.suppress(Exception):
                reader.close()

    def _scan_messages(self, channel_ids: Collection[int]) -> Iterator[tuple[int, int, bytes]]:
        wanted = {t.topic: t.channel_id for t in self.topics.values()
                  if t.channel_id in channel_ids}
        if not wanted:
            return       # rosbags reads every connection when given none
        with self._reader() as reader:
            connections = [c for c in reader.connections if c.topic in wanted]
            messages = reader.messages(connections=connections)
            while True:
                try:
                    connection, log_time, data = next(messages)
                except StopIteration:
                    return
                except Exception as exc:     # a damaged database or file: one line
                    raise _unreadable(self.source, exc) from None
                yield wanted[connection.topic], log_time, data


def _unreadable(source: Path, exc: BaseException) -> ConfigError:
    detail = " ".join(str(exc).split()) or type(exc).__name__
    return ConfigError(str(source), "", f"cannot be read as a rosbag2 bag (rosbags: {detail})",
                       allowed=_EXPECTED)


def _qos_profiles_yaml(profiles: list[Any]) -> str:
    """rosbags' QoS profiles as an ``offered_qos_profiles`` YAML string (rosbag2 Jazzy names)."""
    if not profiles:
        return ""

    def span(t: Any) -> dict[str, int]:
        return {"sec": int(t.sec), "nsec": int(t.nsec)}

    return yaml.safe_dump([{
        "history": q.history.name.lower(), "depth": int(q.depth),
        "reliability": q.reliability.name.lower(), "durability": q.durability.name.lower(),
        "deadline": span(q.deadline), "lifespan": span(q.lifespan),
        "liveliness": q.liveliness.name.lower(),
        "liveliness_lease_duration": span(q.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": bool(q.avoid_ros_namespace_conventions),
    } for q in profiles], sort_keys=False)


def _open_storage(path: Path) -> Bag:
    """The reader for ``path`` (see the module docstring), or a ConfigError saying what is wrong."""
    mode = _bag_path_mode(path)
    if stat.S_ISREG(mode) and path.name == "metadata.yaml":
        path = path.parent
        mode = _bag_path_mode(path)
    if stat.S_ISDIR(mode):
        return _open_directory(path)
    head = _head(path)
    if head == scan.MAGIC:
        return McapBag(path, path)
    if head.startswith(_ROS1_MAGIC) or path.suffix == ".bag":
        raise _ros1_bag(path)
    if path.suffix == ".db3" and head:
        return RosbagsBag(path, "sqlite3")
    problem = "is empty" if not head else "is not an MCAP file (no MCAP magic at its start)"
    raise ConfigError(str(path), "", problem, allowed=_EXPECTED)


def _open_directory(bag_dir: Path) -> Bag:
    """A rosbag2 directory: its ``metadata.yaml`` if it is sound, else the storage files it holds."""
    listed, problem = _bag_metadata(bag_dir)
    if listed is not None:
        storage_id, files, compressed = listed
        missing = [f for f in files if not f.is_file()]
        for f in missing:
            if os.path.lexists(f):
                _bag_path_mode(f)               # a FIFO, a device, a loop: said as such
        if missing:
            raise ConfigError(str(missing[0]), "", "is listed in metadata.yaml but missing",
                              allowed=_EXPECTED)
        if storage_id == "mcap" and len(files) == 1 and not compressed:
            return McapBag(bag_dir, _checked_mcap(files[0]))
        if compressed == "file":
            for f in files:
                _check_compressed_file(f)
        return RosbagsBag(bag_dir, storage_id)
    mcaps, db3s = sorted(bag_dir.glob("*.mcap")), sorted(bag_dir.glob("*.db3"))
    if problem is not None:
        if len(mcaps) != 1:
            raise ConfigError(str(bag_dir / "metadata.yaml"), "", problem,
                              allowed="rosbag2 metadata (or one .mcap file beside it)")
        warn(BagContentWarning(f"{bag_dir / 'metadata.yaml'}: {problem}; reading "
                               f"{mcaps[0].name} alone"))
    if len(mcaps) == 1:
        return McapBag(bag_dir, _checked_mcap(mcaps[0]))
    if len(mcaps) > 1 or len(db3s) > 1:
        count = len(mcaps) if len(mcaps) > 1 else len(db3s)
        raise ConfigError(str(bag_dir), "", f"is a split bag ({count} files) without "
                          "metadata.yaml", allowed="a rosbag2 directory with its metadata.yaml")
    if db3s:
        _head(db3s[0])                          # a regular file, never a FIFO handed to sqlite
        return RosbagsBag(db3s[0], "sqlite3")
    if list(bag_dir.glob("*.bag")):
        raise _ros1_bag(next(bag_dir.glob("*.bag")))
    raise ConfigError(str(bag_dir), "", "is not a bag: the directory holds no .mcap file and no "
                      ".db3 file", allowed=_EXPECTED)


def _bag_path_mode(path: Path) -> int:
    """``st_mode`` of a bag path that is a directory or a regular file; anything else (missing,
    a FIFO, a device, a symlink loop, a NUL byte in the name) is one ConfigError line."""
    name = os.fspath(path)
    if "\0" in name:
        raise ConfigError(quote(name), "", "the file name holds a NUL byte", allowed=_EXPECTED)
    try:
        mode = os.stat(name).st_mode
    except FileNotFoundError:
        raise ConfigError(name, "", "does not exist", allowed=_EXPECTED) from None
    except OSError as exc:
        raise ConfigError(name, "", f"cannot be read as a bag ({exc.strerror or exc})",
                          allowed=_EXPECTED) from None
    if not (stat.S_ISDIR(mode) or stat.S_ISREG(mode)):
        raise ConfigError(name, "", f"cannot be read as a bag: it is {file_kind(mode)}",
                          allowed=_EXPECTED)
    return mode


def _head(path: Path) -> bytes:
    """The first bytes of a bag file, opened as a regular file only (never blocks)."""
    with open_input_file(path, "bag") as f:
        return f.read(len(scan.MAGIC))


def _checked_mcap(path: Path) -> Path:
    head = _head(path)
    if head != scan.MAGIC:
        problem = "is empty" if not head else "is not an MCAP file (no MCAP magic at its start)"
        raise ConfigError(str(path), "", problem, allowed=_EXPECTED)
    return path


def _ros1_bag(path: Path) -> ConfigError:
    return ConfigError(str(path), "", "is a ROS 1 bag",
                       allowed=f"a rosbag2 bag; convert it with: rosbags-convert --src {path} "
                       f"--dst {path.with_suffix('')}-ros2")


def _check_compressed_file(path: Path) -> None:
    """A whole-file zstd storage (rosbag2 ``compression_mode: FILE``) that ``rosbags`` would
    inflate into the temporary directory: its frame must state its size, within
    :func:`~netmrac.bag._mcap_scan.chunk_size_limit` of the file's own size (as a chunk)."""
    import zstandard

    with open_input_file(path, "bag") as f:     # a regular file only (never blocks)
        head = f.read(18)                        # the largest zstd frame header
    size = path.stat().st_size
    try:
        claimed = zstandard.frame_content_size(head)
    except zstandard.ZstdError:
        raise ConfigError(str(path), "", "is not a zstd file", "a zstd-compressed rosbag2 "
                          "storage file (compression_format: zstd)") from None
    if claimed < 0:
        raise ConfigError(str(path), "", "is a zstd frame that does not state its size",
                          "a file rosbag2 compressed (its frames state their size)")
    if claimed > scan.chunk_size_limit(size):
        raise ConfigError(str(path), "", scan.chunk_size_problem(claimed, size).replace(
            "a chunk claims", "its zstd frame claims"), "a compressed rosbag2 storage file")


def _bag_metadata(bag_dir: Path) -> tuple[tuple[str, list[Path], bool] | None, str | None]:
    """``((storage id, files, compression mode or ""), None)`` from a sound ``metadata.yaml``, else
    ``(None, problem)`` -- ``problem`` is None when there is no ``metadata.yaml``."""
    meta = bag_dir / "metadata.yaml"
    if not meta.exists() and not meta.is_symlink():
        return None, None
    try:
        data = parse_yaml(read_input_bytes(meta, "bag metadata").decode("utf-8"), str(meta))
    except ConfigError as exc:      # a FIFO, a device, a huge file, an alias bomb: one line
        return None, exc.problem
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        return None, f"is not YAML ({' '.join(str(exc).split())[:120]})"
    info = data.get("rosbag2_bagfile_information") if isinstance(data, dict) else None
    if not isinstance(info, dict):
        return None, "has no rosbag2_bagfile_information mapping"
    names, storage_id = info.get("relative_file_paths"), info.get("storage_identifier")
    if not (isinstance(names, list) and names and all(isinstance(n, str) for n in names)):
        return None, "relative_file_paths is not a list of file names"
    if not isinstance(storage_id, str) or not storage_id:
        return None, "storage_identifier is missing"
    mode = str(info.get("compression_mode") or "").lower()
    files = [bag_dir / Path(n).name for n in names]
    return (storage_id, files, "" if mode in ("", "none") else mode), None


def is_netmrac_topic(topic: str) -> bool:
    """True for the topics netmrac nodes publish (``/leader/...``, ``/agent_<i>/...``)."""
    return topic.startswith(NETMRAC_TOPIC_PREFIXES)


def open_bag(path: str | os.PathLike[str] | Bag, *, require_netmrac: bool = True) -> Bag:
    """Open a rosbag2 bag -- a directory, an ``.mcap`` or ``.db3`` file -- for reading.

    netmrac's own MCAP reader serves a bag in one MCAP file; ``rosbags`` every other rosbag2
    bag (:class:`RosbagsBag`). A directory whose ``metadata.yaml`` is garbage but which holds
    one ``.mcap`` file is read from that file, with a :class:`BagContentWarning`.

    Raises
    ------
    ConfigError
        If ``path`` does not exist, is not a rosbag2 bag (a ROS 1 bag is named as such, with
        the command that converts it), cannot be read, holds no messages, or (with
        ``require_netmrac``) has no message on a netmrac topic.

    Warns
    -----
    TruncatedBagWarning
        If the file is cut off or damaged; the bag then holds the messages before the damage.
    """
    if isinstance(path, Bag):
        return path
    if not isinstance(path, (str, os.PathLike)) or "\0" in os.fspath(path):
        raise ConfigError(quote(path), "", "is not the path of a bag (a str or Path, no NUL)",
                          "a bag directory or its .mcap file")
    source = Path(path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        bag = _open_storage(source)
    if bag.message_count == 0 and bag.damage is not None \
            and "cut off" not in bag.damage.reason:      # damaged, not merely stopped early
        raise ConfigError(str(source), "", f"is an empty bag: {bag.damage.reason} at byte "
                          f"{bag.damage.offset}, before any complete message",
                          allowed="a bag recorded by a netmrac run")
    for caught_warning in caught:
        warn(caught_warning.message)
    if bag.message_count == 0:
        cut = " before its first complete chunk (the recorder stopped early)" if bag.damage else ""
        raise ConfigError(str(source), "", f"is an empty bag: no messages{cut}",
                          allowed="a bag recorded by a netmrac run")
    if require_netmrac and not any(is_netmrac_topic(t.topic) and t.message_count
                                   for t in bag.topics.values()):
        found = ", ".join(f"{t.topic} ({t.message_count})" for t in bag.topics.values())
        raise ConfigError(str(source), "", f"has no messages on netmrac topics (it has {found})",
                          allowed="topics /leader/... or /agent_<i>/...")
    return bag


def read_raw(path: str | os.PathLike[str] | Bag,
             topics: Iterable[str] | None = None) -> Iterator[RawMessage]:
    """Yield ``(topic, msg_type, log_time_ns, data)`` of each message, in storage order."""
    return open_bag(path).messages(topics)


def read_topics(path: str | os.PathLike[str] | Bag) -> dict[str, TopicInfo]:
    """Topics of a bag with type, message count and offered QoS (YAML string)."""
    return dict(open_bag(path).topics)


def read_metadata(path: str | os.PathLike[str] | Bag) -> dict[str, dict[str, str]]:
    """MCAP metadata records of a bag by name (includes rosbag2's own ``rosbag2`` record)."""
    return open_bag(path).metadata()


def read_attachments(path: str | os.PathLike[str] | Bag) -> dict[str, bytes]:
    """MCAP attachments of a bag by name."""
    return open_bag(path).attachments()


def read_joint_state_columns(path: str | os.PathLike[str] | Bag,
                             topics: Iterable[str] | None = None) -> dict[str, JointStateColumns]:
    """Decode the JointState topics of a bag (default: all of them) into columns."""
    return open_bag(path).joint_state_columns(topics)
