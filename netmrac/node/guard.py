"""The guards of a node's inputs: who may publish each topic and what its samples look like.

Every netmrac sample is a JointState whose ``header.frame_id`` is the sending node. A node
checks every sample it takes against its sender's layout (:meth:`InputGuard.sample`) and,
periodically, that the sender's one publisher is all that writes the topic
(:meth:`InputGuard.check_publishers`); either failure ends the run with one line naming the
topic and the intruder (docs/security.md). :func:`matched` and :func:`missing_matches` are
the start-up checks of a node's publishers and subscriptions.
"""
from __future__ import annotations

import math
import os
import struct
import time
from typing import Iterable

from netmrac.base.errors import NodeFailure, quote
from netmrac.wire.codec import TAIL


# -- guarded inputs ------------------------------------------------------------------------
UNNAMED_GRACE_S = 3.0
"""s a publisher may stay nameless (its node's discovery data not yet in) before it counts
as foreign."""


UNKNOWN_NAMES = ("_NODE_NAME_UNKNOWN_", "_NODE_NAMESPACE_UNKNOWN_")


class InputGuard:
    """The checks of one input topic: who must publish it and what its samples look like.

    Every netmrac sample is a JointState whose ``header.frame_id`` is the sending node.
    ``template`` is the sender's sample as its SampleCodec (or BatchCodec) encodes it, with
    ``n_values`` values; a genuine sample is that template with another stamp and values:
    :meth:`check` compares the bytes around them (encapsulation, frame_id, names, closing
    empty arrays) and the length, checks that the stamp is a valid time and the values
    finite, and returns the values. :meth:`check_publishers` compares the publishers matched on the topic (node name +
    namespace, from the ROS graph) with the one expected node. Both raise NodeFailure naming
    the topic and the intruder: a run with an input it cannot trust ends (docs/security.md).
    """

    def __init__(self, node_name: str, topic: str, sender: str, template: bytes,
                 n_values: int = 1):
        self.node_name, self.topic, self.sender = node_name, topic, sender
        self.head = b"\x00\x01\x00\x00"                          # plain CDR, little-endian
        self.size = len(template)
        self.values_at = self.size - TAIL - 8 * n_values
        self.middle = bytes(template[12:self.values_at])
        self.tail = bytes(template[-TAIL:])
        # the whole sample in one unpack: encapsulation, stamp, the fixed middle (frame_id,
        # names, the position count), the values, the closing empty arrays
        self.layout = struct.Struct(f"<4siI{self.values_at - 12}s{n_values}d{TAIL}s")
        self.n_values = n_values
        self.unnamed_since: float | None = None

    def check(self, data) -> tuple[float, ...]:
        """The values of ``data``; NodeFailure unless it is a well-formed sample of the sender."""
        return self.sample(data)[1]

    def sample(self, data) -> tuple[int, tuple[float, ...]]:
        """(header.stamp in ns, values) of ``data``; NodeFailure unless it is a well-formed
        sample of the sender."""
        if len(data) == self.size:
            fields = self.layout.unpack(data)
            head, sec, nsec, middle = fields[:4]
            values = fields[4:-1]
            if head == self.head and middle == self.middle and fields[-1] == self.tail:
                if sec >= 0 and nsec < 1_000_000_000 and all(map(math.isfinite, values)):
                    return sec * 1_000_000_000 + nsec, values
                self.reject(f"a stamp of {sec} s {nsec} ns" if sec < 0 or nsec >= 1_000_000_000
                            else f"non-finite values {values}")
        self.reject(_sample_problem(bytes(data), self.sender))

    def reject(self, problem: str):
        """End the run: a sample of this topic cannot be trusted (``problem`` says why)."""
        raise NodeFailure(f"{self.node_name}: {self.topic}: rejected a sample: {problem} "
                          f"(only well-formed samples of /{self.sender} are accepted); the run "
                          "cannot trust this input (docs/security.md)")

    def check_publishers(self, node) -> None:
        """Raise NodeFailure unless the sender's one publisher is all that writes the topic.

        A node of another name is an intruder; so is a second publisher under the sender's
        name (a node that forges it): a run has one node of each name, with one publisher
        per topic, so two of them cannot both be genuine -- unless all but one belong to a
        process that is gone (:func:`stale_publisher`): a sender killed and started again
        by the launcher stays in DDS discovery until its lease runs out (about 20 s), and
        that dead participant is no forger.
        """
        foreign, unnamed, named = [], False, 0
        infos = list(node.get_publishers_info_by_topic(self.topic))
        own = [i for i in infos if i.node_namespace.rstrip("/") + "/" + i.node_name
               == "/" + self.sender]
        if len(own) > 1:                   # a restarted sender's previous life is not a forger
            stale = {id(i) for i in own if stale_publisher(node, i)}
            infos = [i for i in infos if id(i) not in stale]
        for info in infos:
            if info.node_name in UNKNOWN_NAMES or info.node_namespace in UNKNOWN_NAMES:
                unnamed = True
                continue
            full = info.node_namespace.rstrip("/") + "/" + info.node_name
            if full != "/" + self.sender:
                foreign.append(full)
            else:
                named += 1
        if named > 1:
            foreign.append(f"{named} publishers that call themselves /{self.sender} (a run has "
                           "one; the others forge its name)")
        now = time.monotonic()
        if not unnamed:
            self.unnamed_since = None
        elif self.unnamed_since is None:
            self.unnamed_since = now
        elif now - self.unnamed_since > UNNAMED_GRACE_S:
            foreign.append(f"a participant that names no ROS node (for {UNNAMED_GRACE_S:g} s)")
        if foreign:
            raise NodeFailure(f"{self.node_name}: {self.topic}: published by "
                              f"{', '.join(sorted(foreign))}; only /{self.sender} may publish "
                              "it, the run cannot trust this input (docs/security.md)")


