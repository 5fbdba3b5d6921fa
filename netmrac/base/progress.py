"""Progress of long work on stderr: ``simulate  42% (8400/20000 rounds, 3 s, 2800 rounds/s)``.

One reporter for every command and call that runs over a few seconds (``simulate``,
``simulate_batch``, ``analyze`` of several bags, ``paper``; ``launch`` prints its leader's
progress lines). A terminal gets one line redrawn in place every 0.2 s, a pipe or file a line
every 10 s; nothing is printed before ``delay`` s have passed, so quick work stays silent.
``-q`` on the command line, ``progress=None`` in Python, turn it off.
"""
from __future__ import annotations

import sys
import time
from typing import Callable

AUTO = "auto"
DELAY_S = 2.0
"""Seconds of work before the first progress line of ``progress="auto"``."""


class Progress:
    """``progress(done, total)``: a stderr line with the share done, the time and the rate."""

    def __init__(self, label: str, *, unit: str = "rounds", quiet: bool = False,
                 delay: float = 0.0):
        self.label, self.unit, self.quiet, self.delay = label, unit, quiet, delay
        self.t0, self.last = time.monotonic(), 0.0
        self.tty = sys.stderr.isatty()
        self.shown, self.said = False, None

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        elapsed = now - self.t0
        if self.quiet or elapsed < self.delay or (done, total) == self.said or (
                done < total and now - self.last < (0.2 if self.tty else 10.0)):
            return
        self.last, self.shown, self.said = now, True, (done, total)
        rate = done / elapsed if elapsed > 0 else 0.0
        text = (f"{self.label}  {100 * done / max(total, 1):3.0f}% ({done}/{total} {self.unit}, "
                f"{elapsed:.0f} s, {rate:.4g} {self.unit}/s)")
        print(("\r" if self.tty else "") + text, end="" if self.tty and done < total else "\n",
              file=sys.stderr, flush=True)


def progress_callback(progress, label: str, unit: str = "rounds") -> Callable | None:
    """The callback for a ``progress=`` argument: ``"auto"`` a :class:`Progress` that speaks
    after :data:`DELAY_S` s, a callable itself, None (or False) nothing."""
    if progress is None or progress is False:
        return None
    if isinstance(progress, str) and progress == AUTO:
        return Progress(label, unit=unit, delay=DELAY_S)
    if callable(progress):
        return progress
    from netmrac.base.errors import ConfigError, quote

    raise ConfigError(label, "progress", f"is {quote(progress)}",
                      '"auto", None or a callable progress(done, total)')
