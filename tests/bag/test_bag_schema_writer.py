"""Schema text as rosbag2 writes it, and the writer's checks of its input."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from bag_synthetic import JOINT_STATE, joint_state, wire_bytes
from mcap_ros2._dynamic import generate_dynamic

import netmrac.bag
from netmrac.bag import BagWriter, message_definition, type_description_hash
from netmrac.base.errors import ConfigError

SHARE = Path(os.environ["AMENT_PREFIX_PATH"].split(os.pathsep)[0]) / "share"
RULE = "=" * 80


def msg_file(pkg: str, name: str) -> str:
    return (SHARE / pkg / "msg" / f"{name}.msg").read_text()


def test_joint_state_definition_is_rosbag2s_concatenation():
    assert message_definition(JOINT_STATE) == (
        msg_file("sensor_msgs", "JointState")
        + f"\n{RULE}\nMSG: std_msgs/Header\n" + msg_file("std_msgs", "Header")
        + f"\n{RULE}\nMSG: builtin_interfaces/Time\n" + msg_file("builtin_interfaces", "Time"))


def test_clock_definition_and_caching():
    text = message_definition("rosgraph_msgs/msg/Clock")
    time_text = msg_file("builtin_interfaces", "Time")
    assert text == (msg_file("rosgraph_msgs", "Clock")
                    + f"\n{RULE}\nMSG: builtin_interfaces/Time\n" + time_text)
    assert message_definition("rosgraph_msgs/msg/Clock") is text


def test_each_dependency_appears_once():
    text = message_definition("sensor_msgs/msg/MultiDOFJointState")
    headers = [line for line in text.splitlines() if line.startswith("MSG: ")]
    assert len(headers) == len(set(headers))
    assert "MSG: geometry_msgs/Vector3" in headers and "MSG: builtin_interfaces/Time" in headers


def test_definitions_parse_with_mcap_ros2():
    for msg_type in (JOINT_STATE, "rosgraph_msgs/msg/Clock", "sensor_msgs/msg/MultiDOFJointState"):
        decoders = generate_dynamic(msg_type, message_definition(msg_type))
        assert msg_type in decoders or msg_type.replace("/msg/", "/") in decoders


def test_type_hash_from_installed_type_description():
    assert type_description_hash(JOINT_STATE) == (
        "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e")
    assert type_description_hash("sensor_msgs/JointState") == type_description_hash(JOINT_STATE)


@pytest.mark.parametrize("msg_type, problem", [
    ("nope_msgs/msg/Thing", "no nope_msgs/msg/Thing.msg under"),
    ("not a type", "is not a ROS 2 type name"),
])
def test_unknown_types_are_config_errors(msg_type: str, problem: str):
    with pytest.raises(ConfigError, match=problem):
        message_definition(msg_type)
    assert type_description_hash(msg_type) == ""


@pytest.mark.system
def test_ament_prefix_path_is_set_on_import():
    env = {k: v for k, v in os.environ.items() if k != "AMENT_PREFIX_PATH"}
    code = "import os, sys, netmrac.bag; assert os.environ['AMENT_PREFIX_PATH'] == sys.prefix"
    subprocess.run([sys.executable, "-c", code], check=True, env=env,
                   cwd=Path(__file__).resolve().parents[2])


# -- writer ------------------------------------------------------------------------------------


def test_writer_refuses_a_non_empty_directory(tmp_path: Path):
    (tmp_path / "old.txt").write_text("x")
    with pytest.raises(ConfigError, match="already exists and is not an empty directory"):
        BagWriter(tmp_path)


def test_writer_checks_topics_and_metadata(tmp_path: Path):
    with BagWriter(tmp_path / "b", storage_name="custom.mcap") as writer:
        channel = writer.add_topic("/agent_1/y", JOINT_STATE)
        assert writer.add_topic("/agent_1/y", JOINT_STATE) == channel
        with pytest.raises(ConfigError, match="already registered as sensor_msgs/msg/JointState"):
            writer.add_topic("/agent_1/y", "rosgraph_msgs/msg/Clock")
        with pytest.raises(ConfigError, match="is not an absolute topic name"):
            writer.add_topic("agent_1/y", JOINT_STATE)
        with pytest.raises(ConfigError, match="offered_qos_profiles: is not a list"):
            writer.add_topic("/agent_1/e", JOINT_STATE, qos_profiles_yaml="reliable")
        with pytest.raises(ConfigError, match="is not a registered topic"):
            writer.write("/agent_2/y", b"", 0)
        with pytest.raises(ConfigError, match="non-string entries"):
            writer.add_metadata("netmrac", {"seed": 3})  # type: ignore[dict-item]
        writer.write(channel, wire_bytes(joint_state(5, "agent_1", ["y"], [1.0])), 10, 7)
    assert (tmp_path / "b" / "custom.mcap").is_file()
    (message,) = netmrac.bag.read_raw(tmp_path / "b")
    assert message.log_time_ns == 10
    with pytest.raises(RuntimeError, match="already closed"):
        writer.write(channel, b"", 0)
    writer.close()  # idempotent


def test_writer_keeps_given_qos_and_lz4(tmp_path: Path):
    qos = netmrac.bag.offered_qos_yaml(reliability="best_effort", depth=1)
    with BagWriter(tmp_path / "b", compression="lz4") as writer:
        writer.add_topic("/leader/r", JOINT_STATE, qos_profiles_yaml=qos)
        writer.write("/leader/r", wire_bytes(joint_state(0, "leader", ["r"], [2.0])), 1)
    assert netmrac.bag.read_topics(tmp_path / "b")["/leader/r"].offered_qos_profiles == qos
    assert "best_effort" in (tmp_path / "b" / "metadata.yaml").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("fast", [True, False], ids=["into-the-chunk", "one-by-one"])
def test_writing_many_at_once_makes_the_bag_one_write_each_makes(tmp_path: Path, monkeypatch,
                                                                 fast: bool):
    """write_many (the recorder's batches) against write: the same messages, times, counts
    and summary, also across chunk boundaries, read back by netmrac, mcap and rosbags."""
    from mcap.reader import make_reader
    from rosbags.highlevel import AnyReader

    import netmrac.bag.writer as writer_module
    if not fast:
        monkeypatch.setattr(writer_module, "_fast_chunk", lambda writer: None)
    payloads = [wire_bytes(joint_state(k, f"agent_{k % 3}", ["y"], [k * 0.5]))
                for k in range(600)]
    bags = {}
    for name in ("one", "many"):
        with BagWriter(tmp_path / name, chunk_size=4096) as writer:
            ids = [writer.add_topic(f"/agent_{i}/y", JOINT_STATE) for i in range(3)]
            channels = [ids[k % 3] for k in range(600)]
            for start in range(0, 600, 50):          # 12 batches, each logged at one time
                part = slice(start, start + 50)
                if name == "one":
                    for c, p in zip(channels[part], payloads[part]):
                        writer.write(c, p, 1000 + start)
                else:
                    writer.write_many(channels[part], payloads[part], 1000 + start)
        bags[name] = tmp_path / name
    raw = {name: [(m.topic, m.log_time_ns, bytes(m.data)) for m in netmrac.bag.read_raw(path)]
           for name, path in bags.items()}
    assert raw["many"] == raw["one"] and len(raw["one"]) == 600
    summaries = {}
    for name, path in bags.items():
        with open(next(path.glob("*.mcap")), "rb") as f:
            stats = make_reader(f).get_summary().statistics
        summaries[name] = (stats.message_count, dict(stats.channel_message_counts),
                           stats.message_start_time, stats.message_end_time, stats.chunk_count)
        with AnyReader([path]) as reader:
            assert sum(1 for _ in reader.messages()) == 600
    assert summaries["many"] == summaries["one"]
    assert summaries["one"][4] > 1                    # chunks were cut in between
    meta = [yaml.safe_load((path / "metadata.yaml").read_text()) for path in bags.values()]
    assert meta[0]["rosbag2_bagfile_information"]["message_count"] == \
        meta[1]["rosbag2_bagfile_information"]["message_count"] == 600
