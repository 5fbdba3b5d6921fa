"""What ``scripts/analyze.py`` reports for a bag: norms, final gains beside theta*, run metadata.

:func:`analyse_bag` reads one bag (:func:`~netmrac.analysis.bag_trajectory.load_run`), cuts the
time window and builds a JSON-ready report of the same shape as ``simulate.py --json``
(:func:`netmrac.sim.report.norms_report`: ``network``, ``agents``, ``tracking``, ``meta``) plus
``complete`` and ``rounds`` (the last round every topic holds against the planned one),
``theta`` (final gains and theta* per agent) and, for realtime runs, ``realtime`` (missed
deadlines and input ages). The table functions turn reports into rows that :func:`render`
prints as aligned text, Markdown or CSV.
"""
from __future__ import annotations

import csv
import io
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from netmrac.bag import BagContentWarning, TruncatedBagWarning
from netmrac.base.errors import ConfigError
from netmrac.model.scenario import Scenario
from netmrac.sim.report import NORM_KEYS, describe, format_rows, norms_report
from netmrac.sim.trajectory import Trajectory

from netmrac.analysis.bag_checks import RunInfoMismatchWarning
from netmrac.analysis.bag_trajectory import IncompleteRunWarning, load_run

FORMATS = ("text", "md", "csv")
READ_WARNINGS = (TruncatedBagWarning, BagContentWarning, IncompleteRunWarning,
                 RunInfoMismatchWarning)
"""What reading a bag may warn about; :func:`analyse_bag` collects these."""
Cell = str | int | float | None
Table = tuple[list[str], list[list[Cell]]]

NORM_HEAD = [f"{signal}: {key}" for signal in ("e", "y-y_l") for key in NORM_KEYS]
THETA_DIST = "dist(theta(T),theta*)"     # Euclidean; no '|' (it would split Markdown cells)
COMPARISON_KEYS = ["bag", "graph", "mode", "tuner", "T [s]", "e: l2", "e: linf", "e: l2_sampled",
                   "y-y_l: l2"]
"""The columns of the default comparison table (all of them with ``wide``)."""
TABLE_WIDTH = 120
"""Characters the default text comparison table fits in (long bag names are shortened)."""


@dataclass
class Analysis:
    """One analysed bag.

    Attributes
    ----------
    label : str
        Short name of the bag (run folder name for ``<run>/bag``), unique among the bags.
    report : dict
        JSON-ready report (see the module docstring).
    trajectory : Trajectory
        The analysed samples (the time window only).
    theta_star : ndarray
        (m, p) theta* of each agent, NaN where the plant has none.
    warnings : list of str
        Warnings issued while reading (cut-off file, incomplete rounds).
    """

    label: str
    report: dict[str, Any]
    trajectory: Trajectory
    theta_star: np.ndarray
    warnings: list[str] = field(default_factory=list)


def analyse_bag(path: str | os.PathLike[str], t0: float | None = None,
                t1: float | None = None, label: str | None = None, *,
                scenario: str | os.PathLike[str] | None = None,
                graph: str | os.PathLike[str] | None = None) -> Analysis:
    """Read bag ``path`` and report on its samples with ``t0 <= t <= t1``.

    ``scenario`` and ``graph`` (files) supply or override the bag's run files
    (:func:`~netmrac.analysis.bag_trajectory.load_run`).

    Raises
    ------
    ConfigError
        The path is not a bag with netmrac topics, the scenario or graph do not match the
        recording, or the window holds no sample.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = load_run(path, scenario=scenario, graph=graph)
    notes = [str(w.message) for w in caught if issubclass(w.category, READ_WARNINGS)]
    for w in caught:
        if not issubclass(w.category, READ_WARNINGS):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    full = run.trajectory
    inside = bool(len(full.t)) and (t0 is None or t0 <= full.t[-1] + 1e-12) and (
        t1 is None or t1 >= full.t[0] - 1e-12)
    traj = window(full, t0, t1) if inside else None      # Trajectory.window checks the bounds
    if traj is None or not len(traj.t):
        span = f"[{_num(t0, '-inf')}, {_num(t1, 'inf')}] s"
        raise ConfigError(str(path), "", f"has no samples in the window {span} (it covers "
                          f"{full.t[0]:.6g}..{full.t[-1]:.6g} s)",
                          "--from/--to inside the recorded time")
    star = theta_star_matrix(run.scenario, traj)
    report = norms_report(traj)
    report["complete"] = run.rounds["complete"]
    report["rounds"] = {"recorded": run.rounds["recorded"], "planned": run.rounds["planned"]}
    report["theta"] = _theta_report(traj, star)
    if "missed" in full.extra:
        report["realtime"] = _realtime_report(full, traj)
    report["meta"].update(
        label=label or bag_label(path),
        layers={str(i): int(q) for i, q in zip(traj.agent_ids, traj.layers)},
        window={"from": float(traj.t[0]), "to": float(traj.t[-1]), "samples": len(traj.t)},
        warnings=notes)
    return Analysis(report["meta"]["label"], report, traj, star, notes)


def window(traj: Trajectory, t0: float | None, t1: float | None) -> Trajectory:
    """:meth:`Trajectory.window`, also cutting per-agent dict signals (realtime ``age``)."""
    nested = {k: v for k, v in traj.extra.items() if isinstance(v, dict)}
    flat = Trajectory(**{**vars(traj), "extra": {k: v for k, v in traj.extra.items()
                                                 if k not in nested}})
    cut = flat.window(t0, t1)
    keep = np.isin(traj.t, cut.t)
    for name, per_agent in nested.items():
        cut.extra[name] = {i: {s: a[keep] for s, a in per.items()}
                           for i, per in per_agent.items()}
    return cut


def theta_star_matrix(scenario: Scenario | None, traj: Trajectory) -> np.ndarray:
    """(m, p) theta* of the trajectory's agents from the scenario; NaN where unknown."""
    star = np.full(traj.theta.shape[1:], np.nan)
    if scenario is not None:
        for col, i in enumerate(traj.agent_ids):
            known = scenario.agent(i).theta_star
            if known is not None and len(known) == star.shape[1]:
                star[col] = known
    return star


