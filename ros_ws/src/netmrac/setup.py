"""ament_python package ``netmrac``: the repository's ``netmrac`` package as ROS 2 executables.

``netmrac`` next to this file is a symlink to the repository's package (whose ``agent``,
``leader`` and ``graph`` are symlinks to the design card's folders; setuptools follows
them), so ``colcon build`` installs exactly what ``pip install .`` does, plus
``lib/netmrac/{agent,leader,recorder,replay,netmrac}`` for ``ros2 run netmrac <executable>``
and the shipped scenarios and graphs under ``share/netmrac/{scenarios,graphs}``.
"""
from __future__ import annotations

import os
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "netmrac"
HERE = Path(__file__).parent
DATA = HERE / PACKAGE / "data"
SUBPACKAGES = ("agent", "leader", "graph")   # symlinks of netmrac/ to the design card's folders


def _check_the_code() -> None:
    """Stop with one line when the code the package links to is not there (the folder was
    copied into another workspace without the repository: a build would install nothing)."""
    code = (HERE / PACKAGE).absolute()
    missing = [str(p) for p in (code, *(code / s for s in SUBPACKAGES))
               if not (p / "__init__.py").is_file()]
    if missing:
        link = f" (a symlink to {os.readlink(code)})" if code.is_symlink() else ""
        # printed, not only the exit's text: colcon runs this file through run_setup(), which
        # swallows SystemExit
        print(f"error: {code}{link}: the netmrac code is not there ({missing[0]} has no "
              "__init__.py): this folder was copied without the repository it links to; link "
              "it into your workspace instead (ln -s /path/to/netmrac/ros_ws/src/netmrac "
              "<ws>/src/), or copy it with the code (cp -rL) -- docs/deployment.md",
              file=sys.stderr, flush=True)
        sys.exit(1)


_check_the_code()


def _shared_data() -> list[tuple[str, list[str]]]:
    """Shipped scenarios and graphs, under share/netmrac/ with their layout (scenarios name
    their graph as ``../graphs/<name>.yaml``)."""
    groups: dict[str, list[str]] = {}
    for path in sorted(DATA.rglob("*.yaml")):
        rel = path.relative_to(HERE)
        target = f"share/{PACKAGE}/{path.parent.relative_to(DATA).as_posix()}"
        groups.setdefault(target, []).append(rel.as_posix())
    return sorted(groups.items())


setup(
    name=PACKAGE,
    version=ET.parse(HERE / "package.xml").findtext("version"),
    description="netmrac agent, leader, recorder and replay as ROS 2 executables, and the "
                "netmrac command",
    license="Apache-2.0",
    packages=find_packages(include=[PACKAGE, f"{PACKAGE}.*"]),
    # the same package data as pyproject.toml: load_scenario("paper_m1") works when installed
    package_data={PACKAGE: ["data/scenarios/*.yaml", "data/graphs/*.yaml", "paper/data/*",
                            "py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        *_shared_data(),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    entry_points={
        "console_scripts": [
            "agent = netmrac.agent.node:main",
            "leader = netmrac.leader.node:main",
            "recorder = netmrac.bag.recorder:main",
            "replay = netmrac.launch.replay:main",
            "netmrac = netmrac.cli.main:main",
        ],
    },
)
