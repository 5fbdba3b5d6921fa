"""scripts/analyze.py as a user runs it: one bag, several bags, plots, damaged and wrong input."""
from __future__ import annotations

import csv
import io
import json
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

import netmrac.bag
from rosbags_convert import convert as _convert
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.bag import BagWriter, write_run_files
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate
from netmrac.sim.report import norms_report
from netmrac.wire import LEADER_R

ROOT = Path(__file__).resolve().parents[2]
DURATION = 0.3
GRAPHS = ("star_5", "cyclic_5", "path_5")


def run(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "scripts/analyze.py"), *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)


def run_in_process(capsys, monkeypatch, *args) -> tuple[int, str, str]:
    """analyze.py in this process (no interpreter start-up): exit code, stdout, stderr."""
    monkeypatch.setattr(sys, "argv", ["analyze.py", *map(str, args)])
    with pytest.raises(SystemExit) as done:
        runpy.run_path(str(ROOT / "scripts/analyze.py"), run_name="__main__")
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


@pytest.fixture(scope="module")
def bags(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, dict]]:
    """Synthetic bags of default.yaml on three graphs: name -> (bag, simulate's norms report)."""
    root = tmp_path_factory.mktemp("bags")
    out = {}
    for graph in GRAPHS:
        scenario = load_scenario(ROOT / "netmrac/data/scenarios/default.yaml",
                                 graph=ROOT / f"netmrac/data/graphs/{graph}.yaml", duration=DURATION)
        traj = simulate(scenario)
        # small chunks: a cut-off copy then has complete chunks before the cut
        bag = write_bag_from_trajectory(traj, scenario, root / graph / "bag", chunk_size=8192)
        out[graph] = (bag, norms_report(traj))
    return out


@pytest.mark.system
def test_one_bag_prints_norms_gains_and_metadata(bags) -> None:
    bag, expected = bags["star_5"]
    res = run(bag)
    assert res.returncode == 0 and res.stderr == "", res.stderr
    out = res.stdout
    assert f"bag: {bag}" in out and "61 samples" in out
    assert "default on star-5 (m = 5), sync, tuner gradient, error local" in out
    assert "error norms" in out and "final gains theta_i" in out and "realtime" not in out
    network = next(line for line in out.splitlines() if line.startswith("network"))
    assert f"{expected['network']['l2']:.4f}" in network


@pytest.mark.system
def test_json_has_the_simulate_shape(bags) -> None:
    bag, expected = bags["cyclic_5"]
    res = run(bag, "--json")
    assert res.returncode == 0, res.stderr
    report = json.loads(res.stdout)
    assert {k: report[k] for k in ("network", "agents", "tracking")} == {
        k: expected[k] for k in ("network", "agents", "tracking")}
    assert report["meta"]["graph"] == "cyclic-5" and report["meta"]["label"] == "cyclic_5"
    assert set(report["theta"]["agents"]) == {"1", "2", "3", "4", "5"}


@pytest.mark.system
def test_markdown_and_csv(bags) -> None:
    bag, expected = bags["path_5"]
    md = run(bag, "--md", "--from", "0.1")
    assert md.returncode == 0, md.stderr
    assert "### error norms" in md.stdout and "| agent 5 | 5 |" in md.stdout
    assert "t = 0.1...0.3 s" in md.stdout
    res = run(bag, "--csv")
    rows = list(csv.DictReader(io.StringIO(res.stdout)))
    assert [r["row"] for r in rows][-1] == "network"
    assert float(rows[-1]["y-y_l: linf"]) == expected["tracking"]["network"]["linf"]


