"""A non-editable install, as a researcher gets it: ``pip install <checkout>`` in a new venv.

One wheel per session (``pip wheel --no-deps`` of a clean copy of the package's files, so the
build writes nothing into the checkout), one venv outside the checkout, pip's cache reused:

- by default ``pip install -c requirements.lock <wheel>`` (the plain install: no ROS);
- under ``make test312`` (NETMRAC_UBUNTU2404=1, .venv312 on the emulated Ubuntu 24.04 system
  Python) the path docs/deployment.md gives Noble users: a venv with
  ``--system-site-packages`` and ``pip install '<wheel>[ros]'``, the lock's pins for everything
  but the distro's numpy, scipy, matplotlib and PyYAML, which pip must keep (they satisfy the
  requirements) -- checked by version and by where they import from.

Then, from a directory that is not the checkout: the Python API gives the paper's m = 1 cell,
the ``netmrac`` command writes plots, reproduces Table T3 and analyses a bag rewritten to
sqlite3 (the bag readers come with the install); without the [ros] extra, ``launch`` is one
line naming it.
"""
from __future__ import annotations

import ast
import json
import os
import shutil
import subprocess
import sys
import venv
from pathlib import Path

import pytest
import ubuntu2404

import netmrac

pytestmark = [pytest.mark.system, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
FILES = ("pyproject.toml", "README.md", "LICENSE")
FOLDERS = ("netmrac", "netmrac_agent", "netmrac_leader", "netmrac_graph")  # netmrac's symlinks
MISSING = [name for name in ("simulate", "load_scenario") if not hasattr(netmrac, name)]
UBUNTU2404 = os.environ.get("NETMRAC_UBUNTU2404") == "1"
LOCK = ROOT / ("requirements-ubuntu2404.lock" if UBUNTU2404 else "requirements.lock")
DISTRO = {name.lower(): version for name, version in ubuntu2404.DISTRO.items()}
"""Ubuntu 24.04's python3-numpy, -scipy, -matplotlib, -yaml (tools/ubuntu2404_env.py)."""


def _run(argv: list[str], cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTHON", "VIRTUAL_ENV", "AMENT_", "ROS_"))}
    env["MPLBACKEND"] = "Agg"
    return subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="session")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """bin/ of a venv (outside the checkout) holding the wheel of this checkout."""
    if MISSING:
        pytest.skip(f"the Python API is not there yet: netmrac.{', netmrac.'.join(MISSING)}")
    base = tmp_path_factory.mktemp("install")
    assert not base.is_relative_to(ROOT)
    source = base / "source"
    source.mkdir()
    for name in FILES:
        shutil.copy2(ROOT / name, source / name)
    for name in FOLDERS:
        shutil.copytree(ROOT / name, source / name, symlinks=True,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    wheels = base / "wheels"
    built = _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(wheels),
                  str(source)], cwd=base)
    assert built.returncode == 0, built.stdout + built.stderr
    (base / "build.log").write_text(built.stdout + built.stderr)
    wheel = next(wheels.glob("netmrac-*.whl"))
    env_dir = base / "venv"
    venv.EnvBuilder(with_pip=True, system_site_packages=UBUNTU2404).create(env_dir)
    bin_dir = env_dir / "bin"
    if UBUNTU2404:
        constraints = base / "constraints.txt"   # no pin for the distro's packages
        constraints.write_text("".join(
            line + "\n" for line in LOCK.read_text().splitlines()
            if line.split("==")[0].strip().lower() not in DISTRO))
        argv = ["-c", str(constraints), f"{wheel}[ros]"]
    else:
        argv = ["-c", str(LOCK), str(wheel)]
    done = _run([str(bin_dir / "python"), "-m", "pip", "install", "-q", "--no-compile", *argv],
                cwd=base)
    assert done.returncode == 0, done.stdout + done.stderr
    return bin_dir


def test_the_build_prints_no_warning_banner(installed: Path) -> None:
    """setuptools' banners (a deprecated ``project.license`` table, transitional editable
    modes) come from the project's own packaging: there are none."""
    log = (installed.parent.parent / "build.log").read_text()
    assert "Warning" not in log and "deprecat" not in log.lower() and "!!" not in log, log


