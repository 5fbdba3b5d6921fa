"""What a finished run reports about its bag: norms table, realtime misses and ages, losses.

``netmrac launch`` (and ``scripts/launch.py``) prints :func:`run_summary` after the nodes have
stopped: the bag is read back with :func:`netmrac.analysis.bag_trajectory.load_run`, so the
table is the one ``netmrac analyze`` would print for it.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from netmrac.analysis.bag_trajectory import load_run
from netmrac.base.errors import ConfigError
from netmrac.sim.report import describe, norms_report, norms_table


@dataclass
class RunSummary:
    """The summary of one run.

    ``lines`` go to stdout; ``warnings`` are the reader's warnings (e.g. a bag cut off by a
    crash); ``problem`` says why there is no table (no bag, or a bag that cannot be analysed).
    """

    lines: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    problem: str | None = None
    run: Any = None          # the RecordedRun read back (None: no table)
    report: dict | None = None   # norms_report of its trajectory


def run_summary(bag: Path, wall_s: float) -> RunSummary:
    """Summarise the run recorded in ``bag`` that took ``wall_s`` s of wall time.

    Parameters
    ----------
    bag : Path
        The run's bag directory (``<run>/bag``).
    wall_s : float
        Wall-clock duration of the run, printed beside the sample count.

    Returns
    -------
    RunSummary
        The norms table (and realtime / impairment lines when the bag has them), or only a
        ``problem`` when no bag was written or it cannot be analysed.
    """
    bag = Path(bag)
    out = RunSummary()
    if not (bag / "metadata.yaml").exists() and not any(bag.glob("*.mcap")):
        out.problem = f"no bag was written in {bag}"
        return out
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            run = load_run(bag)
        out.warnings += [str(w.message) for w in caught]
    except ConfigError as exc:
        out.problem = f"the bag cannot be analysed: {exc}"
        return out
    traj = run.trajectory
    out.run, out.report = run, norms_report(traj)
    out.lines += [f"\nbag: {bag}  ({len(traj.t)} samples, wall {wall_s:.1f} s)",
                  describe(traj.meta), norms_table(out.report)]
    if "missed" in traj.extra:
        out.lines.append(_realtime_line(traj.extra))
    if "drops" in traj.extra:
        lost = {f"{i}<-{src}": int(v[-1]) for i, per in traj.extra["drops"].items()
                for src, v in per.items()}
        out.lines.append("impairment layer: messages lost per link " + ", ".join(
            f"{link} {n}" for link, n in lost.items()))
    return out


def _realtime_line(extra: dict) -> str:
    """Missed deadlines per agent and the median / p99 age of the neighbour data used."""
    missed = extra["missed"][-1]
    ages = [a for per in extra["age"].values() for a in per.values()]
    flat = np.concatenate(ages) if ages else np.zeros(1)
    return (f"realtime: missed deadlines per agent {missed.astype(int).tolist()}, neighbour "
            f"data age median {np.median(flat) * 1e3:.2f} ms, p99 "
            f"{np.percentile(flat, 99) * 1e3:.2f} ms")
