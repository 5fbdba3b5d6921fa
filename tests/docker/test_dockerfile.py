"""docker/Dockerfile: what it installs and runs, checked without a Docker engine.

The static tests read the Dockerfile: a base pinned to an exact tag, a dependency layer (from
pyproject.toml and requirements.lock only) before the code, the code installed without
dependencies, a non-root default user. The ``docker_install`` test replays it: every COPY and
RUN step for real in a directory standing in for the image (container paths rebased; the step
that creates the user is read, not run), so the pip installs are the Dockerfile's own command
lines on a fresh Python 3.11 venv. Then the installed image environment starts the entrypoint,
imports rclpy, runs a short scenario with ``netmrac launch``, and -- as the image's user --
simulates with plots and analyses that run's bag rewritten to sqlite3 (the bag readers are in
the image). Not covered: the python:3.11-slim base itself (this host's Python 3.11 and Debian
stand in for it), a real ``docker build``, and ``launch`` as the image's user (the domain lock
files in /tmp/netmrac-domains are shared with the host).
"""
from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from dockerfile_replay import (
    DOCKERFILE,
    ROOT,
    Rebase,
    exec_form,
    host_environment,
    image_user,
    is_account_step,
    parse_dockerfile,
    replay,
)

INSTRUCTIONS = parse_dockerfile()


def of(keyword: str) -> list[str]:
    return [i.args for i in INSTRUCTIONS if i.keyword == keyword]


def copied_sources() -> list[str]:
    return [s.rstrip("/") for args in of("COPY") for s in shlex.split(args)[:-1]]


BASE = re.compile(r"python:(?P<version>3\.11\.\d+)-slim-(?P<debian>[a-z]+)(@sha256:[0-9a-f]{64})?")


def test_base_image_is_pinned_and_the_entrypoint_set() -> None:
    (base,) = of("FROM")
    assert BASE.fullmatch(base), f"{base}: not an exact python:3.11.N-slim-<debian> tag"
    assert exec_form(of("ENTRYPOINT")[0]) == ["netmrac-entrypoint"]
    assert "docker/entrypoint.sh /usr/local/bin/netmrac-entrypoint" in of("COPY")
    assert (ROOT / "docker" / "entrypoint.sh").stat().st_mode & 0o111, "entrypoint not executable"


def package_folders() -> set[str]:
    """netmrac/ and the design card's folders its symlinked subpackages point to."""
    links = {os.path.relpath((ROOT / "netmrac" / p.name).resolve(), ROOT)
             for p in (ROOT / "netmrac").iterdir() if p.is_symlink()}
    assert {"netmrac_agent", "netmrac_leader", "netmrac_graph"} <= links
    return {"netmrac", *links}


def sources_of(ins) -> list[str]:
    return [s.rstrip("/") for s in shlex.split(ins.args)[:-1]]


def pip_runs() -> list:
    return [i for i in INSTRUCTIONS if i.keyword == "RUN" and "pip install" in i.args]


def test_the_dependencies_are_a_layer_before_the_code() -> None:
    """The ~100 ROS wheels are installed from pyproject.toml and the lock alone, so an edit of
    the code rebuilds only the layers after them; the code is then installed --no-deps."""
    dependencies, code = pip_runs()
    before = [s for i in INSTRUCTIONS if i.keyword == "COPY" and i.line < dependencies.line
              for s in sources_of(i)]
    assert set(before) == {"pyproject.toml", "requirements.lock"}, before
    assert "-c requirements.lock" in dependencies.args
    assert "['dependencies']" in dependencies.args and "['ros']" in dependencies.args
    assert "--no-deps" in code.args and "--no-deps" not in dependencies.args
    sources = copied_sources()
    between = [s for i in INSTRUCTIONS if i.keyword == "COPY"
               and dependencies.line < i.line < code.line for s in sources_of(i)]
    # pyproject.toml names README.md (readme) and the licence text goes with the package
    assert {"README.md", "LICENSE", *package_folders()} <= set(between), between
    assert "scripts" in sources
    assert all((ROOT / s).exists() for s in sources), "a COPY source does not exist"


