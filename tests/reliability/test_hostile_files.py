"""Hostile files and names, unit by unit: safe input opening, bounded YAML and quoting, run
folders that stay inside --out, the recorder's claim on its bag directory, the end record,
the domain-id bound, the node that stopped first, the launcher's signal handling."""
from __future__ import annotations

import re

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from netmrac.base.errors import ConfigError, quote
from netmrac.base.files import MAX_TEXT_BYTES, open_input_file, read_input_text
from netmrac.base.yamlfile import MAX_NESTING, check_number, parse_yaml, read_yaml

ROOT = Path(__file__).resolve().parents[2]


# ------------------------------------------------------------------ opening input files
def test_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "scenario.yaml"
    os.mkfifo(fifo)
    done = threading.Event()
    errors = []

    def read():
        try:
            read_yaml(fifo, "scenario")
        except ConfigError as exc:
            errors.append(str(exc))
        done.set()

    threading.Thread(target=read, daemon=True).start()
    assert done.wait(5), "reading a FIFO blocked"
    assert "FIFO" in errors[0]


HANG_GUARD_S = 60.0
"""A hang guard, far above any honest run (milliseconds): these tests assert that the
hostile input is refused, not how fast (timings belong in benchmarks/, issue 24 class 8)."""

@pytest.mark.parametrize("name, words", [("/dev/zero", "character device"),
                                         ("/dev/null", "character device")])
def test_devices_are_refused(name, words):
    with pytest.raises(ConfigError, match=words):
        read_input_text(name, "graph")


def test_directory_loop_nul_and_path_through_a_file(tmp_path):
    loop = tmp_path / "loop.yaml"
    loop.symlink_to(loop.name)
    (tmp_path / "file.yaml").write_text("a: 1\n")
    cases = {tmp_path: "a directory", loop: "symlink loop",
             f"{tmp_path}/a\0b.yaml": "NUL byte", tmp_path / "file.yaml" / "x": "not a directory",
             tmp_path / "missing.yaml": "does not exist", "": "empty file name"}
    for path, words in cases.items():
        with pytest.raises(ConfigError) as err:
            read_input_text(path, "scenario")
        assert words in str(err.value) and "\n" not in str(err.value), (path, err.value)


@pytest.mark.slow
def test_size_cap_is_checked_before_reading(tmp_path):
    huge = tmp_path / "huge.yaml"
    with open(huge, "wb") as fh:
        fh.truncate(50 << 30)                 # 50 GiB, sparse: reading it would take minutes
    t0 = time.monotonic()
    with pytest.raises(ConfigError, match=r"50 GiB, more than the 1 MiB cap"):
        read_yaml(huge, "scenario")
    assert time.monotonic() - t0 < HANG_GUARD_S     # reading 50 GiB would take minutes
    exact = tmp_path / "exact.yaml"
    exact.write_bytes(b"#" * MAX_TEXT_BYTES)
    assert read_yaml(exact, "scenario")[0] is None


def test_open_input_file_returns_a_blocking_binary_file(tmp_path):
    path = tmp_path / "bag.mcap"
    path.write_bytes(b"\x89MCAP0\r\n")
    link = tmp_path / "link.mcap"
    link.symlink_to(path)                     # a link to a regular file is fine
    with open_input_file(link, "bag") as fh:
        assert fh.read() == b"\x89MCAP0\r\n"
        import fcntl
        assert not fcntl.fcntl(fh.fileno(), fcntl.F_GETFL) & os.O_NONBLOCK


# ------------------------------------------------------------------ bounded YAML
def test_alias_bomb_is_refused_quickly():
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 12)]
    t0 = time.monotonic()
    with pytest.raises(ConfigError, match="aliases expand to more than"):
        parse_yaml("\n".join(lines), "bomb.yaml")
    assert time.monotonic() - t0 < HANG_GUARD_S     # 9**12 values would take hours
    assert parse_yaml("a: &a [1, 2]\nb: *a\n", "ok.yaml") == {"a": [1, 2], "b": [1, 2]}


@pytest.mark.parametrize("text", ["[" * 5000 + "]" * 5000, "{a: " * 5000 + "1" + "}" * 5000,
                                  "- " * 3000 + "1"])
def test_deep_nesting_is_one_line(text):
    with pytest.raises(ConfigError, match=f"nests deeper than {MAX_NESTING} levels"):
        parse_yaml(text, "deep.yaml")
    parse_yaml("[" * (MAX_NESTING - 1) + "]" * (MAX_NESTING - 1), "ok.yaml")


