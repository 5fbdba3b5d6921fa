"""Supervisor: output prefixing, readiness, retries, failure detection, escalation, reaping.

The children are tiny ``python -c`` scripts (no ROS). Every wait is on a condition with a
timeout; no test sleeps to synchronise.
"""
from __future__ import annotations

import io
import mmap
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from netmrac.base.errors import RunError
from netmrac.launch.supervisor import (
    ChildSpec,
    Supervisor,
    cleanup_shm,
    install_signal_handlers,
    shm_in_use,
    snapshot_shm,
)

pytestmark = [pytest.mark.system]

PY = sys.executable

HANG = "import time\nwhile True: time.sleep(1)\n"
READY_THEN_HANG = "print('READY', flush=True)\n" + HANG
IGNORE_INT = textwrap.dedent("""\
    import signal, time
    def note(sig, frame):
        print('got', signal.Signals(sig).name, flush=True)
    signal.signal(signal.SIGINT, note)
    print('READY', flush=True)
    while True: time.sleep(1)
    """)
IGNORE_INT_TERM = IGNORE_INT.replace(
    "signal.signal(signal.SIGINT, note)",
    "signal.signal(signal.SIGINT, note); signal.signal(signal.SIGTERM, note)")


def py(code: str) -> list[str]:
    return [PY, "-c", code]