def test_the_api_gives_the_papers_m1_cell_from_anywhere(installed: Path, tmp_path: Path) -> None:
    code = ("import netmrac as nm; "
            "print(nm.simulate(nm.load_scenario('paper_m1')).norms()['network']); "
            "print(nm.__file__)")
    done = _run([str(installed / "python"), "-c", code], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    network, where = done.stdout.strip().splitlines()[-2:]
    assert Path(where).is_relative_to(installed.parent), "imported the checkout, not the install"
    cell = ast.literal_eval(network)
    assert round(cell["l2_sampled"], 2) == 77.19 and round(cell["linf"], 2) == 27.08


def test_the_command_writes_plots(installed: Path, tmp_path: Path) -> None:
    plots = tmp_path / "plots"
    done = _run([str(installed / "netmrac"), "simulate", "paper_m1", "--plot", str(plots)],
                cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    pngs = sorted(plots.glob("*.png"))
    assert pngs and all(p.stat().st_size > 1000 for p in pngs), done.stdout
    version = _run([str(installed / "python"), "-m", "netmrac", "--version"], cwd=tmp_path)
    assert version.returncode == 0 and netmrac.__version__ in version.stdout


def test_the_paper_table_t3_from_the_install(installed: Path, tmp_path: Path) -> None:
    done = _run([str(installed / "netmrac"), "paper", "--table", "t3", "--duration", "2",
                 "--out", str(tmp_path / "paper")], cwd=tmp_path)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert "m = 1 gives the same errors on every network" in done.stdout
    data = json.loads((tmp_path / "paper" / "paper.json").read_text())
    assert len(data["cells"]) == 2 * 21                 # both error forms
    assert (tmp_path / "paper" / "fig2a_local.png").stat().st_size > 10_000


def test_a_sqlite3_bag_is_analysed_from_the_install(installed: Path, sqlite_bag: Path,
                                                    tmp_path: Path) -> None:
    done = _run([str(installed / "netmrac"), "analyze", str(sqlite_bag), "--scenario",
                 "paper_m1", "--json"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    assert json.loads(done.stdout)["network"]["linf"] > 0
    assert "Traceback" not in done.stderr


@pytest.mark.skipif(UBUNTU2404, reason="the Ubuntu 24.04 path installs the [ros] extra")
def test_without_the_ros_extra_launch_is_one_line_naming_it(installed: Path,
                                                            tmp_path: Path) -> None:
    done = _run([str(installed / "netmrac"), "launch", "paper_m1"], cwd=tmp_path)
    assert done.returncode == 1 and done.stderr.count("\n") == 1, done.stderr[-2000:]
    assert "pip install 'netmrac[ros]'" in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "runs").exists()


@pytest.mark.skipif(not UBUNTU2404, reason="the Ubuntu 24.04 path (make test312)")
def test_the_distros_packages_are_kept_and_ros_works_over_them(installed: Path,
                                                               tmp_path: Path) -> None:
    """pip installed netmrac[ros] beside the system's numpy, scipy, matplotlib and PyYAML:
    the venv imports them, at Noble's versions, from the system's site-packages."""
    code = ("import importlib, importlib.metadata as m, json, sys, rclpy, sensor_msgs.msg; "
            f"mods = {ubuntu2404.MODULES!r}; "
            "print(json.dumps({'base': sys.base_prefix, 'prefix': sys.prefix, 'dists': "
            "{d.lower(): [m.version(d), importlib.import_module(n).__file__] "
            "for d, n in mods.items()}}))")
    done = _run([str(installed / "python"), "-c", code], cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    found = json.loads(done.stdout.strip().splitlines()[-1])
    for dist, (version, where) in found["dists"].items():
        assert version == DISTRO[dist], (dist, version)
        assert Path(where).is_relative_to(found["base"]), f"{dist} from {where}"
        assert not Path(where).is_relative_to(found["prefix"]), f"{dist} was replaced"
    site = next((installed.parent / "lib").glob("python3.*/site-packages"))
    own = {p.name.split("-")[0].lower() for p in site.glob("*.dist-info")}
    assert not own & set(DISTRO), f"pip put {own & set(DISTRO)} into the venv"
    assert {"netmrac", "rosbags", "mcap"} <= own
