"""``--set section.key=value``: a scenario field changed on the command line, checked as in a file.

``tuner.gamma=2.0``, ``tuner.kind=ht2``, ``timing.dt=5e-4``, ``reference={kind: sine,
amplitude: 2, frequency_hz: 0.5}``, ``plants.agents.3.num=[1, 5]``,
``impairments.links.3<-2.drop=0.5``. The value is YAML (a number, a word, a flow list or
mapping), read by the strict reader of scenario files; the key is the dotted path of the
field in the file. The scenario is then rebuilt by :meth:`Scenario.with_`, so the file's
validators decide, and a bad key or value is one line naming the ``--set`` and what is allowed.
"""
from __future__ import annotations

import copy
from typing import Any, Iterable

from netmrac.base.errors import ConfigError, quote
from netmrac.base.yamlfile import parse_yaml
from netmrac.model.scenario import CHANGED_WITH_SET, TOP_KEYS, _plain

SHORTHANDS = {"plants": ("paper", {"default": "paper"}), "impairments": ("none", {})}
"""Sections whose one-word form stands for a mapping that a ``--set`` can go into."""


def parse_setting(text: str) -> tuple[list[Any], Any]:
    """``"tuner.gamma=2.0"`` -> (``["tuner", "gamma"]``, ``2.0``); one ConfigError line if bad."""
    option = f"--set {quote(text)}"
    key, eq, raw = str(text).partition("=")
    key = key.strip()
    if not eq or not key:
        raise ConfigError(option, "", "is not KEY=VALUE",
                          "section.key=value, e.g. tuner.gamma=2.0 or timing.duration=5")
    parts = key.split(".")
    if any(not p.strip() for p in parts):
        raise ConfigError(option, "", f"the key {quote(key)} has an empty part",
                          "dotted names such as tuner.gamma or plants.agents.3.num")
    value = parse_yaml(raw, option) if raw.strip() else None
    if value is None:
        raise ConfigError(option, key, "has no value", "a YAML value after '=', e.g. 2.0, ht2, "
                          "[1, 5] or {kind: step, amplitude: 1}")
    return [int(p) if p.strip().isdigit() else p.strip() for p in parts], value


def apply_settings(scenario, settings: Iterable[str]):
    """``scenario`` with every ``--set`` of ``settings`` applied in order, then validated once
    (so ``plants.agents.2.num=...`` and ``plants.agents.2.den=...`` may come together); an
    error names the ``--set`` whose key it is about."""
    settings = list(settings)
    if not settings:
        return scenario
    data = copy.deepcopy(scenario.data)
    keys = []
    for text in settings:
        path, value = parse_setting(text)
        option = f"--set {quote(text)}"
        top = path[0]
        if top == "graph":
            raise ConfigError(option, "graph", "cannot be set here",
                              "--graph FILE (a graph file or a shipped graph name)")
        if top not in TOP_KEYS:
            raise ConfigError(option, str(top), "is not a scenario section",
                              ", ".join(k for k in TOP_KEYS if k != "graph"))
        data[top] = _plain(_with_value(data.get(top), path, 1, value, option), option)
        keys.append((".".join(map(str, path)), option))
    try:
        return scenario._rebuilt(data, how=CHANGED_WITH_SET)
    except ConfigError as exc:
        raise ConfigError(_culprit(keys, exc.field), exc.field, exc.problem, exc.allowed) \
            from None


def _culprit(keys: list[tuple[str, str]], field: str) -> str:
    """The ``--set`` an error about ``field`` is about: the last whose key is ``field`` or
    lies above or below it; else every ``--set`` given."""
    def related(key: str) -> bool:
        return field == key or field.startswith(key + ".") or field.startswith(key + "[") \
            or key.startswith(field + ".")

    hits = [option for key, option in keys if related(key)]
    return hits[-1] if hits else " ".join(option for _, option in keys)


def _with_value(current: Any, path: list, depth: int, value: Any, option: str) -> Any:
    """``current`` with ``path[depth:]`` set to ``value`` (mappings made where missing)."""
    if depth == len(path):
        return value
    if depth == 1 and path[0] in SHORTHANDS and current == SHORTHANDS[path[0]][0]:
        current = copy.deepcopy(SHORTHANDS[path[0]][1])
    if current is None:
        current = {}
    if not isinstance(current, dict):
        where = ".".join(map(str, path[:depth]))
        raise ConfigError(option, where, f"is {quote(current)}, not a mapping, so "
                          f"{'.'.join(map(str, path))} cannot be set",
                          f"--set {where}=VALUE (the whole field)")
    key = path[depth]
    current[key] = _with_value(current.get(key), path, depth + 1, value, option)
    return current
