"""Every command-line tool, fed every file of the bad-input corpus, ends the same way.

``manifest*.yaml`` list case -> CLI -> argv -> expected phrases. Each case runs the real
command in a subprocess (working directory ``cases/``, so argv names the corpus files as a
user would) and must exit with code 2 and print exactly one line, ``error: <file>: <field>:
<problem> (allowed: ...)``, on stderr, with no traceback. ``{tmp}`` in argv is the test's
tmp_path. A case whose CLI does not exist (yet) is skipped, naming the missing script.
``make: [kind, name]`` (``manifest_hostile.yaml``) creates ``{tmp}/name`` first: a FIFO, a
symlink loop, a sparse 2 MiB file, a link to /dev/zero, a directory, bag directories with a
FIFO or an oversized chunk inside, a bag whose samples are damaged (``bag_nan``, ...), or a
planted link (``link``, ``hardlink``, ``dir_link``) to ``{tmp}/victim.txt`` /
``{tmp}/victim_dir``, which must be unchanged afterwards. ``env: {NAME: value}`` is set for
the command (``ROS_DOMAIN_ID``, ``PYTHONIOENCODING``, ...). Hostile and class cases (every
manifest but ``manifest.yaml``) must print a line of at most LINE characters.
``cli: netmrac`` runs the console command (``python -m netmrac``). No case is timed: a
command that does not end within HANG_GUARD s (far above any honest run, which takes about
a second) fails as hung (issue 24, class 8: a functional test asserts behaviour, not speed).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

pytestmark = [pytest.mark.system]

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CASES = HERE / "cases"
MANIFEST = [dict(entry, manifest=path.name) for path in sorted(HERE.glob("manifest*.yaml"))
            for entry in yaml.safe_load(path.read_text())]
HANG_GUARD = 300.0
LINE = 400
VICTIM_TEXT = "a file outside the output that no netmrac command may change\n"


def make_victims(tmp: Path) -> None:
    """``{tmp}/victim.txt`` and ``{tmp}/victim_dir/keep.txt``: what planted links point to."""
    (tmp / "victim.txt").write_text(VICTIM_TEXT)
    (tmp / "victim_dir").mkdir(exist_ok=True)
    (tmp / "victim_dir" / "keep.txt").write_text(VICTIM_TEXT)


def victims_unchanged(tmp: Path) -> None:
    if (tmp / "victim.txt").exists() or (tmp / "victim_dir").exists():
        assert (tmp / "victim.txt").read_text() == VICTIM_TEXT, "victim.txt was written"
        assert sorted(p.name for p in (tmp / "victim_dir").iterdir()) == ["keep.txt"], \
            "something was written into victim_dir"
        assert (tmp / "victim_dir" / "keep.txt").read_text() == VICTIM_TEXT


DAMAGED_BAGS = ("bag_nan", "bag_inf", "bag_huge", "bag_swapped", "bag_nanosec", "bag_no_y")


def make_damaged_bag(kind: str, path: Path) -> None:
    """A netmrac bag of ``scenario_ok.yaml`` (0.5 s, 101 rounds) with one damage: a NaN in
    agent 2's y at round 40 (``bag_nan``), inf in r at round 30, y = 1e300 at round 40, the
    stamps of rounds 40 and 41 swapped, agent 2's state stamp of round 40 written with
    nanosec >= 1e9, or state samples without the field ``y``."""
    import dataclasses

    import numpy as np

    from netmrac.analysis import synthetic
    from netmrac.model.scenario import load_scenario
    from netmrac.sim.network import simulate

    scenario = load_scenario(CASES / "scenario_ok.yaml", duration=0.5)
    traj = simulate(scenario)
    changed = {}
    if kind in ("bag_nan", "bag_huge"):
        changed["y"] = traj.y.copy()
        changed["y"][40, 1] = np.nan if kind == "bag_nan" else 1e300
    elif kind == "bag_inf":
        changed["r"] = traj.r.copy()
        changed["r"][30] = np.inf
    elif kind == "bag_swapped":
        changed["t"] = traj.t.copy()
        changed["t"][[40, 41]] = changed["t"][[41, 40]]
    original = synthetic._joint_states

    def payloads(frame_id, names, stamps, values):
        if kind == "bag_no_y" and len(names) > 1:
            names = ["why" if n == "y" else n for n in names]
        out = original(frame_id, names, stamps, values)
        if kind == "bag_nanosec" and frame_id == "agent_2" and len(names) > 1:
            raw = bytearray(out[40])
            sec, ns = divmod(int(stamps[40]), 10**9)
            raw[4:12] = (sec - 1).to_bytes(4, "little", signed=True) + \
                (ns + 10**9).to_bytes(4, "little")
            out[40] = bytes(raw)
        return out

    synthetic._joint_states = payloads
    try:
        synthetic.write_bag_from_trajectory(dataclasses.replace(traj, **changed), scenario, path)
    finally:
        synthetic._joint_states = original


def make_runtime_file(kind: str, path: Path, tmp: Path | None = None) -> None:
    """The hostile file ``make: [kind, name]`` asks for (never committed to the corpus)."""
    tmp = path.parent if tmp is None else tmp
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "loop":
        path.symlink_to(path.name)
    elif kind == "huge":
        with open(path, "wb") as fh:
            fh.truncate(2 << 20)
    elif kind == "zero":
        path.symlink_to("/dev/zero")
    elif kind == "dir":
        path.mkdir()
    elif kind == "bagdir_fifo":
        path.mkdir()
        os.mkfifo(path / "bag_0.mcap")
    elif kind == "bagdir_meta_fifo":
        path.mkdir()
        os.mkfifo(path / "metadata.yaml")
    elif kind == "bagdir_chunk":
        path.mkdir()
        shutil.copy(CASES / "bag_chunk_claims_1e12_zstd.mcap", path / "bag_0.mcap")
    elif kind == "params_file":
        path.mkdir()
        (path / "params").write_text("a file where compose writes a folder\n")
    elif kind in DAMAGED_BAGS:
        make_damaged_bag(kind, path)
    elif kind in ("link", "hardlink"):      # planted at a name netmrac writes, to outside
        make_victims(tmp)
        path.parent.mkdir(parents=True, exist_ok=True)
        if kind == "link":
            path.symlink_to(tmp / "victim.txt")
        else:
            os.link(tmp / "victim.txt", path)
    elif kind == "copy_bag":                # a second bag to analyse (an overlay)
        shutil.copytree(CASES / "bag_ok_small", path)
    elif kind == "dir_link":                # a folder netmrac makes, planted as a link
        make_victims(tmp)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.symlink_to(tmp / "victim_dir")
    else:
        raise ValueError(f"unknown make kind {kind!r}")

SCRIPTS = {"simulate": "simulate.py", "launch": "launch.py", "make_graph": "make_graph.py",
           "make_compose": "make_compose.py", "analyze": "analyze.py", "replay": "replay.py",
           "paper": "paper.py"}
MODULES = {"agent": "netmrac.agent.node", "leader": "netmrac.leader.node",
           "recorder": "netmrac.bag.recorder", "netmrac": "netmrac"}


def command(cli: str) -> list[str]:
    if cli in MODULES:
        return [sys.executable, "-m", MODULES[cli]]
    script = ROOT / "scripts" / SCRIPTS[cli]
    if not script.exists():
        pytest.skip(f"scripts/{SCRIPTS[cli]} does not exist yet")
    return [sys.executable, str(script)]


def run_case(entry: dict, tmp_path: Path) -> subprocess.CompletedProcess:
    makes = entry.get("make", [])
    for kind, name in ([makes] if makes and isinstance(makes[0], str) else makes):
        make_runtime_file(kind, tmp_path / name, tmp_path)
    argv = [str(a).replace("{tmp}", str(tmp_path)) for a in entry["argv"]]
    # the environment a launched node gets (UDP-only Fast DDS profile, localhost): with
    # rmw_fastrtps's own localhost transports (shared memory), a node that exits 2 during
    # start-up could leave Fast DDS port files in /dev/shm (seen once in CI)
    from netmrac.launch.environment import child_environment
    env = child_environment(231, log_dir=tmp_path / "ros-log")
    env["PYTHONPATH"] = str(ROOT)
    env.pop("NETMRAC_TEST_HANG_AT_START", None)
    env.update({k: str(v) for k, v in entry.get("env", {}).items()})
    try:
        return subprocess.run(command(entry["cli"]) + argv, cwd=CASES, env=env,
                              capture_output=True, text=True, timeout=HANG_GUARD)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{entry.get('case')}: no answer within {HANG_GUARD:g} s (a hang)")


def test_manifest_is_consistent():
    names = [e["case"] for e in MANIFEST]
    assert len(names) == len(set(names)), "duplicate case names"
    assert len(names) >= 250, "issue 13: at least 250 cases in all"
    for entry in MANIFEST:
        assert set(entry) <= {"case", "cli", "argv", "expect", "note", "make", "manifest",
                              "env"}, entry
        assert entry["cli"] in SCRIPTS or entry["cli"] in MODULES, entry
        assert entry["expect"], entry
        for arg in entry["argv"]:
            if str(arg).endswith(".yaml") and "{tmp}" not in str(arg) \
                    and not str(arg).startswith("nowhere") \
                    and not (CASES / arg).parent.is_file():       # a path through a file
                assert (CASES / arg).exists(), f"{entry['case']}: {arg} is not in cases/"
    used = {a for e in MANIFEST for a in map(str, e["argv"])}
    unused = sorted(p.name for p in CASES.glob("*.yaml")
                    if p.name not in used and not p.name.endswith("_ok.yaml"))
    assert not unused, f"corpus files no case uses: {unused}"


@pytest.mark.parametrize("entry", MANIFEST, ids=[e["case"] for e in MANIFEST])
def test_bad_input_is_one_line_and_exit_2(entry, tmp_path):
    proc = run_case(entry, tmp_path)
    out = proc.stdout + proc.stderr
    assert "Traceback" not in out, out
    assert proc.returncode == 2, out
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, out
    line = lines[0]
    assert line.startswith("error: "), line
    assert "(allowed: " in line, line
    for phrase in entry["expect"]:
        assert phrase in line, f"{phrase!r} not in {line!r}"
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").iterdir()), \
        "a rejected launch left a run directory"
    victims_unchanged(tmp_path)
    if entry["manifest"] != "manifest.yaml":
        assert len(line) <= LINE, f"{len(line)} characters: {line[:200]}"


def test_foreign_bag_directory_survives_the_recorder(tmp_path):
    """A recorder pointed at a directory of someone's .mcap files deletes nothing."""
    theirs = tmp_path / "someones_bags"
    theirs.mkdir()
    for k in range(3):
        (theirs / f"survey_{k}.mcap").write_bytes(b"their data %d\n" % k)
    params = tmp_path / "recorder.yaml"
    params.write_text((CASES / "params_recorder_foreign_dir.yaml").read_text()
                      .replace("bag.path: someones_bags", f"bag.path: {theirs}"))
    proc = run_case({"cli": "recorder", "argv": ["--ros-args", "--params-file", str(params)]},
                    tmp_path)
    assert proc.returncode == 2 and "nothing was deleted" in proc.stderr, proc.stderr
    assert sorted(p.name for p in theirs.iterdir()) == [f"survey_{k}.mcap" for k in range(3)]
    for k in range(3):
        assert (theirs / f"survey_{k}.mcap").read_bytes() == b"their data %d\n" % k