def bag_label(path: str | os.PathLike[str]) -> str:
    """Name of a bag: ``runs/<run>/bag`` -> ``<run>``; ``x/b/b_0.mcap`` -> ``b``; else its name."""
    p = Path(path).absolute()
    if p.suffix == ".mcap":
        if p.stem != f"{p.parent.name}_0":
            return p.stem
        p = p.parent
    return p.parent.name if p.name == "bag" and p.parent.name else p.name


def unique_labels(labels: list[str]) -> list[str]:
    """``labels`` with repeats numbered (``run``, ``run-2``, ...)."""
    seen: dict[str, int] = {}
    out = []
    for label in labels:
        seen[label] = seen.get(label, 0) + 1
        out.append(label if seen[label] == 1 else f"{label}-{seen[label]}")
    return out


# -- report parts ----------------------------------------------------------------------------

def _theta_report(traj: Trajectory, star: np.ndarray) -> dict[str, Any]:
    """Final gains theta_i(T) beside theta*_i and their distance, per agent."""
    final = traj.theta[-1]
    agents = {}
    for col, i in enumerate(traj.agent_ids):
        known = not np.isnan(star[col]).any()
        agents[str(i)] = {
            "final": final[col].tolist(),
            "star": star[col].tolist() if known else None,
            "error": float(np.linalg.norm(final[col] - star[col])) if known else None}
    return {"t": float(traj.t[-1]), "agents": agents}


def _realtime_report(full: Trajectory, traj: Trajectory) -> dict[str, Any]:
    """Missed deadlines within the window and input ages (ms) per agent and for the network."""
    first = int(np.searchsorted(full.t, traj.t[0]))
    missed_full = full.extra["missed"]
    before = missed_full[first - 1] if first > 0 else np.zeros(full.m)
    missed = traj.extra["missed"][-1] - before
    agents, every = {}, []
    for col, i in enumerate(traj.agent_ids):
        ages = {s: a * 1e3 for s, a in traj.extra["age"][i].items()}
        every += list(ages.values())
        agents[str(i)] = {"missed": int(missed[col]),
                          "age_ms": {s: _spread(a) for s, a in ages.items()},
                          "age_all_ms": _spread(np.concatenate(list(ages.values())))}
    return {"agents": agents, "network": {"missed": int(missed.sum()),
                                          "age_all_ms": _spread(np.concatenate(every))}}


def _spread(ms: np.ndarray) -> dict[str, float]:
    return {"median": float(np.median(ms)), "p99": float(np.percentile(ms, 99)),
            "max": float(np.max(ms))}


def _num(value: float | None, unset: str) -> str:
    return unset if value is None else f"{value:g}"


# -- tables ----------------------------------------------------------------------------------

def _norm_cells(report: dict[str, Any], key: str) -> list[Cell]:
    """The six norms of agent ``key`` (or ``"network"``): consensus error, then tracking."""
    e, t = ((report["network"], report["tracking"]["network"]) if key == "network" else
            (report["agents"][key], report["tracking"]["agents"][key]))
    return [e[k] for k in NORM_KEYS] + [t[k] for k in NORM_KEYS]


def norms_rows(report: dict[str, Any]) -> Table:
    """Per-agent (and network) norms of the consensus and tracking errors, with layer q."""
    layers = report["meta"]["layers"]
    rows = [[f"agent {i}", layers[i]] + _norm_cells(report, i) for i in report["agents"]]
    rows.append(["network", None] + _norm_cells(report, "network"))
    return ["", "q"] + NORM_HEAD, rows


def theta_rows(report: dict[str, Any]) -> Table:
    """Final gains theta_i(T) beside theta*_i (names of :mod:`netmrac.model.signals`:
    ``theta_r(T)``, ..., ``theta*_r``, ...)."""
    from netmrac.model.signals import gain_names, gain_suffixes

    agents = report["theta"]["agents"]
    p = len(next(iter(agents.values()))["final"])
    head = [""] + [f"{n}(T)" for n in gain_names(p)] + [
        f"theta*_{s}" for s in gain_suffixes(p)] + [
        THETA_DIST]
    rows = [[f"agent {i}"] + a["final"] + (a["star"] or [None] * p) + [a["error"]]
            for i, a in agents.items()]
    return head, rows


