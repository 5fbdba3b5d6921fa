"""Writing rosbag2-compatible (ROS 2 Jazzy, metadata version 9) MCAP bags.

A bag is a directory ``<bag>/`` holding ``<bag>_0.mcap`` and, once closed, ``metadata.yaml``.
Messages are written as the raw CDR bytes a publisher sent; nothing is re-encoded.
"""
from __future__ import annotations

import os
import struct
import time
from importlib import metadata as _package_metadata
from pathlib import Path
from types import TracebackType
from typing import Literal

import numpy as np
import yaml
from mcap.writer import LIBRARY_IDENTIFIER as MCAP_LIBRARY
from mcap.writer import CompressionType
from mcap.writer import Writer as McapWriter
from mcap.records import MessageIndex

from netmrac.bag.schema import message_definition, type_description_hash
from netmrac.base.errors import ConfigError
from netmrac.base.files import create_new_file, make_dir, write_file

ROS_DISTRO = "jazzy"
METADATA_VERSION = 9
STORAGE_IDENTIFIER = "mcap"
METADATA_FILE = "metadata.yaml"
ROSBAG2_METADATA_RECORD = "rosbag2"
DEFAULT_CHUNK_SIZE = 1 << 20


def _library() -> str:
    """The MCAP header's library string, e.g. ``netmrac/0.2.0; mcap-python/1.6.0``."""
    try:
        ours = _package_metadata.version("netmrac")
    except _package_metadata.PackageNotFoundError:
        ours = "unknown"
    return f"netmrac/{ours}; {MCAP_LIBRARY}"


LIBRARY = _library()

_INFINITE = {"sec": 9223372036, "nsec": 854775807}  # RMW_DURATION_INFINITE, as rosbag2 writes it
_COMPRESSION = {
    "zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE,
}


def offered_qos_yaml(
    reliability: Literal["reliable", "best_effort"] = "reliable",
    durability: Literal["volatile", "transient_local"] = "volatile",
    history: Literal["keep_last", "keep_all"] = "keep_last",
    depth: int = 10,
) -> str:
    """Return an ``offered_qos_profiles`` string (one profile) in rosbag2 Jazzy's YAML format.

    The defaults are those of a default rclpy publisher: reliable, volatile, keep-last 10,
    infinite deadline/lifespan/lease, automatic liveliness.
    """
    profile = {
        "history": history,
        "depth": depth,
        "reliability": reliability,
        "durability": durability,
        "deadline": dict(_INFINITE),
        "lifespan": dict(_INFINITE),
        "liveliness": "automatic",
        "liveliness_lease_duration": dict(_INFINITE),
        "avoid_ros_namespace_conventions": False,
    }
    return _dump_yaml([profile])


