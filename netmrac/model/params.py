"""Typed, validated access to a node's ROS parameters (agent, leader, recorder alike)."""
from __future__ import annotations

from typing import Any, Mapping

from netmrac.base.errors import ConfigError, quote
from netmrac.base.yamlfile import check_number, check_numbers
from netmrac.model.validate import check_kind, check_list


class ParamReader:
    """Typed access to a node's ROS parameters; every rejection is one line naming the key.

    ``known`` lists every parameter the node takes (a typo is an error, not ignored);
    ``optional_lists`` are arrays a params file leaves out when empty.
    """

    def __init__(self, params: Mapping[str, Any], source: str, known, *,
                 optional_lists=(), doc: str = "the node's params module"):
        self.params, self.source, self.doc = params, source, doc
        self.optional_lists = tuple(optional_lists)
        unknown = sorted(set(params) - set(known))
        if unknown:
            raise ConfigError(source, unknown[0], "is not a known parameter",
                              ", ".join(sorted(known)))

    def get(self, key: str) -> Any:
        if key in self.optional_lists and key not in self.params:
            return []
        if key not in self.params:
            raise ConfigError(self.source, key, "is missing", f"see {self.doc}")
        return self.params[key]

    def num(self, key: str, **bounds) -> float:
        """A finite number within ``bounds`` (``low``, ``high``, ``low_open``)."""
        return check_number(self.get(key), self.source, key, **bounds)

    def list(self, key: str) -> list:
        """A list parameter; a scalar or text where a list belongs is one ConfigError line."""
        return check_list(self.get(key), self.source, key)

    def numbers(self, key: str, min_len: int = 1) -> list[float]:
        """A list of at least ``min_len`` finite numbers."""
        return check_numbers(self.list(key), self.source, key, min_len=min_len)

    def integer(self, key: str, low: int, high: int | None = None) -> int:
        """An integer in ``low..high`` (no upper bound when ``high`` is None)."""
        value = self.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value < low or (
                high is not None and value > high):
            raise ConfigError(self.source, key, f"is {quote(value)}",
                              f"an integer >= {low}" if high is None
                              else f"an integer in {low}..{high}")
        return value

    def choice(self, key: str, choices) -> str:
        """One of ``choices``."""
        return check_kind(self.get(key), self.source, key, tuple(choices))