@pytest.mark.parametrize("text", ["? [1, 2]\n: 3\n", "{[a]: 1}", "? {a: 1}\n: 2\n"])
def test_unhashable_keys_are_one_line(text):
    with pytest.raises(ConfigError, match="cannot be a key"):
        parse_yaml(text, "keys.yaml")


def test_integers_too_big_for_a_float_are_out_of_range():
    for value in (10 ** 400, -(10 ** 400), 2 ** 1024):
        with pytest.raises(ConfigError, match="is out of range"):
            check_number(value, "f.yaml", "tuner.gamma", low=0.0, low_open=True)
    assert check_number(2 ** 1023, "f.yaml", "x") == float(2 ** 1023)


def test_quote_is_short_and_cheap():
    nested: list = [1]
    for _ in range(40):
        nested = [nested] * 9                 # 9**40 leaves if expanded
    t0 = time.monotonic()
    for value in (nested, "x" * 10 ** 7, 10 ** 5000, {"k" * 1000: "v" * 1000}, b"\0" * 999):
        assert len(quote(value)) <= 60
    assert time.monotonic() - t0 < HANG_GUARD_S     # a full repr of 9**40 leaves never ends
    assert quote("fast") == "'fast'" and quote(3.5) == "3.5"


def test_config_error_is_always_one_short_line():
    exc = ConfigError("f.yaml", "k" * 500, "is " + "x" * 10000 + "\nTraceback", "a\nb")
    assert "\n" not in str(exc) and len(str(exc)) < 700


# ------------------------------------------------------------------ run folders
def test_scenario_name_cannot_leave_out(tmp_path):
    from netmrac.launch.run import LaunchOptions, _make_run_dir, safe_folder_name

    assert safe_folder_name("../../x") == "x"
    assert safe_folder_name("/etc/passwd") == "etc_passwd"
    assert safe_folder_name("..") == "run" and safe_folder_name("") == "run"
    assert safe_folder_name("paper m1 (T=60)") == "paper_m1_T_60"
    assert "/" not in safe_folder_name("a/" * 100) and len(safe_folder_name("a" * 500)) <= 64
    out = tmp_path / "runs"
    for name in ("../../x", "/abs/olute", "..", "a\0b", "~user"):
        scenario = SimpleNamespace(name=name, graph=SimpleNamespace(name=name))
        run_dir = _make_run_dir(scenario, LaunchOptions(out=out))
        assert run_dir.parent == out, (name, run_dir)
        run_dir.rmdir()
    assert sorted(tmp_path.iterdir()) == [out]


def test_domain_id_232_is_refused_before_anything_starts(tmp_path):
    from netmrac.launch.run import LaunchOptions, check_options

    with pytest.raises(ConfigError) as err:
        check_options(LaunchOptions(out=tmp_path / "runs", domain_id=232), processes=5)
    assert "232 is too high" in str(err.value) and "0..231" in str(err.value)
    check_options(LaunchOptions(out=tmp_path / "runs", domain_id=231), processes=5)
    assert not (tmp_path / "runs").exists()


@pytest.mark.parametrize("priority, mode, problem", [
    (10, "sync", "sync rounds have no deadlines"), (100, "realtime", "1..99"),
    (-1, "realtime", "1..99"), (True, "realtime", "1..99"), (2.5, "realtime", "1..99")])
def test_a_real_time_priority_is_an_integer_of_realtime_runs(tmp_path, priority, mode,
                                                              problem):
    from netmrac.launch.run import LaunchOptions, check_options

    with pytest.raises(ConfigError, match=r"--rt-priority.*" + problem.replace(".", r"\.")):
        check_options(LaunchOptions(out=tmp_path / "runs", mode=mode, rt_priority=priority))
    check_options(LaunchOptions(out=tmp_path / "runs", mode="realtime", rt_priority=99))
    assert not (tmp_path / "runs").exists()


def test_first_stopped_names_the_lowest_last_round():
    from netmrac.launch.run import first_stopped

    assert first_stopped({"leader": 463, "agent_1": 463, "agent_2": 463, "agent_3": 406}) \
        == "agent_3"
    assert first_stopped({"leader": 100, "agent_1": 100, "agent_2": 100}) is None
    assert first_stopped({"leader": 50, "agent_1": 50, "agent_2": 50, "agent_3": 40}) == "agent_3"
    assert first_stopped({"leader": 40, "agent_1": 40, "agent_2": 41}) == "leader"
    assert first_stopped({"leader": 90, "agent_1": 40, "agent_2": 40}) is None


