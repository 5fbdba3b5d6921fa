"""child_environment and the Fast DDS profile: every variable, every profile element."""
from __future__ import annotations

import os
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from netmrac.base.errors import ConfigError
from netmrac.launch.environment import LEFTOVER_VARIABLES, child_environment
from netmrac.launch.fastdds import profile_xml, write_profile

NS = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}

BASE = {
    "PATH": "/usr/bin",
    "HOME": "/home/someone",
    "AMENT_PREFIX_PATH": f"/opt/other:{sys.prefix}",
    "ROS_LOCALHOST_ONLY": "1",
    "ROS_STATIC_PEERS": "192.0.2.7",
    "ROS_DISCOVERY_SERVER": "192.0.2.8:11811",
    "FASTDDS_BUILTIN_TRANSPORTS": "SHM",
    "ROS_DOMAIN_ID": "0",
    "ROS_LOG_DIR": "/somewhere/else",
}


def parse(path: str | Path) -> ET.Element:
    return ET.parse(path).getroot()


def test_every_variable_for_localhost(tmp_path: Path) -> None:
    base = dict(BASE)
    env = child_environment(37, log_dir=tmp_path / "run" / "ros-log", base=base)
    assert base == BASE  # the base mapping is not modified
    assert env["ROS_DOMAIN_ID"] == "37"
    # the netmrac profile itself confines discovery to 127.0.0.1 (see fastdds.py)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"
    assert env["RMW_IMPLEMENTATION"] == "rmw_fastrtps_cpp"
    assert env["AMENT_PREFIX_PATH"] == f"{sys.prefix}:/opt/other"  # prepended, not duplicated
    log_dir = tmp_path / "run" / "ros-log"
    assert env["ROS_LOG_DIR"] == str(log_dir) and log_dir.is_dir()
    assert env["PYTHONUNBUFFERED"] == "1"
    assert env["RCUTILS_COLORIZED_OUTPUT"] == "0"
    profile = Path(env["FASTRTPS_DEFAULT_PROFILES_FILE"])
    assert profile == log_dir / "fastdds-profile.xml" and profile.is_file()
    for name in LEFTOVER_VARIABLES:
        assert name not in env
    assert env["PATH"] == "/usr/bin" and env["HOME"] == "/home/someone"  # the rest is kept
    assert set(env) - set(BASE) == {"ROS_AUTOMATIC_DISCOVERY_RANGE", "RMW_IMPLEMENTATION",
                                    "PYTHONUNBUFFERED", "RCUTILS_COLORIZED_OUTPUT",
                                    "FASTRTPS_DEFAULT_PROFILES_FILE"}


def test_localhost_profile_is_udp_only_on_loopback(tmp_path: Path) -> None:
    env = child_environment(5, log_dir=tmp_path, base={}, max_participants=64)
    root = parse(env["FASTRTPS_DEFAULT_PROFILES_FILE"])
    descriptors = root.findall(".//f:transport_descriptor", NS)
    assert [d.findtext("f:type", namespaces=NS) for d in descriptors] == ["UDPv4"]
    udp = descriptors[0]
    assert udp.findtext("f:maxInitialPeersRange", namespaces=NS) == "64"
    assert [a.text for a in udp.findall("f:interfaceWhiteList/f:address", NS)] == ["127.0.0.1"]
    participant = root.find(".//f:participant", NS)
    assert participant is not None and participant.get("is_default_profile") == "true"
    rtps = participant.find("f:rtps", NS)
    assert rtps.findtext("f:useBuiltinTransports", namespaces=NS) == "false"
    assert [t.text for t in rtps.findall("f:userTransports/f:transport_id", NS)] == \
        [udp.findtext("f:transport_id", namespaces=NS)]
    peers = rtps.findall("f:builtin/f:initialPeersList/f:locator/f:udpv4/f:address", NS)
    meta = rtps.findall("f:builtin/f:metatrafficUnicastLocatorList/f:locator/f:udpv4/f:address", NS)
    assert [p.text for p in peers] == ["127.0.0.1"] and [m.text for m in meta] == ["127.0.0.1"]


def test_subnet_discovery_uses_the_ros_range_and_no_loopback_pinning(tmp_path: Path) -> None:
    env = child_environment(5, log_dir=tmp_path, base={}, discovery="subnet")
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
    text = Path(env["FASTRTPS_DEFAULT_PROFILES_FILE"]).read_text()
    assert "interfaceWhiteList" not in text and "initialPeersList" not in text
    parse(env["FASTRTPS_DEFAULT_PROFILES_FILE"])


def test_default_transport_adds_shared_memory(tmp_path: Path) -> None:
    env = child_environment(5, log_dir=tmp_path, base={}, transport="default")
    root = parse(env["FASTRTPS_DEFAULT_PROFILES_FILE"])
    types = [d.findtext("f:type", namespaces=NS) for d in root.findall(".//f:transport_descriptor", NS)]
    assert types == ["SHM", "UDPv4"]
    assert len(root.findall(".//f:userTransports/f:transport_id", NS)) == 2


