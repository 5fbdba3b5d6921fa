"""Reserve a ROS_DOMAIN_ID for one run, so that parallel runs never share a domain.

Only distinct domain ids isolate runs on one machine (localhost discovery still lets all
participants of a domain on this host find each other). A reservation is an exclusive
``fcntl.flock`` on ``/tmp/netmrac-domains/<id>.lock``, held through an open file descriptor
for as long as the launcher (and any child it passes the descriptor to) lives. The kernel
drops the lock when the last holder exits, so a crash never leaks a reservation. The holder
writes its pid into the file so that a refused request can say who has the domain.

The lock directory is shared by every user of the machine (domain ids are a machine-wide
resource), so nothing in it is trusted as it is:

* the directory must be a real directory (``lstat``: not a symlink) owned by root or by us,
  and either sticky and world-writable (mode 1777, like ``/tmp``) or writable by its owner
  only; anything else is refused with one line;
* lock files are opened with ``O_NOFOLLOW`` (a planted symlink is never followed), created
  with ``O_EXCL`` (mode 0644), and checked with ``fstat``: a regular file, owned by us, with one
  link. A file that fails a check is never written: its domain counts as taken;
* a lock file is only truncated and written (the pid) by its owner, once it holds the lock.

The largest usable id follows from Fast DDS's port formula, see :func:`max_domain_id`.
"""
from __future__ import annotations

import errno
import fcntl
import os
import random
import stat
from pathlib import Path
from types import TracebackType

from netmrac.base.errors import ConfigError, RunError
from netmrac.launch.environment import MAX_DOMAIN_ID

LOCK_DIR = Path("/tmp/netmrac-domains")
"""Where the lock files live (shared by every user of the machine)."""

AUTO_RANGE = range(10, 101)
"""Ids picked automatically: clear of 0 (everyone's default) and, for Linux, of the ephemeral
port range that Fast DDS ports of domains above 101 run into."""

PORTS_PER_DOMAIN = 250
PORT_BASE = 7400
PARTICIPANT_PORT_OFFSET = 11
"""Offset ``d3`` of a participant's user-traffic unicast port, the highest of its ports."""
PARTICIPANT_ID_GAIN = 2
MAX_PORT = 65535


def max_domain_id(participants: int) -> int:
    """Largest domain id whose Fast DDS ports fit below 65536 for ``participants`` ids.

    Participant id ``p`` of domain ``d`` uses UDP ports up to
    ``7400 + 250*d + 11 + 2*p`` (RTPS well-known ports: PB + DG*d + d3 + PG*p), so the ids
    ``0..participants-1`` need ``d <= (65535 - 7411 - 2*(participants-1)) / 250``: 232 for
    up to 63 participants, 231 for the 120 ids a netmrac run's profile probes.
    """
    highest = PORT_BASE + PARTICIPANT_PORT_OFFSET + PARTICIPANT_ID_GAIN * (max(participants, 1) - 1)
    return (MAX_PORT - highest) // PORTS_PER_DOMAIN


class DomainReservation:
    """An exclusive hold on one ROS domain id; release it by closing (or leave it to exit).

    Attributes
    ----------
    domain_id : int
        The reserved id, for ``ROS_DOMAIN_ID``.
    lock_path : Path
        The lock file held.
    """

    def __init__(self, domain_id: int, lock_path: Path, fd: int):
        self.domain_id = domain_id
        self.lock_path = lock_path
        self._fd: int | None = fd

    @property
    def held(self) -> bool:
        """Whether this object still holds the lock."""
        return self._fd is not None

    def fileno(self) -> int:
        """Descriptor holding the lock; pass it to children so the lock lives as long as they do."""
        if self._fd is None:
            raise ValueError("reservation already released")
        return self._fd

    def release(self) -> None:
        """Give the domain back (idempotent). Children that inherited the descriptor keep it."""
        if self._fd is not None:
            fd, self._fd = self._fd, None
            os.close(fd)

    def __enter__(self) -> DomainReservation:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.release()

    def __repr__(self) -> str:
        state = "held" if self.held else "released"
        return f"DomainReservation(domain_id={self.domain_id}, {state})"


