"""Domain reservation: exclusive between processes, clear refusal, distinct auto-picks."""
from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from netmrac.base.errors import ConfigError, RunError
from netmrac.launch.domains import domain_holder, reserve_domain

pytestmark = [pytest.mark.system]

PY = sys.executable
ROOT = Path(__file__).resolve().parents[2]


def holder(lock_dir: Path, requested: int | None, id_range: range | None = None) -> subprocess.Popen[str]:
    """A process that reserves a domain, prints ``HELD <id>`` and keeps it until stdin closes."""
    code = textwrap.dedent(f"""\
        import sys
        from netmrac.launch.domains import reserve_domain
        kw = {{}} if {id_range!r} is None else {{'id_range': {id_range!r}}}
        res = reserve_domain({requested!r}, lock_dir={str(lock_dir)!r}, skip_busy_ports=False, **kw)
        print('HELD', res.domain_id, flush=True)
        sys.stdin.read()
        """)
    return subprocess.Popen([PY, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            text=True, cwd=ROOT)


def held_id(proc: subprocess.Popen[str]) -> int:
    assert proc.stdout is not None
    line = proc.stdout.readline()  # blocks until the child holds its lock (or dies)
    assert line.startswith("HELD "), f"holder failed: {line!r}"
    return int(line.split()[1])


def release(proc: subprocess.Popen[str]) -> None:
    assert proc.stdin is not None
    proc.stdin.close()
    assert proc.wait(timeout=20) == 0


def test_requested_id_is_exclusive_between_processes(tmp_path: Path) -> None:
    proc = holder(tmp_path, 42)
    try:
        assert held_id(proc) == 42
        assert domain_holder(42, tmp_path) == proc.pid
        with pytest.raises(ConfigError) as err:
            reserve_domain(42, lock_dir=tmp_path)
        msg = str(err.value)
        assert msg.startswith("--domain-id: ROS domain 42 is in use by netmrac run PID "
                              f"{proc.pid}")
        assert "leave --domain-id out" in msg
    finally:
        release(proc)
    with reserve_domain(42, lock_dir=tmp_path) as res:  # free again once the holder is gone
        assert res.domain_id == 42 and res.held
        assert (tmp_path / "42.lock").read_text().strip() == str(os.getpid())
    assert not res.held and domain_holder(42, tmp_path) is None


def test_a_crashed_holder_leaks_nothing(tmp_path: Path) -> None:
    proc = holder(tmp_path, 17)
    assert held_id(proc) == 17
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=20)
    with reserve_domain(17, lock_dir=tmp_path) as res:
        assert res.domain_id == 17


def test_concurrent_auto_picks_are_distinct(tmp_path: Path) -> None:
    ids = range(30, 34)  # exactly as many ids as reservers
    procs = [holder(tmp_path, None, ids) for _ in range(4)]
    try:
        got = [held_id(p) for p in procs]
        assert sorted(got) == list(ids)
        with pytest.raises(RunError, match="no free ROS domain id in 30..33"):
            reserve_domain(None, id_range=ids, lock_dir=tmp_path, skip_busy_ports=False)
    finally:
        for p in procs:
            release(p)
    with reserve_domain(None, id_range=ids, lock_dir=tmp_path, skip_busy_ports=False) as res:
        assert res.domain_id in ids


def test_auto_pick_skips_held_ids_from_a_random_start(tmp_path: Path) -> None:
    ids = range(10, 20)
    with reserve_domain(12, lock_dir=tmp_path):
        picks = set()
        for seed in range(30):
            with reserve_domain(None, id_range=ids, lock_dir=tmp_path,
                                rng=random.Random(seed), skip_busy_ports=False) as res:
                picks.add(res.domain_id)
        assert 12 not in picks and len(picks) > 3


def test_lock_is_not_inherited_unless_passed(tmp_path: Path) -> None:
    res = reserve_domain(55, lock_dir=tmp_path)
    plain = subprocess.Popen([PY, "-c", "import sys; sys.stdin.read()"], stdin=subprocess.PIPE)
    passed = subprocess.Popen([PY, "-c", "import sys; sys.stdin.read()"], stdin=subprocess.PIPE,
                              pass_fds=[res.fileno()])
    try:
        res.release()
        # the child that was handed the descriptor keeps the domain reserved (orphaned nodes)
        with pytest.raises(ConfigError, match="ROS domain 55 is in use"):
            reserve_domain(55, lock_dir=tmp_path)
    finally:
        for p in (plain, passed):
            p.stdin.close()  # type: ignore[union-attr]
            p.wait(timeout=20)
    with reserve_domain(55, lock_dir=tmp_path) as again:
        assert again.domain_id == 55


@pytest.mark.parametrize("bad", [-1, 233, 1.5, "7", True])
def test_invalid_requested_id_is_a_config_error(tmp_path: Path, bad: object) -> None:
    with pytest.raises(ConfigError, match="--domain-id: .* is not a valid ROS domain id"):
        reserve_domain(bad, lock_dir=tmp_path)  # type: ignore[arg-type]


def test_release_is_idempotent(tmp_path: Path) -> None:
    res = reserve_domain(None, lock_dir=tmp_path, skip_busy_ports=False)
    res.release()
    res.release()
    with pytest.raises(ValueError):
        res.fileno()