FASTDDS_VENDOR = (1, 15)
"""The RTPS vendor id of eProsima Fast DDS, the first two bytes of its GUIDs (and of rmw's
endpoint GIDs)."""


def _guid_process(gid) -> tuple[tuple[int, int], int] | None:
    """(host id, low 16 bits of the process id) of a Fast DDS endpoint GID, or None.

    Fast DDS makes a participant's GUID prefix as vendor id (2 bytes), host id (2), process
    id (2, little-endian: the pid's low 16 bits), a random number (2), participant id (4).
    """
    raw = list(gid or ())
    if len(raw) < 12 or tuple(raw[:2]) != FASTDDS_VENDOR:
        return None
    return (raw[2], raw[3]), raw[4] | raw[5] << 8


def _own_host(node) -> tuple[int, int] | None:
    """The host id in this process's own participant GUID (from its /rosout publisher)."""
    host = getattr(node, "_netmrac_host_id", ...)
    if host is ...:
        host = None
        for info in node.get_publishers_info_by_topic("/rosout"):
            if info.node_name == node.get_name() and \
                    info.node_namespace == node.get_namespace():
                found = _guid_process(getattr(info, "endpoint_gid", None))
                host = found[0] if found else None
                break
        if host is not None:
            try:
                node._netmrac_host_id = host
            except AttributeError:          # a node that takes no attributes: look again
                pass
    return host


def _live_pids_low16() -> set[int]:
    """The low 16 bits of every live (not zombie) process id on this machine."""
    live = set()
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", "rb") as fh:
                state = fh.read(512).rsplit(b")", 1)[1].split()[0]
        except (OSError, IndexError):
            continue                        # gone meanwhile
        if state not in (b"Z", b"X"):
            live.add(int(name) & 0xFFFF)
    return live


def stale_publisher(node, info) -> bool:
    """Whether the publisher ``info`` belongs to a participant whose process is gone.

    Only provable on this machine: the endpoint GID's host id must be this process's own
    and no live process may have the pid it names (its low 16 bits, so a live process that
    happens to share them keeps the publisher counted: a false alarm at worst, never a
    forger let through). A publisher on another host is never taken for stale.
    """
    found = _guid_process(getattr(info, "endpoint_gid", None))
    if found is None:
        return False
    host = _own_host(node)
    if host is None or found[0] != host:
        return False
    return found[1] not in _live_pids_low16()


def _sample_problem(data: bytes, sender: str) -> str:
    """What is wrong with a sample that is not the sender's layout (for the message)."""
    try:
        from rclpy.serialization import deserialize_message
        from sensor_msgs.msg import JointState

        msg = deserialize_message(data, JointState)
    except Exception:  # noqa: BLE001 - any failure means: not a JointState in CDR
        return f"{len(data)} bytes that are not a CDR JointState"
    if msg.header.frame_id != sender:
        return f"frame_id {quote(msg.header.frame_id)} (expected {sender!r})"
    return f"names {quote(list(msg.name))}, {len(msg.position)} positions, " \
           f"{len(msg.velocity)} velocities, {len(msg.effort)} efforts ({len(data)} bytes)"


def matched(publishers: Iterable[tuple[object, int]], subscriptions: Iterable[object]) -> bool:
    """Each publisher has at least its expected subscribers and each subscription a publisher."""
    return all(p.get_subscription_count() >= n for p, n in publishers) and all(
        s.get_publisher_count() >= 1 for s in subscriptions)


def missing_matches(publishers, subscriptions) -> list[str]:
    """Topic names still waiting for a match (for the start-up timeout message)."""
    out = [f"{p.topic_name} ({p.get_subscription_count()}/{n} subscribers)"
           for p, n in publishers if p.get_subscription_count() < n]
    return out + [f"{s.topic_name} (no publisher)" for s in subscriptions
                  if s.get_publisher_count() < 1]