@pytest.mark.system
def test_several_bags_give_one_comparison_table_and_prefixed_plots(bags, tmp_path: Path) -> None:
    paths = [bags[g][0] for g in GRAPHS]
    res = run(*paths)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert lines[0].split()[:3] == ["bag", "graph", "mode"]
    assert max(len(line) for line in lines) <= 120
    body = [ln.split() for ln in lines[2:2 + len(GRAPHS)]]
    assert [(r[0], r[1]) for r in body] == [("star_5", "star-5"), ("cyclic_5", "cyclic-5"),
                                            ("path_5", "path-5")]
    wide = run(*paths, "--wide").stdout.splitlines()
    assert wide[0].split()[:3] == ["bag", "scenario", "graph"] and "missed" in wide[0]
    table = list(csv.DictReader(io.StringIO(run(*paths, "--csv").stdout)))
    assert [r["graph"] for r in table] == ["star-5", "cyclic-5", "path-5"]
    assert float(table[2]["e: l2"]) == bags["path_5"][1]["network"]["l2"]
    reports = json.loads(run(*paths[:2], "--json", "--plot", tmp_path).stdout)
    assert [r["meta"]["label"] for r in reports] == list(GRAPHS[:2])
    kinds = ["errors", "gains", "inputs", "norms", "outputs"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [f"{g}_{k}.png" for g in GRAPHS[:2] for k in kinds] + ["overlay.png"])


@pytest.mark.system
def test_a_bag_cut_off_by_a_crash_is_analysed_up_to_its_last_complete_round(
        bags, tmp_path: Path) -> None:
    bag, _ = bags["star_5"]
    cut = tmp_path / "crashed" / "bag"
    cut.mkdir(parents=True)
    data = (bag / "bag_0.mcap").read_bytes()
    (cut / "bag_0.mcap").write_bytes(data[:int(len(data) * 0.6)])   # no summary, no metadata.yaml
    res = run(cut, "--json")
    assert res.returncode == 0, res.stderr
    warnings = res.stderr.strip().splitlines()
    assert warnings and all(w.startswith("warning: ") for w in warnings)
    assert "reading stopped there after" in res.stderr and "complete messages" in res.stderr
    report = json.loads(res.stdout)
    # the last round every topic holds completely is the last one analysed
    with pytest.warns(netmrac.bag.TruncatedBagWarning):
        columns = netmrac.bag.read_joint_state_columns(cut)
    needed = [LEADER_R, "/leader/y"] + [f"/agent_{i}/state" for i in range(1, 6)]
    last = min(columns[t].stamp_ns[-1] for t in needed) / 1e9
    assert report["meta"]["window"]["to"] == pytest.approx(last) and 0 < last < DURATION
    assert report["meta"]["warnings"] == [w[len("warning: "):] for w in warnings]


def _write(bag_dir: Path, topic: str | None = None, msg_type: str = "", data: bytes = b"",
           run_files: bool = False) -> Path:
    with BagWriter(bag_dir) as writer:
        if topic:
            writer.add_topic(topic, msg_type)
            if data:
                writer.write(topic, data, 1_700_000_000_000_000_000)
        if run_files:
            write_run_files(writer, "name: x\n", "name: g\n", {"delta": 0.005})
    return bag_dir


def _string_bag(path: Path) -> Path:
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    return _write(path, "/chatter", "std_msgs/msg/String", serialize_message(String(data="hi")))


def _no_run_files(path: Path) -> Path:
    from netmrac.wire.codec import SampleCodec

    return _write(path, LEADER_R, "sensor_msgs/msg/JointState",
                  SampleCodec("leader", ["r"]).encode(0, [1.0]))


def _text_file(path: Path) -> Path:
    path.write_text("not a bag\n")
    return path


def _empty_file(path: Path) -> Path:
    path.with_suffix(".mcap").touch()
    return path.with_suffix(".mcap")


def _empty_dir(path: Path) -> Path:
    path.mkdir()
    return path


@pytest.mark.parametrize("make, extra, phrase", [
    (lambda p: p / "missing", [], "does not exist"),
    (_text_file, [], "is not an MCAP file"),
    (_empty_dir, [], "holds no .mcap file"),
    (_empty_file, [], "is empty"),
    (lambda p: _write(p / "empty", "/leader/r", "sensor_msgs/msg/JointState"), [],
     "is an empty bag"),
    (_string_bag, [], "has no messages on netmrac topics"),
    (_no_run_files, [], "lacks the run files"),
    ("star_5", ["--from", "5"], "has no samples in the window"),
    ("star_5", ["--from", "0.2", "--to", "0.1"], "--to"),
    ("star_5", ["--json", "--csv"], "not allowed with argument"),
    ("star_5", ["--bogus"], "unrecognized arguments"),
], ids=["missing", "text-file", "empty-dir", "empty-file", "empty-bag", "no-netmrac-topics",
        "no-run-files", "window-after-end", "window-reversed", "two-formats", "bad-option"])