def reserve_domain(requested: int | None = None, *, id_range: range = AUTO_RANGE,
                   lock_dir: str | os.PathLike[str] = LOCK_DIR,
                   rng: random.Random | None = None,
                   skip_busy_ports: bool = True) -> DomainReservation:
    """Reserve ``requested``, or pick a free domain id from ``id_range``.

    Parameters
    ----------
    requested : int, optional
        The id the user asked for (``--domain-id``), 0..232. It is refused if another
        netmrac run holds it.
    id_range : range
        Ids to pick from when ``requested`` is None; the scan starts at a random place to
        keep concurrent launchers from contending for the same ids.
    lock_dir : path
        Directory of the lock files.
    rng : random.Random, optional
        Source of the random start (for tests).
    skip_busy_ports : bool
        When picking, also skip ids whose Fast DDS UDP ports are bound already (a ROS
        process that is not a netmrac run, or one left over from a crashed run).

    Returns
    -------
    DomainReservation
        Use as a context manager, or keep it for the launcher's lifetime.

    Raises
    ------
    ConfigError
        ``requested`` is not a valid id, or another netmrac run holds it (the message names
        that run's pid).
    RunError
        No id of ``id_range`` is free.
    """
    directory = check_lock_dir(lock_dir)
    if requested is not None:
        if isinstance(requested, bool) or not isinstance(requested, int) \
                or not 0 <= requested <= MAX_DOMAIN_ID:
            raise ConfigError("--domain-id", "", f"{requested!r} is not a valid ROS domain id",
                              f"an integer in 0..{MAX_DOMAIN_ID}")
        path = directory / f"{requested}.lock"
        fd = _try_lock(path)
        if fd is None:
            raise ConfigError("--domain-id", "", f"ROS domain {requested} "
                              f"{_describe_holder(path)}",
                              "another id, or leave --domain-id out to pick a free one")
        return DomainReservation(requested, path, fd)

    ids = list(id_range)
    if not ids or ids[0] < 0 or max(ids) > MAX_DOMAIN_ID:
        raise ValueError(f"id_range must lie within 0..{MAX_DOMAIN_ID}")
    start = (rng or random.SystemRandom()).randrange(len(ids))
    busy = _bound_udp_ports() if skip_busy_ports else set()
    for k in range(len(ids)):
        domain_id = ids[(start + k) % len(ids)]
        if busy and _domain_ports(domain_id) & busy:
            continue
        path = directory / f"{domain_id}.lock"
        fd = _try_lock(path)
        if fd is not None:
            return DomainReservation(domain_id, path, fd)
    raise RunError(f"no free ROS domain id in {ids[0]}..{ids[-1]}: all are reserved by other "
                   f"netmrac runs (lock files in {directory}) or their ports are in use")


def domain_holder(domain_id: int, lock_dir: str | os.PathLike[str] = LOCK_DIR) -> int | None:
    """Pid written by the run that reserved ``domain_id`` if it is reserved now, else None.

    Returns ``-1`` for a reserved domain whose holder wrote no pid (yet), or whose lock file
    is not one of ours (a file of another user, or something planted).
    """
    path = Path(lock_dir) / f"{domain_id}.lock"
    if not os.path.lexists(path):
        return None
    fd = _try_lock(path, create=False)
    if fd is not None:
        os.close(fd)
        return None
    pid = _read_pid(path)
    return -1 if pid is None else pid


def check_lock_dir(directory: str | os.PathLike[str]) -> Path:
    """Create the lock directory if missing (mode 1777) and verify it; return it.

    Raises
    ------
    ConfigError
        One line when the path is a symlink or not a directory, is owned by another user
        (not root), or is writable by others without the sticky bit.
    """
    directory = Path(directory)
    allowed = ("a directory owned by root or you, mode 1777 (sticky) or writable by you only; "
               f"remove {directory} to let netmrac make it")
    try:
        directory.parent.mkdir(parents=True, exist_ok=True)
        os.mkdir(directory, 0o700)
        os.chmod(directory, 0o1777)      # ours, just made: other users' runs may lock here too
    except FileExistsError:
        pass
    except OSError as exc:
        raise ConfigError(str(directory), "", f"cannot create the domain lock directory: "
                          f"{exc.strerror or exc}", allowed) from None
    st = os.lstat(directory)
    mode = stat.S_IMODE(st.st_mode)
    if stat.S_ISLNK(st.st_mode) or not stat.S_ISDIR(st.st_mode):
        problem = "is a symlink" if stat.S_ISLNK(st.st_mode) else "is not a directory"
    elif st.st_uid not in (0, os.geteuid()):
        problem = f"is owned by uid {st.st_uid}, not by root or you"
    elif mode & 0o022 and mode & 0o7777 != 0o1777:
        problem = f"has mode {mode:04o}: others may write to it but it is not sticky (1777)"
    else:
        return directory
    raise ConfigError(str(directory), "", f"domain lock directory {problem}", allowed)


