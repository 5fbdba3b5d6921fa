#!/usr/bin/env python3
"""Ubuntu 24.04's Python stack, emulated: a "system" Python 3.12 with the distro's numpy,
scipy, matplotlib and PyYAML, and a venv over it made as a Noble user makes one.

    python3.12 tools/ubuntu2404_env.py --system DIR --venv DIR --lock LOCK [--editable SRC]

1. DIR of --system stands in for Ubuntu's /usr: this Python 3.12's interpreter, libpython,
   headers and standard library, hard-linked (copied across file systems), with an empty
   site-packages of its own (Ubuntu's /usr/lib/python3/dist-packages).
2. The distro's packages go into that site-packages, exactly at Noble's versions (numpy 1.26.4,
   scipy 1.11.4, matplotlib 3.6.3, PyYAML 6.0.1; their own dependencies at the lock's pins).
   No pip is left in the system (Ubuntu's python3 has none without python3-pip). matplotlib
   3.6.3 has no cp312 wheel: pip builds it, as Debian does, against the system freetype and
   qhull (libfreetype-dev, libqhull-dev), once; pip's cache keeps the wheel.
3. The venv of --venv is ``python3 -m venv --system-site-packages`` of that system Python, as
   docs/deployment.md tells Noble users; with --editable SRC it gets ``pip install -e
   'SRC[ros,test]'`` with the lock as constraints. It must not replace any distro package:
   checked afterwards (exit 2 naming the package if it did).

Exit codes: 0 done, 2 a step failed (one line naming it).
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

DISTRO = {"numpy": "1.26.4", "scipy": "1.11.4", "matplotlib": "3.6.3", "PyYAML": "6.0.1"}
"""Ubuntu 24.04's python3-numpy, python3-scipy, python3-matplotlib, python3-yaml."""
MODULES = {"numpy": "numpy", "scipy": "scipy", "matplotlib": "matplotlib", "PyYAML": "yaml"}
VERSION = "python%d.%d" % sys.version_info[:2]


def fail(message: str) -> None:
    print(f"ubuntu2404_env: {message}", file=sys.stderr, flush=True)
    sys.exit(2)


def link_or_copy(src: str, dst: str) -> None:
    try:
        os.link(src, dst)
    except OSError:
        shutil.copy2(src, dst)


def make_system(system: Path) -> Path:
    """The interpreter, libpython, headers and stdlib of this Python under ``system``."""
    prefix = Path(sys.base_prefix)
    if system.exists():
        shutil.rmtree(system)
    (system / "bin").mkdir(parents=True)
    (system / "lib").mkdir()
    python = system / "bin" / VERSION
    link_or_copy(os.path.realpath(sys._base_executable), str(python))
    (system / "bin" / "python3").symlink_to(VERSION)
    for library in prefix.glob("lib/libpython*"):
        if library.is_file():
            link_or_copy(str(library), str(system / "lib" / library.name))
    shutil.copytree(prefix / "lib" / VERSION, system / "lib" / VERSION, symlinks=True,
                    copy_function=link_or_copy,
                    ignore=shutil.ignore_patterns("site-packages", "test", "__pycache__",
                                                  "idlelib", "turtledemo"))
    (system / "lib" / VERSION / "site-packages").mkdir()
    include = Path(sysconfig.get_paths()["include"])
    if include.is_dir():
        shutil.copytree(include, system / "include" / include.name, symlinks=True,
                        copy_function=link_or_copy)
    done = subprocess.run([str(python), "-c", "import sys, sysconfig; "
                           "print(sys.prefix); print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True)
    if done.returncode != 0 or Path(done.stdout.split()[0]) != system.absolute():
        fail(f"the system Python in {system} does not start from there: {done.stderr.strip()}")
    return python


def pip_env(mplsetup: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTHON", "VIRTUAL_ENV"))}
    env["MPLSETUPCFG"] = str(mplsetup)      # matplotlib 3.6.3: system freetype and qhull
    return env


def run(argv: list[str], what: str, env: dict[str, str]) -> None:
    print(f"ubuntu2404_env: {what}", flush=True)
    done = subprocess.run(argv, env=env)
    if done.returncode != 0:
        hint = (" (building matplotlib 3.6.3 needs the freetype and qhull headers: "
                "tools/system-packages libfreetype-dev libqhull-dev pkg-config g++)"
                if "distro" in what else "")
        fail(f"{what} failed (exit code {done.returncode}){hint}")


def check_not_replaced(venv: Path, system: Path) -> None:
    """Every distro package imports from the system, at its version; none is in the venv."""
    code = ("import importlib, importlib.metadata as m, json, sys; "
            f"mods = {MODULES!r}; "
            "print(json.dumps({d: [m.version(d), importlib.import_module(n).__file__] "
            "for d, n in mods.items()}))")
    done = subprocess.run([str(venv / "bin" / "python"), "-c", code], capture_output=True,
                          text=True, env={k: v for k, v in os.environ.items()
                                          if not k.startswith(("PYTHON", "VIRTUAL_ENV"))})
    if done.returncode != 0:
        fail(f"the venv cannot import the distro packages: {done.stderr.strip()[-300:]}")
    import json

    for dist, (version, where) in json.loads(done.stdout).items():
        if version != DISTRO[dist] or not Path(where).is_relative_to(system.absolute()):
            fail(f"pip replaced the distro's {dist} {DISTRO[dist]}: the venv imports {dist} "
                 f"{version} from {where}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--system", type=Path, required=True)
    parser.add_argument("--venv", type=Path, required=True)
    parser.add_argument("--lock", type=Path, required=True)
    parser.add_argument("--editable", type=Path)
    args = parser.parse_args()
    if sys.version_info[:2] != (3, 12):
        fail(f"needs Python 3.12 (Noble's), not {sys.version.split()[0]}")
    system, venv = args.system.absolute(), args.venv.absolute()
    python = make_system(system)
    mplsetup = system / "mplsetup.cfg"
    mplsetup.write_text("[libs]\nsystem_freetype = true\nsystem_qhull = true\n")
    env = pip_env(mplsetup)
    pins = [f"{d}=={v}" for d, v in DISTRO.items()]
    # this Python's pip installs into the system Python (pip --python): the system gets no pip
    run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--root-user-action=ignore",
         "--no-warn-script-location", "-c", str(args.lock), *pins],
        f"the distro's packages into {system} ({', '.join(pins)})", env)
    if venv.exists():
        shutil.rmtree(venv)
    run([str(python), "-m", "venv", "--system-site-packages", str(venv)],
        f"python3 -m venv --system-site-packages {venv}", env)
    if args.editable:
        run([str(venv / "bin" / "python"), "-m", "pip", "install", "-q", "-c", str(args.lock),
             "-e", f"{args.editable}[ros,test]"],
            f"pip install -e '{args.editable}[ros,test]' into {venv}", env)
    check_not_replaced(venv, system)


if __name__ == "__main__":
    main()
