"""ros_ws/: colcon builds the ``netmrac`` ament_python package and its executables run the nodes.

``ros_ws/src/netmrac/netmrac`` is a symlink to the repository's package (its ``agent``,
``leader`` and ``graph`` are symlinks in turn); the build must install every file of it.

colcon-core and colcon-ros (pinned with hashes in colcon-requirements.txt) are installed with
``pip --no-deps --target`` into a cache directory and run on the project interpreter, so
the build uses the project venv's setuptools and the executables its rclpy. The build is
checked the way ``ros2 run netmrac agent`` finds it (ament index prefix + ``lib/netmrac/``),
and a one-agent scenario runs from the installed recorder, agent and leader executables.
Not covered: a real ROS 2 Jazzy installation (its Python 3.12 stack is covered by
tests/compat/ in .venv312) and the ``ros2`` CLI itself, neither of which exists here.
"""
from __future__ import annotations

import filecmp
import hashlib
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import xml.etree.ElementTree as ET
from configparser import ConfigParser
from pathlib import Path

import numpy as np
import pytest

import netmrac

ROOT = Path(__file__).resolve().parents[2]
PACKAGE_SRC = ROOT / "ros_ws" / "src" / "netmrac"
PINS = Path(__file__).with_name("colcon-requirements.txt")
EXECUTABLES = {"agent": "netmrac.agent.node:main", "leader": "netmrac.leader.node:main",
               "recorder": "netmrac.bag.recorder:main", "replay": "netmrac.launch.replay:main",
               "netmrac": "netmrac.cli.main:main"}
REQUIRED_DEPENDS = {"rclpy", "std_msgs", "sensor_msgs", "rosgraph_msgs", "python3-numpy",
                    "python3-scipy", "python3-yaml", "python3-matplotlib"}
SITE = Path(sysconfig.get_path("purelib", vars={"base": ""}).lstrip("/"))  # lib/python3.X/...

pytestmark = [pytest.mark.system, pytest.mark.slow,
              pytest.mark.skipif(importlib.util.find_spec("rclpy") is None,
                                reason="needs rclpy (the [ros] extra)")]


def package_files() -> list[Path]:
    """Every file of the netmrac package that an install carries (through its symlinks)."""
    out = []
    for folder, dirs, files in os.walk(ROOT / "netmrac", followlinks=True):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        out += [Path(folder, f).relative_to(ROOT / "netmrac") for f in files
                if f.endswith((".py", ".yaml", ".typed"))]
    return sorted(out)


@pytest.fixture(scope="module")
def colcon() -> Path:
    """A pinned install of colcon (on PYTHONPATH when it runs: setup.py imports it too).

    Kept in ~/.cache/netmrac-tests/colcon-<hash of the pins> so only the first run downloads.
    """
    digest = hashlib.sha256(PINS.read_bytes()).hexdigest()[:16]
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "netmrac-tests"
    target = cache / f"colcon-{digest}"
    if not (target / "colcon_core").is_dir():
        cache.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=".colcon-", dir=cache))
        done = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                               "--require-hashes", "--target", str(staging), "-r", str(PINS)],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout + done.stderr
        try:
            staging.rename(target)          # atomic; a parallel worker may have won the race
        except OSError:
            shutil.rmtree(staging)
    return target


def colcon_build(colcon: Path, base: Path, *options: str,
                 src: Path = ROOT / "ros_ws" / "src") -> subprocess.CompletedProcess[str]:
    """``colcon build --base-paths SRC`` with build, install and log bases in ``base``."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("COLCON_", "AMENT_"))}
    env["COLCON_HOME"] = str(base / "colcon-home")     # no user defaults or mixins
    env["PYTHONPATH"] = str(colcon)
    command = [sys.executable, "-c", "import sys; from colcon_core.command import main; "
               "sys.exit(main())"]
    return subprocess.run([*command, "--log-base", str(base / "log"), "build", "--base-paths",
                           str(src), "--build-base", str(base / "build"),
                           "--install-base", str(base / "install"), "--event-handlers",
                           "console_direct-", *options], cwd=base, env=env,
                          capture_output=True, text=True, timeout=300)


def build(colcon: Path, base: Path, *options: str,
          src: Path = ROOT / "ros_ws" / "src") -> Path:
    """``colcon build --base-paths SRC`` into ``base``; returns the install base."""
    done = colcon_build(colcon, base, *options, src=src)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-4000:]
    assert "Finished <<< netmrac" in done.stdout
    return base / "install"


def assert_full_package(install: Path) -> None:
    """The install holds every file of the repository's package, unchanged."""
    site = install / "netmrac" / SITE
    sources = package_files()
    _, mismatch, missing = filecmp.cmpfiles(ROOT / "netmrac", site / "netmrac",
                                            [str(s) for s in sources], shallow=False)
    assert not mismatch and not missing, (mismatch, missing)


