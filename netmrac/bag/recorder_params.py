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
from netmrac.model.defaults import MAX_ROUNDS, MAX_TIMEOUT, MAX_WINDOW, MIN_DELTA, MODES
from netmrac.model.params import Param, ParamReader
from netmrac.model.validate import (MAX_DELTA, TOPIC_NAME, check_name_list, check_round_length,
                                    check_rounds, check_timeout, check_window)

PARAMETERS: dict[str, Param] = {
    "bag.path": Param("absolute path of the bag directory to create (new or empty)"),
    "topics": Param("the topics recorded (every data topic of the run)"),
    "timing.delta": Param("communication period Delta in s (round k = stamp / Delta)",
                          MIN_DELTA, MAX_DELTA),
    "timing.rounds": Param("rounds K of the run", 1, MAX_ROUNDS),
    "mode": Param("sync (progress on /netmrac/progress paces the leader) | realtime"),
    "sync.window": Param("rounds the leader may run ahead of the recorder", 1, MAX_WINDOW),
    "sync.timeout": Param("s a round may stay incomplete before the recorder fails, > 0",
                          0.0, MAX_TIMEOUT, low_open=True),
    "run.scenario_file": Param("absolute path of the scenario file attached to the bag",
                               optional=True),
    "run.graph_file": Param("absolute path of the graph file attached to the bag",
                            optional=True),
    "run.info_json": Param("the run's metadata as JSON text (attached to the bag)",
                           optional=True),
    "run.id": Param("id of the launch (a restarted recorder moves its own earlier attempt "
                    "aside)", optional=True),
    "run.stop_file": Param("absolute path of the launcher's stop note (why a run ended)",
                           optional=True),
}
"""Every parameter of ``recorder``, declared once: the keys a params file may hold, what
``ros2 param describe recorder NAME`` shows, the bounds :func:`recorder_config` enforces."""
REQUIRED = tuple(key for key, param in PARAMETERS.items() if not param.optional)
OPTIONAL = tuple(key for key, param in PARAMETERS.items() if param.optional)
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
    rd = ParamReader(params, source, PARAMETERS, doc="netmrac/bag/recorder.py")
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
        window=check_window(rd.integer("sync.window"), source, "sync.window"),
        timeout=check_timeout(rd.num("sync.timeout"), source, "sync.timeout"),
        scenario_file=text["run.scenario_file"], graph_file=text["run.graph_file"],
        run_info=info, run_id=text["run.id"], stop_file=text["run.stop_file"])
