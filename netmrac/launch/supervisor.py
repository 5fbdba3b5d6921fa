"""Start, watch and stop the node processes of one run, and clean up after them.

A :class:`Supervisor` owns the child processes of one run. Each child runs in its own process
group (so a signal reaches the node and anything it spawned, and the launcher's terminal
Ctrl-C does not reach the nodes behind the launcher's back); its stdout and stderr are merged
into one pipe that a reader thread copies, line by line and prefixed with ``[name] ``, to the
launcher's stdout and to ``<log_dir>/<name>.log``.

Start-up is guarded because Fast DDS occasionally deadlocks inside ``Node()`` when many
processes start at once: a child given a ``ready_line`` must print it within a timeout, or its
group is SIGKILLed and it is started again (``retries`` times) before :class:`RunError` names
it. :meth:`Supervisor.start_many` staggers starts and waits for readiness in parallel.

Stopping escalates SIGINT -> SIGTERM -> SIGKILL and reaps every child. Processes are never
left behind: an ``atexit`` hook SIGKILLs what is still running when the launcher exits, and
every child is started with ``NETMRAC_LAUNCHER_PID`` so that a netmrac node asks the kernel
for SIGHUP when the launcher dies (even by SIGKILL; see
:func:`netmrac.node.process.watch_launcher`) and stops itself cleanly.

A second stop request ("kill now", the second Ctrl-C) SIGKILLs every child except the
``spared`` ones (the recorder), which still get their clean stop so that the bag is finalised;
only a third request kills them too.

Fast DDS's shared-memory transport leaves files in ``/dev/shm`` when a process is killed;
:func:`snapshot_shm` and :func:`cleanup_shm` remove those of a run once nobody uses them.
"""
from __future__ import annotations

import atexit
import collections
import fnmatch
import os
import signal
import subprocess
import sys
import threading
import time
import weakref
from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TextIO

from netmrac.base.errors import RunError
from netmrac.base.files import make_dir, open_output
from netmrac.node.process import LAUNCHER_PID_VARIABLE

DEFAULT_READY_TIMEOUT = 20.0
"""Seconds a child with a ``ready_line`` gets to print it when no ``ready_timeout`` is given."""

DEFAULT_GRACE = (5.0, 3.0)
"""Seconds to wait after SIGINT, then after SIGTERM, before SIGKILL."""

KEPT_LINES = 500
"""Lines of output kept in memory per child (for :meth:`Supervisor.output` and errors)."""

SHM_DIR = "/dev/shm"
SHM_PATTERNS: tuple[str, ...] = ("fastrtps_*", "sem.fastrtps_*", "fastdds_*", "sem.fastdds_*")
"""Names of Fast DDS shared-memory files (segments, port queues, their locks and semaphores)."""

_POLL_S = 0.05  # longest sleep between checks while waiting; waits also wake on child output


@dataclass(frozen=True)
class ChildSpec:
    """How to start one child process.

    Parameters
    ----------
    name : str
        Unique name of the child in the run (``"leader"``, ``"agent_3"``); prefixes its
        output and names its log file. Letters, digits, ``_``, ``-`` and ``.`` only.
    argv : sequence of str
        Command line.
    env : mapping, optional
        Complete environment (see :func:`netmrac.launch.environment.child_environment`);
        the launcher's own if omitted.
    ready_line : str, optional
        Text the child prints (anywhere in a line of stdout or stderr) once it is up.
        Without it the child counts as started as soon as it is spawned.
    ready_timeout : float, optional
        Seconds to wait for ``ready_line``; :data:`DEFAULT_READY_TIMEOUT` if omitted.
    retries : int
        How many times to kill and start again a child that missed its ready line.
    cwd : path, optional
        Working directory of the child.
    alive_line : str, optional
        Text the child prints once it got past the step that can hang (DDS participant
        creation) and is only waiting for others. A child that printed it is not killed at its
        ready deadline while another starting child has not printed its own alive line yet
        (that one is the culprit: it is killed and retried, the others keep waiting for it).
    done_line : str, optional
        Text the child prints once its work is done and only its teardown remains;
        :meth:`Supervisor.done_at` tells when it came.
    """

    name: str
    argv: Sequence[str]
    env: Mapping[str, str] | None = None
    ready_line: str | None = None
    ready_timeout: float | None = None
    retries: int = 1
    cwd: str | os.PathLike[str] | None = None
    alive_line: str | None = None
    done_line: str | None = None