def sourced(install: Path, base: dict[str, str] | None = None) -> dict[str, str]:
    """The environment after ``. install/setup.sh`` (what a user does before ``ros2 run``)."""
    done = subprocess.run(["sh", "-c", f'. "{install}/setup.sh" && env -0'],
                          env=dict(os.environ if base is None else base), capture_output=True,
                          timeout=60, check=True)
    return dict(item.split("=", 1) for item in done.stdout.decode().split("\0") if "=" in item)


def ros2_run(env: dict[str, str], package: str, executable: str) -> str:
    """Where ``ros2 run PACKAGE EXECUTABLE`` finds the program: <prefix>/lib/<package>/."""
    code = ("from ament_index_python.packages import get_package_prefix; "
            f"print(get_package_prefix({package!r}))")
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=60, cwd="/")
    assert done.returncode == 0, done.stderr
    path = Path(done.stdout.strip()) / "lib" / package / executable
    assert os.access(path, os.X_OK), f"{path} is not an executable"
    return str(path)


@pytest.fixture(scope="module")
def install(colcon, tmp_path_factory) -> Path:
    return build(colcon, tmp_path_factory.mktemp("ws"))


def test_manifest_is_format_3_ament_python_with_the_runtime_depends() -> None:
    root = ET.parse(PACKAGE_SRC / "package.xml").getroot()
    assert root.get("format") == "3" and root.findtext("name") == "netmrac"
    assert root.findtext("version") == netmrac.__version__
    assert root.findtext("export/build_type") == "ament_python"
    assert root.findtext("license") == "Apache-2.0" and (ROOT / "LICENSE").is_file()
    assert "Apache License" in (ROOT / "LICENSE").read_text()[:200]
    maintainer = root.find("maintainer")
    assert maintainer is not None and maintainer.text and "@" in maintainer.get("email", "")
    assert "TODO" not in maintainer.text and "example.org" not in maintainer.get("email")
    depends = {e.text: e for e in root if e.tag in ("depend", "exec_depend")}
    assert REQUIRED_DEPENDS <= set(depends)
    for name in REQUIRED_DEPENDS:               # real constraints: Jazzy / Ubuntu 24.04 floors
        assert depends[name].get("version_gte"), f"{name} has no version constraint"
    assert depends["python3-numpy"].get("version_gte") == "1.26.4"
    assert (PACKAGE_SRC / "resource" / "netmrac").is_file()
    cfg = ConfigParser()
    cfg.read(PACKAGE_SRC / "setup.cfg")
    assert cfg["develop"]["script_dir"] == cfg["install"]["install_scripts"] == "$base/lib/netmrac"


def test_the_python_package_is_a_symlink_to_the_repository_code() -> None:
    links = sorted(p.name for p in PACKAGE_SRC.iterdir() if p.is_symlink())
    assert links == ["netmrac"], "ros_ws/src/netmrac links the netmrac package, nothing else"
    link = PACKAGE_SRC / "netmrac"
    assert not os.path.isabs(os.readlink(link)) and link.resolve() == (ROOT / "netmrac").resolve()
    assert (link / "agent" / "node.py").resolve() == (ROOT / "netmrac_agent" / "node.py").resolve()


def test_build_installs_the_same_code_and_the_executables(install: Path) -> None:
    prefix = install / "netmrac"
    assert (prefix / "share/ament_index/resource_index/packages/netmrac").is_file()
    assert (prefix / "share/netmrac/package.xml").read_text() == \
        (PACKAGE_SRC / "package.xml").read_text()
    for name in ("scenarios/default.yaml", "scenarios/paper_m1.yaml", "graphs/star_5.yaml"):
        assert (prefix / "share/netmrac" / name).is_file(), name
    assert sorted(p.name for p in (prefix / "lib/netmrac").iterdir()) == sorted(EXECUTABLES)
    site = prefix / SITE
    sources = package_files()
    assert Path("agent/node.py") in sources and Path("data/scenarios/paper_m1.yaml") in sources
    assert_full_package(install)
    entry_points = next(site.glob("netmrac-*.egg-info")) / "entry_points.txt"
    cfg = ConfigParser()
    cfg.read(entry_points)
    assert dict(cfg["console_scripts"]) == EXECUTABLES


