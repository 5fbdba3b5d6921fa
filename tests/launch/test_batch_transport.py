"""The batched transport (netmrac.wire.batch): codecs, alignment, the window, the recorder's map."""
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from netmrac.bag.recorder import batch_sources
from netmrac.base.errors import ConfigError
from netmrac.wire import run_topics
from netmrac.wire.batch import (MAX_BATCH, BatchCodec, ClockCodec, batch_end, batch_rounds,
                                read_batch)
from netmrac.wire.cdr import canonical_cdr


def test_batch_round_trip_and_rclpy_agree():
    codec = BatchCodec("agent_3", ["y", "e", "u"])
    rows = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.5]]
    data = codec.encode(7_000_000, rows)
    frame, names, stamp, values = read_batch(data)
    assert (frame, names, stamp) == ("agent_3", ("y", "e", "u"), 7_000_000)
    assert values.tolist() == rows
    msg = deserialize_message(data, JointState)
    assert list(msg.position) == [v for r in rows for v in r] and tuple(msg.name) == names
    msg.header.stamp.sec, msg.header.stamp.nanosec = 0, 7_000_000
    assert canonical_cdr(serialize_message(msg)) == data        # rclpy's own bytes
    with pytest.raises(ValueError):
        codec.encode(0, [[1.0, 2.0]])
    with pytest.raises(ValueError):
        read_batch(b"\x00\x01\x00\x00" + bytes(8))


def test_clock_bytes_are_rclpy_bytes():
    msg = Clock()
    msg.clock.sec, msg.clock.nanosec = 12, 345
    assert ClockCodec().encode(12_000_000_345) == bytes(serialize_message(msg))


@pytest.mark.parametrize("window", [1, 2, 3, 4, 7, 64, 100, 1000])
def test_batches_are_aligned_and_never_deadlock_the_window(window):
    """The protocol with its window, in a few lines: leader blocks, agent batches, recorder."""
    size = batch_rounds(window)
    assert 1 <= size <= min(window, MAX_BATCH)
    rounds = 5 * size + 3
    progress, sent, taken = -1, -1, -1
    for _ in range(10 * rounds):
        while sent < rounds and batch_end(sent + 1, size, rounds) <= progress + window:
            sent = batch_end(sent + 1, size, rounds)         # the leader sends a block
        taken = sent                                         # agents take what they have
        recorded = taken if taken == batch_end(taken, size, rounds) else \
            (taken // size) * size - 1                       # whole batches only
        assert recorded <= progress + window                 # never outruns the recorder
        progress = recorded
        if progress >= rounds:
            break
    assert progress == rounds


def test_recorder_sources_of_the_bag_topics():
    sources = batch_sources(run_topics(2, laplacian=True))
    assert sources == {"/netmrac/leader_block": ("/leader/r", "/leader/y", "/clock"),
                       "/agent_1/batch": ("/agent_1/y", "/agent_1/state", "/agent_1/e"),
                       "/agent_2/batch": ("/agent_2/y", "/agent_2/state", "/agent_2/e")}
    with pytest.raises(ConfigError, match="topics"):
        batch_sources(["/leader/r", "/other"])


def test_batches_of_one_length_with_other_names_are_read_as_they_are():
    """read_batch remembers layouts; a batch of the same size with other names, frame or
    counts is walked anew (the remembered bytes are all but the stamp and the values)."""
    a = BatchCodec("agent_1", ["y", "e"]).encode(10**9, [[1.0, 2.0]] * 4)
    b = BatchCodec("agent_2", ["y", "u"]).encode(2 * 10**9, [[3.0, 4.0]] * 4)
    c = BatchCodec("agent_3", ["y", "e"]).encode(0, [[5.0, 6.0]] * 3)   # a shorter last batch
    assert len(a) == len(b)
    for _ in range(2):
        assert read_batch(a)[:3] == ("agent_1", ("y", "e"), 10**9)
        assert read_batch(b)[:3] == ("agent_2", ("y", "u"), 2 * 10**9)
        frame, names, _, values = read_batch(c)
        assert (frame, names, values.shape) == ("agent_3", ("y", "e"), (3, 2))
    broken = bytearray(a)
    broken[-8:] = (7).to_bytes(4, "little") + bytes(4)   # a velocity[] the payload lacks
    with pytest.raises(ValueError):
        read_batch(bytes(broken))
