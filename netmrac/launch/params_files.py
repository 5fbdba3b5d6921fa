"""ROS params files of a run (standard ``<node>: ros__parameters:`` layout), from scenario + graph."""
from __future__ import annotations

import json
import os
from functools import partial
from pathlib import Path

import yaml

from netmrac.base.files import make_dir, write_file

from netmrac.agent.params import agent_parameters, without_empty_lists
from netmrac.agent.rounds import leader_block_readers, topic_readers
from netmrac.leader.params import leader_parameters
from netmrac.model.metadata import run_info
from netmrac.wire import agent_node, run_topics


PATH_PARAMETERS = ("bag.path", "run.scenario_file", "run.graph_file", "run.stop_file")
"""The recorder's path parameters: written absolute, so that a node started by hand from any
directory finds the same files (and writes the bag where the launcher would have)."""


def absolute_paths(params: dict) -> dict:
    """``params`` with every non-empty :data:`PATH_PARAMETERS` value made absolute."""
    return {k: os.path.abspath(v) if k in PATH_PARAMETERS and v else v
            for k, v in params.items()}


def _dump(sections: dict[str, dict]) -> str:
    doc = {name: {"ros__parameters": params} for name, params in sections.items()}
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100)


def write_params_files(scenario, params_dir: Path, *, mode: str, window: int, timeout: float,
                       recorder: dict, groups: list[list[int]] | None = None) -> dict[str, Path]:
    """Write agents.yaml (one section per agent), leader.yaml and recorder.yaml.

    ``groups``: the agent ids of each agent process (default: one process per agent); a
    stepped group subscribes once to the leader's blocks (netmrac.agent.rounds).
    """
    groups = groups if groups is not None else [[i] for i in scenario.graph.agent_ids]
    make_dir(params_dir)
    agents = {agent_node(i): without_empty_lists(
        agent_parameters(scenario, i, mode=mode, window=window, timeout=timeout,
                         readers=_readers(scenario, i, groups, mode)))
        for i in scenario.graph.agent_ids}
    ready = list(agents) + ["recorder"]
    paths = {"agents": params_dir / "agents.yaml", "leader": params_dir / "leader.yaml",
             "recorder": params_dir / "recorder.yaml"}
    write_file(paths["agents"], _dump(agents))
    block_readers = leader_block_readers(groups, mode, scenario.impairments)
    write_file(paths["leader"], _dump({"leader": leader_parameters(
        scenario, ready, mode=mode, window=window, timeout=timeout,
        agent_readers=block_readers)}))
    write_file(paths["recorder"], _dump({"recorder": absolute_paths(recorder)}))
    return paths


def _readers(scenario, agent_id: int, groups: list[list[int]], mode: str):
    """(y, e) subscriptions agent ``agent_id``'s topics get from the agent processes ``groups``
    (None with a process per agent: the node's own count)."""
    if all(len(ids) == 1 for ids in groups):
        return None
    g = scenario.graph
    count = partial(topic_readers, agent_id, groups=groups, mode=mode,
                    impairments=scenario.impairments)
    listeners = sorted(g.out_weights(agent_id))
    e_readers = g.in_neighbours(agent_id) if scenario.error_form == "laplacian" else []
    return count(listeners), count(e_readers)


def recorder_parameters(scenario, *, bag_path: str, scenario_file: str, graph_file: str,
                        mode: str, window: int, timeout: float, group: int,
                        processes: int) -> dict:
    """The recorder's ros__parameters: its topics, the run files and run info for the bag."""
    info = run_info(scenario, mode, group=group, processes=processes)
    return absolute_paths({"bag.path": bag_path,
            "topics": run_topics(scenario.m, scenario.error_form == "laplacian",
                                 clock=mode == "sync"),
            "timing.delta": scenario.timing.delta, "timing.rounds": scenario.timing.rounds,
            "mode": mode, "run.scenario_file": scenario_file, "run.graph_file": graph_file,
            "run.info_json": json.dumps(info), "sync.window": window, "sync.timeout": timeout})