def failure_line(name: str, code: int, lines: Sequence[str]) -> str:
    """``<name> failed (exit code N): <why>``: the child's own ``error:`` line; for a child
    killed by a signal that printed none, the signal, and its last output only as such (the
    last line of a killed node is no reason)."""
    lines = [ln for ln in lines if ln.strip()]
    errors = [ln[len("error: "):] for ln in lines if ln.startswith("error: ")]
    if errors:
        return f"{name} failed (exit code {code}): {errors[-1]}"
    last = f"; its last output was: {lines[-1]}" if lines else "; it printed nothing"
    if code < 0:
        try:
            signame = signal.Signals(-code).name
        except ValueError:
            signame = f"signal {-code}"
        return (f"{name} failed (exit code {code}): killed by {signame}, not stopped by the "
                f"launcher (the node printed no error){last}")
    return f"{name} failed (exit code {code}) without an error line{last}"


class _Child:
    """One attempt at running a :class:`ChildSpec` (internal bookkeeping)."""

    def __init__(self, spec: ChildSpec, attempt: int, proc: subprocess.Popen[bytes],
                 log: IO[str] | None, log_path: Path | None, lines: collections.deque[str]):
        self.spec = spec
        self.name = spec.name
        self.attempt = attempt
        self.proc = proc
        self.log = log
        self.log_path = log_path
        self.lines = lines
        self.ready = spec.ready_line is None
        self.alive = self.ready
        self.eof = False
        self.stop_requested = False
        self.started_at = time.monotonic()
        self.done_at: float | None = None     # when ``spec.done_line`` came
        self.reader: threading.Thread | None = None

    def exited(self) -> bool:
        """Whether the process has ended, without reaping it (its pid, and group, stay ours)."""
        if self.proc.returncode is not None:
            return True
        try:
            info = os.waitid(os.P_PID, self.proc.pid, os.WEXITED | os.WNOHANG | os.WNOWAIT)
        except ChildProcessError:  # reaped elsewhere
            self.proc.poll()
            return True
        return info is not None


_LIVE: weakref.WeakSet[Supervisor] = weakref.WeakSet()


@atexit.register
def _kill_leftovers() -> None:
    """Last resort at launcher exit: SIGKILL and reap every child still running."""
    for sup in list(_LIVE):
        sup.kill_all()