OUTPUTS = yaml.safe_load((HERE / "outputs.yaml").read_text())


@pytest.mark.parametrize("entry", OUTPUTS, ids=[e["case"] for e in OUTPUTS])
def test_output_folders_with_planted_links(entry, tmp_path):
    """Nothing is written through a link planted in an output folder (issue 24, class 3):
    the command does its work, the link is replaced by netmrac's own file, its target (and
    everything outside the output) is unchanged; generated YAML holds only its own keys."""
    before = _outside(tmp_path)
    proc = run_case(entry, tmp_path)
    out = proc.stdout + proc.stderr
    assert "Traceback" not in out, out
    assert proc.returncode == entry["exit"], out
    victims_unchanged(tmp_path)
    for name in entry.get("replaced", []):
        path = tmp_path / name
        assert path.is_file() and not path.is_symlink() and path.stat().st_nlink == 1, name
        assert path.read_bytes() != VICTIM_TEXT.encode(), name
    if "yaml_keys" in entry:
        name, keys = entry["yaml_keys"]
        text = (tmp_path / name).read_text()
        assert list(yaml.safe_load(text)) == keys, text[:400]
    assert _outside(tmp_path) == before, "something was written next to the test folder"
    assert not list(tmp_path.glob("**/.*.tmp")), "a temporary file was left"


def _outside(tmp_path: Path) -> list[str]:
    """What lies beside the test's folder (a write through a link would land there)."""
    return sorted(p.name for p in tmp_path.parent.iterdir() if p != tmp_path)