def test_the_default_user_is_not_root() -> None:
    name, uid = image_user(INSTRUCTIONS)
    assert name not in ("root", "0") and uid not in (0, None), (name, uid)
    (user,) = [i for i in INSTRUCTIONS if i.keyword == "USER"]
    assert all(i.line < user.line for i in INSTRUCTIONS if i.keyword == "RUN"), \
        "every install step runs before USER (as root, into /opt/venv)"
    assert [i for i in INSTRUCTIONS if is_account_step(i)] == \
        [i for i in INSTRUCTIONS if i.keyword == "RUN" and "useradd" in i.args]


def test_entrypoint_runs_the_nodes_and_the_netmrac_commands() -> None:
    text = (ROOT / "docker" / "entrypoint.sh").read_text()
    for node, module in (("agent", "netmrac.agent.node"), ("leader", "netmrac.leader.node"),
                         ("recorder", "netmrac.bag.recorder")):
        assert f'{node})' in text and f"python -m {module}" in text
    assert 'exec netmrac "$cmd" "$@"' in text
    for command in ("launch", "simulate", "analyze", "replay", "paper", "graph", "compose"):
        assert re.search(rf"\b{command}\b[|)]", text), command


def test_pip_install_uses_the_lock_file_like_the_makefile() -> None:
    run = pip_runs()[0].args
    make = next(line for line in (ROOT / "Makefile").read_text().splitlines()
                if "pip install" in line and "requirements.lock" in line)
    assert "-c requirements.lock" in make and "-c requirements.lock" in run
    assert "ros" in re.search(r"['\"]\.\[([\w,]+)\]['\"]", make).group(1).split(",")
    # the lock holds pins only (pip refuses editable lines as constraints)
    lock = (ROOT / "requirements.lock").read_text().splitlines()
    assert all("==" in ln and not ln.startswith("-e") for ln in lock
               if ln.strip() and not ln.startswith("#"))


def test_dockerignore_keeps_local_state_out_of_the_context() -> None:
    ignore = (DOCKERFILE.parent / "Dockerfile.dockerignore").read_text().split()
    assert {".git", ".venv", "**/__pycache__", "runs"} <= set(ignore)


def as_user(uid: int) -> list[str]:
    """A command prefix that runs as ``uid`` (already that user, or root dropping to it)."""
    if os.getuid() == uid or os.getuid() != 0:
        return []
    setpriv = shutil.which("setpriv")
    if setpriv is None:
        pytest.skip("needs setpriv (util-linux) to run as the image's user")
    return [setpriv, f"--reuid={uid}", f"--regid={uid}", "--clear-groups"]


def install_base_python(usr_local: Path) -> Path:
    """This host's Python 3.11 laid out as python:3.11-slim has it (``/usr/local/bin/python``,
    ``/usr/local/lib/python3.11``, ``libpython``), hard-linked where possible: the image's
    user must reach it, and pyenv's prefix may lie below a directory only root enters."""
    prefix = Path(sys.base_prefix)
    version = "python%d.%d" % sys.version_info[:2]

    def link(src: str, dst: str) -> None:
        try:
            os.link(src, dst)
        except OSError:
            shutil.copy2(src, dst)

    (usr_local / "bin").mkdir(parents=True, exist_ok=True)
    (usr_local / "lib").mkdir(exist_ok=True)
    link(os.path.realpath(sys._base_executable), usr_local / "bin" / version)
    (usr_local / "bin" / "python").symlink_to(version)
    for library in prefix.glob("lib/libpython*.so*"):
        link(library, usr_local / "lib" / library.name)
    shutil.copytree(prefix / "lib" / version, usr_local / "lib" / version, copy_function=link,
                    symlinks=True, ignore=shutil.ignore_patterns(
                        "site-packages", "test", "tests", "__pycache__", "idlelib", "tkinter",
                        "turtledemo"))
    (usr_local / "lib" / version / "site-packages").mkdir()
    return usr_local / "bin" / "python"


