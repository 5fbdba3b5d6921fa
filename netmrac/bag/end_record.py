"""How a recording ended: the ``netmrac-end.json`` attachment the recorder writes on closing.

A bag that is finalised tells why its run ended and at which round, so that a run cut short (a
stopped or dying launcher, a failed node) is never mistaken for a complete one::

    {"reason": "the launcher got SIGHUP", "round": 1902, "planned_rounds": 6000,
     "complete": false}

``round`` is the last round the recorder holds completely (sync mode) or the last round it
saw (realtime mode); ``complete`` is ``round >= planned_rounds``. :func:`read_end_record`
returns None for a bag without the record (older bags, a recorder that was SIGKILLed).
"""
from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass

from netmrac.bag.reader import Bag, open_bag
from netmrac.bag.writer import BagWriter
from netmrac.base.errors import ConfigError
from netmrac.model.defaults import MAX_ROUNDS
from netmrac.base.yamlfile import parse_json

END_ATTACHMENT = "netmrac-end.json"
JSON_MEDIA_TYPE = "application/json"
FINISHED = "finished"
"""The ``reason`` of a run that ended on its own with every round recorded."""


@dataclass(frozen=True)
class EndRecord:
    """Why and when a recording ended.

    Attributes
    ----------
    reason : str
        ``"finished"``, or words such as ``"the launcher got SIGHUP"``, ``"launcher died
        (parent-death signal)"``, ``"failed: recorder: round 12 incomplete ..."``.
    round : int
        Last round recorded (-1: none).
    planned_rounds : int
        Rounds the run was planned for (K = duration / Delta).
    complete : bool
        Every planned round was recorded.
    """

    reason: str
    round: int
    planned_rounds: int
    complete: bool

    @property
    def early(self) -> bool:
        """The run ended before its planned last round."""
        return not self.complete


def write_end_record(writer: BagWriter, reason: str, last_round: int,
                     planned_rounds: int) -> EndRecord:
    """Attach the end record to a bag being written (call just before ``writer.close()``)."""
    record = EndRecord(str(reason), int(last_round), int(planned_rounds),
                       int(last_round) >= int(planned_rounds))
    writer.add_attachment(END_ATTACHMENT, json.dumps(asdict(record)).encode("utf-8"),
                          JSON_MEDIA_TYPE)
    return record


def read_end_record(path: str | os.PathLike[str] | Bag) -> EndRecord | None:
    """The end record of a bag, or None if it has none (or it cannot be read).

    Parameters
    ----------
    path : path or Bag
        A bag directory, an ``.mcap`` file, or an opened :class:`~netmrac.bag.reader.Bag`.
    """
    try:
        bag = path if isinstance(path, Bag) else open_bag(path)
        data = bag.attachments().get(END_ATTACHMENT)
    except Exception:  # noqa: BLE001 - an unreadable bag simply has no end record
        return None
    if data is None:
        return None
    try:
        raw = parse_json(data.decode("utf-8"), END_ATTACHMENT)
        record = EndRecord(str(raw["reason"])[:200], int(raw["round"]),
                           int(raw["planned_rounds"]), bool(raw["complete"]))
        if not 0 <= record.round <= MAX_ROUNDS or not 0 < record.planned_rounds <= MAX_ROUNDS:
            return None               # not what a recorder writes: no record to report
        return record
    except (ConfigError, ValueError, KeyError, TypeError, OverflowError, UnicodeDecodeError):
        return None