def realtime_rows(report: dict[str, Any]) -> Table:
    """Missed deadlines and input ages (all sources of an agent together), per agent."""
    head = ["", "missed", "age median [ms]", "age p99 [ms]", "age max [ms]"]
    rt = report["realtime"]
    rows = [[f"agent {i}", a["missed"]] + list(a["age_all_ms"].values())
            for i, a in rt["agents"].items()]
    rows.append(["network", rt["network"]["missed"]] + list(rt["network"]["age_all_ms"].values()))
    return head, rows


def agent_tables(report: dict[str, Any]) -> list[tuple[str, Table]]:
    """The tables of one bag, titled: norms, final gains, realtime (when present)."""
    tables = [("error norms", norms_rows(report)), (
        f"final gains theta_i(t = {report['theta']['t']:.6g} s) and theta*_i", theta_rows(report))]
    if "realtime" in report:
        tables.append(("realtime: missed deadlines and input ages", realtime_rows(report)))
    return tables


def joined(tables: list[tuple[str, Table]]) -> Table:
    """The tables of :func:`agent_tables` joined on their first column (one row per agent)."""
    head: list[str] = ["row"]
    order: list[str] = []
    cells: dict[str, dict[str, Cell]] = {}
    for _, (columns, rows) in tables:
        head += columns[1:]
        for row in rows:
            if row[0] not in cells:
                order.append(str(row[0]))
                cells[str(row[0])] = {}
            cells[str(row[0])].update(zip(columns[1:], row[1:]))
    return head, [[label] + [cells[label].get(c) for c in head[1:]] for label in order]


def comparison_rows(analyses: list[Analysis], wide: bool = True) -> Table:
    """One row per bag: what ran, the network norms, the largest gain error, missed deadlines.

    ``T [s]`` is the analysed time span; the norms are those of the network signal. Without
    ``wide`` only the :data:`COMPARISON_KEYS` columns.
    """
    head = ["bag", "scenario", "graph", "m", "mode", "T [s]", "delta [s]", "tuner", "error"] + [
        *NORM_HEAD, f"max {THETA_DIST}", "missed"]
    rows = []
    for a in analyses:
        r, meta = a.report, a.report["meta"]
        errors = [x["error"] for x in r["theta"]["agents"].values() if x["error"] is not None]
        rows.append([a.label, meta.get("scenario"), meta.get("graph"), meta.get("m"),
                     meta.get("mode"), meta["window"]["to"] - meta["window"]["from"],
                     meta.get("delta"), meta.get("tuner"), meta.get("error_form")]
                    + _norm_cells(r, "network")
                    + [max(errors) if errors else None,
                       r["realtime"]["network"]["missed"] if "realtime" in r else None])
    if not wide:
        keep = [head.index(c) for c in COMPARISON_KEYS]
        head, rows = [head[j] for j in keep], [[row[j] for j in keep] for row in rows]
    return head, rows


def fit_labels(table: Table, width: int = TABLE_WIDTH) -> Table:
    """``table`` (first column: bag names) with the names shortened in the middle (``...``) so
    that its text rendering fits ``width`` characters, if that keeps them distinct."""
    head, rows = table
    text = render(table, "text")
    excess = max(len(line) for line in text.splitlines()) - width
    longest = max(len(str(row[0])) for row in rows)
    if excess <= 0 or longest - excess < 12:
        return table
    keep = longest - excess

    def short(name: str) -> str:
        if len(name) <= keep:
            return name
        tail = (keep - 3) // 2
        return name[:keep - 3 - tail] + "..." + name[len(name) - tail:]

    names = [short(str(row[0])) for row in rows]
    if len(set(names)) < len(names):
        return table
    return head, [[name] + row[1:] for name, row in zip(names, rows)]


def header_lines(analysis: Analysis) -> list[str]:
    """What ran and what was read: bag, samples, window, the run description."""
    meta = analysis.report["meta"]
    win = meta["window"]
    return [f"bag: {meta['bag']}  ({win['samples']} samples, t = {win['from']:.6g}..."
            f"{win['to']:.6g} s, {meta.get('rounds', '?')} rounds planned)",
            describe(meta)]


def render(table: Table, fmt: str) -> str:
    """A table as aligned text, Markdown (``md``) or CSV; numbers rounded except in CSV."""
    if fmt not in FORMATS:
        raise ValueError(f"format {fmt!r} is not one of {FORMATS}")
    head, rows = table
    if fmt == "csv":
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(head)
        writer.writerows([["" if c is None else c for c in row] for row in rows])
        return out.getvalue().rstrip("\n")
    return format_rows(head, [[_text(c) for c in row] for row in rows], markdown=fmt == "md")


def _text(cell: Cell) -> str:
    if cell is None:
        return "-"
    if isinstance(cell, float):
        return f"{cell:.4f}"
    return str(cell)
