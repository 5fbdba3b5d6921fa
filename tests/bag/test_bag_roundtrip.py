"""A closed bag reads back identically with our reader, rosbags and mcap_ros2."""
from __future__ import annotations

import warnings

import numpy as np
import pytest
import yaml
from bag_synthetic import CLOCK, GRAPH_TEXT, JOINT_STATE, RUN_INFO, SCENARIO_TEXT, SyntheticBag
from mcap_ros2.reader import read_ros2_messages
from rclpy.serialization import deserialize_message
from rosbags.highlevel import AnyReader
from sensor_msgs.msg import JointState

import netmrac.bag
from netmrac.bag import open_bag
from netmrac.base.errors import ConfigError


def stamp_ns(msg) -> int:  # noqa: ANN001  (rclpy or rosbags or mcap_ros2 message)
    stamp = msg.header.stamp if hasattr(msg, "header") else msg.clock
    return stamp.sec * 1_000_000_000 + stamp.nanosec


@pytest.fixture(autouse=True)
def no_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


def test_raw_messages_are_the_written_bytes_in_file_order(synthetic_bag: SyntheticBag):
    got = list(netmrac.bag.read_raw(synthetic_bag.bag_dir))
    assert [(m.topic, m.msg_type, m.log_time_ns, m.data) for m in got] == [
        (w.topic, w.msg_type, w.log_time_ns, w.data) for w in synthetic_bag.messages]


def test_raw_messages_of_selected_topics(synthetic_bag: SyntheticBag):
    got = list(netmrac.bag.read_raw(synthetic_bag.mcap_path, topics=["/clock", "/agent_2/e"]))
    expected = [w for w in synthetic_bag.messages if w.topic in ("/clock", "/agent_2/e")]
    assert [(m.topic, m.data) for m in got] == [(w.topic, w.data) for w in expected]


def test_topics_have_types_counts_qos_and_hash(synthetic_bag: SyntheticBag):
    topics = netmrac.bag.read_topics(synthetic_bag.bag_dir)
    assert set(topics) == {w.topic for w in synthetic_bag.messages}
    for name, info in topics.items():
        assert info.message_count == len(synthetic_bag.of(name))
        assert info.msg_type == (CLOCK if name == "/clock" else JOINT_STATE)
        assert info.offered_qos_profiles == netmrac.bag.offered_qos_yaml()
        assert info.type_description_hash.startswith("RIHS01_")


@pytest.mark.slow
def test_columns_equal_per_message_deserialization(synthetic_bag: SyntheticBag):
    columns = netmrac.bag.read_joint_state_columns(synthetic_bag.bag_dir)
    assert set(columns) == {w.topic for w in synthetic_bag.messages if w.msg_type == JOINT_STATE}
    for topic, cols in columns.items():
        written = synthetic_bag.of(topic)
        decoded = [deserialize_message(w.data, JointState) for w in written]
        assert cols.log_time_ns.dtype == np.int64 and cols.stamp_ns.dtype == np.int64
        assert cols.values.dtype == np.float64
        assert cols.values.shape == (len(written), len(decoded[0].name))
        np.testing.assert_array_equal(cols.log_time_ns, [w.log_time_ns for w in written])
        np.testing.assert_array_equal(cols.stamp_ns, [stamp_ns(m) for m in decoded])
        np.testing.assert_array_equal(cols.values, [list(m.position) for m in decoded])
        assert cols.names == tuple(decoded[0].name)
        assert cols.frame_id == decoded[0].header.frame_id == topic.split("/")[1]
        assert len(cols) == len(written)
        np.testing.assert_array_equal(cols.column(cols.names[-1]), cols.values[:, -1])


def test_columns_of_selected_topics(synthetic_bag: SyntheticBag):
    columns = netmrac.bag.read_joint_state_columns(synthetic_bag.bag_dir, topics=["/agent_1/state"])
    assert list(columns) == ["/agent_1/state"]
    assert columns["/agent_1/state"].names[:4] == ("y", "e", "u", "g")


def test_columns_reject_unknown_and_non_joint_state_topics(synthetic_bag: SyntheticBag):
    with pytest.raises(ConfigError, match="/agent_9/y: is not a topic"):
        netmrac.bag.read_joint_state_columns(synthetic_bag.bag_dir, topics=["/agent_9/y"])
    with pytest.raises(ConfigError, match="/clock: carries rosgraph_msgs"):
        netmrac.bag.read_joint_state_columns(synthetic_bag.bag_dir, topics=["/clock"])