def test_ros2_run_finds_the_executables_and_they_use_the_installed_code(install: Path) -> None:
    env = sourced(install)
    agent = ros2_run(env, "netmrac", "agent")
    assert agent == str(install / "netmrac/lib/netmrac/agent")
    done = subprocess.run([agent, "--help"], env=env, capture_output=True, text=True,
                          timeout=60, cwd="/")
    assert done.returncode == 0 and "--agents" in done.stdout, done.stderr
    where = subprocess.run([sys.executable, "-c", "import netmrac.agent.node as m; "
                            "print(m.__file__)"], env=env, capture_output=True, text=True,
                           timeout=60, cwd="/")
    assert Path(where.stdout.strip()).is_relative_to(install), where.stderr
    replay = subprocess.run([ros2_run(env, "netmrac", "replay"), "--help"], env=env,
                            capture_output=True, text=True, timeout=60, cwd="/")
    assert replay.returncode == 0 and "bag" in replay.stdout, replay.stderr
    command = ros2_run(env, "netmrac", "netmrac")
    version = subprocess.run([command, "--version"], env=env, capture_output=True, text=True,
                             timeout=60, cwd="/")
    assert version.returncode == 0 and netmrac.__version__ in version.stdout, version.stderr
    # the shipped scenarios are package data of the install
    done = subprocess.run([command, "simulate", "paper_m1", "--duration", "0.2", "--json"],
                          env=env, capture_output=True, text=True, timeout=120, cwd="/")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["network"]["linf"] > 0


@pytest.mark.ros
def test_installed_nodes_run_a_scenario(install: Path, tmp_path: Path, scenario_file) -> None:
    """recorder, agent and leader from lib/netmrac/ on a private domain: a complete bag."""
    from netmrac.analysis.bag_trajectory import read_run
    from netmrac.model.scenario import load_scenario
    from netmrac.launch import (ChildSpec, Supervisor, child_environment, cleanup_shm,
                                reserve_domain, snapshot_shm)
    from netmrac.launch.params_files import write_params_files
    from netmrac.wire import run_topics

    scenario = load_scenario(scenario_file("paper_m1", timing={"duration": 0.05}))
    bag = tmp_path / "bag"
    (tmp_path / "scenario.yaml").write_text(scenario.text)
    (tmp_path / "graph.yaml").write_text(scenario.graph_text)
    recorder = {"bag.path": str(bag), "topics": run_topics(scenario.m, False),
                "timing.delta": scenario.timing.delta, "timing.rounds": scenario.timing.rounds,
                "mode": "sync", "run.scenario_file": str(tmp_path / "scenario.yaml"),
                "run.graph_file": str(tmp_path / "graph.yaml"),
                "run.info_json": json.dumps({"scenario": scenario.name, "mode": "sync"}),
                "sync.window": 64, "sync.timeout": 10.0}
    files = write_params_files(scenario, tmp_path / "params", mode="sync", window=64,
                               timeout=10.0, recorder=recorder)
    shm_before = snapshot_shm()
    with reserve_domain() as domain:
        env = sourced(install, child_environment(domain.domain_id, log_dir=tmp_path / "ros-log"))
        argv = {name: [ros2_run(env, "netmrac", name)] for name in ("recorder", "agent", "leader")}
        specs = [ChildSpec("recorder", argv["recorder"] + ["--ros-args", "--params-file",
                                                           str(files["recorder"])], env),
                 ChildSpec("agent_1", argv["agent"] + ["--agents", "1", "--ros-args",
                                                       "--params-file", str(files["agents"])],
                           env),
                 ChildSpec("leader", argv["leader"] + ["--ros-args", "--params-file",
                                                       str(files["leader"])], env)]
        with Supervisor(tmp_path / "logs", pass_fds=[domain.fileno()]) as sup:
            sup.start_many(specs)
            finished = sup.wait_all(timeout=90)
            codes = {name: sup.returncode(name) for name in sup.names()}
            output = {name: sup.output(name) for name in sup.names()}
            sup.stop()
    cleanup_shm(shm_before)
    assert finished and codes == {"recorder": 0, "agent_1": 0, "leader": 0}, output
    assert "READY agent_1" in output["agent_1"] and "READY recorder" in output["recorder"]
    trajectory = read_run(bag).trajectory
    assert len(trajectory.t) == scenario.timing.rounds + 1