_OPEN_FLAGS = os.O_RDWR | os.O_NOFOLLOW | os.O_CLOEXEC | os.O_NONBLOCK | os.O_NOCTTY


def _open_lock_file(path: Path, create: bool = True) -> int | None:
    """A descriptor on our own lock file ``path`` (made with ``O_EXCL`` if missing), or None.

    None when ``path`` is a symlink, not a regular file, another user's, has other hard
    links, or cannot be opened: such a file is never modified and its domain counts as taken.
    """
    fd = None
    if create:
        try:
            fd = os.open(path, _OPEN_FLAGS | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            pass
        except OSError:
            return None
    if fd is None:
        try:
            fd = os.open(path, _OPEN_FLAGS)
        except OSError:               # ELOOP: a symlink; EACCES: another user's; ENOENT: gone
            return None
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode) or st.st_uid != os.geteuid() or st.st_nlink != 1:
        os.close(fd)
        return None
    return fd


def _try_lock(path: Path, create: bool = True) -> int | None:
    """Return a descriptor holding an exclusive flock on ``path``, or None if someone has it."""
    fd = _open_lock_file(path, create)
    if fd is None:
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
            return None
        raise
    os.ftruncate(fd, 0)              # our own regular file (checked by fstat), locked by us
    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
    return fd


def _read_pid(path: Path) -> int | None:
    """The pid in lock file ``path``, read without following a symlink (at most 32 bytes)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC | os.O_NONBLOCK)
    except OSError:
        return None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        text = os.read(fd, 32).decode("ascii", "replace").strip()
    except OSError:
        return None
    finally:
        os.close(fd)
    return int(text) if text.isdigit() else None


def _describe_holder(path: Path) -> str:
    """Why the domain of lock file ``path`` cannot be taken: ``is in use by <who>``, or
    ``cannot be used: <what is wrong with its lock file>`` when no run holds it."""
    try:
        st = os.lstat(path)
    except OSError:
        st = None
    if st is not None and stat.S_ISLNK(st.st_mode):
        return (f"cannot be used: its lock file {path} is a symlink, which netmrac never "
                "follows (remove it)")
    if st is not None and not stat.S_ISREG(st.st_mode):
        return f"cannot be used: its lock file {path} is not a regular file (remove it)"
    if st is not None and st.st_uid != os.geteuid():
        return (f"is in use by another user (uid {st.st_uid}), whose lock file {path} netmrac "
                "may not use")
    if st is not None and st.st_nlink != 1:
        return (f"cannot be used: its lock file {path} has {st.st_nlink} hard links, so "
                "netmrac does not write it (remove it)")
    pid = _read_pid(path)
    if pid is None:
        return f"is in use by another netmrac run (lock {path})"
    try:
        os.kill(pid, 0)
        alive = True
    except ProcessLookupError:
        alive = False
    except PermissionError:
        alive = True
    if alive:
        return f"is in use by netmrac run PID {pid} (lock {path})"
    return (f"is in use by the node processes of netmrac run PID {pid}, which has exited but "
            f"left them running (lock {path})")


def _domain_ports(domain_id: int) -> set[int]:
    """The UDP ports Fast DDS uses for ``domain_id`` (RTPS well-known port rules)."""
    base = PORT_BASE + PORTS_PER_DOMAIN * domain_id
    return set(range(base, base + PORTS_PER_DOMAIN))


def _bound_udp_ports() -> set[int]:
    """Local UDP ports bound on this machine (IPv4 and IPv6), from /proc/net."""
    ports: set[int] = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(table, encoding="ascii") as fh:
                next(fh, None)
                for line in fh:
                    fields = line.split()
                    if len(fields) > 1 and ":" in fields[1]:
                        ports.add(int(fields[1].rsplit(":", 1)[1], 16))
        except OSError:
            continue
    return ports
