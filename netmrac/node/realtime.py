"""Real-time priority of an agent process's spin loop (``launch --rt-priority N``).

docs/runtime-environment.md says what it needs (root, CAP_SYS_NICE or an RLIMIT_RTPRIO).
"""
from __future__ import annotations

import os

from netmrac.node.console import say


RT_PRIORITY_VARIABLE = "NETMRAC_RT_PRIORITY"
"""An agent process's real-time priority (SCHED_FIFO), set by ``launch --rt-priority``."""


MAX_RT_PRIORITY = 99


def take_realtime_priority(node) -> None:
    """Realtime mode: run this (the spin loop's) thread at the SCHED_FIFO priority of
    RT_PRIORITY_VARIABLE, so a tick preempts the other processes on its core; without the
    right (CAP_SYS_NICE), one warning line and normal scheduling."""
    text = os.environ.get(RT_PRIORITY_VARIABLE, "")
    if not text:
        return
    try:
        priority = int(text)
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (ValueError, OSError) as exc:
        say(node, f"warning: {node.get_name()}: no real-time priority {text!r} "
                  f"({getattr(exc, 'strerror', None) or exc}); the ticks run at normal priority",
            level="warning")
        return
    say(node, f"{node.get_name()}: real-time priority {priority} (SCHED_FIFO)")
