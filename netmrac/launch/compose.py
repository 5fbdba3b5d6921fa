"""A docker compose file that runs a scenario with one container per ROS node.

:func:`write_compose` (``netmrac compose``, ``scripts/make_compose.py``) writes the compose file
and, next to it, ``params/`` (the ROS params files of write_params_files, the scenario and graph
texts the recorder embeds in the bag, the Fast DDS profile) and ``out/`` (bag and ROS logs).
Every service runs in ``/netmrac`` with ``./params`` mounted read-only at ``/netmrac/params``
and ``./out`` at ``/netmrac/out``; the recorder's paths in the generated files are absolute
paths inside the containers (``/netmrac/out/bag``, ``/netmrac/params/scenario.yaml``). Build the
image first (docker/Dockerfile), then ``docker compose -f FILE up``. See docs/deployment.md.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from netmrac.base.errors import ConfigError, quote
from netmrac.base.errors import one_line
from netmrac.base.files import check_output_dir, check_output_file, make_dir, write_file
from netmrac.model.defaults import DEFAULT_TIMEOUT, DEFAULT_WINDOW
from netmrac.model.scenario import Scenario
from netmrac.model.validate import check_timeout, check_window
from netmrac.launch.environment import (DISCOVERY_RANGES, MAX_DOMAIN_ID, PROFILE_FILENAME,
                                        RMW_IMPLEMENTATION)
from netmrac.launch.fastdds import MAX_PARTICIPANTS_LIMIT, write_profile
from netmrac.launch.params_files import recorder_parameters, write_params_files
from netmrac.launch.run import agent_groups, check_distributable, check_group
from netmrac.wire import agent_node

NETWORKS = ("bridge", "host")
DEFAULT_DOMAIN_ID = 42
"""Fixed at generation time (a compose file cannot reserve one); change it with --domain-id."""
DEFAULT_IMAGE = "netmrac:latest"
WORKDIR = "/netmrac"
"""Working directory of every container; ./params and ./out are mounted below it."""


def service_environment(domain_id: int, network: str) -> dict[str, str]:
    """ROS/DDS variables of every service (the container counterpart of child_environment)."""
    return {
        "ROS_DOMAIN_ID": str(domain_id),
        # host: the netmrac profile does localhost discovery itself (see
        # docs/runtime-environment.md, "Why SYSTEM_DEFAULT"); bridge: multicast on the bridge.
        "ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT" if network == "host"
        else DISCOVERY_RANGES["subnet"],
        "RMW_IMPLEMENTATION": RMW_IMPLEMENTATION,
        "FASTRTPS_DEFAULT_PROFILES_FILE": f"params/{PROFILE_FILENAME}",
        "ROS_LOG_DIR": "out/logs",
        "PYTHONUNBUFFERED": "1",
        "RCUTILS_COLORIZED_OUTPUT": "0",
    }


def project_name(text: str) -> str:
    """A compose project name (lower-case letters, digits, '-' and '_') from a scenario name."""
    name = re.sub(r"[^a-z0-9_-]+", "-", text.lower()).strip("-_")
    return f"netmrac-{name}" if name else "netmrac"


MAX_ID = 2 ** 32 - 2
"""Largest UID/GID Linux accepts (2^32 - 1 is the "no id" value)."""
IMAGE_NAME = re.compile(r"[a-z0-9]+(?:[._-][a-z0-9]+)*(?::[0-9]+)?"
                        r"(?:/[a-z0-9]+(?:[._-][a-z0-9]+)*)*(?::[A-Za-z0-9_][A-Za-z0-9_.-]{0,127})?"
                        r"(?:@sha256:[0-9a-f]{64})?")
"""A Docker image reference (the distribution spec's grammar, without upper-case hosts)."""


def compose_document(scenario: Scenario, *, network: str, domain_id: int, image: str,
                     group: int, user: str | None) -> dict[str, Any]:
    """The compose file as a mapping: recorder, agent services and leader, in start order."""
    env = service_environment(domain_id, network)
    volumes = ["./params:/netmrac/params:ro", "./out:/netmrac/out"]

    def service(argv: list[str]) -> dict[str, Any]:
        spec: dict[str, Any] = {"image": image, "init": True, "working_dir": WORKDIR,
                                "command": argv, "environment": dict(env),
                                "volumes": list(volumes)}
        if user:
            spec["user"] = user
        if network == "host":
            spec["network_mode"] = "host"
        else:
            spec["networks"] = ["netmrac"]
        spec["restart"] = "no"
        return spec

    services: dict[str, Any] = {
        "recorder": service(["recorder", "--ros-args", "--params-file", "params/recorder.yaml"])}
    for ids in agent_groups(scenario.m, group):
        text = str(ids[0]) if len(ids) == 1 else f"{ids[0]}-{ids[-1]}"
        name = agent_node(ids[0]) if len(ids) == 1 else f"agents_{text}"
        services[name] = service(["agent", "--agents", text, "--ros-args", "--params-file",
                                  "params/agents.yaml"])
    leader = service(["leader", "--ros-args", "--params-file", "params/leader.yaml"])
    leader["depends_on"] = list(services)   # it waits for their READY anyway; start it last
    services["leader"] = leader
    doc: dict[str, Any] = {"name": project_name(scenario.name), "services": services}
    if network == "bridge":
        doc["networks"] = {"netmrac": {"driver": "bridge"}}
    return doc


def write_compose(scenario: Scenario, output: Path, *, network: str = "bridge",
                  mode: str = "sync", domain_id: int = DEFAULT_DOMAIN_ID,
                  image: str = DEFAULT_IMAGE, group: int = 0, window: int = DEFAULT_WINDOW,
                  timeout: float = DEFAULT_TIMEOUT, user: str | None = None) -> Path:
    """Write ``output`` plus ``params/`` and ``out/`` next to it; return the compose file."""
    check_distributable(scenario)
    if network not in NETWORKS:
        raise ConfigError("--network", "", f"is {network!r}", " or ".join(NETWORKS))
    if not 0 <= domain_id <= MAX_DOMAIN_ID:
        raise ConfigError("--domain-id", "", f"{domain_id} is not a valid ROS domain id",
                          f"an integer in 0..{MAX_DOMAIN_ID}")
    check_group(group)
    if user is not None and not (re.fullmatch(r"\d{1,10}(:\d{1,10})?", user) and all(
            int(part) <= MAX_ID for part in user.split(":"))):
        raise ConfigError("--user", "", f"is {quote(user)}",
                          f"UID or UID:GID in 0..{MAX_ID}, e.g. 1000:1000")
    if not IMAGE_NAME.fullmatch(image):
        raise ConfigError("--image", "", f"is {quote(image)}",
                          "a Docker image reference: [registry/]name[:tag], lower-case name")
    processes = len(agent_groups(scenario.m, group)) + 2
    if network == "host" and processes > MAX_PARTICIPANTS_LIMIT:
        raise ConfigError("--group", "", f"{processes} containers exceed the "
                          f"{MAX_PARTICIPANTS_LIMIT} participants localhost discovery reaches",
                          f"--group {-(-scenario.m // (MAX_PARTICIPANTS_LIMIT - 2))} or more")
    check_window(window, "--window", "")
    check_timeout(timeout, "--timeout", "")
    output = Path(check_output_file(output, "-o", make_parents=True))
    params = output.parent / "params"
    for folder in (params, output.parent / "out"):     # made next to the compose file
        check_output_dir(folder, "-o", own=True)
    try:
        make_dir(output.parent, user_named=True)
        make_dir(output.parent / "out")
    except OSError as exc:
        raise ConfigError("-o", "", f"cannot make {output.parent / 'out'}: "
                          f"{exc.strerror or exc}", "a writable folder") from None
    # absolute paths inside the containers (./params and ./out are mounted below WORKDIR)
    recorder = recorder_parameters(scenario, bag_path=f"{WORKDIR}/out/bag",
                                   scenario_file=f"{WORKDIR}/params/scenario.yaml",
                                   graph_file=f"{WORKDIR}/params/graph.yaml", mode=mode,
                                   window=window,
                                   timeout=timeout,
                                   group=group, processes=processes)
    write_params_files(scenario, params, mode=mode, window=window, timeout=timeout,
                       recorder=recorder, groups=agent_groups(scenario.m, group))
    write_file(params / "scenario.yaml", scenario.text_beside("graph.yaml"))
    write_file(params / "graph.yaml", scenario.graph_text)
    write_profile(params / PROFILE_FILENAME, localhost=network == "host")
    doc = compose_document(scenario, network=network, domain_id=domain_id, image=image,
                           group=group, user=user)
    # user text in a comment line is one_line's: a line break cannot start a line of YAML
    header = (f"# netmrac: scenario {one_line(scenario.name)} ({scenario.m} agents, {mode}), "
              f"network {network}, ROS_DOMAIN_ID {domain_id}.\n"
              f"# Written by netmrac compose; params/ next to this file. Run:\n"
              f"#   docker build -f docker/Dockerfile -t {image} .   (in the repository)\n"
              f"#   docker compose -f {one_line(output.name)} up\n")
    write_file(output, header + yaml.safe_dump(doc, sort_keys=False, width=100))
    return output
