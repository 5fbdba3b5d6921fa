"""Issue 24's rules at their shared mechanisms, without processes: the safe-write helper, user
text, messages, strict JSON, overflow-free norms (the corpus cases run the commands)."""
from __future__ import annotations

import errno
import json
import os
import re
import warnings

import numpy as np
import pytest

from netmrac.base.errors import ConfigError, one_line
from netmrac.base.files import (create_new_file, make_dir, move_aside, open_output,
                                output_name, write_file, write_with)
from netmrac.base.text import check_name, json_text, unprintable


# ------------------------------------------------------------------ class 3: the write helper
def _victim(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("theirs\n")
    return victim


def test_write_file_replaces_a_planted_symlink_and_a_hard_link(tmp_path):
    victim = _victim(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "a.png").symlink_to(victim)
    os.link(victim, out / "b.png")
    write_file(out / "a.png", b"ours")
    write_with(out / "b.png", lambda fh: fh.write(b"ours too"))
    assert victim.read_text() == "theirs\n" and victim.stat().st_nlink == 1
    assert not (out / "a.png").is_symlink() and (out / "a.png").read_bytes() == b"ours"
    assert (out / "b.png").read_bytes() == b"ours too"
    assert sorted(p.name for p in out.iterdir()) == ["a.png", "b.png"]     # no temporary left


def test_a_failed_write_leaves_no_temporary_and_the_old_file(tmp_path):
    target = tmp_path / "t.txt"
    target.write_text("old\n")

    def fail(fh):
        fh.write(b"half")
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OSError):
        write_with(target, fail)
    with pytest.raises(ConfigError, match="-o: cannot write .*No space left on device"):
        write_with(target, fail, option="-o")
    assert target.read_text() == "old\n" and os.listdir(tmp_path) == ["t.txt"]


def test_streamed_files_are_created_new_and_appended_only_when_sound(tmp_path):
    victim = _victim(tmp_path)
    (tmp_path / "bag_0.mcap").symlink_to(victim)
    with pytest.raises(FileExistsError):
        create_new_file(tmp_path / "bag_0.mcap")
    (tmp_path / "agent_2.log").symlink_to(victim)
    with open_output(tmp_path / "agent_2.log") as log:        # a new log replaces the link
        log.write("attempt 1\n")
    with open_output(tmp_path / "agent_2.log", append=True) as log:
        log.write("attempt 2\n")
    assert (tmp_path / "agent_2.log").read_text() == "attempt 1\nattempt 2\n"
    os.link(victim, tmp_path / "hard.log")
    with pytest.raises(OSError, match="one link"):
        open_output(tmp_path / "hard.log", append=True)
    assert victim.read_text() == "theirs\n"


def test_own_folders_are_real_directories_and_names_stay_in_their_folder(tmp_path):
    (tmp_path / "victim_dir").mkdir()
    (tmp_path / "params").symlink_to(tmp_path / "victim_dir")
    with pytest.raises(OSError) as caught:
        make_dir(tmp_path / "params")
    assert caught.value.errno == errno.ELOOP
    assert make_dir(tmp_path / "params", user_named=True).is_dir()   # a user's own link: fine
    with pytest.raises(FileExistsError):
        make_dir(tmp_path / "victim_dir", exist_ok=False)
    for bad in ("../x.png", "a/b.png", "..", ".", "", "a\0b"):
        with pytest.raises(ConfigError, match="prefix:"):
            output_name(tmp_path, bad, "prefix")
    assert output_name(tmp_path, "..outputs.png") == tmp_path / "..outputs.png"


def test_move_aside_keeps_every_byte_under_the_next_free_name(tmp_path):
    bag = tmp_path / "bag"
    for n in (1, 2):
        bag.mkdir()
        (bag / "bag_0.mcap").write_bytes(b"attempt %d" % n)
        assert move_aside(bag) == tmp_path / f"bag.attempt-{n}"
    assert (tmp_path / "bag.attempt-1" / "bag_0.mcap").read_bytes() == b"attempt 1"
    assert (tmp_path / "bag.attempt-2" / "bag_0.mcap").read_bytes() == b"attempt 2"


