"""The environment every ROS node process of a run is started with.

One function, :func:`child_environment`, builds it from the launcher's own environment. Each
variable it sets or removes, and why, is listed in ``docs/runtime-environment.md``.
"""
from __future__ import annotations

import os
import sys
from collections.abc import Collection, Mapping
from pathlib import Path
from typing import Literal

from netmrac.base.errors import ConfigError
from netmrac.base.files import make_dir
from netmrac.launch.fastdds import (
    DEFAULT_MAX_PARTICIPANTS,
    DEFAULT_TRANSPORT,
    MAX_PARTICIPANTS_LIMIT,
    TRANSPORTS,
    Transport,
    write_profile,
)

Discovery = Literal["localhost", "subnet"]

DISCOVERY_RANGES: dict[str, str] = {"localhost": "LOCALHOST", "subnet": "SUBNET"}
"""``discovery`` argument -> value of ``ROS_AUTOMATIC_DISCOVERY_RANGE``."""

MAX_DOMAIN_ID = 232
"""Largest ROS domain id Fast DDS can map to UDP ports (``7400 + 250*id + 249 <= 65535``)."""

RMW_IMPLEMENTATION = "rmw_fastrtps_cpp"

PROFILE_FILENAME = "fastdds-profile.xml"
"""Name of the profile written into ``log_dir`` when no ``profile`` is given."""

LEFTOVER_VARIABLES: tuple[str, ...] = (
    "ROS_LOCALHOST_ONLY",        # deprecated since Iron; would fight ROS_AUTOMATIC_DISCOVERY_RANGE
    "ROS_STATIC_PEERS",          # would add peers (possibly off-machine) to discovery
    "ROS_DISCOVERY_SERVER",      # would switch Fast DDS to client/server discovery
    "ROS_SUPER_CLIENT",          # only meaningful with a discovery server
    "FASTDDS_BUILTIN_TRANSPORTS",  # would override the transports chosen by the profile
    "FASTDDS_ENVIRONMENT_FILE",  # could inject any of the above from a file
    "RMW_FASTRTPS_USE_QOS_FROM_XML",  # would make QoS depend on a user XML instead of code
)
"""Variables removed from the inherited environment unless named in ``keep``."""


def child_environment(
    domain_id: int,
    *,
    log_dir: str | os.PathLike[str],
    discovery: Discovery = "localhost",
    base: Mapping[str, str] = os.environ,
    profile: str | os.PathLike[str] | None = None,
    transport: Transport = DEFAULT_TRANSPORT,
    max_participants: int = DEFAULT_MAX_PARTICIPANTS,
    keep: Collection[str] = (),
) -> dict[str, str]:
    """Return the environment for a node process of one run.

    Parameters
    ----------
    domain_id : int
        ``ROS_DOMAIN_ID`` of the run (0..232); reserve it with
        :func:`netmrac.launch.domains.reserve_domain` so parallel runs never share one.
    log_dir : path
        ``ROS_LOG_DIR``: the ROS log files of the run go here (created if missing), not
        into ``~/.ros/log``.
    discovery : {"localhost", "subnet"}
        ``ROS_AUTOMATIC_DISCOVERY_RANGE``. ``"localhost"`` sends nothing off the machine.
    base : mapping
        Environment to start from (the launcher's by default); it is not modified.
    profile : path, optional
        An existing Fast DDS XML profile to use. If omitted, one is written to
        ``<log_dir>/fastdds-profile.xml`` with ``transport`` and ``max_participants``.
    transport : {"udp", "default"}
        Transports of the written profile, see :func:`netmrac.launch.fastdds.profile_xml`.
    max_participants : int
        Participants per domain that can discover each other with localhost discovery.
    keep : collection of str
        Names from :data:`LEFTOVER_VARIABLES` to keep instead of removing.

    Returns
    -------
    dict
        A new environment mapping, ready for ``subprocess.Popen(env=...)``.

    Raises
    ------
    ConfigError
        For a domain id, discovery range or transport that is not allowed.
    """
    if isinstance(domain_id, bool) or not isinstance(domain_id, int) \
            or not 0 <= domain_id <= MAX_DOMAIN_ID:
        raise ConfigError("--domain-id", "", f"{domain_id!r} is not a valid ROS domain id",
                          f"an integer in 0..{MAX_DOMAIN_ID}")
    if discovery not in DISCOVERY_RANGES:
        raise ConfigError("--discovery", "", f"{discovery!r} is not a discovery range",
                          " or ".join(DISCOVERY_RANGES))
    if transport not in TRANSPORTS:
        raise ConfigError("--transport", "", f"{transport!r} is not a transport",
                          " or ".join(TRANSPORTS))
    if isinstance(max_participants, bool) or not isinstance(max_participants, int) \
            or not 1 <= max_participants <= MAX_PARTICIPANTS_LIMIT:
        raise ConfigError("--max-participants", "", f"{max_participants!r} participants per "
                          "domain cannot be discovered on localhost",
                          f"an integer in 1..{MAX_PARTICIPANTS_LIMIT}")
    unknown = set(keep) - set(LEFTOVER_VARIABLES)
    if unknown:
        raise ValueError(f"keep names variables that are never removed: {sorted(unknown)}")

    log_path = Path(log_dir).absolute()
    make_dir(log_path, user_named=True)
    if profile is None:
        profile_path = write_profile(log_path / PROFILE_FILENAME, transport=transport,
                                     max_participants=max_participants,
                                     localhost=discovery == "localhost")
    else:
        profile_path = Path(profile).absolute()
        if not profile_path.is_file():
            raise ConfigError(str(profile_path), "", "Fast DDS profile does not exist",
                              "an XML file written by netmrac.launch.fastdds.write_profile")

    env = dict(base)
    for name in LEFTOVER_VARIABLES:
        if name not in keep:
            env.pop(name, None)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    # With localhost discovery rmw_fastrtps (Jazzy) replaces the transports by its own SHM +
    # UDPv4 (32 participant ids). Our profile implements localhost discovery itself (UDP on
    # 127.0.0.1 only, unicast announcements to 127.0.0.1), so the rmw is told to keep it.
    own_localhost = discovery == "localhost" and profile is None
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SYSTEM_DEFAULT" if own_localhost \
        else DISCOVERY_RANGES[discovery]
    env["RMW_IMPLEMENTATION"] = RMW_IMPLEMENTATION
    env["AMENT_PREFIX_PATH"] = _prepend_path(sys.prefix, env.get("AMENT_PREFIX_PATH", ""))
    env["ROS_LOG_DIR"] = str(log_path)
    env["PYTHONUNBUFFERED"] = "1"
    env["RCUTILS_COLORIZED_OUTPUT"] = "0"
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(profile_path)
    return env


def _prepend_path(entry: str, path_list: str) -> str:
    """Put ``entry`` first in an ``os.pathsep`` list, dropping empty parts and duplicates of it."""
    rest = [p for p in path_list.split(os.pathsep) if p and p != entry]
    return os.pathsep.join([entry, *rest])
