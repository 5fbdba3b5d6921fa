"""A distributed run from start to kept results: what ``netmrac launch`` and ``nm.launch`` do.

:func:`launch_and_keep` runs the scenario (:func:`netmrac.launch.run.launch`), reads the bag
back (:func:`netmrac.launch.summary.run_summary`) and keeps the results in the run folder:

* ``summary.json`` -- exit status, why the run ended (the bag's end record, the failed node),
  the norms report of ``simulate --json``, the step metrics, what was printed;
* ``summary.md`` -- the same for a reader: status, the run line, the tables in Markdown.

The command prints the summary's lines; the Python API returns the trajectory. One code path.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from netmrac.base.files import write_file
from netmrac.launch.run import LaunchOptions, LaunchResult, launch
from netmrac.launch.summary import RunSummary, run_summary
from netmrac.sim.report import describe, norms_table

SUMMARY_JSON = "summary.json"
SUMMARY_MD = "summary.md"
STATUS = {0: "finished", 1: "failed", 130: "interrupted"}


@dataclass
class LaunchOutcome:
    """A launched run and what was kept of it (``summary.trajectory`` is None without a bag)."""

    result: LaunchResult
    summary: RunSummary
    record: dict

    @property
    def trajectory(self):
        return None if self.summary.run is None else self.summary.run.trajectory


def quiet_echo(line: str) -> bool:
    """The node lines ``-q`` (or ``progress=None``) still shows: errors, warnings and
    tracebacks (every line stays in ``logs/<node>.log``)."""
    low = line.lower()
    return "error" in low or "warning" in low or "traceback" in low


def launch_and_keep(scenario, opts: LaunchOptions) -> LaunchOutcome:
    """Launch ``scenario``, read its bag, write ``summary.json`` and ``summary.md`` beside it."""
    result = launch(scenario, opts)
    summary = run_summary(result.bag, result.wall_s)
    record = summary_record(scenario, opts, result, summary)
    traj = None if summary.run is None else summary.run.trajectory
    if traj is not None:
        traj.meta["run_dir"] = str(result.run_dir)
    write_file(result.run_dir / SUMMARY_JSON, json.dumps(_finite(record), indent=2) + "\n",
               option="--out")
    write_file(result.run_dir / SUMMARY_MD, summary_markdown(record, summary), option="--out")
    return LaunchOutcome(result, summary, record)


def _ending(summary: RunSummary, result: LaunchResult) -> dict[str, Any]:
    """Why the run ended: the bag's end record, else what the launcher saw."""
    from netmrac.bag.end_record import read_end_record

    record = read_end_record(result.bag) if (result.bag / "metadata.yaml").exists() or \
        any(result.bag.glob("*.mcap")) else None
    ended: dict[str, Any] = {}
    if record is not None:
        ended = {"reason": record.reason, "round": record.round,
                 "planned_rounds": record.planned_rounds, "complete": record.complete}
    elif summary.run is not None and summary.run.rounds:
        rounds = summary.run.rounds
        ended = {"round": rounds.get("recorded"), "planned_rounds": rounds.get("planned"),
                 "complete": bool(rounds.get("complete"))}
    if result.failures:
        ended["failures"] = [str(name) for name, _code in result.failures]
        ended["failure"] = result.failure
        ended.setdefault("reason", f"failed: {result.failures[0][0]}")
    if result.code == 130:
        ended.setdefault("reason", "interrupted")
    ended.setdefault("reason", "finished" if result.code == 0 else "unknown (no end record)")
    return ended


def summary_record(scenario, opts: LaunchOptions, result: LaunchResult,
                   summary: RunSummary) -> dict[str, Any]:
    """The content of ``summary.json``."""
    traj = None if summary.run is None else summary.run.trajectory
    record: dict[str, Any] = {
        "run": result.run_dir.name, "bag": "bag", "scenario": scenario.name,
        "scenario_source": scenario.source, "graph": scenario.graph.name, "m": scenario.m,
        "mode": opts.mode, "group": opts.group, "domain_id": result.domain_id,
        "exit_code": result.code, "status": STATUS.get(result.code, "failed"),
        "ended": _ending(summary, result), "wall_s": round(result.wall_s, 3),
        "samples": None if traj is None else len(traj.t),
        "rounds": None if summary.run is None else summary.run.rounds,
        "norms": summary.report, "step_info": None, "problem": summary.problem,
        "warnings": list(summary.warnings), "printed": "\n".join(summary.lines).strip("\n"),
    }
    if traj is not None:
        try:
            record["step_info"] = traj.step_info()
        except Exception:  # noqa: BLE001 - metrics of an odd run must not lose the summary
            record["step_info"] = None
    return record


def summary_markdown(record: dict[str, Any], summary: RunSummary) -> str:
    """``summary.md``: status, why the run ended, the run line and the tables in Markdown."""
    ended = record["ended"]
    lines = [f"# {record['run']}", "",
             f"- status: **{record['status']}** (exit code {record['exit_code']})",
             f"- ended: {ended.get('reason')}" + (
                 f" at round {ended['round']} of {ended['planned_rounds']}"
                 if "round" in ended else ""),
             f"- scenario: {record['scenario']} ({record['scenario_source']}), graph "
             f"{record['graph']}, m = {record['m']}, {record['mode']} mode",
             f"- wall time: {record['wall_s']:.1f} s, ROS_DOMAIN_ID {record['domain_id']}"]
    if record["samples"] is not None:
        lines.append(f"- bag: `bag/` ({record['samples']} samples)")
    if summary.problem:
        lines += ["", f"**No table:** {summary.problem}"]
    if summary.report is not None and summary.run is not None:
        lines += ["", describe(summary.run.trajectory.meta), "",
                  "## Norms (consensus error e and tracking error y - y_l)", "",
                  norms_table(summary.report, markdown=True)]
    if record.get("step_info"):
        from netmrac.sim.metrics import step_info_table

        lines += ["", "## Step response of y_i against y_l", "",
                  step_info_table(record["step_info"], markdown=True)]
    extra = [line for line in summary.lines if line.startswith(("realtime:", "impairment"))]
    if extra:
        lines += [""] + [f"- {line}" for line in extra]
    if summary.warnings:
        lines += ["", "## Warnings", ""] + [f"- {w}" for w in summary.warnings]
    return "\n".join(lines) + "\n"


def _finite(value: Any) -> Any:
    """JSON-safe: inf/NaN become None (JSON has no such numbers)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {str(k): _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        try:
            return _finite(value.item())
        except (TypeError, ValueError):
            return str(value)
    if isinstance(value, Path):
        return str(value)
    return value
