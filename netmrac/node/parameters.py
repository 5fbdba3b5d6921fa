"""A node's ROS parameters: read as a dict, described for ``ros2 param``, params files checked.

netmrac's nodes declare their parameters from the overrides they are started with (a params
file or ``-p``), read them once into a dict (:func:`parameters_of`), validate them with the
scenario's validators (their ``params.py``) and then make every one read-only with a
description and, where the validator has bounds, a range (:func:`describe_parameters`). A
params file is checked before rcl parses it (:func:`check_ros_args`): a bad one is one line.
"""
from __future__ import annotations

import sys
from typing import Callable, Mapping

from netmrac.base.errors import ConfigError, NetmracError
from netmrac.base.files import read_input_text
from netmrac.base.yamlfile import parse_yaml
from netmrac.graph.graph import MAX_AGENTS
from netmrac.model.params import Param


ROS_BUILTIN_PARAMETERS = ("use_sim_time", "start_type_description_service")


def parameters_of(node, *, sim_time_refused: str) -> dict:
    """The parameters given to ``node`` (params file or ``-p``), rclpy's built-in ones left out.

    ``use_sim_time: true`` is not dropped silently: netmrac's nodes do not follow /clock (the
    leader publishes it; a sync round is its stamp), so it is refused with one ConfigError
    line saying ``sim_time_refused`` (why, and what to do instead), and a later attempt to set
    it at runtime is rejected by a parameter callback with the same reason.
    """
    from rcl_interfaces.msg import SetParametersResult

    source = f"ros-params of {node.get_name()}"
    if node.get_parameter("use_sim_time").value:
        raise ConfigError(source, "use_sim_time", f"is true, but {sim_time_refused}",
                          "false (the default)")

    def refuse_sim_time(parameters) -> SetParametersResult:
        bad = any(p.name == "use_sim_time" and p.value for p in parameters)
        return SetParametersResult(successful=not bad,
                                   reason=f"use_sim_time: {sim_time_refused}" if bad else "")

    node.add_on_set_parameters_callback(refuse_sim_time)
    return {name: p.value for name, p in node.get_parameters_by_prefix("").items()
            if name not in ROS_BUILTIN_PARAMETERS}


SIM_TIME_REFUSED = {
    "agent": "a follower's time is the round number k of the samples' stamps (t_k = k Delta), "
             "not /clock; leave it false, and give /clock consumers a replay of the bag "
             "(netmrac replay BAG --clock)",
    "leader": "the leader is the source of /clock (sync mode) and cannot follow it; leave it "
              "false",
    "recorder": "the recorder writes each sample's own stamp (simulated time) and the wall "
                "clock as receive time, and never follows /clock; leave it false",
}
"""Why each netmrac node refuses ``use_sim_time: true`` (docs/runtime-environment.md)."""


INT64_MAX = 2 ** 63 - 1


def describe_parameters(node, table: Mapping[str, Param]) -> None:
    """Give every declared netmrac parameter of ``node`` its descriptor from its node's
    :class:`~netmrac.model.params.Param` table (``PARAMETERS`` of the node's params module).

    Each becomes read-only (it defines the run; the node reads it once) with a description
    and, where it has bounds, a range (FloatingPointRange for a float, IntegerRange for an
    integer; an open bound is stated in the description). Called after validation, so every
    value is inside its range.
    """
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.parameter import Parameter

    for name, param in node.get_parameters_by_prefix("").items():
        if name in ROS_BUILTIN_PARAMETERS:
            continue
        doc = table.get(name, Param("(not a netmrac parameter)"))
        declared = node.describe_parameter(name)      # rclpy's own object: not changed
        descriptor = ParameterDescriptor(type=declared.type, description=doc.description,
                                         read_only=True)
        if doc.low is not None or doc.high is not None:
            if param.type_ == Parameter.Type.DOUBLE:
                descriptor.floating_point_range = [FloatingPointRange(
                    from_value=float(-sys.float_info.max if doc.low is None else doc.low),
                    to_value=float(sys.float_info.max if doc.high is None else doc.high),
                    step=0.0)]
            elif param.type_ == Parameter.Type.INTEGER:
                descriptor.integer_range = [IntegerRange(
                    from_value=-INT64_MAX if doc.low is None else int(doc.low),
                    to_value=INT64_MAX if doc.high is None else int(doc.high), step=1)]
        node.set_descriptor(name, descriptor)


