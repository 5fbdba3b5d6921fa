"""Fast DDS XML profile for one run.

Every child of a run loads the same profile through ``FASTRTPS_DEFAULT_PROFILES_FILE``
(see :mod:`netmrac.launch.environment`). The profile does two things:

* chooses the transports: ``"udp"`` (UDPv4 only: nothing is created in ``/dev/shm``) or
  ``"default"`` (Fast DDS's own shared memory + UDPv4; the launcher removes what its nodes
  leave in ``/dev/shm``); a launch picks one with :func:`run_transport`;
* raises ``maxInitialPeersRange`` of the UDPv4 transport. With
  ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` rmw_fastrtps adds ``127.0.0.1`` as an initial
  peer *without a port*, and Fast DDS then announces a participant only to the ports of
  participant ids ``0 .. maxInitialPeersRange-1`` (default 4). Participants with higher ids
  are found only when they announce themselves to a low id, so two late participants
  (ids >= 4) never see each other. Raising the range to the number of participants a run
  may have fixes that. See ``docs/runtime-environment.md`` for the measurements.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Literal
from xml.sax.saxutils import escape

Transport = Literal["udp", "default"]

TRANSPORTS: tuple[str, ...] = ("udp", "default")
"""Accepted values of ``transport``."""

DEFAULT_TRANSPORT: Transport = "udp"
"""The profile's default: UDPv4 only, no ``/dev/shm`` files."""

RUN_TRANSPORTS: tuple[str, ...] = ("auto",) + TRANSPORTS
"""Accepted values of a launch's ``transport`` (``LaunchOptions``, ``--transport``)."""


def run_transport(choice: str, mode: str, discovery: str, whole_run: bool) -> Transport:
    """The transports of a run's nodes: ``choice``, or for ``"auto"`` shared memory + UDP
    (``"default"``) when the run is real time and every node is on this host (localhost
    discovery, ``whole_run``: no ``--only``), else UDP only.

    Measured at m = 13 with a process per agent (docs/performance.md): in real time at
    Delta = 5 ms shared memory missed fewer deadlines in 4 of 5 interleaved pairs (median 11 %
    against 20 %), at 10 ms the two were level; in sync mode it saved no CPU per round. Across
    hosts or network namespaces shared memory would bypass the links.
    """
    if choice != "auto":
        return choice       # type: ignore[return-value]
    single_host = discovery == "localhost" and whole_run
    return "default" if mode == "realtime" and single_host else "udp"

DEFAULT_MAX_PARTICIPANTS = 120
"""Participant ids probed on localhost; 120 is the most Fast DDS's port rules give one domain."""

MAX_PARTICIPANTS_LIMIT = 120
"""Participant id ``p`` uses port ``7400 + 250*domain + 11 + 2*p``; ids >= 120 run into the next domain."""

PROFILE_NAME = "netmrac_participant"

WRITER_PROFILE_NAME = "netmrac_writer"

RECEIVE_BUFFER_BYTES = 4 * 1024 * 1024
"""UDP receive buffer of every participant (the kernel caps it at net.core.rmem_max).

With Linux's default 208 KiB, the recorder's socket overflowed on a busy 2-core machine (about
one datagram per round dropped at m = 13, each one resent only after a heartbeat)."""

HEARTBEAT_PERIOD_MS = 50
"""Heartbeat period of reliable writers in the profile with subnet discovery (other hosts).

A reliable reader asks for a lost sample again only when a heartbeat tells it what it misses;
Fast DDS's default period is 3 s, and in sync mode (one round in flight per link) every lost
datagram would stall the run that long. Measured on a 10 % lossy link: docs/multi-host.md."""

LOCALHOST_HEARTBEAT_PERIOD_MS = 200
"""Heartbeat period of reliable writers with localhost discovery (one machine).

Loopback loses a datagram only when a receive buffer overflows (rare with
:data:`RECEIVE_BUFFER_BYTES`), but every heartbeat costs a datagram and an acknowledgement per
writer-reader pair while samples flow: at 50 ms they were a quarter of the datagrams of an m = 13
sync round (50.4 -> 36.1 per round with a longer period,
benchmarks/results/2026-12-14-to-18-sittings.md). A loss then
stalls the lockstep for up to this long."""


def heartbeat_period_ms(localhost: bool) -> int:
    """The heartbeat period of the profile: short across hosts, longer on one machine."""
    return LOCALHOST_HEARTBEAT_PERIOD_MS if localhost else HEARTBEAT_PERIOD_MS


