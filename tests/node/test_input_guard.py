"""InputGuard.check_publishers: the publishers matched on an input topic, from the ROS graph.

The sender's one publisher passes; a node of another name fails; a second publisher under the
sender's own name (a node forging it, whose samples would be well formed) fails too.
"""
from __future__ import annotations

import os
from types import SimpleNamespace

import pytest

from netmrac.base.errors import NodeFailure
from netmrac.node.guard import InputGuard


class FakeNode:
    """What check_publishers asks of a node: the publishers of a topic (name, namespace)."""

    def __init__(self, *names: str):
        self.names = names

    def get_publishers_info_by_topic(self, topic):
        return [SimpleNamespace(node_name=n, node_namespace="/") for n in self.names]


def guard() -> InputGuard:
    return InputGuard("agent_3", "/agent_2/y", "agent_2", bytes(64))


def test_the_senders_one_publisher_passes():
    guard().check_publishers(FakeNode("agent_2"))


def test_a_node_of_another_name_is_named():
    with pytest.raises(NodeFailure, match=r"agent_3: /agent_2/y: published by "
                                          r"/intruder; only /agent_2 may publish it"):
        guard().check_publishers(FakeNode("agent_2", "intruder"))


def test_a_second_publisher_under_the_senders_name_is_a_forgery():
    with pytest.raises(NodeFailure, match=r"/agent_2/y: published by 2 publishers that call "
                                          r"themselves /agent_2 .*forge its name"):
        guard().check_publishers(FakeNode("agent_2", "agent_2"))


def _gid(pid: int, host: tuple[int, int] = (7, 9)) -> list[int]:
    """A Fast DDS endpoint GID: vendor 1.15, host id, the pid's low 16 bits, random, ids."""
    return [1, 15, *host, pid & 0xFF, (pid >> 8) & 0xFF, 33, 44, 0, 0, 0, 1, 0, 0, 19, 3]


class DiscoveryNode:
    """A node whose ROS graph holds publishers with GIDs, and its own /rosout publisher."""

    def __init__(self, publishers, host=(7, 9)):
        self.publishers, self.host = publishers, host

    def get_name(self):
        return "agent_3"

    def get_namespace(self):
        return "/"

    def get_publishers_info_by_topic(self, topic):
        if topic == "/rosout":
            return [SimpleNamespace(node_name="agent_3", node_namespace="/",
                                    endpoint_gid=_gid(os.getpid(), self.host))]
        return [SimpleNamespace(node_name=n, node_namespace="/", endpoint_gid=g)
                for n, g in self.publishers]


def _dead_pid() -> int:
    """A pid whose low 16 bits no live process has (a participant whose process is gone)."""
    live = {int(p) & 0xFFFF for p in os.listdir("/proc") if p.isdigit()}
    return next(p for p in range(300, 0xFFFF) if p not in live)


def test_a_restarted_senders_dead_participant_is_not_a_forger():
    """Issue 24, class 6: the sender killed and started again lingers in discovery under its
    name until its lease runs out; its process is gone, so it is not counted."""
    dead = _dead_pid()
    guard().check_publishers(DiscoveryNode([("agent_2", _gid(dead)),
                                            ("agent_2", _gid(os.getppid()))]))


def test_a_second_live_publisher_under_the_senders_name_stays_a_forgery():
    with pytest.raises(NodeFailure, match="2 publishers that call themselves /agent_2"):
        guard().check_publishers(DiscoveryNode([("agent_2", _gid(os.getpid())),
                                                ("agent_2", _gid(os.getppid()))]))


def test_a_dead_looking_publisher_of_another_host_is_never_taken_for_stale():
    dead = _dead_pid()
    with pytest.raises(NodeFailure, match="2 publishers that call themselves /agent_2"):
        guard().check_publishers(DiscoveryNode([("agent_2", _gid(dead, host=(1, 2))),
                                                ("agent_2", _gid(os.getpid()))]))


def test_only_the_senders_own_name_is_forgiven_a_dead_participant():
    with pytest.raises(NodeFailure, match="published by /intruder"):
        guard().check_publishers(DiscoveryNode([("agent_2", _gid(os.getpid())),
                                                ("intruder", _gid(_dead_pid()))]))


# -- InputGuard.check: each sample against the sender's layout --------------------------------

def sample_guard() -> tuple[InputGuard, object]:
    from netmrac.wire.codec import SampleCodec

    codec = SampleCodec("agent_2", ["y"])
    return InputGuard("agent_3", "/agent_2/y", "agent_2", codec.encode(0, [0.0])), codec


def test_a_genuine_sample_gives_its_values():
    g, codec = sample_guard()
    assert g.check(codec.encode(123_000_000, [2.5])) == (2.5,)


@pytest.mark.parametrize("data, problem", [
    (b"\x00\x01\x00\x00 these bytes are not CDR", "bytes that are not a CDR JointState"),
    (b"\x00\x01\x00\x00abc", "bytes that are not a CDR JointState"),
    (b"", "0 bytes that are not a CDR JointState"),
])
def test_a_malformed_sample_is_rejected_in_one_line(data, problem):
    g, _ = sample_guard()
    with pytest.raises(NodeFailure, match=rf"agent_3: /agent_2/y: rejected a sample: .*{problem}"):
        g.check(data)


def test_another_frame_id_and_non_finite_values_are_rejected():
    from netmrac.wire.codec import SampleCodec

    g, codec = sample_guard()
    with pytest.raises(NodeFailure, match=r"frame_id 'intruder' \(expected 'agent_2'\)"):
        g.check(SampleCodec("intruder", ["y"]).encode(0, [1.0]))
    with pytest.raises(NodeFailure, match=r"non-finite values \(nan,\)"):
        g.check(codec.encode(0, [float("nan")]))
