"""Batches: several rounds of one node in one JointState sample (leader blocks, agent records).

What is not needed within the round travels in batches (docs/bag-format.md, "Transport"):
the leader's open-loop r and y_l go to the agents in blocks ahead of time, the agents' round
samples go to the recorder after the fact. A batch is a JointState whose ``name`` lists the
fields of one round and whose ``position`` holds n rounds one after the other
(``[f_0(t_k), f_1(t_k), ..., f_0(t_{k+1}), ...]``); ``header.stamp`` is t_k of its first
round and ``header.frame_id`` the node. Batches are aligned: batch b holds rounds
b B .. (b + 1) B - 1 (the last one ends at the final round), B = :func:`batch_rounds`.
"""
from __future__ import annotations

import struct

import numpy as np

from netmrac.wire.cdr import _layout, canonical_cdr
from netmrac.wire.codec import _STAMP, TAIL, split_ns, stamp_ns

MAX_BATCH = 16
"""Rounds per batch at most (with the default window of 64: 16)."""


def batch_rounds(window: int) -> int:
    """Rounds per batch for a sync window of ``window`` rounds: window / 4, 1..MAX_BATCH.

    Batches of B <= window rounds cannot deadlock the window: the recorder's progress moves
    by whole batches, and the leader may always send the batch after it.
    """
    return max(1, min(MAX_BATCH, window // 4))


def batch_end(k: int, size: int, last: int) -> int:
    """The last round of the batch that holds round ``k`` (``last``: the run's final round)."""
    return min((k // size + 1) * size - 1, last)


class BatchCodec:
    """Encode batches of fixed ``frame_id`` and field ``names`` (templates per round count)."""

    def __init__(self, frame_id: str, names: list[str]):
        self.frame_id, self.names, self.width = frame_id, list(names), len(names)
        self._templates: dict[int, tuple[bytearray, int, struct.Struct]] = {}

    def _template(self, n_values: int):
        if n_values not in self._templates:
            from rclpy.serialization import serialize_message
            from sensor_msgs.msg import JointState

            msg = JointState()
            msg.header.frame_id = self.frame_id
            msg.name = self.names
            msg.position = [0.0] * n_values
            buf = bytearray(canonical_cdr(serialize_message(msg)))
            self._templates[n_values] = (buf, len(buf) - TAIL - 8 * n_values,
                                         struct.Struct(f"<{n_values}d"))
        return self._templates[n_values]

    def encode(self, stamp: int, rows) -> bytes:
        """CDR bytes of the batch of ``rows`` (one list of ``width`` values per round)."""
        flat = [v for row in rows for v in row]
        if len(flat) != self.width * len(rows):
            raise ValueError(f"every round of a {self.frame_id} batch has {self.width} values")
        template, offset, values = self._template(len(flat))
        buf = template[:]
        _STAMP.pack_into(buf, 4, *split_ns(stamp))
        values.pack_into(buf, offset, *flat)
        return bytes(buf)


_LAYOUTS: dict[int, list[tuple]] = {}
MAX_LAYOUTS = 1024     # distinct batch layouts remembered (a run has about 2 per source)


def _known_layout(data: bytes):
    """The layout of ``data`` (cdr._layout), remembered: a source's batches differ only in
    their stamp (bytes 4..12) and values, so every other byte identifies the layout."""
    for layout, body, tail in _LAYOUTS.get(len(data), ()):
        if data[:4] == body[:4] and data[12:layout.position_offset] == body[4:] \
                and data[len(data) - len(tail):] == tail:
            return layout
    layout = _layout(data)
    if layout is not None:
        if sum(map(len, _LAYOUTS.values())) >= MAX_LAYOUTS:
            _LAYOUTS.clear()
        end = layout.position_offset + 8 * layout.n_position
        body = bytes(data[:4]) + bytes(data[12:layout.position_offset])
        _LAYOUTS.setdefault(len(data), []).append((layout, body, bytes(data[end:])))
    return layout


def read_batch(data: bytes) -> tuple[str, tuple[str, ...], int, np.ndarray]:
    """(frame_id, field names, stamp of the first round in ns, values (n rounds x fields)).

    Raises ValueError for a payload that is not a batch (not a little-endian plain-CDR
    JointState, no names, or a position count that is not a whole number of rounds).
    """
    layout = _known_layout(data)
    if layout is None or layout.byte_order != "<" or not layout.names \
            or layout.n_position % len(layout.names):
        raise ValueError("not a netmrac batch (JointState with names and whole rounds)")
    values = np.frombuffer(data, "<f8", layout.n_position, layout.position_offset)
    return (layout.frame_id, layout.names, stamp_ns(data),
            values.reshape(-1, len(layout.names)))


class ClockCodec:
    """CDR bytes of ``rosgraph_msgs/msg/Clock`` samples (what the leader publishes on /clock)."""

    def __init__(self):
        from rclpy.serialization import serialize_message
        from rosgraph_msgs.msg import Clock

        self._template = bytes(serialize_message(Clock()))[:12]   # header + sec + nanosec

    def encode(self, stamp: int) -> bytes:
        buf = bytearray(self._template)
        _STAMP.pack_into(buf, 4, *split_ns(stamp))
        return bytes(buf)
