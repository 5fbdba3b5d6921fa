"""The ROS environment a node or the player is started in, checked before rclpy starts.

A node started by hand and ``netmrac replay`` without ``--domain-id`` join the domain of
``ROS_DOMAIN_ID``; rcl and Fast DDS answer a bad value with their own text, a traceback or a
quiet fallback (``-1`` is domain 0, ``999`` a Fast DDS port error, ``abc`` an RCLError).
:func:`check_ros_environment` checks it like ``--domain-id`` and names the variable in one
line; ``RMW_IMPLEMENTATION`` must name the middleware the PyPI wheels carry (rcl exits 102
for any other).
"""
from __future__ import annotations

import os
from typing import Mapping

from netmrac.base.errors import ConfigError, quote

FASTDDS_MAX_DOMAIN_ID = 232
"""Largest domain id Fast DDS can map to UDP ports for participant 0 (7400 + 250 d + 11 <=
65535); the launcher, with its profile's 120 participant ids, uses at most 231."""
RMW = "rmw_fastrtps_cpp"


def check_ros_environment(environ: Mapping[str, str] = os.environ, *,
                          max_domain_id: int = FASTDDS_MAX_DOMAIN_ID) -> None:
    """One :class:`ConfigError` line for a ``ROS_DOMAIN_ID`` that is not an integer in
    0..``max_domain_id`` (unset or empty: rcl's default, 0) or an ``RMW_IMPLEMENTATION``
    other than :data:`RMW`."""
    text = environ.get("ROS_DOMAIN_ID", "")
    if text.strip():
        allowed = f"an integer in 0..{max_domain_id}, or unset (domain 0)"
        try:
            value = int(text.strip(), 10)
        except ValueError:
            raise ConfigError("ROS_DOMAIN_ID", "", f"is {quote(text)}, not an integer",
                              allowed) from None
        if not 0 <= value <= max_domain_id:
            raise ConfigError("ROS_DOMAIN_ID", "", f"is {value}" + (
                ": Fast DDS cannot map it to UDP ports" if value > max_domain_id else ""),
                allowed)
    rmw = environ.get("RMW_IMPLEMENTATION", "")
    if rmw.strip() and rmw.strip() != RMW:
        raise ConfigError("RMW_IMPLEMENTATION", "", f"is {quote(rmw)}",
                          f"{RMW} (Fast DDS, the only middleware of the PyPI wheels), or unset")


__all__ = ["FASTDDS_MAX_DOMAIN_ID", "RMW", "check_ros_environment"]