@pytest.mark.ros
def test_the_installed_command_launches_an_experiment(install: Path, tmp_path: Path) -> None:
    """``netmrac launch`` from lib/netmrac/, outside the checkout: its own domain, processes
    and recorder, all from the install; the bag it writes is the in-process simulation."""
    from netmrac.analysis.bag_trajectory import read_run
    from netmrac.model.scenario import load_scenario
    from netmrac.sim.network import simulate

    env = sourced(install)
    done = subprocess.run([ros2_run(env, "netmrac", "netmrac"), "launch", "paper_m1",
                           "--duration", "0.05", "--out", str(tmp_path / "runs")], env=env,
                          capture_output=True, text=True, timeout=180, cwd="/")
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    (run_dir,) = [p for p in (tmp_path / "runs").iterdir() if p.name != "latest"]
    assert (tmp_path / "runs" / "latest").resolve() == run_dir.resolve()
    logged = (run_dir / "logs").rglob("*")
    assert not any("Traceback" in p.read_text(errors="replace") for p in logged if p.is_file())
    ran = read_run(run_dir / "bag").trajectory
    np.testing.assert_allclose(ran.y, simulate(load_scenario("paper_m1", duration=0.05)).y,
                               rtol=1e-9, atol=1e-12)


def test_symlink_install_runs_the_repository_files(colcon, tmp_path: Path) -> None:
    install = build(colcon, tmp_path, "--symlink-install")
    env = sourced(install)
    where = subprocess.run([sys.executable, "-c", "import netmrac.agent.node as m; "
                            "print(m.__file__)"], env=env, capture_output=True, text=True,
                           timeout=60, cwd="/")
    assert Path(where.stdout.strip()).resolve() == (ROOT / "netmrac_agent/node.py").resolve()
    done = subprocess.run([ros2_run(env, "netmrac", "agent"), "--help"], env=env,
                          capture_output=True, text=True, timeout=60, cwd="/")
    assert done.returncode == 0 and "--agents" in done.stdout, done.stderr


def another_workspace(tmp_path: Path, how: str) -> Path:
    """``<ws>/src/`` of a new workspace holding ros_ws/src/netmrac as a user puts it there:
    ``cp -r`` (links kept), ``cp -rL`` (links followed) or ``ln -s``."""
    src = tmp_path / "ws" / "src"
    src.mkdir(parents=True)
    (src / "other_pkg").mkdir()          # the workspace's own content stays untouched
    if how == "ln -s":
        (src / "netmrac").symlink_to(PACKAGE_SRC)
    else:
        shutil.copytree(PACKAGE_SRC, src / "netmrac", symlinks=how == "cp -r")
    return src


@pytest.mark.parametrize("how", ["cp -rL", "ln -s"])
def test_the_package_put_into_another_workspace_builds_in_full(colcon, tmp_path: Path,
                                                               how: str) -> None:
    src = another_workspace(tmp_path, how)
    install = build(colcon, tmp_path / "ws", src=src)
    assert_full_package(install)
    env = sourced(install)
    done = subprocess.run([ros2_run(env, "netmrac", "netmrac"), "simulate", "paper_m1",
                           "--duration", "0.1", "--json"], env=env, capture_output=True,
                          text=True, timeout=120, cwd="/")
    assert done.returncode == 0 and json.loads(done.stdout)["network"]["linf"] > 0, done.stderr


def test_a_copy_without_the_code_fails_the_build_with_one_message(colcon,
                                                                 tmp_path: Path) -> None:
    """``cp -r`` keeps the relative link to the repository's code, which then dangles: colcon
    must fail naming the link and the two ways that work, not install an empty package."""
    src = another_workspace(tmp_path, "cp -r")
    assert (src / "netmrac" / "netmrac").is_symlink() and not (src / "netmrac" / "netmrac").exists()
    done = colcon_build(colcon, tmp_path / "ws", src=src)
    output = done.stdout + done.stderr
    assert done.returncode != 0, output[-3000:]
    assert "Finished <<< netmrac" not in done.stdout
    lines = [ln for ln in output.splitlines() if "the netmrac code is not there" in ln]
    assert lines and "cp -rL" in lines[0] and "ln -s" in lines[0], output[-3000:]
    assert not list((tmp_path / "ws" / "install").glob("netmrac/lib/python*/site-packages/netmrac"))
