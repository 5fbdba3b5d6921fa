"""Damaged and invalid bags: crash-truncated files read up to the damage; bad paths are refused."""
from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
from bag_synthetic import JOINT_STATE, SyntheticBag, joint_state, wire_bytes, write_synthetic_bag
from mcap.reader import make_reader

import netmrac.bag
from netmrac.bag import BagWriter, TruncatedBagWarning
from netmrac.base.errors import ConfigError


def cut_copy(bag: SyntheticBag, tmp_path: Path, size: int) -> Path:
    """A copy of the bag's MCAP file cut to ``size`` bytes, as a crash would leave it."""
    target = tmp_path / f"cut_{size}.mcap"
    target.write_bytes(bag.mcap_path.read_bytes()[:size])
    return target


def read_cut(path: Path) -> tuple[list[netmrac.bag.RawMessage], list[warnings.WarningMessage]]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        messages = list(netmrac.bag.read_raw(path))
    return messages, caught


def chunk_spans(bag: SyntheticBag) -> list[tuple[int, int]]:
    with open(bag.mcap_path, "rb") as f:
        summary = make_reader(f).get_summary()
    return sorted((c.chunk_start_offset, c.chunk_start_offset + c.chunk_length)
                  for c in summary.chunk_indexes)


@pytest.mark.slow
@pytest.mark.parametrize("fraction", [0.3, 0.6, 0.9, 0.999])
def test_truncated_file_yields_a_prefix_and_warns(large_synthetic_bag: SyntheticBag,
                                                  tmp_path: Path, fraction: float):
    synthetic_bag = large_synthetic_bag
    size = synthetic_bag.mcap_path.stat().st_size
    messages, caught = read_cut(cut_copy(synthetic_bag, tmp_path, int(size * fraction)))
    truncation = [w for w in caught if issubclass(w.category, TruncatedBagWarning)]
    assert len(truncation) == 1, [str(w.message) for w in caught]
    expected = synthetic_bag.messages[:len(messages)]
    assert [(m.topic, m.log_time_ns, m.data) for m in messages] == [
        (w.topic, w.log_time_ns, w.data) for w in expected]
    assert 0 < len(messages) < len(synthetic_bag.messages) or fraction > 0.99
    text = str(truncation[0].message)
    assert f"after {len(messages)} complete messages" in text
    assert f"last logged at {messages[-1].log_time_ns} ns" in text