class Supervisor:
    """The child processes of one run.

    Parameters
    ----------
    log_dir : path, optional
        Directory for one ``<name>.log`` per child (created if missing); no log files if
        omitted.
    echo : bool or callable
        Copy every child line, prefixed ``[name] ``, to ``out``; a callable ``echo(line)``
        chooses the lines (e.g. all but progress lines).
    out : text stream, optional
        Where to echo; the current ``sys.stdout`` (looked up at each line) if omitted.
    pass_fds : sequence of int
        File descriptors every child inherits, e.g. ``reservation.fileno()`` of the run's
        :class:`~netmrac.launch.domains.DomainReservation`, so that children orphaned by a
        crashed launcher keep their domain reserved until they end.
    spared : collection of str
        Children the first escalated stop request does not SIGKILL (e.g. ``{"recorder"}``,
        which must finalise the bag); a second escalation kills them too.

    Notes
    -----
    Use it as a context manager (``with Supervisor(...) as sup:``) or call :meth:`stop` in a
    ``finally``. Not meant to be shared between threads, except :meth:`request_stop`.
    """

    def __init__(self, log_dir: str | os.PathLike[str] | None = None, *,
                 echo: bool | Callable[[str], bool] = True,
                 out: TextIO | None = None, pass_fds: Sequence[int] = (),
                 spared: Collection[str] = ()):
        self.log_dir = Path(log_dir) if log_dir is not None else None
        self.echo = echo
        self._out = out
        self._out_lock = threading.Lock()
        self._pass_fds = tuple(pass_fds)
        self._cond = threading.Condition(threading.RLock())  # reentrant: signal handlers use it
        self._children: dict[str, _Child] = {}
        self._stop_requested = False
        self._escalated = False
        self._spared = frozenset(spared)
        self._escalations = 0
        _LIVE.add(self)

    # ------------------------------------------------------------------ start
    def start(self, name: str, argv: Sequence[str], env: Mapping[str, str] | None = None, *,
              ready_timeout: float | None = None, ready_line: str | None = None,
              retries: int = 1, cwd: str | os.PathLike[str] | None = None) -> int:
        """Start one child and, if ``ready_line`` is given, wait until it is ready.

        Returns
        -------
        int
            Process id of the child.

        Raises
        ------
        RunError
            If the child could not be spawned, or missed its ready line on every attempt
            (it is then killed; the other children keep running).
        """
        spec = ChildSpec(name, tuple(argv), env, ready_line, ready_timeout, retries, cwd)
        return self.start_many([spec])[name]

    def start_many(self, specs: Iterable[ChildSpec], *, stagger_s: float = 0.05) -> dict[str, int]:
        """Start several children ``stagger_s`` apart and wait for their readiness in parallel.

        A child that misses its ready line (timeout, or exits first) is SIGKILLed and started
        again up to ``spec.retries`` times while the others keep starting.

        Returns
        -------
        dict
            Name -> process id of every child started.

        Raises
        ------
        RunError
            Naming every child that failed on all its attempts, the time allowed and its log
            file; or if a stop was requested while children were starting. Children that did
            start keep running: call :meth:`stop`.
        """
        specs = list(specs)
        names = [s.name for s in specs]
        for spec in specs:
            self._check_spec(spec, names)
        pending: list[_Child] = []
        failures: list[str] = []
        for i, spec in enumerate(specs):
            if i and stagger_s > 0:
                time.sleep(stagger_s)  # pacing of starts, not synchronisation
            if self._stop_requested:
                break
            pending.append(self._spawn(spec, 1))

        ready: list[_Child] = []
        while pending:
            if self._stop_requested:
                raise RunError("start of the run interrupted by a stop request "
                               f"(not ready: {', '.join(c.name for c in pending)})")
            # a child that was ready and failed meanwhile is why the others wait: say so now
            for child in ready:
                code = child.proc.poll()
                if code not in (None, 0) and not child.stop_requested:
                    raise RunError(failure_line(child.name, code, list(child.lines)))
            retry: list[_Child] = []
            with self._cond:
                now = time.monotonic()
                for child in list(pending):
                    if child.ready:
                        pending.remove(child)
                        ready.append(child)
                    elif child.eof and child.exited() or now >= self._deadline(child, pending):
                        pending.remove(child)
                        retry.append(child)
                if pending and not retry:
                    soonest = min(self._deadline(c, pending) for c in pending)
                    self._cond.wait(max(0.0, min(soonest - now, 0.5)))
            for k, child in enumerate(retry):
                reason = self._not_ready_reason(child)
                self._kill(child)
                if child.attempt <= child.spec.retries:
                    if k and stagger_s > 0:
                        time.sleep(stagger_s)
                    note = f"{reason}; starting it again (attempt {child.attempt + 1})"
                    pending.append(self._spawn(child.spec, child.attempt + 1, note=note))
                    for other in pending:     # who waited for it gets a full timeout again
                        if other.alive:
                            other.started_at = max(other.started_at, time.monotonic())
                else:
                    failures.append(self._failure_text(child, reason))
            if failures:
                break        # the run cannot start; the others are only waiting for the culprit
        if failures:
            raise RunError("; ".join(failures))
        return {name: self._children[name].proc.pid for name in names if name in self._children}

    def _check_spec(self, spec: ChildSpec, batch: Sequence[str]) -> None:
        """Reject bad names, duplicates and a child of that name that is still running."""
        ok = spec.name and all(ch.isalnum() or ch in "_-." for ch in spec.name) \
            and spec.name not in (".", "..")
        if not ok:
            raise ValueError(f"child name {spec.name!r}: use letters, digits, '_', '-', '.'")
        if batch.count(spec.name) > 1:
            raise ValueError(f"child name {spec.name!r} appears twice")
        old = self._children.get(spec.name)
        if old is not None and not old.exited():
            raise ValueError(f"a child named {spec.name!r} is already running")
        if not spec.argv:
            raise ValueError(f"child {spec.name!r}: empty argv")
        if spec.retries < 0:
            raise ValueError(f"child {spec.name!r}: retries must be >= 0")

    def _deadline(self, child: _Child, pending: Sequence[_Child] = ()) -> float:
        """When ``child`` must be ready; an alive child waits as long as a stuck one may take."""
        timeout = child.spec.ready_timeout
        own = child.started_at + (DEFAULT_READY_TIMEOUT if timeout is None else timeout)
        if child.alive and child.spec.alive_line is not None and any(
                c is not child and not c.alive for c in pending):
            return float("inf")      # waits for the stuck one (which is bounded by retries)
        return own

    def _spawn(self, spec: ChildSpec, attempt: int, note: str | None = None) -> _Child:
        """Popen one attempt in a new session, with its output reader thread.

        ``note`` (why this is a new attempt) goes first into the log, memory and echo.
        """
        log: IO[str] | None = None
        log_path: Path | None = None
        if self.log_dir is not None:
            make_dir(self.log_dir, user_named=True)
            log_path = self.log_dir / f"{spec.name}.log"
            log = open_output(log_path, append=attempt > 1)   # never through a planted link
        try:
            env = dict(spec.env if spec.env is not None else os.environ)
            env["NETMRAC_ATTEMPT"] = str(attempt)   # which start attempt (logs, test hooks)
            env[LAUNCHER_PID_VARIABLE] = str(os.getpid())   # nodes stop when we die
            proc = subprocess.Popen(
                list(spec.argv), env=env,
                cwd=spec.cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT, start_new_session=True, close_fds=True,
                pass_fds=self._pass_fds)
        except OSError as exc:
            if log is not None:
                log.close()
            raise RunError(f"{spec.name} could not be started: {exc}") from exc
        old = self._children.get(spec.name)
        lines = old.lines if old is not None and attempt > 1 else collections.deque(maxlen=KEPT_LINES)
        child = _Child(spec, attempt, proc, log, log_path, lines)
        if note:
            self._emit(child, f"netmrac: {note}")
        child.reader = threading.Thread(target=self._read, args=(child,),
                                        name=f"netmrac-{spec.name}", daemon=True)
        with self._cond:
            self._children[spec.name] = child
        child.reader.start()
        return child

    def _read(self, child: _Child) -> None:
        """Reader thread: copy each output line of ``child`` to the log, ``out`` and memory."""
        stream = child.proc.stdout
        assert stream is not None
        try:
            for raw in iter(stream.readline, b""):
                line = raw.decode("utf-8", "replace").rstrip("\r\n")
                spec = child.spec
                self._emit(child, line, ready=bool(spec.ready_line) and spec.ready_line in line,
                           alive=bool(spec.alive_line) and spec.alive_line in line,
                           done=bool(spec.done_line) and spec.done_line in line)
        except (OSError, ValueError):
            pass
        finally:
            stream.close()
            if child.log is not None:
                try:
                    child.log.close()
                except OSError:
                    pass
            with self._cond:
                child.eof = True
                self._cond.notify_all()

    def _emit(self, child: _Child, line: str, *, ready: bool = False,
              alive: bool = False, done: bool = False) -> None:
        """Record one line of ``child``: log file, prefixed echo, then memory (readiness, its
        end), so that whoever waits for a line finds it already logged and echoed."""
        if child.log is not None:
            try:
                child.log.write(line + "\n")
            except (OSError, ValueError):
                child.log = None
        if self.echo and (self.echo is True or self.echo(line)):
            with self._out_lock:
                out = self._out if self._out is not None else sys.stdout
                try:
                    out.write(f"[{child.name}] {line}\n")
                    out.flush()
                except (OSError, ValueError, AttributeError):
                    pass  # launcher stdout gone; keep draining the pipe
        with self._cond:
            child.lines.append(line)
            if ready:
                child.ready = True
            if ready or alive:
                child.alive = True
            if done and child.done_at is None:
                child.done_at = time.monotonic()
            self._cond.notify_all()

    def _not_ready_reason(self, child: _Child) -> str:
        if child.eof and child.exited():
            code = child.proc.poll()
            return (f"exited with code {code} before printing {child.spec.ready_line!r}")
        timeout = child.spec.ready_timeout
        timeout = DEFAULT_READY_TIMEOUT if timeout is None else timeout
        return f"did not start within {timeout:g} s"

    def _failure_text(self, child: _Child, reason: str) -> str:
        tries = child.attempt
        text = f"{child.name} {reason} (tried {tries} time{'s' if tries != 1 else ''})"
        if child.log_path is not None:
            return f"{text} — see {child.log_path}"
        tail = [ln for ln in list(child.lines)[-3:] if not ln.startswith("netmrac: ")]
        return f"{text} — last output: {' | '.join(tail)}" if tail else f"{text} — no output"

    # ------------------------------------------------------------------ watch
    def names(self) -> list[str]:
        """Names of all children, in start order."""
        return list(self._children)

    def pid(self, name: str) -> int:
        """Process id of the current attempt of ``name``."""
        return self._children[name].proc.pid

    def log_path(self, name: str) -> Path | None:
        """Log file of ``name`` (None without ``log_dir``)."""
        return self._children[name].log_path

    def output(self, name: str) -> list[str]:
        """The last :data:`KEPT_LINES` lines ``name`` printed (stdout and stderr merged)."""
        with self._cond:
            return list(self._children[name].lines)

    def done_at(self, name: str) -> float | None:
        """``time.monotonic()`` when ``name`` printed its ``done_line``; None before that, or
        for a child without one."""
        return self._children[name].done_at

    def returncode(self, name: str) -> int | None:
        """Exit code of ``name`` (negative: killed by that signal), None while it runs."""
        return self._children[name].proc.poll()

    def poll(self) -> list[tuple[str, int]]:
        """Return ``(name, returncode)`` of every child that has exited, in start order."""
        result = []
        for child in list(self._children.values()):
            code = child.proc.poll()
            if code is not None:
                result.append((child.name, code))
        return result

    def running(self) -> list[str]:
        """Names of the children still running."""
        return [c.name for c in list(self._children.values()) if c.proc.poll() is None]

    def failed(self) -> list[tuple[str, int]]:
        """Children that exited on their own with a non-zero code (not stopped by us)."""
        return [(c.name, code) for c in list(self._children.values())
                if not c.stop_requested and (code := c.proc.poll()) not in (None, 0)]

    def wait_for_line(self, name: str, text: str, timeout: float) -> bool:
        """Wait until ``name`` has printed a line containing ``text``; False on timeout/exit."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                child = self._children[name]
                if any(text in ln for ln in child.lines):
                    return True
                remaining = deadline - time.monotonic()
                if remaining <= 0 or child.eof:
                    return False
                self._cond.wait(min(remaining, 0.5))

    def wait_for_exit(self, names: Collection[str] | None = None,
                      timeout: float | None = None) -> list[tuple[str, int]]:
        """Wait until one of ``names`` (default: all children) has exited, or a stop is requested.

        Returns
        -------
        list of (str, int)
            The exited children among ``names`` (empty on timeout or stop request).
        """
        wanted = set(self._children) if names is None else set(names)
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            exited = [(n, c) for n, c in self.poll() if n in wanted]
            if exited or self._stop_requested or not wanted:
                return exited
            remaining = None if deadline is None else deadline - time.monotonic()
            if remaining is not None and remaining <= 0:
                return []
            with self._cond:
                self._cond.wait(_POLL_S if remaining is None else min(remaining, _POLL_S))

    def wait_all(self, timeout: float | None = None, names: Collection[str] | None = None) -> bool:
        """Wait until every child (or every one of ``names``) has exited.

        Returns
        -------
        bool
            True if they all exited within ``timeout``; they are then reaped.
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            children = [c for c in list(self._children.values()) if names is None or c.name in names]
            if all(c.exited() for c in children):
                for c in children:
                    c.proc.poll()
                return True
            remaining = None if deadline is None else deadline - time.monotonic()
            if remaining is not None and remaining <= 0:
                return False
            with self._cond:
                self._cond.wait(_POLL_S if remaining is None else min(remaining, _POLL_S))

    # ------------------------------------------------------------------ stop
    @property
    def stop_requested(self) -> bool:
        """True once :meth:`request_stop` was called (e.g. by the first Ctrl-C)."""
        return self._stop_requested

    def request_stop(self, escalate: bool = False) -> None:
        """Ask the launcher to stop; with ``escalate``, SIGKILL the children right now.

        The first escalation spares the ``spared`` children (they keep their clean stop, so
        the recorder finalises its bag); the next one kills them too. Safe to call from a
        signal handler (see :func:`install_signal_handlers`): it wakes every wait of this
        supervisor and makes a running :meth:`stop` skip its grace periods.
        """
        with self._cond:
            self._stop_requested = True
            if escalate:
                self._escalations += 1
                if self._escalations > 1 or not self._spared:
                    self._escalated = True
            self._cond.notify_all()
        if escalate:
            for child in list(self._children.values()):
                if not child.exited() and (self._escalated or child.name not in self._spared):
                    child.stop_requested = True
                    self._signal(child, signal.SIGKILL)

    def stop(self, grace: tuple[float, float] = DEFAULT_GRACE, *,
             first: Sequence[str] = ()) -> dict[str, int]:
        """Stop every child: SIGINT, wait ``grace[0]``; SIGTERM, wait ``grace[1]``; SIGKILL.

        Parameters
        ----------
        grace : (float, float)
            Seconds to wait after SIGINT and after SIGTERM.
        first : sequence of str
            Names stopped (through the whole escalation) before the others, e.g. the agents
            and the leader before the recorder, so that the recorder flushes last.

        Returns
        -------
        dict
            Name -> exit code of every child (negative: the signal that ended it). Every
            child is reaped. Calling it again returns the same codes.
        """
        self._check_known(first, "stop(first=...)")
        with self._cond:
            self._stop_requested = True
        ordered = list(dict.fromkeys(first))
        groups = [ordered, [n for n in self._children if n not in ordered]]
        for group in groups:
            children = [self._children[n] for n in group]
            if children:
                self._stop_group(children, grace)
        return {name: child.proc.returncode for name, child in self._children.items()
                if child.proc.returncode is not None}

    def stop_some(self, names: Collection[str],
                  grace: tuple[float, float] = DEFAULT_GRACE) -> dict[str, int]:
        """Stop only ``names`` (the same SIGINT, SIGTERM, SIGKILL escalation as :meth:`stop`);
        the others run on. Returns name -> exit code of each stopped child."""
        self._check_known(names, "stop_some()")
        children = [self._children[n] for n in dict.fromkeys(names)]
        self._stop_group(children, grace)
        return {c.name: c.proc.returncode for c in children}

    def _check_known(self, names: Collection[str], caller: str) -> None:
        unknown = [n for n in names if n not in self._children]
        if unknown:
            raise ValueError(f"{caller} names unknown children: {unknown}")

    def _stop_group(self, children: list[_Child], grace: tuple[float, float]) -> None:
        for child in children:
            child.stop_requested = True
        for sig, wait_s in ((signal.SIGINT, grace[0]), (signal.SIGTERM, grace[1])):
            live = [c for c in children if not c.exited()]
            if not live or self._escalated:
                break
            for child in live:
                self._signal(child, sig)
            self._wait_exited(live, wait_s)
        for child in children:
            self._kill(child)

    def _wait_exited(self, children: list[_Child], timeout: float) -> None:
        """Wait until all ``children`` have exited, ``timeout`` passed or stop was escalated."""
        deadline = time.monotonic() + timeout
        while not self._escalated:
            if all(c.exited() for c in children):
                return
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return
            with self._cond:
                self._cond.wait(min(remaining, _POLL_S))

    def _signal(self, child: _Child, sig: int) -> None:
        """Send ``sig`` to the process group of ``child`` while its pid is still ours."""
        if child.proc.returncode is not None:
            return  # reaped: the group id may belong to someone else by now
        try:
            os.killpg(child.proc.pid, sig)
        except (ProcessLookupError, PermissionError):
            pass

    def _kill(self, child: _Child) -> None:
        """SIGKILL the whole group of ``child`` (also what it spawned), reap it, end its reader."""
        self._signal(child, signal.SIGKILL)
        try:
            child.proc.wait(timeout=10.0)
        except subprocess.TimeoutExpired:  # stuck in the kernel; nothing more we can do
            pass
        if child.reader is not None and child.reader is not threading.current_thread():
            child.reader.join(timeout=2.0)

    def kill_all(self) -> None:
        """SIGKILL and reap every child at once (the ``atexit`` last resort)."""
        for child in list(self._children.values()):
            child.stop_requested = True
            self._signal(child, signal.SIGKILL)
        for child in list(self._children.values()):
            self._kill(child)

    def __enter__(self) -> Supervisor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
