"""Column-wise decoding of ``sensor_msgs/msg/JointState`` CDR payloads.

All messages of a netmrac topic come from one publisher with fixed field names, so they have the
same CDR byte layout and differ only in the stamp and the position values. Such a topic is
decoded in bulk: the payloads are concatenated and read with one structured numpy dtype whose
field offsets come from walking the first message. Every data byte besides the stamp and the
values (encapsulation header, frame id, names, array lengths, velocity, effort; not alignment
padding, whose content is undefined) is checked to equal the first message's, so the bulk result
is exactly what per-message deserialization gives. Topics that fail the check are decoded
message by message with rclpy.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netmrac.bag.errors import BagContentWarning, warn
from netmrac.base.errors import ConfigError
from netmrac.wire.cdr import _BODY, _Layout, _layout, canonical_cdr  # noqa: F401  (re-exported)

JOINT_STATE_TYPE = "sensor_msgs/msg/JointState"

_CHECK_ROWS = 1 << 16


@dataclass(frozen=True)
class JointStateColumns:
    """All JointState messages of one topic, as columns.

    Attributes
    ----------
    log_time_ns : ndarray of int64, shape (n,)
        Time the recorder received each message.
    stamp_ns : ndarray of int64, shape (n,)
        ``header.stamp`` (simulation time) as ``sec * 1e9 + nanosec``.
    frame_id : str
        ``header.frame_id`` of the first message: the publishing node.
    names : tuple of str
        ``name`` of the first message: the field names.
    values : ndarray of float64, shape (n, len(names))
        ``position`` of each message, one column per name.
    """

    log_time_ns: np.ndarray
    stamp_ns: np.ndarray
    frame_id: str
    names: tuple[str, ...]
    values: np.ndarray

    def __len__(self) -> int:
        return len(self.log_time_ns)

    def column(self, name: str) -> np.ndarray:
        """The values of field ``name`` (a view into :attr:`values`)."""
        try:
            return self.values[:, self.names.index(name)]
        except ValueError:
            raise KeyError(f"no field {name!r}; fields are {', '.join(self.names)}") from None


def decode_joint_states(log_times: list[int], payloads: list[bytes],
                        where: str) -> JointStateColumns:
    """Decode the JointState ``payloads`` of one topic (``where`` names it in warnings)."""
    log_time_ns = np.asarray(log_times, dtype=np.int64)
    if not payloads:
        return JointStateColumns(log_time_ns, np.zeros(0, np.int64), "", (),
                                 np.zeros((0, 0), np.float64))
    layout = _layout(payloads[0])
    if layout is not None and layout.n_position == len(layout.names):
        bulk = _decode_bulk(layout, payloads)
        if bulk is not None:
            stamp_ns, values, nanosec = bulk
            _check_nanosec(nanosec, log_time_ns, where)
            return JointStateColumns(log_time_ns, stamp_ns, layout.frame_id, layout.names, values)
    return _decode_each(log_time_ns, payloads, where)


def _check_nanosec(nanosec: np.ndarray, log_time_ns: np.ndarray, where: str) -> None:
    """Every ``header.stamp.nanosec`` below 10^9 (a valid ROS time), or one line naming the
    first message that is not (its stamp would be read as another time)."""
    bad = np.flatnonzero(np.asarray(nanosec) >= 1_000_000_000)
    if bad.size:
        i = int(bad[0])
        raise ConfigError(where, "", f"message {i + 1} (logged at {int(log_time_ns[i])} ns): "
                          f"header.stamp.nanosec is {int(nanosec[i])}, not below 10^9",
                          "valid ROS times (nanosec in 0..999999999)")


def _decode_bulk(layout: _Layout, payloads: list[bytes]) -> tuple[np.ndarray, np.ndarray] | None:
    """Stamps and values of same-layout payloads, or ``None`` if they do not share one layout."""
    n, length = len(payloads), len(payloads[0])
    if any(len(p) != length for p in payloads):
        return None
    blob = b"".join(payloads)
    if not _same_bytes(blob, n, length, layout.fixed):
        return None
    o = layout.byte_order
    record = np.dtype({
        "names": ["sec", "nanosec", "values"],
        "formats": [o + "i4", o + "u4", (o + "f8", (layout.n_position,))],
        "offsets": [_BODY, _BODY + 4, layout.position_offset],
        "itemsize": length,
    })
    rows = np.frombuffer(blob, dtype=record)
    stamp_ns = rows["sec"].astype(np.int64) * 1_000_000_000 + rows["nanosec"]
    values = np.ascontiguousarray(rows["values"], dtype=np.float64)
    return stamp_ns, values, rows["nanosec"]


def _same_bytes(blob: bytes, n: int, length: int, spans: tuple[tuple[int, int], ...]) -> bool:
    """True if all ``length``-byte rows of ``blob`` equal the first one within ``spans``."""
    rows = np.frombuffer(blob, np.uint8).reshape(n, length)
    for lo, hi in spans:
        first = rows[0, lo:hi]
        for block in range(0, n, _CHECK_ROWS):
            part = rows[block:block + _CHECK_ROWS, lo:hi]
            if not (part == first).all():
                return False
    return True


def _decode_each(log_time_ns: np.ndarray, payloads: list[bytes], where: str) -> JointStateColumns:
    """Per-message fallback with rclpy; columns follow the first message's names."""
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import JointState

    messages = []
    for i, payload in enumerate(payloads):
        try:                 # walked here first: rmw would print its complaint to stderr
            if _layout(payload) is None:
                raise ValueError("not a plain-CDR JointState")
            messages.append(deserialize_message(payload, JointState))
        except Exception:  # noqa: BLE001 - rmw's error for any bytes that are not the type
            raise ConfigError(where, "", f"message {i + 1} (logged at {int(log_time_ns[i])} ns, "
                              f"{len(payload)} bytes) is not a CDR JointState",
                              "a bag whose messages are what their topic's type says") from None
    first = messages[0]
    names = tuple(first.name)
    frame_id = first.header.frame_id
    column_of = {name: j for j, name in enumerate(names)}
    _check_nanosec(np.array([m.header.stamp.nanosec for m in messages], dtype=np.int64),
                   log_time_ns, where)
    stamp_ns = np.array([m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
                         for m in messages], dtype=np.int64)
    values = np.full((len(messages), len(names)), np.nan)
    other_names = bad_length = 0
    for i, m in enumerate(messages):
        position = m.position
        if len(position) != len(m.name):
            bad_length += 1
        if tuple(m.name) == names:
            k = min(len(position), len(names))
            values[i, :k] = position[:k]
            continue
        other_names += 1
        for name, value in zip(m.name, position):
            j = column_of.get(name)
            if j is not None:
                values[i, j] = value
    other_frame = sum(m.header.frame_id != frame_id for m in messages)
    n = len(messages)
    if other_names:
        warn(BagContentWarning(
            f"{where}: {other_names} of {n} messages have other names than the first "
            f"({', '.join(names)}); their values are mapped by name, missing ones are NaN"))
    if bad_length:
        warn(BagContentWarning(
            f"{where}: {bad_length} of {n} messages have a different number of names and "
            f"positions; missing values are NaN"))
    if other_frame:
        warn(BagContentWarning(
            f"{where}: {other_frame} of {n} messages have another frame_id than the first "
            f"({frame_id!r})"))
    return JointStateColumns(log_time_ns, stamp_ns, frame_id, names, values)
