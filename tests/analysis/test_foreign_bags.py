"""Bags netmrac did not write, and bags that lie about themselves.

A netmrac bag rewritten by ``rosbags-convert`` (to sqlite3 rosbag2, back to MCAP, through a
ROS 1 bag and back) loses its attachments; with ``scenario=``/``graph=`` it must analyse to
the original's norms. Scenarios and graphs -- attached or supplied -- that do not match the
recording (other m, other Delta, an extra agent topic, a swapped graph of the same m, other
input sources) are one ConfigError; a cut-off run is a warning and ``complete: false``.
"""
from __future__ import annotations

import json
import re
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

import netmrac.bag
from rosbags_convert import convert
from netmrac.analysis.bag_checks import RunInfoMismatchWarning
from netmrac.analysis.bag_trajectory import IncompleteRunWarning, read_run
from netmrac.analysis.summary import analyse_bag
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.bag import BagContentWarning, BagWriter
from netmrac.bag.run_files import GRAPH_ATTACHMENT, RUN_INFO_METADATA, SCENARIO_ATTACHMENT
from netmrac.base.errors import ConfigError
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate
from netmrac.sim.norms import trajectory_norms

pytestmark = [pytest.mark.system, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
GRAPHS = ROOT / "netmrac/data/graphs"
DURATION = 0.3
REL_TOL = 1e-9


def rewrite(src: Path, dst: Path, *, attachments: dict[str, bytes] | None = None,
            run_info: dict[str, str] | None = None, copies: dict[str, str] | None = None) -> Path:
    """A copy of bag ``src`` with other attachments / run info, and ``copies`` {new: old}
    topics carrying the messages of an existing one."""
    bag = netmrac.bag.open_bag(src)
    with BagWriter(dst) as writer:
        for name, data in (attachments if attachments is not None else bag.attachments()).items():
            writer.add_attachment(name, data, "application/yaml")
        writer.add_metadata(RUN_INFO_METADATA, run_info if run_info is not None else
                            bag.metadata()[RUN_INFO_METADATA])
        for t in bag.topics.values():
            writer.add_topic(t.topic, t.msg_type, t.offered_qos_profiles)
        copies = copies or {}
        for new, old in copies.items():
            writer.add_topic(new, bag.topics[old].msg_type, bag.topics[old].offered_qos_profiles)
        for m in bag.messages():
            writer.write(m.topic, bytes(m.data), m.log_time_ns)
            for new, old in copies.items():
                if m.topic == old:
                    writer.write(new, bytes(m.data), m.log_time_ns + 1)
    return dst


@pytest.fixture(scope="module")
def made(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The original synthetic bag (default.yaml on star_5, 0.3 s), its scenario as a file
    with that duration, and its rosbags-converted copies."""
    root = tmp_path_factory.mktemp("foreign")
    scenario = load_scenario(ROOT / "netmrac/data/scenarios/default.yaml",
                             graph=GRAPHS / "star_5.yaml", duration=DURATION)
    original = write_bag_from_trajectory(simulate(scenario), scenario, root / "original",
                                         chunk_size=8192)   # a cut copy keeps whole chunks
    data = yaml.safe_load(scenario.text)
    data["timing"]["duration"] = DURATION
    data["graph"] = str(GRAPHS / "star_5.yaml")
    (root / "scenario.yaml").write_text(yaml.safe_dump(data))
    sqlite = convert(original, root / "sqlite")
    return {"original": original, "scenario": root / "scenario.yaml", "sqlite": sqlite,
            "mcap": convert(sqlite, root / "mcap", "--dst-storage", "mcap"),
            "ros1": convert(convert(original, root / "ros1.bag"), root / "from_ros1")}


def flat(tree, prefix: str = "") -> dict[str, float]:
    """A nested norms dictionary as {"agents.3.l2": value, ...}."""
    if not isinstance(tree, dict):
        return {prefix: float(tree)}
    return {k: v for key, sub in tree.items() for k, v in flat(sub, f"{prefix}{key}.").items()}


def assert_same_norms(run, original) -> None:
    got, want = flat(trajectory_norms(run.trajectory)), flat(trajectory_norms(original.trajectory))
    assert got.keys() == want.keys()
    for key, value in want.items():
        assert got[key] == pytest.approx(value, rel=REL_TOL, abs=0), key


@pytest.mark.parametrize("name, storage", [("sqlite", "rosbag2 sqlite3"), ("mcap", "mcap"),
                                           ("ros1", "rosbag2 sqlite3")])
def test_converted_bags_analyse_to_the_original_norms(made, name: str, storage: str) -> None:
    bag = netmrac.bag.open_bag(made[name])
    assert bag.storage == storage and bag.attachments() == {}
    with pytest.raises(ConfigError, match="lacks the run files scenario.yaml, graph.yaml"):
        read_run(bag)
    original = read_run(made["original"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")          # complete, consistent: nothing to warn about
        run = read_run(made[name], scenario=made["scenario"])
    assert run.rounds == {"complete": True, "recorded": 60, "planned": 60}
    np.testing.assert_allclose(run.trajectory.y, original.trajectory.y, rtol=REL_TOL)
    assert_same_norms(run, original)
    assert run.trajectory.meta["mode"] == "sync"


def test_sqlite_bag_reads_like_the_mcap_original(made) -> None:
    original, sqlite = netmrac.bag.open_bag(made["original"]), netmrac.bag.open_bag(made["sqlite"])
    assert {t: i.message_count for t, i in sqlite.topics.items()} == {
        t: i.message_count for t, i in original.topics.items()}
    assert "reliability: reliable" in sqlite.topics["/agent_1/y"].offered_qos_profiles
    want = [(m.topic, m.log_time_ns, bytes(m.data)) for m in original.messages(["/agent_2/state"])]
    assert [(m.topic, m.log_time_ns, bytes(m.data))
            for m in sqlite.messages(["/agent_2/state"])] == want


def test_supplied_files_override_the_attached_ones(made) -> None:
    run = read_run(made["original"], graph=GRAPHS / "star_5.yaml")
    assert run.scenario.graph.name == "star-5"
    with pytest.raises(ConfigError, match=r"path_5.yaml: weights: of graph path-5 do not "
                                          r"match the run: e_\d by Eq. 3"):
        read_run(made["original"], graph=GRAPHS / "path_5.yaml")


def test_a_swapped_graph_attachment_is_refused(made, tmp_path: Path) -> None:
    attached = netmrac.bag.open_bag(made["original"]).attachments()
    forged = rewrite(made["original"], tmp_path / "forged", attachments={
        SCENARIO_ATTACHMENT: attached[SCENARIO_ATTACHMENT],
        GRAPH_ATTACHMENT: (GRAPHS / "cyclic_5.yaml").read_bytes()})
    with pytest.raises(ConfigError, match=r"attachment graph.yaml: weights: of graph cyclic-5 "
                                          "do not match the run"):
        read_run(forged)


@pytest.mark.parametrize("extra", ["/agent_6/state", "/agent_0/state"])
def test_an_extra_agent_topic_is_refused(made, tmp_path: Path, extra: str) -> None:
    bag = rewrite(made["original"], tmp_path / "extra", copies={extra: "/agent_5/state"})
    with pytest.raises(ConfigError, match=f"{extra}: belongs to no agent of graph star-5 "
                                          r"\(m = 5"):
        read_run(bag)


def test_another_m_or_delta_is_refused(made, tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="belongs to no agent of graph star-3"):
        read_run(made["sqlite"], scenario=made["scenario"], graph=GRAPHS / "star_3.yaml")
    with pytest.raises(ConfigError, match="/agent_6/state, .*is not in the bag, but graph "
                                          "random-9"):
        read_run(made["sqlite"], scenario=made["scenario"], graph=GRAPHS / "random_9.yaml")
    data = yaml.safe_load(made["scenario"].read_text())
    data["timing"]["delta"] = 0.001
    other = tmp_path / "delta.yaml"
    other.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"delta: is 0.001 s in the scenario .* but the "
                                          r"recorded stamps of /leader/r are 0.005 s apart"):
        read_run(made["sqlite"], scenario=other)


def test_garbage_run_info_is_one_line(made, tmp_path: Path) -> None:
    info = netmrac.bag.open_bag(made["original"]).metadata()[RUN_INFO_METADATA]
    bag = rewrite(made["original"], tmp_path / "bad_info", run_info={**info, "rounds": "many"})
    with pytest.raises(ConfigError, match=r"metadata netmrac.rounds: is 'many' \(allowed: a "
                                          r"whole number in 1\.\.100000000"):
        read_run(bag)
    huge = rewrite(made["original"], tmp_path / "huge_m", run_info={**info, "m": "1000000000"})
    with pytest.raises(ConfigError, match=r"metadata netmrac.m: is '1000000000' \(allowed: a "
                                          r"whole number in 1\.\.1000"):
        read_run(huge)


def test_garbage_metadata_yaml(made, tmp_path: Path) -> None:
    copy = shutil.copytree(made["original"], tmp_path / "copy")
    (copy / "metadata.yaml").write_bytes(b"\xff\xfe garbage \x00\x01")
    with pytest.warns(BagContentWarning, match="metadata.yaml: is not YAML .* reading "
                                               "original_0.mcap alone"):
        run = read_run(copy)
    assert run.rounds["complete"]
    sqlite = shutil.copytree(made["sqlite"], tmp_path / "sqlite")
    (sqlite / "metadata.yaml").write_text("rosbag2_bagfile_information: [1, 2]\n")
    with pytest.raises(ConfigError, match="metadata.yaml: has no rosbag2_bagfile_information"):
        netmrac.bag.open_bag(sqlite)


def test_realtime_sources_must_be_the_graphs(tmp_path: Path) -> None:
    scenario = load_scenario(ROOT / "netmrac/data/scenarios/default.yaml",
                             graph=GRAPHS / "cyclic_5.yaml", duration=0.05)
    bag = write_bag_from_trajectory(simulate(scenario), scenario, tmp_path / "rt",
                                    mode="realtime")
    assert read_run(bag).trajectory.meta["mode"] == "realtime"
    with pytest.raises(ConfigError, match=r"path_5.yaml: agent \d: hears .* in graph path-5, "
                                          "but the run recorded its inputs from"):
        read_run(bag, graph=GRAPHS / "path_5.yaml")


@pytest.mark.filterwarnings("ignore::netmrac.bag.TruncatedBagWarning",
                            "ignore:.*topics hold different numbers of rounds")
def test_a_cut_off_run_is_incomplete(made, tmp_path: Path) -> None:
    cut = tmp_path / "cut"
    cut.mkdir()
    data = (made["original"] / "original_0.mcap").read_bytes()
    (cut / "cut_0.mcap").write_bytes(data[:int(len(data) * 0.6)])
    with pytest.warns(IncompleteRunWarning, match="the run is incomplete: its last complete "
                                                  r"round is \d+ \(t = .* of the 60 planned"):
        read_run(cut)
    a = analyse_bag(cut)            # collects the warnings for the report
    assert any("the run is incomplete" in note for note in a.report["meta"]["warnings"])
    assert a.report["complete"] is False
    assert a.report["rounds"]["planned"] == 60 and 0 < a.report["rounds"]["recorded"] < 60
    json.dumps(a.report)


@pytest.mark.parametrize("change, said", [
    ({"timing": {"dt": 0.0005}}, "dt 0.001 (the scenario: 0.0005)"),
    ({"tuner": {"kind": "ht1", "gamma": 1.0, "beta": 2.0, "mu": 0.0}},
     "tuner 'gradient' (the scenario: 'ht1')"),
], ids=["dt", "tuner"])
def test_an_attached_scenario_that_contradicts_the_run_info_warns(made, tmp_path: Path, change,
                                                                  said) -> None:
    """The norms are of the recorded signals and stand; the warning names what disagrees."""
    attached = netmrac.bag.open_bag(made["original"]).attachments()
    data = yaml.safe_load(attached[SCENARIO_ATTACHMENT])
    for section, fields in change.items():
        data[section] = {**data[section], **fields}
    forged = rewrite(made["original"], tmp_path / "forged", attachments={
        SCENARIO_ATTACHMENT: yaml.safe_dump(data).encode(),
        GRAPH_ATTACHMENT: attached[GRAPH_ATTACHMENT]})
    with pytest.warns(RunInfoMismatchWarning, match=f"run info says {re.escape(said)}"):
        run = read_run(forged)
    np.testing.assert_array_equal(run.trajectory.y, read_run(made["original"]).trajectory.y)


def _file_compressed(sqlite: Path, dst: Path, frame: bytes | None = None) -> Path:
    """``sqlite`` as rosbag2 writes it with ``compression_mode: FILE`` (zstd), or with
    ``frame`` in place of the compressed storage file."""
    import zstandard

    shutil.copytree(sqlite, dst)
    meta = yaml.safe_load((dst / "metadata.yaml").read_text())
    info = meta["rosbag2_bagfile_information"]
    (db3,) = info["relative_file_paths"]
    data = (dst / db3).read_bytes()
    (dst / db3).unlink()
    (dst / f"{db3}.zstd").write_bytes(frame if frame is not None else
                                      zstandard.ZstdCompressor().compress(data))
    info.update(relative_file_paths=[f"{db3}.zstd"], compression_mode="FILE",
                compression_format="zstd")
    for f in info.get("files", []):
        f["path"] = f"{db3}.zstd"
    (dst / "metadata.yaml").write_text(yaml.safe_dump(meta))
    return dst


def test_a_file_compressed_bag_analyses_to_the_original_norms(made, tmp_path: Path) -> None:
    bag = _file_compressed(made["sqlite"], tmp_path / "zstd")
    run = read_run(bag, scenario=made["scenario"])
    assert_same_norms(run, read_run(made["original"]))


@pytest.mark.parametrize("frame, phrase", [
    (b"\x28\xb5\x2f\xfd\xe0" + (10 ** 12).to_bytes(8, "little") + b"\0" * 16,
     "its zstd frame claims 1e+12 bytes uncompressed"),
    (b"not zstd at all" * 4, "is not a zstd file"),
], ids=["claims-1e12", "not-zstd"])
def test_a_compressed_storage_is_checked_before_it_is_inflated(made, tmp_path: Path, frame,
                                                               phrase) -> None:
    """rosbags would inflate the file into TMPDIR: what it claims is checked against its size."""
    bag = _file_compressed(made["sqlite"], tmp_path / "bomb", frame)
    with pytest.raises(ConfigError, match=re.escape(phrase)):
        read_run(bag, scenario=made["scenario"])


def test_a_zstd_frame_that_hides_its_size_is_refused(made, tmp_path: Path) -> None:
    import zstandard

    hidden = zstandard.ZstdCompressor(write_content_size=False).compress(b"\0" * 1000)
    bag = _file_compressed(made["sqlite"], tmp_path / "hidden", hidden)
    with pytest.raises(ConfigError, match="does not state its size"):
        read_run(bag, scenario=made["scenario"])