"""Signals that stop a run: Ctrl-C, ``kill``, and a closed terminal or dropped ssh session."""


def install_signal_handlers(callback: Callable[[bool], None],
                            signals: Sequence[int] = STOP_SIGNALS, *,
                            on_signal: Callable[[int, int], None] | None = None
                            ) -> Callable[[], None]:
    """Route SIGINT/SIGTERM/SIGHUP of the launcher to ``callback(escalate)``.

    The first signal calls ``callback(False)`` (a clean stop request), every later one
    ``callback(True)`` (stop now; see :meth:`Supervisor.request_stop` for what a second and a
    third request do). ``on_signal(signum, count)``, if given, is called first (e.g. to write
    down why the run stops). Typically ``install_signal_handlers(sup.request_stop)``. Must be
    called from the main thread.

    Returns
    -------
    callable
        Restores the previous handlers.
    """
    previous = {sig: signal.getsignal(sig) for sig in signals}
    count = 0

    def handler(signum: int, frame: object) -> None:
        nonlocal count
        count += 1
        if on_signal is not None:
            try:
                on_signal(signum, count)
            except Exception:  # noqa: BLE001 - stopping matters more than the note
                pass
        callback(count > 1)

    for sig in signals:
        signal.signal(sig, handler)

    def restore() -> None:
        for sig, old in previous.items():
            signal.signal(sig, old)

    return restore


