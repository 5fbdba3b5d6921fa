"""``netmrac info BAG``: what ``ros2 bag info`` prints, plus the run the bag recorded.

Files, size, storage, duration, start and end (over the log times), the message count and per
topic its type, count and serialization format -- for any rosbag2 bag netmrac can open (its own
MCAP reader, or ``rosbags`` for sqlite3, split and compressed bags). Then the run: scenario,
graph, m, mode, rounds, and whether it is complete or why not (the recorder's end record);
a bag without run files is said to be one.
"""
from __future__ import annotations

import json
import os
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from netmrac.base.errors import ConfigError
from netmrac.base.files import read_input_bytes, size_text
from netmrac.base.yamlfile import parse_yaml


@dataclass
class TopicLine:
    topic: str
    type: str
    count: int
    serialization_format: str = "cdr"


@dataclass
class BagInfo:
    """What :func:`bag_info` found (``run`` is None for a bag without netmrac run files)."""

    path: str
    files: list[str]
    size_bytes: int
    storage: str
    ros_distro: str
    start_ns: int | None
    end_ns: int | None
    messages: int
    topics: list[TopicLine] = field(default_factory=list)
    run: dict[str, Any] | None = None

    @property
    def duration_ns(self) -> int | None:
        return None if self.start_ns is None or self.end_ns is None else \
            self.end_ns - self.start_ns

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["duration_ns"] = self.duration_ns
        return out


def _metadata(bag_dir: Path) -> dict[str, Any]:
    """``rosbag2_bagfile_information`` of ``bag_dir/metadata.yaml`` ({} if absent or odd)."""
    meta = bag_dir / "metadata.yaml"
    if not meta.is_file():
        return {}
    try:
        data = parse_yaml(read_input_bytes(meta, "bag metadata").decode("utf-8"), str(meta))
    except (ConfigError, UnicodeDecodeError):
        return {}
    info = data.get("rosbag2_bagfile_information") if isinstance(data, dict) else None
    return info if isinstance(info, dict) else {}


def _int(value: Any) -> int | None:
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def _nested(info: dict, key: str, sub: str) -> int | None:
    value = info.get(key)
    return _int(value.get(sub)) if isinstance(value, dict) else None


def _span_of_messages(bag) -> tuple[int | None, int | None]:
    """First and last log time, from the MCAP summary or by reading the messages."""
    low = high = None
    for message in bag.messages():
        t = message.log_time_ns
        low = t if low is None or t < low else low
        high = t if high is None or t > high else high
    return low, high


def bag_info(path: str | os.PathLike[str]) -> BagInfo:
    """Read what ``ros2 bag info`` shows, and the run, from bag ``path``.

    Raises
    ------
    ConfigError
        ``path`` is not a rosbag2 bag netmrac can read (one line).
    """
    from netmrac.bag.reader import McapBag, open_bag

    bag = open_bag(path, require_netmrac=False)
    source = Path(path)
    bag_dir = source if source.is_dir() else source.parent
    meta = _metadata(bag_dir) if source.is_dir() else {}
    if source.is_dir():
        names = meta.get("relative_file_paths")
        files = [str(n) for n in names] if isinstance(names, list) else sorted(
            p.name for p in bag_dir.iterdir() if p.suffix in (".mcap", ".db3"))
    else:
        files = [source.name]
    size = sum((bag_dir / f).stat().st_size for f in files if (bag_dir / f).is_file())
    storage = str(meta.get("storage_identifier") or
                  ("mcap" if isinstance(bag, McapBag) else bag.storage.split()[-1]))
    start = _nested(meta, "starting_time", "nanoseconds_since_epoch")
    duration = _nested(meta, "duration", "nanoseconds")
    end = None if start is None or duration is None else start + duration
    if start is None or end is None:
        start, end = _span_of_messages(bag)
    formats = {}
    for entry in meta.get("topics_with_message_count") or []:
        tm = entry.get("topic_metadata") if isinstance(entry, dict) else None
        if isinstance(tm, dict) and isinstance(tm.get("name"), str):
            formats[tm["name"]] = str(tm.get("serialization_format") or "cdr")
    topics = [TopicLine(t.topic, t.msg_type, t.message_count, formats.get(t.topic, "cdr"))
              for t in bag.topics.values()]
    return BagInfo(path=str(path), files=files, size_bytes=size, storage=storage,
                   ros_distro=str(meta.get("ros_distro") or ""), start_ns=start, end_ns=end,
                   messages=sum(t.count for t in topics), topics=topics, run=_run(bag))


