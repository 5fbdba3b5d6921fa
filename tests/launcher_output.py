"""The output of a launcher subprocess, line by line with arrival times, for tests to wait on."""
from __future__ import annotations

import re
import subprocess
import threading
import time


class OutputLines:
    """Read ``proc.stdout`` (text, stderr merged) in a thread; wait for lines, never sleep."""

    def __init__(self, proc: subprocess.Popen):
        self.proc = proc
        self.lines: list[tuple[float, str | None]] = []    # None marks the end of output
        self._cond = threading.Condition()
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            with self._cond:
                self.lines.append((time.monotonic(), line.rstrip("\n")))
                self._cond.notify_all()
        with self._cond:
            self.lines.append((time.monotonic(), None))
            self._cond.notify_all()

    def text(self) -> str:
        with self._cond:
            return "\n".join(ln for _, ln in self.lines if ln is not None)

    def find(self, pattern: str) -> tuple[float, str] | None:
        """(time, line) of the first line so far matching ``pattern``, or None."""
        rx = re.compile(pattern)
        with self._cond:
            return next(((t, ln) for t, ln in self.lines if ln is not None and rx.search(ln)),
                        None)

    def wait_for(self, pattern: str, timeout: float, what: str = "launcher"):
        """(time, match) of the first line matching ``pattern``; AssertionError after
        ``timeout`` s or when the output ends first."""
        rx = re.compile(pattern)
        deadline = time.monotonic() + timeout
        seen = 0
        with self._cond:
            while True:
                for t, line in self.lines[seen:]:
                    if line is None:
                        raise AssertionError(f"{what} ended before {pattern!r} "
                                             f"(exit {self.proc.poll()}):\n{self.text()}")
                    m = rx.search(line)
                    if m:
                        return t, m
                seen = len(self.lines)
                left = deadline - time.monotonic()
                if left <= 0:
                    raise AssertionError(f"{what}: no {pattern!r} within {timeout} s:\n"
                                         f"{self.text()}")
                self._cond.wait(min(left, 0.5))

    def join(self, timeout: float) -> None:
        self._thread.join(timeout=timeout)
