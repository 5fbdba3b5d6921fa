"""What a netmrac node prints: one line per message, and the lines the launcher reads.

A node's human messages go to stdout (errors to stderr) as single lines, and through its
logger into the run's ROS log directory; rclpy's own console output is turned off so that a
line is not shown twice (:func:`quiet_console_logs`). Two lines are part of the supervisor
protocol (docs/runtime-environment.md): :data:`CREATED_LINE` and :data:`FINISHED_LINE`.
"""
from __future__ import annotations

import sys


CREATED_LINE = "netmrac: created"
"""Printed by :func:`run_nodes` once every node of the process exists (the launcher's sign
that the process got past DDS participant creation, where a start-up deadlock would hang)."""


FINISHED_LINE = "netmrac: finished"
"""Printed by :func:`run_nodes` once every sample of the process is delivered (acknowledged);
only rclpy's teardown remains, so a node stuck after it has done its work."""


def say(node, text: str, *, level: str = "info") -> None:
    """A human message: one line on stdout (what the launcher and a user see) and the same
    text through the node's logger, so the ROS log directory holds it too (run_nodes turns
    the logger's own console output off, so the line is not shown twice)."""
    print(text, flush=True, file=sys.stderr if level == "error" else sys.stdout)
    getattr(node.get_logger(), level)(text)


def quiet_console_logs(args) -> list[str]:
    """``args`` with the ROS loggers' console output off (``--disable-stdout-logs``) unless the
    user asked for it (``--enable-stdout-logs``): every netmrac message is printed once by
    :func:`say` and goes through the logger to the ROS log directory and /rosout."""
    args = list(sys.argv if args is None else args)
    if "--enable-stdout-logs" in args:
        return args
    return args + ["--ros-args", "--disable-stdout-logs"]