def _run(bag) -> dict[str, Any] | None:
    """The run a netmrac bag recorded: run info, scenario and graph names, the end record."""
    from netmrac.analysis import bag_checks as checks
    from netmrac.bag.end_record import read_end_record

    try:
        info = checks.run_info(bag)
    except ConfigError as exc:
        return {"problem": str(exc)}
    attachments = bag.attachments()
    if not info and not attachments:
        return None
    run = {k: info[k] for k in ("scenario", "graph", "m", "mode", "rounds", "duration",
                                "delta", "dt", "tuner", "error_form", "group", "processes")
           if k in info}
    run["attachments"] = sorted(attachments)
    ending = read_end_record(bag)
    if ending is not None:
        run["end"] = {"reason": ending.reason, "round": ending.round,
                      "planned_rounds": ending.planned_rounds, "complete": ending.complete}
    return run


def _stamp(ns: int | None) -> str:
    """``Jan  1 1970 00:00:04.000000000 (4.000000000)``, as ``ros2 bag info`` prints a time."""
    if ns is None:
        return "-"
    sec, frac = divmod(int(ns), 1_000_000_000)
    local = time.strftime("%b %e %Y %H:%M:%S", time.localtime(sec))
    return f"{local}.{frac:09d} ({sec}.{frac:09d})"


def _seconds(ns: int | None) -> str:
    if ns is None:
        return "-"
    sec, frac = divmod(int(ns), 1_000_000_000)
    return f"{sec}.{frac:09d}s"


def run_lines(run: dict[str, Any] | None) -> list[str]:
    """The run part: what ran, and complete or why not."""
    if run is None:
        return ["not a netmrac run (no run info or run files attached): netmrac analyze BAG "
                "--scenario FILE reads its netmrac topics"]
    if "problem" in run:
        return [f"run info unreadable: {run['problem']}"]
    what = f"scenario {run.get('scenario', '?')}, graph {run.get('graph', '?')}, m = " \
           f"{run.get('m', '?')}, {run.get('mode', '?')} mode"
    if "tuner" in run:
        what += f", tuner {run['tuner']}"
    lines = [what]
    if "rounds" in run:
        lines.append(f"{run['rounds']} rounds planned (T = {run.get('duration', '?')} s, "
                     f"delta = {run.get('delta', '?')} s, dt = {run.get('dt', '?')} s)")
    end = run.get("end")
    if end is None:
        lines.append("completion unknown: no end record (the recorder did not close the bag)")
    elif end["complete"]:
        lines.append(f"complete: rounds 0..{end['round']} of {end['planned_rounds']} recorded "
                     f"({end['reason']})")
    else:
        lines.append(f"incomplete: ended at round {end['round']} of {end['planned_rounds']}: "
                     f"{end['reason']}")
    lines.append("attached: " + (", ".join(run["attachments"]) or "nothing"))
    return lines


def render_info(info: BagInfo) -> str:
    """The text of ``netmrac info``: ``ros2 bag info``'s layout, then ``Run:``."""
    pad = " " * 19
    out = [f"{'Files:':<19}{info.files[0] if info.files else '-'}"]
    out += [pad + f for f in info.files[1:]]
    out += [f"{'Bag size:':<19}{size_text(info.size_bytes)}",
            f"{'Storage id:':<19}{info.storage}"]
    if info.ros_distro:
        out.append(f"{'ROS Distro:':<19}{info.ros_distro}")
    out += [f"{'Duration:':<19}{_seconds(info.duration_ns)}",
            f"{'Start:':<19}{_stamp(info.start_ns)}",
            f"{'End:':<19}{_stamp(info.end_ns)}",
            f"{'Messages:':<19}{info.messages}"]
    for k, t in enumerate(info.topics):
        label = "Topic information: " if k == 0 else pad
        out.append(f"{label}Topic: {t.topic} | Type: {t.type} | Count: {t.count} | "
                   f"Serialization Format: {t.serialization_format}")
    if not info.topics:
        out.append("Topic information: ")
    for k, line in enumerate(run_lines(info.run)):
        out.append(f"{'Run:' if k == 0 else '':<19}{line}")
    return "\n".join(out)


def info_json(info: BagInfo) -> str:
    return json.dumps(info.to_dict(), indent=2)
