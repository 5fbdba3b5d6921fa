"""Bags netmrac does not write itself, read through rosbags behind the same open_bag interface.

sqlite3 rosbag2 (a directory with metadata.yaml, or a bare .db3 file) and MCAP written by
rosbags-convert give the messages of the original; ROS 1 bags, garbage metadata.yaml and
damaged databases end with one ConfigError line (or a warning where the MCAP file stands).
"""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

import netmrac.bag
from bag_synthetic import SyntheticBag, write_synthetic_bag
from rosbags_convert import convert
from netmrac.bag import BagContentWarning
from netmrac.bag.reader import McapBag, RosbagsBag
from netmrac.base.errors import ConfigError

pytestmark = [pytest.mark.system]


@pytest.fixture(scope="module")
def small(tmp_path_factory: pytest.TempPathFactory) -> SyntheticBag:
    return write_synthetic_bag(tmp_path_factory.mktemp("small") / "run", steps=200)


@pytest.fixture(scope="module")
def sqlite(small: SyntheticBag, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return convert(small.bag_dir, tmp_path_factory.mktemp("converted") / "sqlite")


def _as_written(bag) -> list[tuple[str, str, int, bytes]]:
    return sorted((m.topic, m.msg_type, m.log_time_ns, bytes(m.data)) for m in bag.messages())


def test_sqlite_directory_and_bare_db3_read_like_the_original(small, sqlite) -> None:
    want = sorted((w.topic, w.msg_type, w.log_time_ns, w.data) for w in small.messages)
    for path in (sqlite, sqlite / "sqlite.db3"):
        bag = netmrac.bag.open_bag(path)
        assert isinstance(bag, RosbagsBag) and bag.storage == "rosbag2 sqlite3"
        assert _as_written(bag) == want
        assert bag.attachments() == {} and bag.metadata() == {}
        columns = bag.joint_state_columns(["/agent_1/state"])["/agent_1/state"]
        assert len(columns) == len(small.of("/agent_1/state")) > 0
    with pytest.raises(ConfigError, match="/nope: is not a topic of this bag"):
        list(netmrac.bag.read_raw(sqlite, ["/nope"]))


def test_mcap_written_by_rosbags_takes_the_fast_path(small, sqlite, tmp_path: Path) -> None:
    bag = netmrac.bag.open_bag(convert(sqlite, tmp_path / "mcap", "--dst-storage", "mcap"))
    assert isinstance(bag, McapBag)
    assert _as_written(bag) == sorted((w.topic, w.msg_type, w.log_time_ns, w.data)
                                      for w in small.messages)


def test_a_ros1_bag_is_named_with_the_command_that_converts_it(small, tmp_path: Path) -> None:
    ros1 = convert(small.bag_dir, tmp_path / "run.bag")
    with pytest.raises(ConfigError, match=r"run.bag: is a ROS 1 bag \(allowed: a rosbag2 bag; "
                                          r"convert it with: rosbags-convert --src"):
        netmrac.bag.open_bag(ros1)


def test_garbage_metadata_yaml(small, sqlite, tmp_path: Path) -> None:
    mcap_dir = shutil.copytree(small.bag_dir, tmp_path / "mcap")
    (mcap_dir / "metadata.yaml").write_text("- just\n- a list\n")
    with pytest.warns(BagContentWarning, match="has no rosbag2_bagfile_information mapping; "
                                               "reading run_0.mcap alone"):
        assert netmrac.bag.open_bag(mcap_dir).message_count == len(small.messages)
    db_dir = shutil.copytree(sqlite, tmp_path / "db")
    (db_dir / "metadata.yaml").write_bytes(b"\x00\xff{{{")
    with pytest.raises(ConfigError, match=r"metadata.yaml: is not YAML"):
        netmrac.bag.open_bag(db_dir)


def test_a_damaged_database_is_one_line(sqlite, tmp_path: Path) -> None:
    broken = shutil.copytree(sqlite, tmp_path / "broken")
    (broken / "sqlite.db3").write_bytes(b"SQLite format 3\x00" + b"\x07" * 4000)
    with pytest.raises(ConfigError, match="cannot be read as a rosbag2 bag") as caught:
        netmrac.bag.open_bag(broken)
    assert "\n" not in str(caught.value)


def test_a_split_bag_with_its_metadata_is_read_through_rosbags(small, tmp_path: Path) -> None:
    import yaml

    parts = [convert(small.bag_dir, tmp_path / "a", "--dst-storage", "mcap", "--include-topic",
                     "/clock"),
             convert(small.bag_dir, tmp_path / "b", "--dst-storage", "mcap", "--exclude-topic",
                     "/clock")]
    split = tmp_path / "split"
    split.mkdir()
    infos = []
    for k, part in enumerate(parts):
        shutil.copy(part / f"{part.name}.mcap", split / f"split_{k}.mcap")
        info = yaml.safe_load((part / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
        infos.append(info)
    merged = dict(infos[0], relative_file_paths=["split_0.mcap", "split_1.mcap"],
                  message_count=sum(i["message_count"] for i in infos),
                  topics_with_message_count=[t for i in infos
                                             for t in i["topics_with_message_count"]],
                  files=[dict(i["files"][0], path=f"split_{k}.mcap")
                         for k, i in enumerate(infos)])
    (split / "metadata.yaml").write_text(yaml.safe_dump({"rosbag2_bagfile_information": merged}))
    bag = netmrac.bag.open_bag(split)
    assert isinstance(bag, RosbagsBag) and bag.storage == "rosbag2 mcap"
    assert _as_written(bag) == sorted((w.topic, w.msg_type, w.log_time_ns, w.data)
                                      for w in small.messages)
