"""Helpers of the reliability tests: a launcher subprocess whose output lines are timestamped."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "launch"))
from runtime_helpers import ROOT, write_case  # noqa: E402

from launcher_output import OutputLines  # noqa: E402

__all__ = ["ROOT", "write_case", "Launcher", "children", "node_pid"]


class Launcher:
    """``scripts/launch.py`` in a subprocess; stdout and stderr merged, each line timestamped."""

    def __init__(self, scenario: Path, *args: str, env: dict | None = None):
        self.proc = subprocess.Popen(
            [sys.executable, str(ROOT / "scripts/launch.py"), str(scenario), *args],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT,
            env={**os.environ, **(env or {})})
        self.out = OutputLines(self.proc)

    @property
    def lines(self):
        return self.out.lines

    @property
    def text(self) -> str:
        return self.out.text()

    def wait_for(self, pattern: str, timeout: float = 120.0) -> tuple[float, re.Match]:
        """(time, match) of the first line matching ``pattern``; fails on timeout or exit."""
        return self.out.wait_for(pattern, timeout)

    def wait(self, timeout: float = 90.0) -> int:
        try:
            code = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            raise
        self.out.join(timeout=10)
        return code

    def kill(self) -> None:
        """SIGINT (a clean stop), then SIGKILL; the launcher reaps its nodes on the way out."""
        if self.proc.poll() is None:
            self.proc.send_signal(2)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()

    def __enter__(self) -> "Launcher":
        return self

    def __exit__(self, *exc) -> None:
        self.kill()


def children(pid: int) -> dict[int, str]:
    """pid -> command line of the direct children of ``pid``."""
    out = {}
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            stat = Path(f"/proc/{name}/stat").read_text()
            cmd = Path(f"/proc/{name}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
            out[int(name)] = cmd
    return out


def node_pid(launcher_pid: int, needle: str) -> int:
    """Pid of the launcher's child whose command line contains ``needle``."""
    found = [p for p, cmd in children(launcher_pid).items() if needle in cmd]
    assert len(found) == 1, (needle, children(launcher_pid))
    return found[0]