def gone(pid: int, timeout: float = 5.0) -> bool:
    """True once ``pid`` no longer exists or is a zombie not ours (e.g. reparented)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            with open(f"/proc/{pid}/stat") as fh:
                state = fh.read().rsplit(")", 1)[1].split()[0]
        except FileNotFoundError:
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.02)
    return False


def not_our_zombie(pid: int) -> bool:
    """The pid was reaped by us: waitpid says it is not (any more) our child."""
    try:
        os.waitpid(pid, os.WNOHANG)
    except ChildProcessError:
        return True
    return False


@pytest.fixture
def sup(tmp_path: Path):
    s = Supervisor(tmp_path / "logs", out=io.StringIO())
    yield s
    s.stop(grace=(0.5, 0.5))


def test_lines_are_prefixed_echoed_and_logged(sup: Supervisor) -> None:
    code = "import sys\nprint('hello', flush=True)\nprint('oops', file=sys.stderr, flush=True)\nprint('bye')"
    sup.start("agent_1", py(code))
    assert sup.wait_all(timeout=20)
    assert sup.wait_for_line("agent_1", "bye", timeout=5)
    echoed = sup._out.getvalue().splitlines()  # type: ignore[union-attr]
    assert "[agent_1] hello" in echoed and "[agent_1] oops" in echoed and "[agent_1] bye" in echoed
    log = sup.log_path("agent_1")
    assert log is not None and log.name == "agent_1.log"
    assert log.read_text().splitlines() == ["hello", "oops", "bye"]
    assert sup.output("agent_1") == ["hello", "oops", "bye"]
    assert sup.poll() == [("agent_1", 0)]
    assert sup.failed() == []


def test_start_waits_for_ready_line(sup: Supervisor) -> None:
    code = "print('booting', flush=True)\nimport time; time.sleep(0.3)\n" + READY_THEN_HANG
    pid = sup.start("leader", py(code), ready_line="READY", ready_timeout=20)
    assert "READY" in sup.output("leader")  # returned only once the line was seen
    assert sup.returncode("leader") is None and sup.pid("leader") == pid
    assert sup.running() == ["leader"]


def test_timeout_kills_retries_and_names_the_node(sup: Supervisor) -> None:
    code = "import os; print('pid', os.getpid(), flush=True)\n" + HANG
    with pytest.raises(RunError) as err:
        sup.start("agent_3", py(code), ready_line="READY", ready_timeout=0.5, retries=1)
    msg = str(err.value)
    assert msg.startswith("agent_3 did not start within 0.5 s (tried 2 times)")
    assert str(sup.log_path("agent_3")) in msg
    log = sup.log_path("agent_3").read_text()  # type: ignore[union-attr]
    pids = [int(line.split()[1]) for line in log.splitlines() if line.startswith("pid ")]
    assert len(pids) == 2 and "attempt 2" in log  # both attempts in one log
    assert all(gone(p) for p in pids)  # each attempt was killed ...
    assert not_our_zombie(pids[1])  # ... and reaped
    assert sup.running() == []


def test_retry_succeeds_after_a_hung_first_attempt(sup: Supervisor, tmp_path: Path) -> None:
    marker = tmp_path / "first-attempt-was-here"
    code = textwrap.dedent(f"""\
        import os, time
        if not os.path.exists({str(marker)!r}):
            open({str(marker)!r}, 'w').close()
            while True: time.sleep(1)   # first attempt: 'deadlocked' in Node()
        print('READY', flush=True)
        while True: time.sleep(1)
        """)
    sup.start("agent_0", py(code), ready_line="READY", ready_timeout=2.5, retries=1)
    assert sup.returncode("agent_0") is None
    assert any("starting it again (attempt 2)" in ln for ln in sup.output("agent_0"))


def test_exit_before_ready_is_reported_with_its_code(tmp_path: Path) -> None:
    out = io.StringIO()
    with Supervisor(None, out=out) as s:
        with pytest.raises(RunError) as err:
            s.start("recorder", py("print('no bag dir'); raise SystemExit(3)"),
                    ready_line="READY", ready_timeout=20, retries=0)
    msg = str(err.value)
    assert msg.startswith("recorder exited with code 3 before printing 'READY' (tried 1 time)")
    assert "no bag dir" in msg  # no log dir: the last output is quoted instead


def test_start_many_waits_in_parallel_and_names_only_the_failures(sup: Supervisor) -> None:
    specs = [ChildSpec("agent_0", py(READY_THEN_HANG), ready_line="READY", ready_timeout=20),
             ChildSpec("agent_1", py(HANG), ready_line="READY", ready_timeout=0.5, retries=0),
             ChildSpec("agent_2", py(READY_THEN_HANG), ready_line="READY", ready_timeout=20)]
    with pytest.raises(RunError) as err:
        sup.start_many(specs, stagger_s=0.01)
    assert "agent_1 did not start" in str(err.value)
    assert "agent_0" not in str(err.value) and "agent_2" not in str(err.value)
    assert sorted(sup.running()) == ["agent_0", "agent_2"]
    pids = sup.start_many([ChildSpec(f"agent_{i}", py(READY_THEN_HANG), ready_line="READY")
                           for i in range(3, 6)], stagger_s=0.01)
    assert sorted(pids) == ["agent_3", "agent_4", "agent_5"]


def test_failure_detection(sup: Supervisor) -> None:
    sup.start("good", py("pass"))
    sup.start("bad", py("raise SystemExit(2)"))
    sup.start("alive", py(READY_THEN_HANG), ready_line="READY")
    assert sup.wait_for_exit(["good", "bad"], timeout=20)  # returns at the first exit
    assert sup.wait_all(timeout=20, names=["good", "bad"])
    assert sup.wait_all(timeout=0.01) is False  # "alive" still runs
    assert sorted(sup.poll()) == [("bad", 2), ("good", 0)]
    assert sup.failed() == [("bad", 2)]
    codes = sup.stop(grace=(5, 5))
    assert codes["bad"] == 2 and codes["good"] == 0
    assert ("alive", codes["alive"]) not in sup.failed()  # stopped by us: not a failure


def test_escalation_sigint_sigterm_sigkill_and_reaping(sup: Supervisor) -> None:
    sup.start("polite", py(READY_THEN_HANG), ready_line="READY")  # dies on SIGINT
    sup.start("deaf_int", py(IGNORE_INT), ready_line="READY")  # dies on SIGTERM
    sup.start("deaf_all", py(IGNORE_INT_TERM), ready_line="READY")  # needs SIGKILL
    pids = {n: sup.pid(n) for n in sup.names()}
    codes = sup.stop(grace=(10.0, 5.0))     # far above a loaded machine's reaction time
    assert codes["polite"] in (-signal.SIGINT, 1)  # KeyboardInterrupt traceback exits 1
    assert codes["deaf_int"] == -signal.SIGTERM
    assert codes["deaf_all"] == -signal.SIGKILL
    assert sup.output("deaf_int")[-1] == "got SIGINT"
    assert sup.output("deaf_all")[-2:] == ["got SIGINT", "got SIGTERM"]
    assert all(not_our_zombie(p) and gone(p) for p in pids.values())
    assert sup.stop() == codes  # idempotent


def test_stop_order_first_stops_agents_before_the_recorder(sup: Supervisor) -> None:
    stamp_on_int = textwrap.dedent("""\
        import signal, sys, time
        def bye(sig, frame):
            print('stopped at', time.monotonic_ns(), flush=True); sys.exit(0)
        signal.signal(signal.SIGINT, bye)
        print('READY', flush=True)
        while True: time.sleep(1)
        """)
    for name in ("recorder", "leader", "agent_0"):
        sup.start(name, py(stamp_on_int), ready_line="READY")
    codes = sup.stop(first=["agent_0", "leader"])
    assert codes == {"recorder": 0, "leader": 0, "agent_0": 0}
    t = {n: int(sup.output(n)[-1].split()[-1]) for n in codes}
    assert t["agent_0"] < t["recorder"] and t["leader"] < t["recorder"]


def test_stop_kills_what_a_child_spawned(sup: Supervisor) -> None:
    code = textwrap.dedent(f"""\
        import subprocess, sys, time
        p = subprocess.Popen([{PY!r}, '-c', 'import time\\nwhile True: time.sleep(1)'])
        print('grandchild', p.pid, flush=True)
        print('READY', flush=True)
        while True: time.sleep(1)
        """)
    sup.start("leader", py(code), ready_line="READY")
    grandchild = int(next(ln for ln in sup.output("leader") if ln.startswith("grandchild")).split()[1])
    sup.stop(grace=(0.2, 0.2))
    assert gone(grandchild)


def test_atexit_hook_kills_children_of_a_launcher_that_forgot_to_stop(tmp_path: Path) -> None:
    launcher = textwrap.dedent(f"""\
        from netmrac.launch.supervisor import Supervisor
        s = Supervisor(echo=False)
        s.start('leader', [{PY!r}, '-c', {READY_THEN_HANG!r}], ready_line='READY')
        print(s.pid('leader'), flush=True)
        """)  # exits without stop()
    res = subprocess.run([PY, "-c", launcher], capture_output=True, text=True, timeout=60,
                         cwd=Path(__file__).resolve().parents[2])
    assert res.returncode == 0, res.stderr
    assert gone(int(res.stdout.split()[-1]))


def test_first_ctrl_c_requests_stop_second_escalates(tmp_path: Path) -> None:
    launcher = textwrap.dedent(f"""\
        import time
        from netmrac.launch.supervisor import Supervisor, install_signal_handlers
        s = Supervisor(echo=False)
        s.start('deaf', [{PY!r}, '-c', {IGNORE_INT_TERM!r}], ready_line='READY')
        install_signal_handlers(s.request_stop)
        print('RUNNING', flush=True)
        while not s.stop_requested:
            s.wait_for_exit(timeout=1)
        print('STOPPING', flush=True)
        t0 = time.monotonic()
        codes = s.stop(grace=(60, 60))
        print('CODES', codes['deaf'], round(time.monotonic() - t0), flush=True)
        """)
    proc = subprocess.Popen([PY, "-c", launcher], stdout=subprocess.PIPE, text=True,
                            cwd=Path(__file__).resolve().parents[2])
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "RUNNING"
        proc.send_signal(signal.SIGINT)
        assert proc.stdout.readline().strip() == "STOPPING"
        proc.send_signal(signal.SIGINT)  # the child ignores SIGINT and SIGTERM: only a kill helps
        _, code, seconds = proc.stdout.readline().split()
        # a hang guard: without the escalation, stop would wait out its 2 x 60 s grace
        assert int(code) == -signal.SIGKILL and int(seconds) < 100
        assert proc.wait(timeout=30) == 0
    finally:
        proc.kill()
        proc.wait()


def test_install_signal_handlers_counts_and_restores() -> None:
    calls: list[bool] = []
    before = signal.getsignal(signal.SIGUSR1)
    restore = install_signal_handlers(calls.append, signals=(signal.SIGUSR1,))
    try:
        signal.raise_signal(signal.SIGUSR1)
        signal.raise_signal(signal.SIGUSR1)
        signal.raise_signal(signal.SIGUSR1)
    finally:
        restore()
    assert calls == [False, True, True]
    assert signal.getsignal(signal.SIGUSR1) == before


def test_bad_specs_are_rejected(sup: Supervisor) -> None:
    with pytest.raises(ValueError):
        sup.start("../x", py("pass"))
    sup.start("dup", py(READY_THEN_HANG), ready_line="READY")
    with pytest.raises(ValueError):
        sup.start("dup", py("pass"))
    with pytest.raises(RunError, match="could not be started"):
        sup.start("missing", ["/nonexistent/binary"])


def test_cleanup_shm_removes_only_new_unused_fastdds_files(tmp_path: Path) -> None:
    shm = tmp_path / "shm"
    shm.mkdir()
    for name in ("fastrtps_old", "fastrtps_new", "sem.fastrtps_port7411_mutex", "other_file",
                 "fastrtps_open_fd", "fastrtps_mapped"):
        (shm / name).write_bytes(b"\0" * 4096)
    before = {"fastrtps_old"}
    assert snapshot_shm(shm) == {"fastrtps_old", "fastrtps_new", "sem.fastrtps_port7411_mutex",
                                 "fastrtps_open_fd", "fastrtps_mapped"}
    held = open(shm / "fastrtps_open_fd", "rb")  # open by a live process (us)
    with open(shm / "fastrtps_mapped", "r+b") as fh:  # mapped, descriptor closed
        mapped = mmap.mmap(fh.fileno(), 4096)
    try:
        assert {"fastrtps_open_fd", "fastrtps_mapped"} <= shm_in_use(shm)
        removed = cleanup_shm(before, shm_dir=shm)
    finally:
        held.close()
        mapped.close()
    assert removed == ["fastrtps_new", "sem.fastrtps_port7411_mutex"]
    assert sorted(os.listdir(shm)) == ["fastrtps_mapped", "fastrtps_old", "fastrtps_open_fd",
                                       "other_file"]
    assert cleanup_shm(before, shm_dir=shm) == ["fastrtps_mapped", "fastrtps_open_fd"]


def test_stop_some_stops_only_the_named_children(sup: Supervisor) -> None:
    sup.start("agent_1", py(READY_THEN_HANG), ready_line="READY")
    sup.start("agent_2", py(IGNORE_INT_TERM), ready_line="READY")   # needs SIGKILL
    codes = sup.stop_some(["agent_2"], grace=(0.5, 0.5))
    assert codes == {"agent_2": -signal.SIGKILL}
    assert sup.running() == ["agent_1"]
    assert sup.failed() == []              # stopped by us, not a failure
    with pytest.raises(ValueError, match="unknown"):
        sup.stop_some(["agent_9"])


def test_a_launcher_without_the_leader_stops_a_node_hung_after_finishing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture) -> None:
    # ``--only agents:...`` on another host: no leader here whose end would start a grace
    # period; a node that printed FINISHED_LINE and then hangs (its teardown spinning in C
    # with the GIL held: SIGINT and SIGTERM go unanswered) is stopped, and the run is complete
    from netmrac.launch import run
    from netmrac.node.console import FINISHED_LINE

    monkeypatch.setattr(run, "TEARDOWN_LIMIT", 1.0)
    done = f"print('READY', flush=True)\nprint('{FINISHED_LINE} agent_1', flush=True)\n"
    hung = (f"import signal, time\nsignal.pthread_sigmask(signal.SIG_BLOCK, "
            f"{{signal.SIGINT, signal.SIGTERM}})\nprint('READY', flush=True)\n"
            f"time.sleep(0.5)\nprint('{FINISHED_LINE} agent_2', flush=True)\n" + HANG)
    slow = "print('READY', flush=True)\nimport time; time.sleep(3)\n" + HANG  # never finishes
    with Supervisor(tmp_path / "logs", out=io.StringIO()) as sup:
        specs = [ChildSpec("agent_1", py(done), ready_line="READY", done_line=FINISHED_LINE),
                 ChildSpec("agent_2", py(hung), ready_line="READY", done_line=FINISHED_LINE)]
        result: list = []
        worker = threading.Thread(target=lambda: result.append(run._supervise(sup, specs)),
                                  daemon=True)
        worker.start()
        worker.join(timeout=30)              # without the rule it would wait for ever
        assert result == [(0, [])], "the launcher did not stop the hung node within 30 s"
        assert sup.returncode("agent_2") == -signal.SIGKILL
        out = capsys.readouterr().out
        assert "netmrac: agent_2 had finished but hung in rclpy teardown; stopped it" in out
        assert "agent_1 had finished" not in out
    # a node that has not finished is never stopped by this rule, however long it runs
    with Supervisor(tmp_path / "logs2", out=io.StringIO()) as sup:
        sup.start_many([ChildSpec("agent_3", py(slow), ready_line="READY",
                                  done_line=FINISHED_LINE)])
        deadline = time.monotonic() + 2.5
        while time.monotonic() < deadline:
            run._stop_hung_in_teardown(sup)
            time.sleep(0.1)
        assert sup.running() == ["agent_3"] and sup.done_at("agent_3") is None
        sup.stop(grace=(0.5, 0.5))