def offered_qos_yaml_of(profiles) -> str:
    """``offered_qos_profiles`` of the QoS profiles publishers really offer, rosbag2 style.

    ``profiles`` are rclpy ``QoSProfile`` objects (e.g. ``TopicEndpointInfo.qos_profile`` of
    ``Node.get_publishers_info_by_topic``), read by attribute so that this layer needs no
    rclpy. An unspecified duration (0) is written as infinite, as rosbag2 does.
    """
    def duration(value) -> dict[str, int]:
        ns = int(getattr(value, "nanoseconds", value) or 0)
        if ns <= 0 or ns >= 2**63 - 1:
            return dict(_INFINITE)
        return {"sec": ns // 10**9, "nsec": ns % 10**9}

    def policy(value) -> str:
        return getattr(value, "name", str(value)).lower()

    return _dump_yaml([{
        "history": policy(q.history),
        "depth": int(q.depth),
        "reliability": policy(q.reliability),
        "durability": policy(q.durability),
        "deadline": duration(q.deadline),
        "lifespan": duration(q.lifespan),
        "liveliness": policy(q.liveliness),
        "liveliness_lease_duration": duration(q.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": bool(q.avoid_ros_namespace_conventions),
    } for q in profiles])


class _RosbagYamlDumper(yaml.SafeDumper):
    """Block-style YAML like rosbag2's yaml-cpp output: indented lists, no anchors/aliases."""

    def ignore_aliases(self, data: object) -> bool:
        return True

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)


def _dump_yaml(data: object) -> str:
    return yaml.dump(data, Dumper=_RosbagYamlDumper, sort_keys=False,
                     default_flow_style=False, allow_unicode=True).strip()


class _WriteThroughFile:
    """A file whose every write goes straight to the OS.

    The MCAP writer issues one write per finished chunk (or per metadata/attachment record),
    so no userspace buffer is needed, and a crash loses at most the chunk being built.
    """

    def __init__(self, path: Path):
        self._file = create_new_file(path)      # new, not through a link; closed in close()

    def write(self, data: bytes | bytearray | memoryview) -> int:
        view = memoryview(data)
        while view:
            view = view[self._file.write(view):]
        return len(data)

    def tell(self) -> int:
        return self._file.tell()

    def flush(self) -> None:
        """Nothing is buffered here."""

    def close(self) -> None:
        self._file.close()


class _Topic:
    __slots__ = ("channel_id", "name", "msg_type", "qos_yaml", "type_hash", "count")

    def __init__(self, channel_id: int, name: str, msg_type: str, qos_yaml: str, type_hash: str):
        self.channel_id, self.name, self.msg_type = channel_id, name, msg_type
        self.qos_yaml, self.type_hash, self.count = qos_yaml, type_hash, 0


class BagWriter:
    """Write a rosbag2 bag directory with one chunked MCAP file (profile ``ros2``).

    Parameters
    ----------
    bag_dir : str or Path
        Bag directory to create; it must not exist or be empty.
    storage_name : str, optional
        File name of the MCAP file inside ``bag_dir``; default ``<dirname>_0.mcap`` as rosbag2.
    compression : {"zstd", "lz4", "none"}
        Chunk compression.
    chunk_size : int
        Uncompressed bytes after which a chunk is written out; a crash loses at most one chunk.

    Use as a context manager, or call :meth:`close`: only a closed bag has its MCAP summary and
    ``metadata.yaml`` (the reader copes without them, rosbag2 and rosbags do not). A writer is
    not thread-safe; call it from one thread (e.g. the recorder's executor).
    """

    def __init__(
        self,
        bag_dir: str | os.PathLike[str],
        *,
        storage_name: str | None = None,
        compression: Literal["zstd", "lz4", "none"] = "zstd",
        chunk_size: int = DEFAULT_CHUNK_SIZE,
    ):
        self.bag_dir = Path(bag_dir)
        if compression not in _COMPRESSION:
            raise ConfigError(str(self.bag_dir), "compression", f"is {compression!r}",
                              allowed=", ".join(_COMPRESSION))
        if self.bag_dir.is_symlink():
            raise ConfigError(str(self.bag_dir), "", "is a symbolic link; a bag is written into "
                              "a real directory, never through a link",
                              allowed="a new bag directory")
        if self.bag_dir.exists() and (not self.bag_dir.is_dir() or any(self.bag_dir.iterdir())):
            raise ConfigError(str(self.bag_dir), "", "already exists and is not an empty directory",
                              allowed="a new bag directory")
        name = storage_name or f"{self.bag_dir.name}_0.mcap"
        if Path(name).name != name or not name.endswith(".mcap"):
            raise ConfigError(str(self.bag_dir), "storage_name", f"is {name!r}",
                              allowed="a plain file name ending in .mcap")
        make_dir(self.bag_dir)
        self.mcap_path = self.bag_dir / name
        self._file = _WriteThroughFile(self.mcap_path)
        self._mcap = McapWriter(self._file, chunk_size=chunk_size,
                                compression=_COMPRESSION[compression])
        self._mcap.start(profile="ros2", library=LIBRARY)
        self._schemas: dict[str, int] = {}
        self._topics: dict[str, _Topic] = {}
        self._by_channel: dict[int, _Topic] = {}
        self._start_ns: int | None = None
        self._end_ns = 0
        self._closed = False

    # -- topics and messages -------------------------------------------------------------------

    def add_topic(self, topic: str, msg_type: str, qos_profiles_yaml: str | None = None) -> int:
        """Register ``topic`` carrying ``msg_type`` (e.g. ``sensor_msgs/msg/JointState``).

        ``qos_profiles_yaml`` is the publishers' offered QoS in rosbag2's YAML list format
        (see :func:`offered_qos_yaml`, the default). Registering the same topic and type again
        returns the existing channel id.
        """
        self._check_open()
        known = self._topics.get(topic)
        if known is not None:
            if known.msg_type != msg_type:
                raise ConfigError(str(self.bag_dir), topic,
                                  f"already registered as {known.msg_type}",
                                  allowed=f"one type per topic, not also {msg_type}")
            return known.channel_id
        if not topic.startswith("/"):
            raise ConfigError(str(self.bag_dir), topic, "is not an absolute topic name",
                              allowed="a name starting with '/'")
        qos_yaml = offered_qos_yaml() if qos_profiles_yaml is None else qos_profiles_yaml
        _parse_qos(qos_yaml, f"{self.bag_dir}: {topic}")
        schema_id = self._schemas.get(msg_type)
        if schema_id is None:
            definition = message_definition(msg_type)
            schema_id = self._mcap.register_schema(msg_type, "ros2msg", definition.encode())
            self._schemas[msg_type] = schema_id
        type_hash = type_description_hash(msg_type)
        channel_id = self._mcap.register_channel(
            topic, "cdr", schema_id,
            metadata={"offered_qos_profiles": qos_yaml, "topic_type_hash": type_hash},
        )
        entry = _Topic(channel_id, topic, msg_type, qos_yaml, type_hash)
        self._topics[topic] = self._by_channel[channel_id] = entry
        return channel_id

    def write(
        self,
        channel_id_or_topic: int | str,
        data: bytes,
        log_time_ns: int,
        publish_time_ns: int | None = None,
    ) -> None:
        """Append one serialized (CDR) message; ``log_time_ns`` is the receive time."""
        entry = (self._by_channel.get(channel_id_or_topic) if isinstance(channel_id_or_topic, int)
                 else self._topics.get(channel_id_or_topic))
        if entry is None or self._closed:
            self._check_open()
            raise ConfigError(str(self.bag_dir), str(channel_id_or_topic),
                              "is not a registered topic or channel id",
                              allowed="call add_topic first")
        self._mcap.add_message(entry.channel_id, log_time_ns, data,
                               log_time_ns if publish_time_ns is None else publish_time_ns)
        entry.count += 1
        if self._start_ns is None or log_time_ns < self._start_ns:
            self._start_ns = log_time_ns
        if log_time_ns > self._end_ns:
            self._end_ns = log_time_ns

    def write_many(self, channel_ids: list[int], payloads: list[bytes],
                   log_time_ns: int | Sequence[int]) -> None:
        """Append the messages ``payloads`` on ``channel_ids``, logged at ``log_time_ns`` (one
        time for all, or one per message).

        The same records and indices as one :meth:`write` each; a recorder writes a batch of
        rounds at once, so the per-message work of the mcap writer (a record object, six
        stream writes) is done here with one pack per message.
        """
        times = [int(log_time_ns)] * len(payloads) if isinstance(log_time_ns, (int, np.integer)) \
            else [int(t) for t in log_time_ns]
        if len(times) != len(payloads):
            raise ValueError(f"{len(times)} log times for {len(payloads)} messages")
        fast = _fast_chunk(self._mcap)
        if fast is None or len(set(channel_ids) - self._by_channel.keys()) or self._closed:
            for channel_id, data, at in zip(channel_ids, payloads, times):
                self.write(channel_id, data, at, at)
            return
        builder, stats, finish, limit = fast
        pack, counts, by_channel = _MESSAGE_HEADER.pack, stats.channel_message_counts, \
            self._by_channel
        i, n = 0, len(payloads)
        while i < n:                 # a segment per chunk: the chunk is cut where write cuts it
            buffer, indices = builder.record_writer._buffer, builder.message_indices
            tell, put, first = buffer.tell, buffer.write, i
            while i < n:
                channel_id, data, at = channel_ids[i], payloads[i], times[i]
                index = indices.get(channel_id)
                if index is None:
                    index = indices[channel_id] = MessageIndex(channel_id=channel_id, records=[])
                index.records.append((at, tell()))
                put(pack(0x05, len(data) + 22, channel_id, 0, at, at))
                put(data)
                counts[channel_id] += 1
                by_channel[channel_id].count += 1
                i += 1
                if tell() > limit:
                    break
            low, high = min(times[first:i]), max(times[first:i])
            if builder.num_messages == 0:
                builder.message_start_time = low
            else:
                builder.message_start_time = min(builder.message_start_time, low)
            builder.message_end_time = max(builder.message_end_time, high)
            builder.num_messages += i - first
            finish()
        if n:
            low, high = min(times), max(times)
            stats.message_start_time = low if stats.message_count == 0 else \
                min(stats.message_start_time, low)
            stats.message_end_time = max(stats.message_end_time, high)
            stats.message_count += n
            if self._start_ns is None or low < self._start_ns:
                self._start_ns = low
            self._end_ns = max(self._end_ns, high)

    # -- metadata and attachments --------------------------------------------------------------

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """Write an MCAP metadata record ``name`` holding string key/value pairs."""
        self._check_open()
        bad = [k for k, v in data.items() if not isinstance(k, str) or not isinstance(v, str)]
        if bad:
            raise ConfigError(str(self.bag_dir), f"metadata.{name}",
                              f"has non-string entries {bad}",
                              allowed="str keys and str values")
        self._mcap.add_metadata(name, dict(data))

    def add_attachment(self, name: str, data: bytes, media_type: str) -> None:
        """Write an MCAP attachment (a named file, e.g. ``scenario.yaml``)."""
        self._check_open()
        now = time.time_ns()
        self._mcap.add_attachment(create_time=now, log_time=now, name=name,
                                  media_type=media_type, data=bytes(data))

    # -- lifetime ------------------------------------------------------------------------------

    def flush(self) -> None:
        """Write out the chunk being built (costs compression ratio; bounds the loss on a crash)."""
        self._check_open()
        self._mcap.flush()

    def close(self) -> None:
        """Finish the MCAP file (summary, footer) and write ``metadata.yaml``. Idempotent."""
        if self._closed:
            return
        self._closed = True
        info = self._bagfile_information()
        try:
            self._mcap.add_metadata(ROSBAG2_METADATA_RECORD,
                                    {"serialized_metadata": _dump_yaml(info)})
            self._mcap.finish()
        finally:
            self._file.close()
        write_file(self.bag_dir / METADATA_FILE,
                   _dump_yaml({"rosbag2_bagfile_information": info}) + "\n")

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return sum(t.count for t in self._topics.values())

    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError(f"bag {self.bag_dir} is already closed")

    def _bagfile_information(self) -> dict[str, object]:
        """The ``rosbag2_bagfile_information`` mapping, in rosbag2 Jazzy's key order."""
        start = self._start_ns or 0
        duration = {"nanoseconds": self._end_ns - start if self._start_ns is not None else 0}
        starting_time = {"nanoseconds_since_epoch": start}
        count = self.message_count
        return {
            "version": METADATA_VERSION,
            "storage_identifier": STORAGE_IDENTIFIER,
            "duration": duration,
            "starting_time": starting_time,
            "message_count": count,
            "topics_with_message_count": [
                {
                    "topic_metadata": {
                        "name": t.name,
                        "type": t.msg_type,
                        "serialization_format": "cdr",
                        "offered_qos_profiles": _parse_qos(t.qos_yaml, t.name),
                        "type_description_hash": t.type_hash,
                    },
                    "message_count": t.count,
                }
                for t in self._topics.values()
            ],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.mcap_path.name],
            "files": [{
                "path": self.mcap_path.name,
                "starting_time": starting_time,
                "duration": duration,
                "message_count": count,
            }],
            "custom_data": None,
            "ros_distro": ROS_DISTRO,
        }