# ---------------------------------------------------------------- a hostile lock directory
def shared_dir(tmp_path: Path) -> Path:
    """A lock directory like /tmp/netmrac-domains: sticky and world-writable."""
    d = tmp_path / "locks"
    d.mkdir()
    os.chmod(d, 0o1777)
    return d


def test_planted_symlink_is_neither_followed_nor_modified(tmp_path: Path) -> None:
    lock_dir = shared_dir(tmp_path)
    target = tmp_path / "precious.txt"
    target.write_text("someone's data\n")
    os.chmod(target, 0o600)
    (lock_dir / "42.lock").symlink_to(target)
    with pytest.raises(ConfigError) as err:
        reserve_domain(42, lock_dir=lock_dir)
    assert "symlink" in str(err.value) and "\n" not in str(err.value)
    # no run holds it: the line says why it cannot be used, not "in use by nobody"
    assert "ROS domain 42 cannot be used: its lock file" in str(err.value), err.value
    assert "nobody" not in str(err.value)
    # an automatic pick skips the planted name and takes another id
    with reserve_domain(None, id_range=range(42, 44), lock_dir=lock_dir,
                        skip_busy_ports=False) as res:
        assert res.domain_id == 43
    assert domain_holder(42, lock_dir) == -1
    assert target.read_text() == "someone's data\n"
    assert os.stat(target).st_mode & 0o7777 == 0o600
    assert (lock_dir / "42.lock").is_symlink()


def test_hard_link_and_fifo_in_the_lock_directory_are_not_written(tmp_path: Path) -> None:
    lock_dir = shared_dir(tmp_path)
    mine = tmp_path / "mine.txt"
    mine.write_text("keep me\n")
    os.link(mine, lock_dir / "50.lock")
    os.mkfifo(lock_dir / "51.lock")
    for domain_id in (50, 51):
        with pytest.raises(ConfigError):
            reserve_domain(domain_id, lock_dir=lock_dir)
    assert mine.read_text() == "keep me\n"


def test_new_lock_file_is_ours_and_not_world_writable(tmp_path: Path) -> None:
    lock_dir = shared_dir(tmp_path)
    with reserve_domain(60, lock_dir=lock_dir):
        st = os.lstat(lock_dir / "60.lock")
        assert st.st_uid == os.geteuid() and st.st_mode & 0o7777 == 0o644
        assert (lock_dir / "60.lock").read_text() == f"{os.getpid()}\n"


@pytest.mark.parametrize("mode", [0o777, 0o775, 0o757])
def test_lock_directory_writable_by_others_without_sticky_bit_is_refused(tmp_path, mode):
    lock_dir = tmp_path / "locks"
    lock_dir.mkdir()
    os.chmod(lock_dir, mode)
    with pytest.raises(ConfigError) as err:
        reserve_domain(42, lock_dir=lock_dir)
    text = str(err.value)
    assert "not sticky" in text and f"{mode:04o}" in text and "\n" not in text
    assert not list(lock_dir.iterdir())


def test_lock_directory_that_is_a_symlink_or_a_file_is_refused(tmp_path: Path) -> None:
    real = shared_dir(tmp_path)
    link = tmp_path / "link"
    link.symlink_to(real)
    with pytest.raises(ConfigError, match="is a symlink"):
        reserve_domain(42, lock_dir=link)
    (tmp_path / "file").write_text("")
    with pytest.raises(ConfigError, match="not a directory"):
        reserve_domain(42, lock_dir=tmp_path / "file")
    assert not list(real.iterdir())


@pytest.mark.skipif(os.geteuid() != 0, reason="chown to another user needs root")
def test_lock_directory_of_another_user_is_refused(tmp_path: Path) -> None:
    lock_dir = shared_dir(tmp_path)
    os.chown(lock_dir, 12345, 12345)
    with pytest.raises(ConfigError, match="owned by uid 12345"):
        reserve_domain(42, lock_dir=lock_dir)


@pytest.mark.skipif(os.geteuid() != 0, reason="chown to another user needs root")
def test_lock_file_of_another_user_is_not_taken_over(tmp_path: Path) -> None:
    lock_dir = shared_dir(tmp_path)
    theirs = lock_dir / "42.lock"
    theirs.write_text("999\n")
    os.chmod(theirs, 0o666)
    os.chown(theirs, 12345, 12345)
    with pytest.raises(ConfigError, match="another user"):
        reserve_domain(42, lock_dir=lock_dir)
    assert theirs.read_text() == "999\n" and os.stat(theirs).st_mode & 0o777 == 0o666


def test_max_domain_id_follows_the_port_formula() -> None:
    from netmrac.launch.domains import max_domain_id

    assert max_domain_id(1) == 232
    assert max_domain_id(63) == 232 and max_domain_id(64) == 231
    assert max_domain_id(120) == 231
    for n in (1, 5, 63, 64, 120):
        d = max_domain_id(n)
        assert 7400 + 250 * d + 11 + 2 * (n - 1) <= 65535 < 7400 + 250 * (d + 1) + 11 + 2 * (n - 1)
