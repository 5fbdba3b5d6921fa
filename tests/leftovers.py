"""What a test's processes left behind: its own processes, Fast DDS /dev/shm files, ROS logs.

Helpers of the autouse ``no_leftovers`` fixture in tests/conftest.py. A /dev/shm file is a
test's leftover only when it appeared during the test, nobody uses it now, and every process
seen owning it while the test ran (the flock() holder of its ``_el`` lock file, from
/proc/locks) was one of the test's processes (descendants of this pytest process, or a
netmrac node naming our tmp dir).
"""
from __future__ import annotations

import os
import signal
import threading
from pathlib import Path

PROCESS_MARKERS = ("ros", "system")
NODE_MODULES = ("netmrac.agent.node", "netmrac.leader.node", "netmrac.bag.recorder",
                "netmrac.launch.replay", "scripts/launch.py", "scripts/replay.py")
ROS_HOME_LOG = Path.home() / ".ros" / "log"
LEFTOVER_WAIT_S = 10.0     # a node that is still shutting down gets this long
WATCH_INTERVAL_S = 0.1     # how often the watcher samples processes and /dev/shm lock owners
SHM_DIR = Path("/dev/shm")


def _children(pid: int) -> list[int]:
    out = []
    try:
        tasks = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return out
    for tid in tasks:
        try:
            with open(f"/proc/{pid}/task/{tid}/children", encoding="ascii") as fh:
                out.extend(int(c) for c in fh.read().split())
        except (OSError, ValueError):
            pass
    return out


def _tree(root: int) -> set[int]:
    """Live descendants of ``root`` (reads only the tree, through /proc/<pid>/task/*/children)."""
    out, todo = set(), [root]
    while todo:
        for child in _children(todo.pop()):
            if child not in out and not _is_zombie(child):
                out.add(child)
                todo.append(child)
    return out


def _is_zombie(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            return fh.read().rsplit(b")", 1)[-1].split()[0] == b"Z"
    except (OSError, IndexError):
        return True


def cmdline(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return fh.read().replace(b"\0", b" ").decode("utf-8", "replace").strip()
    except OSError:
        return ""


def _node_of_ours(pid: int, marker: str) -> bool:
    """A netmrac node naming our tmp dir (a launcher that died re-parents its children, but
    they keep their params-file path)."""
    cmd = cmdline(pid)
    return marker in cmd and any(m in cmd for m in NODE_MODULES)


def _node_processes(marker: str) -> set[int]:
    """netmrac nodes anywhere on the machine that name our tmp dir."""
    return {int(n) for n in os.listdir("/proc") if n.isdigit() and _node_of_ours(int(n), marker)}


def shm_base(name: str) -> str:
    """The Fast DDS object a /dev/shm file belongs to: ``fastrtps_port7411`` for
    ``fastrtps_port7411``, ``fastrtps_port7411_el`` and ``sem.fastrtps_port7411_mutex``."""
    if name.startswith("sem."):
        name = name[4:]
        if name.endswith("_mutex"):
            name = name[:-6]
    return name[:-3] if name.endswith("_el") else name


def shm_lock_owners(shm_dir: Path = SHM_DIR, locks: str = "/proc/locks") -> list[tuple[str, int]]:
    """(Fast DDS object, pid) for every lock held on a ``*_el`` file in ``shm_dir``."""
    inodes = {}
    try:
        dev = os.stat(shm_dir).st_dev
        device = f"{os.major(dev):02x}:{os.minor(dev):02x}"     # as /proc/locks writes it
        with os.scandir(shm_dir) as entries:
            for entry in entries:
                if entry.name.endswith("_el") and entry.name.startswith(("fastrtps_", "fastdds_")):
                    try:
                        inodes[entry.inode()] = shm_base(entry.name)
                    except OSError:
                        pass
    except OSError:
        return []
    if not inodes:
        return []
    owners = []
    try:
        with open(locks, encoding="ascii", errors="replace") as fh:
            lines = fh.read().splitlines()
    except OSError:
        return []
    for line in lines:
        parts = line.split()
        if "->" in parts[:2]:               # a waiter: "1: -> FLOCK ADVISORY WRITE pid dev:ino ..."
            parts = parts[1:]
        try:
            pid = int(parts[4])
            where, _, inode = parts[5].rpartition(":")
            inode = int(inode)
        except (IndexError, ValueError):
            continue
        if where == device and inode in inodes:
            owners.append((inodes[inode], pid))
    return owners


class RunWatch(threading.Thread):
    """While a test runs: which processes were its own, and who owned which Fast DDS object."""

    def __init__(self, marker: str, interval: float = WATCH_INTERVAL_S,
                 shm_dir: Path = SHM_DIR):
        super().__init__(name="netmrac-leftover-watch", daemon=True)
        self.marker, self.interval, self.shm_dir = marker, interval, shm_dir
        self.pids: set[int] = {os.getpid()}         # this process and every descendant seen
        self.ours: set[str] = set()                 # Fast DDS objects an own process owned
        self.theirs: set[str] = set()               # ... and those a foreign process owned
        self._stop_event = threading.Event()
        self._lock = threading.Lock()

    def sample(self) -> None:
        with self._lock:
            self.pids |= _tree(os.getpid())
            for base, pid in shm_lock_owners(self.shm_dir):
                if pid not in self.pids and _node_of_ours(pid, self.marker):
                    self.pids.add(pid)
                (self.ours if pid in self.pids else self.theirs).add(base)

    def run(self) -> None:
        while not self._stop_event.wait(self.interval):
            self.sample()

    def stop(self) -> None:
        self._stop_event.set()
        self.join()
        self.sample()

    def blamed_shm(self, before: set[str], snapshot_shm, shm_in_use) -> set[str]:
        """New, unused /dev/shm files whose every seen owner was one of the test's processes."""
        new = snapshot_shm() - before
        if not new:
            return set()
        self.sample()
        candidates = {n for n in new if shm_base(n) in self.ours
                      and shm_base(n) not in self.theirs}
        return candidates - shm_in_use() if candidates else set()


def ros_logs() -> set[str]:
    try:
        return set(os.listdir(ROS_HOME_LOG))
    except OSError:
        return set()


def log_pid(name: str) -> int | None:
    parts = name.rsplit("_", 2)      # <python|node name>_<pid>_<stamp>.log
    return int(parts[1]) if len(parts) == 3 and parts[1].isdigit() else None


def own_processes(marker: str, watched: bool) -> set[int]:
    """Processes of this test still alive: our tree (and, for process tests, our nodes)."""
    pids = _tree(os.getpid())
    return pids | _node_processes(marker) if watched else pids


def kill_all(pids) -> None:
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