# ------------------------------------------------------------------ the recorder's bag directory
def test_recorder_claims_only_new_empty_or_its_own_directory(tmp_path):
    from netmrac.bag.recorder import _claim_bag_dir, _marker_run_id

    new = tmp_path / "new" / "bag"
    marker, earlier = _claim_bag_dir(new, "run-1")
    assert _marker_run_id(marker) == "run-1" and marker.parent == new.parent and not earlier
    empty = tmp_path / "empty"
    empty.mkdir()
    _claim_bag_dir(empty, "run-1")
    # this run's own unfinished attempt: moved aside whole, byte for byte, and said so
    own = tmp_path / "own" / "bag"
    _claim_bag_dir(own, "run-2")
    own.mkdir()
    (own / "bag_0.mcap").write_bytes(b"first attempt")
    (own / "notes.txt").write_bytes(b"anything else in it stays too")
    _, earlier = _claim_bag_dir(own, "run-2")
    aside = tmp_path / "own" / "bag.attempt-1"
    assert (aside / "bag_0.mcap").read_bytes() == b"first attempt"
    assert (aside / "notes.txt").read_bytes() == b"anything else in it stays too"
    assert not own.exists() and str(aside) in earlier and "2 file(s), 42 bytes" in earlier
    own.mkdir()                     # a second restart: the next free name
    (own / "bag_0.mcap").write_bytes(b"second attempt")
    _claim_bag_dir(own, "run-2")
    assert (tmp_path / "own" / "bag.attempt-2" / "bag_0.mcap").read_bytes() == b"second attempt"
    assert (aside / "bag_0.mcap").read_bytes() == b"first attempt"
    # the same files under another run's marker, or no marker: refused, nothing changed
    own.mkdir()
    (own / "bag_0.mcap").write_bytes(b"third attempt")
    with pytest.raises(ConfigError, match="nothing was deleted or changed"):
        _claim_bag_dir(own, "run-3")
    theirs = tmp_path / "theirs"
    theirs.mkdir()
    (theirs / "survey_0.mcap").write_bytes(b"their data")
    for run_id in ("", "run-1"):
        with pytest.raises(ConfigError, match="not an unfinished recording of this run"):
            _claim_bag_dir(theirs, run_id)
    assert (theirs / "survey_0.mcap").read_bytes() == b"their data"
    assert (own / "bag_0.mcap").read_bytes() == b"third attempt"
    assert sorted(p.name for p in theirs.parent.iterdir() if not p.name.startswith(".")) \
        == ["empty", "new", "own", "theirs"]


def test_recorder_marker_that_is_a_symlink_is_not_followed(tmp_path):
    from netmrac.bag.recorder import _claim_bag_dir

    target = tmp_path / "precious"
    target.write_text("keep\n")
    (tmp_path / ".bag.netmrac-recording").symlink_to(target)
    with pytest.raises(ConfigError, match="is not this user's marker file"):
        _claim_bag_dir(tmp_path / "bag", "run-1")
    assert target.read_text() == "keep\n"
    link = tmp_path / "linked_bag"
    link.symlink_to(tmp_path)
    with pytest.raises(ConfigError, match="not a directory"):
        _claim_bag_dir(link, "run-1")


def test_end_record_round_trip(tmp_path):
    from netmrac.bag.end_record import read_end_record, write_end_record
    from netmrac.bag.writer import BagWriter

    with BagWriter(tmp_path / "bag") as writer:
        channel = writer.add_topic("/leader/r", "sensor_msgs/msg/JointState")
        writer.write(channel, bytes(64), 1, 1)
        record = write_end_record(writer, "the launcher got SIGHUP", 1902, 6000)
    assert record.early
    assert read_end_record(tmp_path / "bag") == record
    with BagWriter(tmp_path / "plain") as writer:
        writer.write(writer.add_topic("/leader/r", "sensor_msgs/msg/JointState"), bytes(64), 1, 1)
    assert read_end_record(tmp_path / "plain") is None
    assert read_end_record(tmp_path / "nowhere") is None


# ------------------------------------------------------------------ the launcher's signals
def test_sighup_is_a_stop_signal():
    from netmrac.launch.supervisor import STOP_SIGNALS

    assert set(STOP_SIGNALS) == {signal.SIGINT, signal.SIGTERM, signal.SIGHUP}


SLEEPER = ("import signal, time\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\n"
           "signal.signal(signal.SIGTERM, signal.SIG_IGN)\nprint('READY', flush=True)\n"
           "time.sleep(600)\n")