# ------------------------------------------------------------------ class 2: user text
@pytest.mark.parametrize("text, words", [
    ("a\nb", "a line break (U+000A)"), ("a\tb", "a tab (U+0009)"),
    ("a\u202eb", "the format character U+202E (RIGHT-TO-LEFT OVERRIDE)"),
    ("a\u200bb", "the format character U+200B (ZERO WIDTH SPACE)"),
    ("a\u2029b", "a paragraph separator (U+2029)"), ("a\x1bb", "the control character U+001B"),
    ("a\u00a0b", "the space character U+00A0 (NO-BREAK SPACE)"),
])
def test_a_name_is_one_line_of_printable_text(text, words):
    assert unprintable(text) == words
    with pytest.raises(ConfigError, match=re.escape(f"holds {words}")):
        check_name(text, "s.yaml", "name")
    assert "\n" not in one_line(text) and one_line(text).isprintable()


def test_printable_names_pass_unchanged():
    for name in ("paper-m1", "Über-Netz θ*", "run 3 (γ = 0.95)", "步骤"):
        assert check_name(name, "s.yaml", "name") == name and one_line(name) == name


def test_markdown_and_text_table_cells_cannot_end_a_row():
    from netmrac.sim.report import format_rows

    md = format_rows(["run", "l2"], [["a|b\n| x | y |", "1"]], markdown=True)
    assert md.splitlines()[2] == r"| a\|b\n\| x \| y \| | 1 |"
    assert len(md.splitlines()) == 3
    assert format_rows(["run"], [["x\u202ey"]]).splitlines()[2] == r"x\u202ey"


# ------------------------------------------------------------------ class 4: numbers
def test_json_output_is_strict_json():
    text = json_text({"a": float("nan"), "b": [np.float64(np.inf), 1.5], "c": np.int64(3)})
    assert json.loads(text) == {"a": None, "b": [None, 1.5], "c": 3}


def test_norms_of_huge_values_neither_overflow_nor_warn():
    from netmrac.sim.norms import _trapezoid, error_norms, norms

    t = np.linspace(0.0, 1.0, 101)
    f = np.full(101, 1e300)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        n = norms(t, f)
        net = error_norms(t, np.stack([f, f], axis=1), [1, 2])["network"]
    assert n == pytest.approx({"l2": 1e300, "linf": 1e300, "l2_sampled": 1e300 * np.sqrt(101)})
    assert net["linf"] == pytest.approx(np.sqrt(2) * 1e300)
    small = norms(t, np.sin(t))                   # the ordinary path is unchanged, exactly
    assert small["l2"] == float(np.sqrt(_trapezoid(np.sin(t) ** 2, t)))


def test_a_run_info_delta_the_scenario_contradicts_is_warned():
    from netmrac.analysis.bag_checks import RunInfoMismatchWarning, check_run_info
    from netmrac.model.scenario import load_scenario

    s = load_scenario("paper_m1")
    with pytest.warns(RunInfoMismatchWarning, match=r"delta 0\.01 \(the scenario: 0\.001\)"):
        check_run_info("bag", s, {"delta": 0.01, "dt": s.timing.dt})


# ------------------------------------------------------------------ class 7: messages
def test_a_killed_node_is_reported_as_killed_not_by_its_last_line():
    from netmrac.launch.supervisor import failure_line

    assert failure_line("agent_2", -9, ["netmrac: created agent_2", "READY agent_2"]) == (
        "agent_2 failed (exit code -9): killed by SIGKILL, not stopped by the launcher (the "
        "node printed no error); its last output was: READY agent_2")
    assert failure_line("agent_2", 3, ["READY agent_2", "error: agent_2: diverged"]) == \
        "agent_2 failed (exit code 3): agent_2: diverged"
    assert failure_line("leader", 1, []) == \
        "leader failed (exit code 1) without an error line; it printed nothing"