def test_cut_inside_a_chunk_keeps_its_complete_blocks(synthetic_bag: SyntheticBag, tmp_path: Path):
    (start, end), *_ = chunk_spans(synthetic_bag)[1:]
    at_start, _ = read_cut(cut_copy(synthetic_bag, tmp_path, start))
    inside, _ = read_cut(cut_copy(synthetic_bag, tmp_path, start + (end - start) * 3 // 4))
    at_end, _ = read_cut(cut_copy(synthetic_bag, tmp_path, end))
    assert len(at_start) < len(inside) < len(at_end)


@pytest.mark.slow
def test_cut_after_the_data_keeps_every_message(synthetic_bag: SyntheticBag, tmp_path: Path):
    last_chunk_end = chunk_spans(synthetic_bag)[-1][1]
    size = synthetic_bag.mcap_path.stat().st_size
    for cut in (last_chunk_end, size - 1):
        messages, caught = read_cut(cut_copy(synthetic_bag, tmp_path, cut))
        assert len(messages) == len(synthetic_bag.messages)
        assert any(issubclass(w.category, TruncatedBagWarning) for w in caught)


@pytest.mark.slow
@pytest.mark.parametrize("compression", ["lz4", "none"])
def test_truncated_columns_match_the_raw_prefix(tmp_path: Path, compression: str):
    bag = write_synthetic_bag(tmp_path / "bag", steps=800, compression=compression,
                              chunk_size=64 * 1024)
    cut = cut_copy(bag, tmp_path, bag.mcap_path.stat().st_size * 2 // 3)
    with pytest.warns(TruncatedBagWarning, match="cut off"):
        bag_cut = netmrac.bag.open_bag(cut)
    raw = list(bag_cut.messages())
    columns = bag_cut.joint_state_columns()
    for topic, cols in columns.items():
        prefix = [m for m in raw if m.topic == topic]
        assert len(cols) == len(prefix) == bag_cut.topics[topic].message_count > 0
        np.testing.assert_array_equal(cols.log_time_ns, [m.log_time_ns for m in prefix])


def test_unclosed_writer_leaves_a_readable_bag(tmp_path: Path):
    """A recorder killed without close(): flushed chunks survive, metadata.yaml is absent."""
    writer = BagWriter(tmp_path / "crashed", chunk_size=4096)
    writer.add_topic("/agent_1/y", JOINT_STATE)
    for k in range(500):
        writer.write("/agent_1/y", wire_bytes(joint_state(k, "agent_1", ["y"], [k])), k)
    writer.flush()
    for k in range(500, 510):  # still in the chunk being built: lost in the crash
        writer.write("/agent_1/y", wire_bytes(joint_state(k, "agent_1", ["y"], [k])), k)
    del writer
    assert not (tmp_path / "crashed" / "metadata.yaml").exists()
    with pytest.warns(TruncatedBagWarning, match="without a Data End record"):
        columns = netmrac.bag.read_joint_state_columns(tmp_path / "crashed")
    np.testing.assert_array_equal(columns["/agent_1/y"].values[:, 0], np.arange(500))


def test_corrupt_chunk_stops_reading_with_a_warning(synthetic_bag: SyntheticBag, tmp_path: Path):
    data = bytearray(synthetic_bag.mcap_path.read_bytes())
    start, end = chunk_spans(synthetic_bag)[1]
    data[(start + end) // 2] ^= 0xFF
    target = tmp_path / "corrupt.mcap"
    target.write_bytes(bytes(data))
    messages, caught = read_cut(target)
    assert 0 < len(messages) < len(synthetic_bag.messages)
    assert any("chunk" in str(w.message) for w in caught
               if issubclass(w.category, TruncatedBagWarning))


# -- paths that are not (usable) bags ---------------------------------------------------------


def test_missing_path(tmp_path: Path):
    with pytest.raises(ConfigError, match=r"nope: does not exist \(allowed: a rosbag2 bag"):
        netmrac.bag.open_bag(tmp_path / "nope")


def test_directory_without_mcap(tmp_path: Path):
    (tmp_path / "notes.txt").write_text("hi")
    with pytest.raises(ConfigError, match="is not a bag: the directory holds no .mcap file"):
        netmrac.bag.open_bag(tmp_path)


def test_file_that_is_not_mcap(tmp_path: Path):
    (tmp_path / "x.mcap").write_text("rosbag2_bagfile_information: {}\n")
    with pytest.raises(ConfigError, match=r"x.mcap: is not an MCAP file"):
        netmrac.bag.read_topics(tmp_path / "x.mcap")
    (tmp_path / "empty.mcap").write_bytes(b"")
    with pytest.raises(ConfigError, match=r"empty.mcap: is empty"):
        netmrac.bag.read_topics(tmp_path / "empty.mcap")


def test_bag_without_messages(tmp_path: Path):
    with BagWriter(tmp_path / "quiet") as writer:
        writer.add_topic("/agent_1/y", JOINT_STATE)
    with pytest.raises(ConfigError, match="quiet: is an empty bag: no messages"):
        netmrac.bag.open_bag(tmp_path / "quiet")


def test_bag_cut_before_its_first_chunk(synthetic_bag: SyntheticBag, tmp_path: Path):
    first_chunk_start = chunk_spans(synthetic_bag)[0][0]
    cut = cut_copy(synthetic_bag, tmp_path, first_chunk_start + 100)
    with (pytest.warns(TruncatedBagWarning),
          pytest.raises(ConfigError, match="empty bag.*stopped early")):
        netmrac.bag.open_bag(cut)


def test_bag_without_netmrac_topics(tmp_path: Path):
    bag = write_synthetic_bag(tmp_path / "clock_only", steps=10)
    only_clock = tmp_path / "only_clock"
    with BagWriter(only_clock) as writer:
        writer.add_topic("/clock", "rosgraph_msgs/msg/Clock")
        writer.add_topic("/agent_1/y", JOINT_STATE)  # registered, never published
        for w in bag.of("/clock"):
            writer.write("/clock", w.data, w.log_time_ns)
    found = r"\(it has /clock \(10\), /agent_1/y \(0\)\)"
    with pytest.raises(ConfigError, match=r"has no messages on netmrac topics " + found):
        netmrac.bag.open_bag(only_clock)
    assert netmrac.bag.open_bag(only_clock, require_netmrac=False).message_count == 10


def test_split_bag_is_refused(synthetic_bag: SyntheticBag, tmp_path: Path):
    bag_dir = tmp_path / "split"
    bag_dir.mkdir()
    shutil.copy(synthetic_bag.mcap_path, bag_dir / "split_0.mcap")
    shutil.copy(synthetic_bag.mcap_path, bag_dir / "split_1.mcap")
    with pytest.raises(ConfigError, match="split bag"):
        netmrac.bag.open_bag(bag_dir)
