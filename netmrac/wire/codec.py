"""Fast encoding and decoding of netmrac's JointState samples (no per-field Python work).

A sample's CDR bytes are a template: the stamp sits at bytes 4..12 and the float64 values at an
offset that depends only on ``frame_id`` and ``names``. Encoding patches a copy of the
template; decoding locates the values once per (topic, message length) by deserializing one
message with rclpy and then reads that place directly.
"""
from __future__ import annotations

import struct

import numpy as np

from netmrac.wire.cdr import canonical_cdr

_STAMP = struct.Struct("<iI")
HEADER_BYTES = 4 + _STAMP.size   # encapsulation, then header.stamp: what stamp_ns reads
TAIL = 8   # the uint32 lengths of the empty velocity[] and effort[] that close a sample


def stamp_ns(data: bytes) -> int:
    """header.stamp (or Clock.clock) of a serialized message, in ns."""
    sec, nsec = _STAMP.unpack_from(data, 4)
    return sec * 1_000_000_000 + nsec


def split_ns(ns: int) -> tuple[int, int]:
    return ns // 1_000_000_000, ns % 1_000_000_000


def _values_offset(data: bytes, values) -> int:
    """Byte offset of the float64 ``values`` inside ``data`` (little-endian CDR)."""
    pattern = struct.pack(f"<{len(values)}d", *values)
    offset = bytes(data).rfind(pattern)
    if offset < 0 or data[:2] != b"\x00\x01":
        raise ValueError("not a little-endian CDR JointState with these values")
    return offset


class SampleCodec:
    """Serialize JointState samples with fixed ``frame_id`` and ``names`` by patching bytes."""

    def __init__(self, frame_id: str, names: list[str]):
        from rclpy.serialization import serialize_message
        from sensor_msgs.msg import JointState

        self.names, self.n = list(names), len(names)
        msg = JointState()
        msg.header.frame_id = frame_id
        msg.name = self.names
        msg.position = [1.0e300 - k for k in range(self.n)]    # sentinel, found below
        # serialize_message leaves padding and trailing bytes uninitialised; raw publishing
        # would send them as they are, so the template is cut and zeroed first.
        self._template = bytearray(canonical_cdr(serialize_message(msg)))
        self._offset = len(self._template) - TAIL - 8 * self.n
        if _values_offset(self._template, msg.position) != self._offset:
            raise RuntimeError("unexpected JointState CDR layout")   # pragma: no cover
        self._values = struct.Struct(f"<{self.n}d")
        self._rows_template = None       # the template as uint8, for encode_rows

    def encode(self, stamp: int, values) -> bytes:
        """CDR bytes of the sample with ``header.stamp`` = ``stamp`` ns."""
        buf = self._template[:]
        _STAMP.pack_into(buf, 4, *split_ns(stamp))
        self._values.pack_into(buf, self._offset, *values)
        return bytes(buf)

    def encode_rows(self, stamps: np.ndarray, rows: np.ndarray) -> list[bytes]:
        """The samples of ``rows`` (n x fields) stamped ``stamps`` (n ns), built at once:
        byte for byte what :meth:`encode` makes of each row (a recorder writes batches)."""
        n, size = len(rows), len(self._template)
        if self._rows_template is None:
            self._rows_template = np.frombuffer(bytes(self._template), dtype=np.uint8)
        stamps = np.asarray(stamps, dtype=np.int64)
        buf = np.empty((n, size), dtype=np.uint8)
        buf[:] = self._rows_template
        stamp = buf[:, 4:12].view("<u4")              # int32 sec, uint32 nanosec (>= 0)
        np.floor_divide(stamps, 1_000_000_000, out=stamp[:, 0], casting="unsafe")
        np.remainder(stamps, 1_000_000_000, out=stamp[:, 1], casting="unsafe")
        buf[:, self._offset:self._offset + 8 * self.n].view("<f8")[:] = rows
        blob = buf.tobytes()
        return [blob[i:i + size] for i in range(0, n * size, size)]


class SampleDecoder:
    """Read the values of JointState samples from one topic (layout learnt from the first)."""

    def __init__(self):
        self._offsets: dict[int, tuple[int, int]] = {}

    def values(self, data: bytes) -> np.ndarray:
        key = len(data)
        if key not in self._offsets:
            from rclpy.serialization import deserialize_message
            from sensor_msgs.msg import JointState

            msg = deserialize_message(bytes(data), JointState)
            n = len(msg.position)
            # wire bytes end with position[] then two empty sequences (velocity, effort)
            offset = len(data) - TAIL - 8 * n
            if msg.velocity or msg.effort or not np.array_equal(
                    np.frombuffer(data, "<f8", n, offset), np.asarray(msg.position)):
                return np.asarray(msg.position)          # not our layout: decode fully
            self._offsets[key] = (offset, n)
        offset, n = self._offsets[key]
        return np.frombuffer(data, "<f8", n, offset)

    def value(self, data: bytes) -> float:
        """The first value (y, r and e samples carry one)."""
        return float(self.values(data)[0])