def _parse_qos(qos_yaml: str, where: str) -> list[dict[str, object]]:
    """Parse an ``offered_qos_profiles`` string into the list metadata.yaml (v9) stores."""
    try:
        profiles = yaml.safe_load(qos_yaml) if qos_yaml.strip() else []
    except yaml.YAMLError as exc:
        raise ConfigError(where, "offered_qos_profiles", f"is not YAML ({exc})") from None
    if not isinstance(profiles, list) or not all(isinstance(p, dict) for p in profiles):
        raise ConfigError(where, "offered_qos_profiles", "is not a list of QoS mappings",
                          allowed="the format of offered_qos_yaml()")
    return profiles


_MESSAGE_HEADER = struct.Struct("<BQHIQQ")   # MCAP Message: opcode, length, channel, seq, times


def _fast_chunk(writer: McapWriter):
    """(chunk builder, statistics, finish-if-full, chunk size) of an mcap Writer, or None when
    this mcap does not have them as 1.5-1.6 does (BagWriter.write_many then writes one by one)."""
    builder = getattr(writer, "_Writer__chunk_builder", None)
    stats = getattr(writer, "_Writer__statistics", None)
    finish = getattr(writer, "_Writer__maybe_finalize_chunk", None)
    limit = getattr(writer, "_Writer__chunk_size", None)
    record_writer = getattr(builder, "record_writer", None)
    if None in (builder, stats, finish, limit) or not hasattr(record_writer, "_buffer") \
            or not hasattr(builder, "message_indices"):
        return None
    return builder, stats, finish, limit