def test_own_profile_is_used_and_rmw_localhost_range_kept(tmp_path: Path) -> None:
    mine = write_profile(tmp_path / "mine.xml", transport="default")
    env = child_environment(5, log_dir=tmp_path / "log", base={}, profile=mine)
    assert env["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(mine)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"  # we cannot vouch for its discovery
    assert not (tmp_path / "log" / "fastdds-profile.xml").exists()
    with pytest.raises(ConfigError, match="Fast DDS profile does not exist"):
        child_environment(5, log_dir=tmp_path, base={}, profile=tmp_path / "missing.xml")


def test_keep_leftovers_on_request(tmp_path: Path) -> None:
    env = child_environment(1, log_dir=tmp_path, base=BASE, keep=["ROS_STATIC_PEERS"])
    assert env["ROS_STATIC_PEERS"] == "192.0.2.7" and "ROS_LOCALHOST_ONLY" not in env
    with pytest.raises(ValueError):
        child_environment(1, log_dir=tmp_path, base=BASE, keep=["PATH"])


def test_ament_prefix_path_when_unset(tmp_path: Path) -> None:
    env = child_environment(1, log_dir=tmp_path, base={})
    assert env["AMENT_PREFIX_PATH"] == sys.prefix


@pytest.mark.parametrize(("kwargs", "source"), [
    ({"domain_id": 233}, "--domain-id"),
    ({"domain_id": -1}, "--domain-id"),
    ({"domain_id": "3"}, "--domain-id"),
    ({"discovery": "everywhere"}, "--discovery"),
    ({"transport": "tcp"}, "--transport"),
    ({"max_participants": 0}, "--max-participants"),
    ({"max_participants": 121}, "--max-participants"),
])
def test_invalid_arguments_are_config_errors(tmp_path: Path, kwargs: dict, source: str) -> None:
    args = {"domain_id": 3, **kwargs}
    domain_id = args.pop("domain_id")
    with pytest.raises(ConfigError) as err:
        child_environment(domain_id, log_dir=tmp_path, base={}, **args)
    assert str(err.value).startswith(f"{source}: ")


def test_write_profile_replaces_atomically(tmp_path: Path) -> None:
    path = tmp_path / "deep" / "p.xml"
    write_profile(path, transport="default")
    write_profile(path, transport="udp", max_participants=8)
    assert "<maxInitialPeersRange>8</maxInitialPeersRange>" in path.read_text()
    assert os.listdir(path.parent) == ["p.xml"]  # no temporary files left
    with pytest.raises(ValueError):
        profile_xml(max_participants=500)
    with pytest.raises(ValueError):
        profile_xml(transport="tcp")  # type: ignore[arg-type]


def test_profile_asks_for_large_receive_buffers_and_a_short_heartbeat() -> None:
    # 208 KiB (Linux's default) overflowed the recorder's socket at m = 13 (docs); the
    # heartbeat: 50 ms across hosts (lossy links recover fast), 200 ms on one machine
    # (fewer datagrams per round; loopback rarely loses one)
    for transport in ("udp", "default"):
        for localhost, period_ms in ((True, 200), (False, 50)):
            text = profile_xml(transport=transport, localhost=localhost)
            assert f"<receiveBufferSize>{4 * 1024 * 1024}</receiveBufferSize>" in text
            assert f"<heartbeatPeriod>\n          <sec>0</sec>\n          " \
                   f"<nanosec>{period_ms * 1_000_000}</nanosec>" in text, text


@pytest.mark.parametrize("choice, mode, discovery, whole_run, expected", [
    ("auto", "realtime", "localhost", True, "default"),    # real time on this host: SHM + UDP
    ("auto", "sync", "localhost", True, "udp"),
    ("auto", "realtime", "subnet", True, "udp"),            # across hosts
    ("auto", "realtime", "localhost", False, "udp"),        # --only: part of a multi-host run
    ("udp", "realtime", "localhost", True, "udp"),
    ("default", "sync", "subnet", False, "default"),
])
def test_the_run_transport_is_shared_memory_only_for_realtime_runs_on_this_host(
        choice, mode, discovery, whole_run, expected):
    from netmrac.launch.fastdds import run_transport

    assert run_transport(choice, mode, discovery, whole_run) == expected


def test_a_bad_launch_transport_is_one_line(tmp_path: Path) -> None:
    from netmrac.base.errors import ConfigError
    from netmrac.launch.run import LaunchOptions, check_options

    with pytest.raises(ConfigError, match=r"--transport: is 'shm'.*auto \| udp \| default"):
        check_options(LaunchOptions(out=tmp_path / "runs", transport="shm"))