def test_bad_input_is_one_line_and_exit_2(bags, tmp_path: Path, capsys, monkeypatch, make,
                                         extra, phrase) -> None:
    path = bags[make][0] if isinstance(make, str) else make(tmp_path / "case")
    code, out, err = run_in_process(capsys, monkeypatch, path, *extra)
    assert code == 2, out + err
    assert phrase in err and len(err.strip().splitlines()) == 1 and err.startswith("error: ")


@pytest.mark.system
def test_bad_input_in_a_real_process_has_no_traceback(tmp_path: Path) -> None:
    res = run(tmp_path / "missing")
    assert res.returncode == 2 and "does not exist" in res.stderr
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1


# -- bags rewritten by rosbags-convert, and bags that lie ---------------------------------------

@pytest.fixture(scope="module")
def converted(bags, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """star_5's bag as sqlite3 rosbag2 and back as MCAP, and its scenario as a file."""
    import yaml

    root = tmp_path_factory.mktemp("converted")
    bag, _ = bags["star_5"]
    sqlite = _convert(bag, root / "sqlite")
    data = yaml.safe_load(netmrac.bag.read_attachments(bag)["scenario.yaml"])
    data["timing"]["duration"] = DURATION
    data["graph"] = str(ROOT / "netmrac/data/graphs/star_5.yaml")
    (root / "scenario.yaml").write_text(yaml.safe_dump(data))
    return {"sqlite": sqlite, "mcap": _convert(sqlite, root / "mcap", "--dst-storage", "mcap"),
            "scenario": root / "scenario.yaml"}


@pytest.mark.system
@pytest.mark.parametrize("kind", ["sqlite", "mcap"])
def test_a_converted_bag_with_scenario_gives_the_original_norms(bags, converted, kind) -> None:
    res = run(converted[kind], "--json", "--scenario", converted["scenario"])
    assert res.returncode == 0 and res.stderr == "", res.stderr
    report = json.loads(res.stdout)
    expected = bags["star_5"][1]
    for part in ("network", "tracking"):
        net = report[part] if part == "network" else report[part]["network"]
        want = expected[part] if part == "network" else expected[part]["network"]
        assert net == pytest.approx(want, rel=1e-9, abs=0)
    assert report["complete"] is True and report["rounds"] == {"recorded": 60, "planned": 60}


@pytest.mark.parametrize("extra, phrase", [
    ([], "lacks the run files scenario.yaml, graph.yaml"),
    (["--graph", ROOT / "netmrac/data/graphs/star_3.yaml"], "belongs to no agent of graph"),
    (["--graph", ROOT / "netmrac/data/graphs/cyclic_5.yaml"], "do not match the run"),
    (["--graph", ROOT / "netmrac/data/graphs/nope.yaml"], "nope.yaml"),
], ids=["no-scenario", "other-m", "swapped-graph", "missing-graph"])
@pytest.mark.system
def test_a_converted_bag_that_does_not_match_is_one_line(converted, capsys, monkeypatch, extra,
                                                         phrase) -> None:
    scenario = ["--scenario", converted["scenario"]] if extra else []
    code, out, err = run_in_process(capsys, monkeypatch, converted["sqlite"], *scenario, *extra)
    assert code == 2, out + err
    assert phrase in err and len(err.strip().splitlines()) == 1 and err.startswith("error: ")


@pytest.mark.system
def test_an_incomplete_run_warns_and_says_so_in_the_json(bags, tmp_path: Path) -> None:
    bag, _ = bags["star_5"]
    cut = tmp_path / "crashed"
    cut.mkdir()
    data = (bag / "bag_0.mcap").read_bytes()
    (cut / "crashed_0.mcap").write_bytes(data[:int(len(data) * 0.6)])
    res = run(cut, "--json")
    assert res.returncode == 0, res.stderr
    assert "warning: " in res.stderr and "the run is incomplete" in res.stderr
    report = json.loads(res.stdout)
    assert report["complete"] is False and report["rounds"]["planned"] == 60
    assert 0 < report["rounds"]["recorded"] < 60
