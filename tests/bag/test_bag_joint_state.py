"""Bulk JointState decoding equals rclpy's per-message deserialization, whatever the bytes."""
from __future__ import annotations

import warnings

import numpy as np
import pytest
from bag_synthetic import joint_state, wire_bytes
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import Stores, get_typestore
from sensor_msgs.msg import JointState

from netmrac.bag import BagContentWarning, canonical_cdr, joint_state as js

NAMES = ["y", "e", "u", "g", "theta_0", "theta_1", "theta_10", "longer_field_name"]


def messages(n: int, names: list[str] = NAMES, frame_id: str = "agent_13") -> list[JointState]:
    rng = np.random.default_rng(n)
    stamps = np.sort(rng.integers(0, 2**40, size=n))
    return [joint_state(int(s), frame_id, names, rng.standard_normal(len(names)))
            for s in stamps]


def expected_columns(payloads: list[bytes]) -> tuple[np.ndarray, np.ndarray]:
    decoded = [deserialize_message(p, JointState) for p in payloads]
    stamps = [m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec for m in decoded]
    return np.array(stamps, np.int64), np.array([list(m.position) for m in decoded])


def decode(payloads: list[bytes]) -> js.JointStateColumns:
    return js.decode_joint_states(list(range(len(payloads))), payloads, where="test: /t")


@pytest.fixture
def no_fallback(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail if the per-message fallback is used."""
    def refuse(*_args: object) -> None:
        raise AssertionError("per-message fallback used")
    monkeypatch.setattr(js, "_decode_each", refuse)


@pytest.mark.parametrize("form", ["wire", "serialize_message"])
def test_bulk_decode_equals_deserialize_message(form: str, no_fallback: None):
    """serialize_message's own output has undefined padding and trailing bytes: still bulk."""
    encode = wire_bytes if form == "wire" else serialize_message
    payloads = [encode(m) for m in messages(500)]
    assert form == "wire" or len(payloads[0]) > len(canonical_cdr(payloads[0]))
    cols = decode(payloads)
    stamps, values = expected_columns(payloads)
    np.testing.assert_array_equal(cols.stamp_ns, stamps)
    np.testing.assert_array_equal(cols.values, values)
    assert cols.names == tuple(NAMES) and cols.frame_id == "agent_13"
    assert cols.values.flags.c_contiguous


def test_bulk_decode_with_velocity_and_no_fields(no_fallback: None):
    msgs = messages(50)
    for m in msgs:
        m.velocity = [1.5] * len(NAMES)
    cols = decode([wire_bytes(m) for m in msgs])
    np.testing.assert_array_equal(cols.values, [list(m.position) for m in msgs])
    empty = decode([wire_bytes(m) for m in messages(5, names=[])])
    assert empty.values.shape == (5, 0) and empty.names == ()


def test_same_length_but_other_names_fall_back_and_warn():
    payloads = [wire_bytes(m) for m in messages(20, names=["a", "b"])]
    payloads += [wire_bytes(m) for m in messages(5, names=["b", "c"])]
    assert len({len(p) for p in payloads}) == 1
    with pytest.warns(BagContentWarning, match="5 of 25 messages have other names"):
        cols = decode(payloads)
    assert cols.names == ("a", "b")
    stamps, values = expected_columns(payloads)
    np.testing.assert_array_equal(cols.stamp_ns, stamps)
    np.testing.assert_array_equal(cols.values[:20], values[:20])
    np.testing.assert_array_equal(cols.values[20:, 1], values[20:, 0])  # "b" mapped by name
    assert np.isnan(cols.values[20:, 0]).all()


def test_other_frame_id_falls_back_and_warns():
    payloads = [wire_bytes(m) for m in messages(4, frame_id="agent_1")]
    payloads += [wire_bytes(m) for m in messages(2, frame_id="agent_2")]
    with pytest.warns(BagContentWarning, match="2 of 6 messages have another frame_id"):
        cols = decode(payloads)
    assert cols.frame_id == "agent_1"
    np.testing.assert_array_equal(cols.values, expected_columns(payloads)[1])


def test_mixed_lengths_fall_back_without_warning():
    payloads = [wire_bytes(m) for m in messages(6)]
    for k, m in enumerate(messages(6)):
        m.velocity = [0.0] * k
        payloads.append(wire_bytes(m))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        cols = decode(payloads)
    np.testing.assert_array_equal(cols.values, expected_columns(payloads)[1])


def test_no_messages():
    cols = decode([])
    assert len(cols) == 0 and cols.values.shape == (0, 0)


def test_canonical_cdr_is_what_rosbags_serializes():
    store = get_typestore(Stores.ROS2_JAZZY)
    for msg in messages(3) + messages(2, names=[]):
        ours = canonical_cdr(serialize_message(msg))
        theirs = store.serialize_cdr(store.deserialize_cdr(ours, "sensor_msgs/msg/JointState"),
                                     "sensor_msgs/msg/JointState")
        assert ours == bytes(theirs)
        assert deserialize_message(ours, JointState) == msg


def test_column_lookup():
    cols = decode([wire_bytes(m) for m in messages(3)])
    np.testing.assert_array_equal(cols.column("theta_10"), cols.values[:, 6])
    with pytest.raises(KeyError, match="no field 'nope'"):
        cols.column("nope")