@pytest.fixture
def image_root():
    """An empty directory standing in for the image's /, traversable by the image's user
    (pytest's tmp_path lies under a directory only its owner may enter)."""
    root = Path(tempfile.mkdtemp(prefix="netmrac-image-"))
    root.chmod(0o755)
    yield root
    shutil.rmtree(root, ignore_errors=True)


@pytest.mark.ros
@pytest.mark.system
@pytest.mark.slow
@pytest.mark.docker_install
def test_replayed_image_installs_and_runs_a_scenario(image_root: Path) -> None:
    import json

    from rosbags_convert import convert

    version = BASE.fullmatch(of("FROM")[0]).group("version")
    assert version.rsplit(".", 1)[0] == "%d.%d" % sys.version_info[:2], \
        f"the base's Python {version} is not this host's {sys.version.split()[0]}"
    image = image_root
    rebase = Rebase({p: image / p.lstrip("/") for p in ("/opt", "/tmp", "/netmrac", "/usr/local")})
    rebase.path("/tmp").mkdir(mode=0o1777)        # what python:3.11-slim has already
    rebase.path("/tmp").chmod(0o1777)
    python = install_base_python(rebase.path("/usr/local"))
    base = host_environment(f"{python.parent}:/usr/bin:/bin")
    base["LD_LIBRARY_PATH"] = str(rebase.path("/usr/local/lib"))   # the image's ldconfig
    # pip's byte-compiling of ~100 packages is not what the replay tests (it never fails an
    # install); without it the replay takes less of make test's time
    base["PIP_COMPILE"] = "0"              # = --no-compile (PIP_NO_COMPILE=1 would not be)
    env, workdir = replay(INSTRUCTIONS, rebase, base)
    assert workdir == rebase.path("/netmrac")
    venv_site = rebase.path("/opt/venv/lib/python3.11/site-packages")
    entry = exec_form(of("ENTRYPOINT")[0])
    name, uid = image_user(INSTRUCTIONS)

    def run(*argv: str, cwd: Path = workdir, user: int | None = None
            ) -> subprocess.CompletedProcess[str]:
        prefix = [] if user is None else as_user(user)
        run_env = env if user is None else env | {"HOME": str(workdir)}
        return subprocess.run([*prefix, *entry, *argv], cwd=cwd, env=run_env,
                              capture_output=True, text=True, timeout=180)

    usage = run(*exec_form(of("CMD")[0]))
    assert usage.returncode == 0 and "launch" in usage.stdout and "agent" in usage.stdout
    probe = run("python", "-c", "import rclpy, rosbags.rosbag2, mcap, netmrac.agent.node, "
                "netmrac.leader.node, netmrac.bag.recorder; print(netmrac.agent.node.__file__)")
    assert probe.returncode == 0, probe.stderr
    assert Path(probe.stdout.strip()).is_relative_to(venv_site)
    out = rebase.path("/tmp") / "runs"
    # a shipped scenario by name: package data of the (non-editable) install
    done = run("launch", "paper_m1", "--duration", "0.05", "--out", str(out))
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert "bag:" in done.stdout
    (bag,) = [p.parent for p in out.glob("*/bag/metadata.yaml")
              if p.parts[-3] != "latest"]       # latest: the link to the same run
    sqlite = convert(bag, rebase.path("/tmp") / "sqlite")      # as `ros2 bag` would store it
    for path in (out, sqlite):
        for p in (path, *path.rglob("*")):
            p.chmod(p.stat().st_mode | 0o555 if p.is_dir() else p.stat().st_mode | 0o444)

    # as the image's user: plots into the working directory, both bags through the readers
    plots = run("simulate", "paper_m1", "--duration", "0.2", "--plot", "figs", user=uid)
    assert plots.returncode == 0, plots.stderr[-3000:]
    assert sorted((workdir / "figs").glob("*.png")), plots.stdout
    norms = {}
    for label, path in (("mcap", bag), ("sqlite", sqlite)):
        read = run("analyze", str(path), "--scenario", "paper_m1", "--json", user=uid)
        assert read.returncode == 0, f"{label}: {read.stderr[-3000:]}"
        norms[label] = json.loads(read.stdout)["network"]
    assert norms["sqlite"] == pytest.approx(norms["mcap"], rel=1e-12)
