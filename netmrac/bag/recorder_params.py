"""The recorder's ROS parameters, validated with the scenario's rules (see
:mod:`netmrac.bag.recorder` for the node and the layout)::

    recorder:
      ros__parameters:
        bag.path: runs/.../bag         topics: [/leader/r, /leader/y, /agent_1/y, ...]
        timing.delta: 0.001            timing.rounds: 10000         mode: sync
        sync.window: 64                sync.timeout: 10.0
        run.scenario_file: ...         run.graph_file: ...          run.info_json: '{...}'
        run.id: ...                    run.stop_file: ...
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from netmrac.base.errors import ConfigError
from netmrac.base.yamlfile import parse_json
from netmrac.model.defaults import MODES
from netmrac.model.params import ParamReader
from netmrac.model.validate import (TOPIC_NAME, check_name_list, check_round_length, check_rounds,
                                    check_timeout, check_window)

REQUIRED = ("bag.path", "topics", "timing.delta", "timing.rounds", "mode", "sync.window",
            "sync.timeout")
OPTIONAL = ("run.scenario_file", "run.graph_file", "run.info_json", "run.id", "run.stop_file")
SOURCE = "ros-params of recorder"


@dataclass(frozen=True, kw_only=True)
class RecorderConfig:
    """The recorder's validated parameters."""

    bag_path: Path
    topics: tuple[str, ...]
    delta: float
    rounds: int
    mode: str
    window: int
    timeout: float
    scenario_file: str = ""
    graph_file: str = ""
    run_info: dict[str, Any] = field(default_factory=dict)
    run_id: str = ""
    stop_file: str = ""


def recorder_config(params: Mapping[str, Any],
                    source: str = SOURCE) -> RecorderConfig:
    """Validate the recorder's parameters (as read from ROS) into a :class:`RecorderConfig`."""
    for key in REQUIRED:              # every missing parameter is named before any bad value
        if key not in params:
            raise ConfigError(source, key, "is missing", "see netmrac/bag/recorder.py")
    rd = ParamReader(params, source, REQUIRED + OPTIONAL, doc="netmrac/bag/recorder.py")
    text = {}
    for key in ("bag.path",) + OPTIONAL:
        value = params.get(key, "")
        if not isinstance(value, str) or (key == "bag.path" and not value.strip()):
            raise ConfigError(source, key, f"is {value!r}",
                              "a directory path" if key == "bag.path" else "text")
        text[key] = value
    info = parse_json(text["run.info_json"] or "{}", source, "run.info_json",
                      "a JSON object as text")
    if not isinstance(info, dict):
        raise ConfigError(source, "run.info_json", f"is {text['run.info_json']!r}",
                          "a JSON object as text")
    return RecorderConfig(
        bag_path=Path(text["bag.path"]),
        topics=check_name_list(rd.list("topics"), source, "topics", min_len=1,
                               allowed="topic names", pattern=TOPIC_NAME),
        mode=rd.choice("mode", MODES),
        delta=check_round_length(rd.get("timing.delta"), source, "timing.delta"),
        rounds=check_rounds(rd.get("timing.rounds"), source, "timing.rounds"),
        window=check_window(rd.integer("sync.window", 1), source, "sync.window"),
        timeout=check_timeout(rd.num("sync.timeout", low=0.0, low_open=True), source,
                              "sync.timeout"),
        scenario_file=text["run.scenario_file"], graph_file=text["run.graph_file"],
        run_info=info, run_id=text["run.id"], stop_file=text["run.stop_file"])