def profile_xml(
    *,
    transport: Transport = DEFAULT_TRANSPORT,
    max_participants: int = DEFAULT_MAX_PARTICIPANTS,
    localhost: bool = True,
) -> str:
    """Return the text of the Fast DDS profile.

    Parameters
    ----------
    transport : {"udp", "default"}
        ``"udp"``: only a UDPv4 transport (no shared memory). ``"default"``: shared memory
        plus UDPv4, as Fast DDS does by default.
    max_participants : int
        ``maxInitialPeersRange`` of the UDPv4 transport, i.e. how many participants per domain
        on this host can discover each other with localhost discovery (1..120).
    localhost : bool
        Restrict the UDPv4 transport to the loopback interface (``interfaceWhiteList``
        127.0.0.1), so no datagram can leave the machine. Use ``False`` with subnet discovery.
        Also chooses the writers' heartbeat period (:func:`heartbeat_period_ms`).

    Returns
    -------
    str
        The XML document.
    """
    if transport not in TRANSPORTS:
        raise ValueError(f"transport must be one of {TRANSPORTS}, not {transport!r}")
    if isinstance(max_participants, bool) or not isinstance(max_participants, int) \
            or not 1 <= max_participants <= MAX_PARTICIPANTS_LIMIT:
        raise ValueError(f"max_participants must be an integer in 1..{MAX_PARTICIPANTS_LIMIT}, "
                         f"not {max_participants!r}")
    whitelist = builtin = ""
    if localhost:
        whitelist = ("        <interfaceWhiteList>\n"
                     "          <address>127.0.0.1</address>\n"
                     "        </interfaceWhiteList>\n")
        # A unicast metatraffic locator stops Fast DDS from adding its multicast one; the
        # initial peer without a port makes it announce to every participant id on 127.0.0.1.
        builtin = ("        <builtin>\n"
                   "          <metatrafficUnicastLocatorList>\n"
                   "            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>\n"
                   "          </metatrafficUnicastLocatorList>\n"
                   "          <initialPeersList>\n"
                   "            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>\n"
                   "          </initialPeersList>\n"
                   "        </builtin>\n")
    descriptors = [
        "      <transport_descriptor>\n"
        "        <transport_id>netmrac_udpv4</transport_id>\n"
        "        <type>UDPv4</type>\n"
        f"        <maxInitialPeersRange>{max_participants}</maxInitialPeersRange>\n"
        f"        <receiveBufferSize>{RECEIVE_BUFFER_BYTES}</receiveBufferSize>\n"
        f"{whitelist}"
        "      </transport_descriptor>\n"
    ]
    ids = ["netmrac_udpv4"]
    if transport == "default":
        descriptors.insert(0,
                           "      <transport_descriptor>\n"
                           "        <transport_id>netmrac_shm</transport_id>\n"
                           "        <type>SHM</type>\n"
                           "      </transport_descriptor>\n")
        ids.insert(0, "netmrac_shm")
    # every run: a reliable reader re-requests a lost datagram (loopback drops them too, in
    # bursts) only when a heartbeat arrives; Fast DDS's 3 s default would stall sync mode
    writer = (f'    <data_writer profile_name="{WRITER_PROFILE_NAME}" is_default_profile="true">\n'
              "      <times>\n"
              "        <heartbeatPeriod>\n"
              "          <sec>0</sec>\n"
              f"          <nanosec>{heartbeat_period_ms(localhost) * 1_000_000}</nanosec>\n"
              "        </heartbeatPeriod>\n"
              "      </times>\n"
              "    </data_writer>\n")
    user_transports = "".join(f"          <transport_id>{escape(i)}</transport_id>\n" for i in ids)
    return (
        '<?xml version="1.0" encoding="UTF-8" ?>\n'
        f"<!-- netmrac run profile: transport={transport}, max_participants={max_participants},"
        f" localhost={localhost}. Written by netmrac.launch.fastdds; do not edit. -->\n"
        '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">\n'
        "  <profiles>\n"
        "    <transport_descriptors>\n"
        f"{''.join(descriptors)}"
        "    </transport_descriptors>\n"
        f'    <participant profile_name="{PROFILE_NAME}" is_default_profile="true">\n'
        "      <rtps>\n"
        f"{builtin}"
        "        <useBuiltinTransports>false</useBuiltinTransports>\n"
        "        <userTransports>\n"
        f"{user_transports}"
        "        </userTransports>\n"
        "      </rtps>\n"
        "    </participant>\n"
        f"{writer}"
        "  </profiles>\n"
        "</dds>\n"
    )


def write_profile(
    path: str | os.PathLike[str],
    *,
    transport: Transport = DEFAULT_TRANSPORT,
    max_participants: int = DEFAULT_MAX_PARTICIPANTS,
    localhost: bool = True,
) -> Path:
    """Write the run's Fast DDS profile to ``path`` (atomically) and return the path.

    Parameters are those of :func:`profile_xml`. The parent directory is created. The file
    is replaced atomically so a child never reads a half-written profile (Fast DDS silently
    falls back to its defaults on a parse error).
    """
    target = Path(path).absolute()
    text = profile_xml(transport=transport, max_participants=max_participants,
                       localhost=localhost)
    from netmrac.base.files import make_dir, write_file     # new file renamed into place

    make_dir(target.parent, user_named=True)
    write_file(target, text)
    return target