@pytest.mark.slow
def test_rosbags_reads_the_same_samples(synthetic_bag: SyntheticBag):
    expected = {(w.topic, w.log_time_ns): w for w in synthetic_bag.messages}
    seen = 0
    with AnyReader([synthetic_bag.bag_dir]) as reader:
        assert {c.topic: c.msgcount for c in reader.connections} == {
            t: len(synthetic_bag.of(t)) for t in {w.topic for w in synthetic_bag.messages}}
        for connection, timestamp, raw in reader.messages():
            w = expected[(connection.topic, timestamp)]
            assert bytes(raw) == w.data and connection.msgtype == w.msg_type
            msg = reader.deserialize(raw, connection.msgtype)
            assert stamp_ns(msg) == stamp_ns(w.msg)
            if w.msg_type == JOINT_STATE:
                assert list(msg.name) == list(w.msg.name)
                assert list(msg.position) == list(w.msg.position)
                assert msg.header.frame_id == w.msg.header.frame_id
            seen += 1
    assert seen == len(expected)


@pytest.mark.slow
def test_mcap_ros2_reads_the_same_samples(synthetic_bag: SyntheticBag):
    got = list(read_ros2_messages(str(synthetic_bag.mcap_path), log_time_order=False))
    assert len(got) == len(synthetic_bag.messages)
    for m, w in zip(got, synthetic_bag.messages):
        assert (m.channel.topic, m.log_time_ns) == (w.topic, w.log_time_ns)
        assert m.schema.name == w.msg_type
        assert stamp_ns(m.ros_msg) == stamp_ns(w.msg)
        if w.msg_type == JOINT_STATE:
            assert list(m.ros_msg.name) == list(w.msg.name)
            assert list(m.ros_msg.position) == list(w.msg.position)


def test_metadata_yaml_has_the_rosbag2_jazzy_layout(synthetic_bag: SyntheticBag):
    doc = yaml.safe_load((synthetic_bag.bag_dir / "metadata.yaml").read_text())
    info = doc["rosbag2_bagfile_information"]
    assert list(info) == [
        "version", "storage_identifier", "duration", "starting_time", "message_count",
        "topics_with_message_count", "compression_format", "compression_mode",
        "relative_file_paths", "files", "custom_data", "ros_distro"]
    times = [w.log_time_ns for w in synthetic_bag.messages]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert info["ros_distro"] == "jazzy"
    assert info["compression_format"] == info["compression_mode"] == ""
    assert info["message_count"] == len(times)
    assert info["starting_time"]["nanoseconds_since_epoch"] == min(times)
    assert info["duration"]["nanoseconds"] == max(times) - min(times)
    assert info["relative_file_paths"] == [synthetic_bag.mcap_path.name]
    assert info["files"] == [{"path": synthetic_bag.mcap_path.name,
                              "starting_time": info["starting_time"],
                              "duration": info["duration"], "message_count": len(times)}]
    counts = {t["topic_metadata"]["name"]: t["message_count"]
              for t in info["topics_with_message_count"]}
    assert counts == {t: len(synthetic_bag.of(t)) for t in counts} and len(counts) == 9
    for entry in info["topics_with_message_count"]:
        meta = entry["topic_metadata"]
        assert meta["serialization_format"] == "cdr"
        assert meta["type_description_hash"] == netmrac.bag.type_description_hash(meta["type"])
        (qos,) = meta["offered_qos_profiles"]
        assert (qos["reliability"], qos["durability"], qos["history"]) == (
            "reliable", "volatile", "keep_last")


def test_mcap_header_channels_and_rosbag2_record(synthetic_bag: SyntheticBag):
    from mcap.reader import make_reader

    with open(synthetic_bag.mcap_path, "rb") as f:
        reader = make_reader(f)
        assert reader.get_header().profile == "ros2"
        assert reader.get_header().library.startswith("netmrac/")
        summary = reader.get_summary()
    assert all(c.message_encoding == "cdr" for c in summary.channels.values())
    assert all(s.encoding == "ros2msg" for s in summary.schemas.values())
    assert {c.chunk_start_offset for c in summary.chunk_indexes} and len(summary.chunk_indexes) >= 3
    assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
    record = netmrac.bag.read_metadata(synthetic_bag.bag_dir)["rosbag2"]
    stored = yaml.safe_load(record["serialized_metadata"])
    assert stored["message_count"] == len(synthetic_bag.messages) and stored["version"] == 9


def test_run_files_round_trip(synthetic_bag: SyntheticBag):
    scenario, graph, run_info = netmrac.bag.read_run_files(synthetic_bag.bag_dir)
    assert (scenario, graph) == (SCENARIO_TEXT, GRAPH_TEXT)
    assert run_info == {"seed": "7", "git": "abc123", "started": "2026-01-01T00:00:00Z"}
    assert set(RUN_INFO) == set(run_info)
    attachments = netmrac.bag.read_attachments(synthetic_bag.bag_dir)
    assert attachments["scenario.yaml"] == SCENARIO_TEXT.encode()


def test_open_bag_once_and_reuse(synthetic_bag: SyntheticBag):
    bag = open_bag(synthetic_bag.bag_dir)
    assert bag.damage is None and bag.message_count == len(synthetic_bag.messages)
    assert netmrac.bag.read_topics(bag) == bag.topics
    assert sum(1 for _ in bag.messages("/leader/r")) == len(synthetic_bag.of("/leader/r"))