# ---------------------------------------------------------------------- /dev/shm hygiene
def snapshot_shm(shm_dir: str | os.PathLike[str] = SHM_DIR) -> set[str]:
    """Names of the Fast DDS files (:data:`SHM_PATTERNS`) now in ``shm_dir``."""
    try:
        names = os.listdir(shm_dir)
    except FileNotFoundError:
        return set()
    return {n for n in names if any(fnmatch.fnmatchcase(n, p) for p in SHM_PATTERNS)}


def shm_in_use(shm_dir: str | os.PathLike[str] = SHM_DIR) -> set[str]:
    """Names of files in ``shm_dir`` that a live process has open or mapped.

    Looks at ``/proc/<pid>/fd`` and ``/proc/<pid>/maps`` of every process this user may
    inspect; processes that cannot be inspected are skipped.
    """
    prefix = os.path.realpath(shm_dir).rstrip("/") + "/"
    used: set[str] = set()

    def add(path: str) -> None:
        if path.startswith(prefix):
            used.add(path[len(prefix):].split(" (deleted)")[0])

    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        fd_dir = f"/proc/{pid}/fd"
        try:
            for fd in os.listdir(fd_dir):
                try:
                    add(os.readlink(f"{fd_dir}/{fd}"))
                except OSError:
                    pass
        except OSError:
            pass
        try:
            with open(f"/proc/{pid}/maps", encoding="utf-8", errors="replace") as fh:
                for line in fh:
                    parts = line.split(None, 5)
                    if len(parts) == 6:
                        add(parts[5].rstrip("\n"))
        except OSError:
            pass
    return used


def cleanup_shm(before: Collection[str], shm_dir: str | os.PathLike[str] = SHM_DIR) -> list[str]:
    """Remove Fast DDS files that appeared in ``shm_dir`` since ``before`` and nobody uses.

    Parameters
    ----------
    before : collection of str
        :func:`snapshot_shm` taken before the run started; those files are never touched.
    shm_dir : path
        The shared-memory directory.

    Returns
    -------
    list of str
        Names removed, sorted.
    """
    candidates = snapshot_shm(shm_dir) - set(before)
    if not candidates:
        return []
    removable = candidates - shm_in_use(shm_dir)
    removed = []
    for name in sorted(removable):
        try:
            os.unlink(os.path.join(shm_dir, name))
            removed.append(name)
        except FileNotFoundError:
            pass
        except PermissionError:
            pass
    return removed