MAX_PARAM_LIST = 4 * MAX_AGENTS + 16
"""Longest array in a ROS params file: a recorder's topics for MAX_AGENTS agents fit."""


PARAMS_FORMAT = ("a ROS 2 params file: <node name>: {ros__parameters: {name: value, ...}}, "
                 "arrays of one type")


def params_files(argv) -> list[str]:
    """The ``--params-file FILE`` arguments after ``--ros-args`` in ``argv``."""
    argv = list(sys.argv if argv is None else argv)
    files, ros = [], False
    for k, arg in enumerate(argv):
        if arg == "--ros-args":
            ros = True
        elif arg == "--" and ros:
            ros = False
        elif ros and arg == "--params-file" and k + 1 < len(argv):
            files.append(argv[k + 1])
    return files


def check_ros_args(argv) -> None:
    """Reject a missing, unparsable or non-ROS params file with one ConfigError line.

    rcl would raise RCLInvalidROSArgsError with a traceback; this names the file, the line
    (through netmrac's strict YAML reader, which also rejects duplicate keys) and what a params
    file must look like. Also runs rcl's own parser, whose extra rules (one type per array) are
    reported the same way.
    """
    from netmrac.base.yamlfile import read_yaml

    argv = list(sys.argv if argv is None else argv)
    for path in params_files(argv):
        data, _ = read_yaml(path, "ROS params")
        if not isinstance(data, dict) or not all(
                isinstance(sec, dict) and isinstance(sec.get("ros__parameters"), dict)
                for sec in data.values()):
            raise ConfigError(path, "(top level)", "is not a ROS 2 params file", PARAMS_FORMAT)
        for node, section in data.items():
            for key, value in section["ros__parameters"].items():
                if isinstance(value, list) and len(value) > MAX_PARAM_LIST:
                    raise ConfigError(path, f"{node}.{key}", f"has {len(value)} entries",
                                      f"at most {MAX_PARAM_LIST} (rcl's parser takes minutes "
                                      "over a longer array)")
    from rclpy.utilities import remove_ros_args
    try:
        remove_ros_args(argv)
    except Exception as exc:  # noqa: BLE001 - RCLInvalidROSArgsError and friends
        text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        text = text.split(", at /")[0].replace("Failed to parse ROS arguments: ", "")
        where = ", ".join(params_files(argv)) or "--ros-args"
        raise ConfigError(where, "", f"rejected by ROS: {text}", PARAMS_FORMAT) from None


def with_params_file(exc: NetmracError, argv) -> str:
    """The message of ``exc``, prefixed with the params file(s) when it is about ROS params."""
    text = str(exc)
    if isinstance(exc, ConfigError) and exc.source.startswith("ros-params"):
        files = params_files(argv)
        if files:
            text = f"{', '.join(files)}: {text}"
    return text


def build_nodes(make_nodes: Callable[[], list], argv) -> list:
    """``make_nodes()``; rclpy's refusal of a parameter it cannot type becomes one line.

    A params file entry that is an empty list or null has no ROS type, and rclpy's automatic
    declaration raises a bare ValueError for it (without naming it): name it here.
    """
    try:
        return make_nodes()
    except ValueError as exc:
        if "PARAMETER_NOT_SET" not in str(exc):
            raise
        raise ConfigError("ros-params", _untyped_parameter(argv) or "(a parameter)",
                          "is an empty list or null, which a ROS params file cannot type",
                          "values, or leave it out (an optional list left out is empty)") \
            from None


def _untyped_parameter(argv) -> str | None:
    """The first ``ros__parameters`` key of the params files in ``argv`` that is [] or null."""
    for path in params_files(argv):
        try:
            data = parse_yaml(read_input_text(path, "params"), path)
        except NetmracError:
            continue
        for section in (data or {}).values() if isinstance(data, dict) else ():
            params = section.get("ros__parameters", {}) if isinstance(section, dict) else {}
            for key, value in (params.items() if isinstance(params, dict) else ()):
                if value is None or value == []:
                    return str(key)
    return None
