"""The ROS environment of a node process, checked before rclpy loads (import this first).

rcl checks ``RMW_IMPLEMENTATION`` when its library is loaded, that is when a node module
imports rclpy, and exits with code 102 and its own text for any middleware but the one it
was built with. A node module imports this module before rclpy; when the process runs that
node (``python -m netmrac.agent.node``, ``ros2 run netmrac agent``), a bad ``ROS_DOMAIN_ID``
or ``RMW_IMPLEMENTATION`` ends it here with one line and exit code 2
(:func:`netmrac.wire.environment.check_ros_environment`). A library import does nothing.
"""
from __future__ import annotations

import os
import sys

NODE_MODULES = frozenset({"netmrac.agent.node", "netmrac.leader.node", "netmrac.bag.recorder"})
NODE_SCRIPTS = frozenset({"agent", "leader", "recorder"})       # ros_ws console scripts


def runs_a_node() -> bool:
    """Whether this process was started as one of netmrac's nodes."""
    main = sys.modules.get("__main__")
    name = getattr(getattr(main, "__spec__", None), "name", None)
    script = os.path.basename(sys.argv[0]) if sys.argv else ""
    return name in NODE_MODULES or (name is None and script in NODE_SCRIPTS)


def check_before_rclpy() -> None:
    """One line and exit code 2 for a bad ROS environment, when this process is a node."""
    if not runs_a_node():
        return
    from netmrac.base.errors import NetmracError, one_line, safe_console
    from netmrac.wire.environment import check_ros_environment

    try:
        check_ros_environment()
    except NetmracError as exc:
        safe_console()
        print(f"error: {one_line(exc)}", file=sys.stderr, flush=True)
        sys.exit(exc.exit_code)


check_before_rclpy()
