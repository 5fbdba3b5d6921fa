"""A node's ROS parameters, declared once per node and read with the scenario's validators.

Each node's params module (``netmrac.agent.params``, ``netmrac.leader.params``,
``netmrac.bag.recorder_params``) holds one table ``PARAMETERS`` of :class:`Param`: the keys a
params file may hold, what ``ros2 param describe`` says of each (netmrac.node.parameters)
and the bounds its reader enforces (:class:`ParamReader` takes a key's bounds from the table;
the shared validators use the same constants, and ``tests/agent/test_params_tables.py``
checks that every declared bound is enforced).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from netmrac.base.errors import ConfigError, quote
from netmrac.base.yamlfile import check_number, check_numbers
from netmrac.model.validate import check_kind, check_list


@dataclass(frozen=True)
class Param:
    """One ROS parameter of a netmrac node, declared once.

    ``description`` is what ``ros2 param describe`` shows (every netmrac parameter is
    read-only); ``low``/``high`` bound a number (``low_open``: strictly above ``low``), shown as
    the parameter's range and enforced by its reader; ``optional``: a params file may leave it
    out (an empty list, which a params file cannot hold, or a value with a default).
    """

    description: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    optional: bool = False

    @property
    def bounds(self) -> dict:
        """The keyword bounds of :func:`netmrac.base.yamlfile.check_number`."""
        out: dict = {}
        if self.low is not None:
            out.update(low=self.low, low_open=self.low_open)
        if self.high is not None:
            out["high"] = self.high
        return out


def shared_parameters() -> dict[str, Param]:
    """The parameters every stepping node (agent and leader) declares the same way: the mode and
    the timeline. One declaration; each node's table adds them (``**shared_parameters()``)."""
    from netmrac.model.defaults import MAX_DT, MAX_ROUNDS

    return {
        "mode": Param("sync (lockstep rounds) | realtime (wall-clock timer at 1/delta)"),
        "timing.dt": Param("RK4 step in s, > 0", 0.0, MAX_DT, low_open=True),
        "timing.delta": Param("communication period Delta in s, a multiple of timing.dt", 0.0,
                              low_open=True),
        "timing.rounds": Param("rounds K of the run (T = K delta)", 1, MAX_ROUNDS),
    }


class ParamReader:
    """Typed access to a node's ROS parameters; every rejection is one line naming the key.

    ``table`` is the node's :class:`Param` table: a key outside it is an error (a typo is not
    ignored), an ``optional`` list may be left out (empty), and :meth:`num` and
    :meth:`integer` take a key's bounds from it unless given.
    """

    def __init__(self, params: Mapping[str, Any], source: str, table: Mapping[str, Param], *,
                 doc: str = "the node's params module"):
        self.params, self.source, self.doc, self.table = params, source, doc, table
        unknown = sorted(set(params) - set(table))
        if unknown:
            raise ConfigError(source, unknown[0], "is not a known parameter",
                              ", ".join(sorted(table)))

    def get(self, key: str) -> Any:
        if key not in self.params and self.table[key].optional:
            return []
        if key not in self.params:
            raise ConfigError(self.source, key, "is missing", f"see {self.doc}")
        return self.params[key]

    def num(self, key: str, **bounds) -> float:
        """A finite number within ``bounds`` (``low``, ``high``, ``low_open``; default: the
        table's)."""
        return check_number(self.get(key), self.source, key, **(bounds or self.table[key].bounds))

    def list(self, key: str) -> list:
        """A list parameter; a scalar or text where a list belongs is one ConfigError line."""
        return check_list(self.get(key), self.source, key)

    def numbers(self, key: str, min_len: int = 1) -> list[float]:
        """A list of at least ``min_len`` finite numbers."""
        return check_numbers(self.list(key), self.source, key, min_len=min_len)

    def integer(self, key: str, low: int | None = None, high: int | None = None) -> int:
        """An integer in ``low..high`` (default: the table's bounds; no upper bound when
        ``high`` is None)."""
        if low is None:
            param = self.table[key]
            low = int(param.low) if param.low is not None else -2 ** 63
            high = None if param.high is None else int(param.high)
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