STOPS_SLOWLY = textwrap.dedent("""\
    import signal, sys, time
    def stop(*_):
        time.sleep(1.0)        # finalising a bag
        print('FINALISED', flush=True)
        sys.exit(0)
    signal.signal(signal.SIGINT, stop)
    print('READY', flush=True)
    time.sleep(600)
    """)


@pytest.mark.slow
def test_second_stop_request_kills_the_nodes_but_spares_the_recorder(tmp_path):
    launcher = textwrap.dedent(f"""\
        import signal, time
        from netmrac.launch.supervisor import Supervisor, install_signal_handlers
        s = Supervisor(echo=False, spared={{'recorder'}})
        s.start('recorder', [{sys.executable!r}, '-c', {STOPS_SLOWLY!r}], ready_line='READY')
        s.start('agent_1', [{sys.executable!r}, '-c', {SLEEPER!r}], ready_line='READY')
        install_signal_handlers(s.request_stop)
        print('RUNNING', flush=True)
        while not s.stop_requested:
            s.wait_for_exit(timeout=1)
        codes = s.stop(first=['agent_1'], grace=(5, 5))
        print('CODES', codes['agent_1'], codes['recorder'],
              any('FINALISED' in ln for ln in s.output('recorder')), flush=True)
        """)
    proc = subprocess.Popen([sys.executable, "-c", launcher], stdout=subprocess.PIPE, text=True,
                            cwd=ROOT)
    try:
        assert proc.stdout.readline().strip() == "RUNNING"
        proc.send_signal(signal.SIGINT)
        time.sleep(0.05)
        proc.send_signal(signal.SIGINT)          # kill now -- but not the recorder
        words = proc.stdout.readline().split()
        assert words[0] == "CODES", words
        assert int(words[1]) == -signal.SIGKILL and int(words[2]) == 0 and words[3] == "True"
        assert proc.wait(timeout=30) == 0
    finally:
        proc.kill()
        proc.wait()


@pytest.mark.parametrize("text, phrase", [
    ("&a [*a]", "a recursive document"),
    ("a: &m {b: 1, c: *m}", "a recursive document"),
    ("n: 1" + "0" * 5000, "too long to read"),
    ('s: "a\\x1bb"', "the control character U+001B"),
    ('s: "a\\0b"', "the control character U+0000"),
    ("[" * 1500 + "]" * 1500, f"nests deeper than {MAX_NESTING} levels"),
], ids=["recursive-list", "recursive-map", "5000-digits", "escape", "nul", "libyaml-depth"])
def test_yaml_that_cannot_be_a_netmrac_file_is_one_line(text: str, phrase: str) -> None:
    with pytest.raises(ConfigError, match=re.escape(phrase)):
        parse_yaml(text, "x.yaml")


def test_shared_aliases_tabs_and_newlines_still_read() -> None:
    assert parse_yaml("a: &s [1, 2]\nb: *s\nc: 'tab\there'\nd: |\n  two\n  lines\n", "x") == {
        "a": [1, 2], "b": [1, 2], "c": "tab\there", "d": "two\nlines\n"}


@pytest.mark.parametrize("text, phrase", [
    ("[" * 100_000, "nests too deeply"),
    ("[" * 100 + "]" * 100, f"nests deeper than {MAX_NESTING} levels"),
    ('{"a": "\\ud800"}', "a lone surrogate U+D800"),
    ('{"a": "\\u001b"}', "the control character U+001B"),
    ("{not json", "is not JSON"),
])
def test_json_of_params_and_bags_is_bounded_and_text(text: str, phrase: str) -> None:
    from netmrac.base.yamlfile import parse_json

    with pytest.raises(ConfigError, match=re.escape(phrase)):
        parse_json(text, "params.yaml", "run.info_json")
    assert parse_json('{"m": 3, "tuner": "ht1"}', "x") == {"m": 3, "tuner": "ht1"}


def test_a_params_array_longer_than_rcl_can_parse_in_time_is_one_line(tmp_path) -> None:
    """rcl's own params parser took minutes over a 200 000-entry array inside the 1 MiB cap:
    arrays are capped before rcl sees the file."""
    from netmrac.wire.node_tools import MAX_PARAM_LIST, check_ros_args

    params = tmp_path / "agents.yaml"
    params.write_text("agent_1:\n  ros__parameters:\n    initial.theta: ["
                      + ", ".join(["0.0"] * (MAX_PARAM_LIST + 1)) + "]\n")
    with pytest.raises(ConfigError, match=rf"agent_1.initial.theta: has {MAX_PARAM_LIST + 1} "
                                          "entries"):
        check_ros_args(["agent", "--ros-args", "--params-file", str(params)])
