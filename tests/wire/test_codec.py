"""The wire format: SampleCodec bytes are JointState CDR (rclpy reads them), decoding reads
them back, canonical_cdr is what a publisher sends, stamps map to rounds and back, QoS."""
from __future__ import annotations

import numpy as np
import pytest

rclpy_serialization = pytest.importorskip("rclpy.serialization")
from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from netmrac.wire.cdr import canonical_cdr  # noqa: E402
from netmrac.wire.codec import SampleCodec, SampleDecoder, split_ns, stamp_ns  # noqa: E402
from netmrac.wire.qos import data_qos, latched_qos  # noqa: E402
from netmrac.wire.timeline import (delta_ns, round_of_stamp, rounds_of_times,  # noqa: E402
                                   stamp_of_round)

deserialize, serialize = rclpy_serialization.deserialize_message, \
    rclpy_serialization.serialize_message
FIELDS = {"y": ["y"], "state": ["y", "e", "u", "g", "theta_0", "theta_1", "theta_2", "theta_3"]}


def joint_state(frame_id: str, names: list[str], stamp: int, values, velocity=()) -> JointState:
    msg = JointState()
    msg.header.frame_id = frame_id
    msg.header.stamp.sec, msg.header.stamp.nanosec = split_ns(stamp)
    msg.name, msg.position, msg.velocity = list(names), [float(v) for v in values], \
        [float(v) for v in velocity]
    return msg


@pytest.mark.parametrize("fields", sorted(FIELDS))
@pytest.mark.parametrize("frame_id", ["agent_1", "leader", "agent_12345"])
def test_encoded_samples_are_what_rclpy_reads(fields: str, frame_id: str) -> None:
    names = FIELDS[fields]
    codec, decoder = SampleCodec(frame_id, names), SampleDecoder()
    rng = np.random.default_rng(len(names) + len(frame_id))
    for stamp in (0, 5_000_000, 2**31 * 10**9 - 1, 123_456_789_012):
        values = rng.normal(scale=1e3, size=len(names))
        data = codec.encode(stamp, values)
        msg = deserialize(data, JointState)
        assert msg.header.frame_id == frame_id and list(msg.name) == names
        assert msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec == stamp
        assert list(msg.position) == list(values)             # bit for bit
        assert len(msg.velocity) == len(msg.effort) == 0
        assert stamp_ns(data) == stamp
        np.testing.assert_array_equal(decoder.values(data), values)
        # the bytes a publisher of the same message sends
        assert data == canonical_cdr(serialize(joint_state(frame_id, names, stamp, values)))


def test_a_topics_decoder_reads_every_sample_and_decodes_foreign_ones_fully() -> None:
    """One decoder per topic (its samples share frame_id and names, so one layout)."""
    decoder = SampleDecoder()
    codec = SampleCodec("agent_2", ["y", "e"])
    for k in range(5):
        np.testing.assert_array_equal(decoder.values(codec.encode(k, [k, -k])), [k, -k])
    assert decoder.value(codec.encode(9, [4.5, 0.0])) == 4.5
    foreign = SampleDecoder()          # a sample with velocity[] is not netmrac's layout
    with_velocity = canonical_cdr(serialize(joint_state("a", ["y"], 7, [3.0], velocity=[9.0])))
    np.testing.assert_array_equal(foreign.values(with_velocity), [3.0])
    np.testing.assert_array_equal(foreign.values(with_velocity), [3.0])   # still decoded fully


@pytest.mark.parametrize("names", [[], ["y"], ["y", "e", "theta_0"], ["a" * 13, "b" * 2]])
def test_canonical_cdr_is_idempotent_exact_and_zero_padded(names: list[str]) -> None:
    msg = joint_state("f" * (len(names) + 1), names, 1_000_000_007, np.arange(len(names)) / 3)
    raw = serialize(msg)
    canon = canonical_cdr(raw)
    assert canonical_cdr(canon) == canon and len(canon) <= len(raw)
    back = deserialize(canon, JointState)
    assert back.header == msg.header and list(back.name) == names
    assert list(back.position) == list(msg.position)
    # two serializations may differ in their uninitialised bytes, never once canonical
    assert canonical_cdr(serialize(msg)) == canon
    assert canon.endswith(b"\x00" * 8)                      # empty velocity[] and effort[]


def test_canonical_cdr_refuses_what_is_not_a_joint_state() -> None:
    text = String()
    text.data = "not a joint state"
    with pytest.raises(ValueError):
        canonical_cdr(serialize(text))
    with pytest.raises(ValueError):
        canonical_cdr(b"\x00\x01\x00\x00")


@pytest.mark.parametrize("delta", [0.001, 0.005, 0.01, 0.0125, 1.0])
def test_stamps_and_rounds_map_both_ways(delta: float) -> None:
    dns = delta_ns(delta)
    assert dns == round(delta * 1e9) and isinstance(dns, int)
    k = np.arange(0, 200_001, 997, dtype=np.int64)
    stamps = stamp_of_round(k, dns)
    np.testing.assert_array_equal(round_of_stamp(stamps, dns), k)
    half = dns // 2
    np.testing.assert_array_equal(round_of_stamp(stamps + half - 1, dns), k)   # nearest
    np.testing.assert_array_equal(round_of_stamp(stamps[1:] - half, dns), k[1:])
    np.testing.assert_array_equal(rounds_of_times(k * delta, dns), k)
    assert round_of_stamp(int(stamps[-1]), dns) == int(k[-1])                  # plain ints


def test_qos_profiles() -> None:
    for window in (1, 64, 500):
        qos = data_qos(window)
        assert qos.reliability == ReliabilityPolicy.RELIABLE
        assert qos.durability == DurabilityPolicy.VOLATILE
        assert qos.history == HistoryPolicy.KEEP_LAST and qos.depth >= 4 * window
    latched = latched_qos()
    assert latched.durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert latched.reliability == ReliabilityPolicy.RELIABLE and latched.depth == 1000
    # the coupling: reliable in sync (every round, in order), best effort in real time
    from netmrac.wire.qos import coupling_qos
    assert coupling_qos(64, "sync") == data_qos(64)
    rt = coupling_qos(64, "realtime")
    assert rt.reliability == ReliabilityPolicy.BEST_EFFORT and rt.depth == data_qos(64).depth
    assert data_qos(64).reliability == ReliabilityPolicy.RELIABLE      # not changed in place


def test_coupling_topics() -> None:
    from netmrac.wire import is_coupling_topic
    assert is_coupling_topic("/agent_1/y") and is_coupling_topic("/agent_13/e")
    for topic in ("/agent_1/state", "/agent_1/batch", "/leader/y", "/agent_x/y", "/agent_/y",
                  "/ns/agent_1/y", "/clock", "y"):
        assert not is_coupling_topic(topic), topic


@pytest.mark.parametrize("fields", ["y", "y e u g theta_0 theta_1 xi_0 xi_1"])
def test_rows_are_encoded_as_one_sample_each(fields: str) -> None:
    """The recorder's batch encoder makes byte for byte what encode makes of each row."""
    codec = SampleCodec("agent_12", fields.split())
    rng = np.random.default_rng(3)
    rows = rng.normal(size=(17, len(fields.split()))) * 1e5
    stamps = np.array([0, 1, 999_999_999, 10**9, 5 * 10**9 + 7] + [10**12 + k for k in range(12)])
    assert codec.encode_rows(stamps, rows) == [codec.encode(int(t), row.tolist())
                                               for t, row in zip(stamps, rows)]
    assert codec.encode_rows(np.array([], dtype=np.int64), rows[:0]) == []
