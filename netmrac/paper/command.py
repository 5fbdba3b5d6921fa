"""Regenerate the paper's Tables T3 and T2, judge its claims, and go beyond it.

    netmrac paper [--table t3|t2|all|tuners] [--error-form local|laplacian|both]
                  [--coupling continuous|sampled] [--ros] [--out DIR] [--impairments]
                  [--defects] [--duration S]

Default: T3 (Star, Cyclic, Path x m = 1..13) and T2 (random graph, m = 9, tuners Θ, Θ1, Θ2),
simulated in process and batched, for both error forms; every cell shows ours (paper) and
ours/paper, for the consensus error e and the tracking error y - y_l, in the paper's L2
convention (samples every 0.01 s), the continuous L2 and L_inf. Then a verdict per claim.
``--table tuners`` runs the tuner search (a few minutes) and T2 at each tuner's best gains;
``--impairments`` the packet-loss x delay sweep (always sampled coupling: impairments are
rounds of a digital network); ``--defects`` the numbers behind the paper's
defects; ``--ros`` re-runs every table cell as a distributed ROS 2 run and compares.
The tables, the tuner search and the figures solve the paper's continuous-time network
(``timing.coupling: continuous``, RK4 at dt = 1 ms, every stage at its own time) unless
``--coupling sampled`` asks for the 1 kHz digital network that ROS runs (a hold over each
Δ = 1 ms round; ``--ros`` compares with that one). Results go to DIR (default out/paper) as JSON, Markdown and PNG figures; progress lines go
to stderr.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from matplotlib.figure import Figure

import numpy as np

from netmrac.base.cli import ArgumentParser, number_arg
from netmrac.base.errors import ConfigError, run_cli
from netmrac.base.files import make_dir, path_exists, write_file
from netmrac.base.progress import Progress
from netmrac.paper import cells as C
from netmrac.paper import defects, figures, search, sweep, tables, verdicts

TABLES = ("t3", "t2", "all", "tuners")
FORMS = {"local": ("local",), "laplacian": ("laplacian",), "both": C.ERROR_FORMS}
COUPLING_NOTES = {
    "continuous": "continuous coupling: the paper's continuous-time network as one ODE, "
                  "classical RK4 at dt, every stage seeing r, y_l and the neighbours at its "
                  "own time",
    "sampled": "sampled coupling: r, y_l and the neighbours held over each round of Δ (the "
               "digital network a ROS run computes)"}


DURATION = number_arg("--duration", low=0.0, low_open=True)
"""``--duration``: s > 0 (the scenarios check whole rounds and their step cap)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``netmrac paper`` to ``parser``."""
    parser.add_argument("--table", choices=TABLES, default="all",
                        help="t3, t2, all (both; default) or tuners (search, then T2 at the "
                        "best gains)")
    parser.add_argument("--error-form", choices=tuple(FORMS), default="both",
                        help="g_i = e_i (local) or (L_m^T e)_i (laplacian, Eq. 22); default both")
    parser.add_argument("--coupling", choices=("continuous", "sampled"),
                        help="continuous (default; the paper's continuous-time network) or "
                        "sampled (a hold over each Δ round, what ROS computes; default with "
                        "--ros). The impairment sweep is always sampled")
    parser.add_argument("--ros", action="store_true",
                        help="also run every T3/T2 cell as a distributed ROS 2 run and compare")
    parser.add_argument("--out", default="out/paper", metavar="DIR",
                        help="output directory (created; default out/paper)")
    parser.add_argument("--impairments", action="store_true",
                        help="run the packet-loss x delay sweep instead of the tables")
    parser.add_argument("--defects", action="store_true",
                        help="print the numbers behind the paper's defects instead")
    parser.add_argument("--duration", type=DURATION, metavar="S",
                        help=f"simulated time T in s instead of the paper's 20, "
                        f"{DURATION.range} (quick looks)")


def run(args: argparse.Namespace) -> int:
    """Run what ``args`` (from :func:`add_arguments`) ask for; return the exit code.

    Bad combinations of options raise :class:`netmrac.base.errors.ConfigError`.
    """
    coupling = getattr(args, "coupling", None) or ("sampled" if args.ros else "continuous")
    if args.ros and coupling != "sampled":
        raise ConfigError("--coupling", "", f"is {coupling}, but --ros compares the cells with "
                          "distributed runs, which compute the sampled network",
                          "--coupling sampled (the default with --ros)")
    timing = {"coupling": coupling}
    if args.duration is not None:
        timing["duration"] = args.duration
    out = Path(args.out)
    if path_exists(out) and not out.is_dir():
        raise ConfigError("--out", "", f"{out} is not a directory", "a directory (created)")
    forms = FORMS[args.error_form]
    if args.impairments and coupling != "sampled" and getattr(args, "coupling", None):
        raise ConfigError("--coupling", "", f"is {coupling}, but impairments (loss, delay, "
                          "silence) are defined on the sampled network only",
                          "--impairments without --coupling, or with --coupling sampled")
    if args.ros and (args.impairments or args.table == "tuners"):
        raise ConfigError("--ros", "", "checks the T3/T2 cells only (the sweeps are hundreds of "
                          "runs; impaired ROS runs are checked by "
                          "tests/launch/test_impaired_sync.py)",
                          "--ros with --table t3 | t2 | all")
    try:
        make_dir(out, user_named=True)
    except OSError as exc:
        raise ConfigError("--out", "", f"cannot create {out} ({exc.strerror})",
                          "a directory (created)") from None
    _select_file_backend()
    output = Output(out, quiet=getattr(args, "verbosity", 0) < 0,
                    verbose=getattr(args, "verbosity", 0) > 0)
    if args.defects:
        return run_defects(output)
    if args.impairments:
        return run_impairments(output, forms, timing)
    output.note(COUPLING_NOTES[coupling])
    if args.table == "tuners":
        return run_tuners(output, forms, timing)
    return run_tables(output, args.table, forms, timing, ros=args.ros)


def _select_file_backend() -> None:
    """The command writes PNG files: use Agg unless the user chose a backend (MPLBACKEND)."""
    if "MPLBACKEND" not in os.environ:
        import matplotlib
        matplotlib.use("Agg")


@dataclass
class Output:
    """Where the results go, and whether progress and ``wrote <file>`` lines are printed
    (not with ``-q``; tables and verdicts always are; ``-v`` adds each step's times)."""

    directory: Path
    quiet: bool = False
    verbose: bool = False
    t_note: str = ""        # appended to every figure's title (a T that is not the paper's)

    def note(self, text: str) -> None:
        """Print a human message (not with ``-q``)."""
        if not self.quiet:
            print(text)

    def timed(self, label: str, work: Callable):
        """Run ``work(progress)``; return its result and the wall and CPU seconds."""
        w0, c0 = time.perf_counter(), time.process_time()
        result = work(Progress(label, quiet=self.quiet))
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        if self.verbose:
            print(f"{label}: {wall:.2f} s wall, {cpu:.2f} s CPU", file=sys.stderr, flush=True)
        return result, wall, cpu

    def write(self, name: str, data: dict, markdown: list[str]) -> None:
        """Write ``<name>.json`` and ``<name>.md``."""
        base = self.directory / name
        write_file(self.directory / f"{name}.json", json.dumps(data, indent=1, default=_json))
        write_file(self.directory / f"{name}.md", "\n".join(markdown) + "\n")
        self.note(f"wrote {base}.json, {base}.md")

    def figure(self, fig: Figure, name: str) -> Path:
        """Write ``fig`` as the PNG ``name``."""
        title = getattr(fig, "_suptitle", None)
        if self.t_note and title is not None and self.t_note not in title.get_text():
            fig.suptitle(title.get_text() + self.t_note, fontsize=title.get_fontsize())
        path = figures.save_figure(fig, self.directory / name)
        self.note(f"wrote {path}")
        return path


def _json(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


def section(text: str, markdown: list[str], *, level: int = 2) -> None:
    """Print an underlined heading and add it to ``markdown``."""
    print(f"\n{text}\n{'=' * len(text)}")
    markdown.append(f"\n{'#' * level} {text}\n")


def settings(timing: dict | None = None) -> dict:
    """The settings every cell shares (with the run's timing overrides), as written into JSON."""
    s = C.paper_scenario("star", 1, timing=timing)
    return {"base": C.BASE_SCENARIO_NAME, "reference": repr(s.reference),
            "tuner": vars(s.tuner), "filter_poles": s.filter_poles,
            "filter_input": s.filter_input, "disturbance": {
                "input": s.agents[0].input_disturbance,
                "output": s.agents[0].output_disturbance},
            "timing": vars(s.timing), "t2_gains": tables.T2_GAINS, "random_seed": C.RANDOM_SEED}


# ---------------------------------------------------------------------------------------------
# --table t3 | t2 | all


def show_tables(results, form: str, table_t2: str, markdown: list[str]) -> None:
    """Print (and collect as Markdown) the T3 and T2 tables and the verdicts of one form."""
    has_t3 = any(r.cell.table == "T3" for r in results)
    has_t2 = any(r.cell.table == table_t2 for r in results)
    for signal, title in C.SIGNALS.items():
        section(f"{form} error form, {title}", markdown)
        if has_t3:
            for norm in C.NORM_NAMES:
                print(tables.t3_table(results, form, signal, norm))
                markdown += [tables.t3_table(results, form, signal, norm, markdown=True), ""]
        if has_t2:
            print(tables.t2_table(results, form, signal, table=table_t2))
            markdown += [tables.t2_table(results, form, signal, table=table_t2, markdown=True),
                         ""]
        print("\nverdicts (L2 in the paper's convention):")
        markdown.append("Verdicts (L2 in the paper's convention):\n")
        for v, v_cont in zip(
                verdicts.result_verdicts(results, form, signal, "l2_sampled", table_t2),
                verdicts.result_verdicts(results, form, signal, "l2", table_t2)):
            note = "" if v.holds == v_cont.holds else (
                f" [with the continuous L2 it {'holds' if v_cont.holds else 'fails'}]")
            print(f"  {v.line()}{note}")
            markdown.append(f"- **{'holds' if v.holds else 'FAILS'}**: {v.claim} -- "
                            f"{v.evidence}{note}")


def verdict_json(results, forms, table_t2: str) -> list[dict]:
    """Every verdict of every form and signal (L2 in the paper's convention) for the JSON."""
    return [{"error_form": form, "signal": signal, "claim": v.claim, "holds": v.holds,
             "evidence": v.evidence}
            for form in forms for signal in C.SIGNALS
            for v in verdicts.result_verdicts(results, form, signal, "l2_sampled", table_t2)]


def ros_check(results, out: Path) -> list[str]:
    """Run every cell distributed (sync mode) and compare with the in-process trajectory."""
    # imported here: only --ros needs the launcher and the bag reader
    from netmrac.analysis.bag_trajectory import read_run
    from netmrac.launch.run import LaunchOptions, launch

    lines = []
    for k, r in enumerate(results, 1):
        c = r.cell
        name = f"{c.table} {c.error_form} {c.row} m={c.m}"
        if r.trajectory is None:
            lines.append(f"{name}: no in-process trajectory ({r.diverged or 'not kept'})")
            continue
        print(f"[{k}/{len(results)}] ROS run {name}", file=sys.stderr, flush=True)
        res = launch(c.scenario, LaunchOptions(out=out / "ros"))
        if res.code != 0:
            lines.append(f"{name}: ROS run failed (exit code {res.code}), see {res.run_dir}")
            continue
        ros = read_run(res.bag).trajectory
        sim = r.trajectory
        n = min(len(ros.t), len(sim.t))
        diff = {a: float(np.abs(getattr(ros, a)[:n] - getattr(sim, a)[:n]).max()
                         / max(np.abs(getattr(sim, a)[:n]).max(), 1e-300))
                for a in ("y", "e", "theta")}
        lines.append(f"{name}: {n}/{len(sim.t)} rounds, max relative difference "
                     + ", ".join(f"{a} {v:.2e}" for a, v in diff.items())
                     + f" ({res.wall_s:.0f} s)")
        print("  " + lines[-1], file=sys.stderr, flush=True)
    return lines


def table_figures(output: Output, results, form: str) -> None:
    """Write Fig. 4 (m = 9 trajectories kept), Fig. 2a (with T3) and Fig. 2b (with T2)."""
    kept = {r.cell.row: r.trajectory for r in results
            if r.trajectory is not None and r.cell.m == 9
            and (r.cell.table == "T3" or (r.cell.table == "T2" and r.cell.row == "gradient"))}
    kept = {("random" if k == "gradient" else k): v for k, v in kept.items()}
    if kept:
        output.figure(figures.figure4(kept, form), f"fig4_{form}.png")
    if any(r.cell.table == "T3" for r in results):
        output.figure(figures.figure2a(results, form), f"fig2a_{form}.png")
    if any(r.cell.table == "T2" for r in results):
        output.figure(figures.figure2b(results, form), f"fig2b_{form}.png")


def duration_note(output: Output, timing: dict | None, markdown: list[str]) -> None:
    """When T is not the paper's: say so on the console and in the Markdown, and mark every
    figure's title (``output.t_note``); the norms then cover a different run."""
    paper_t = C.paper_scenario("star", 1).timing.duration
    t = (timing or {}).get("duration")
    if t is None or float(t) == paper_t:
        return
    text = (f"T = {float(t):g} s, not the paper's {paper_t:g} s: the norms cover {float(t):g} s "
            "of each run, so their ratios to the paper's values and the verdicts do not compare "
            "like with like")
    print(text)
    markdown += ["", f"**{text}.**"]
    output.t_note = f" [T = {float(t):g} s, paper: {paper_t:g} s]"


def run_tables(output: Output, table: str, forms, timing=None, *, ros: bool = False) -> int:
    """Tables T3 and/or T2 with verdicts and figures; ``paper.json``, ``paper.md``."""
    coupling = (timing or {}).get("coupling", "sampled")
    markdown = ["# Tables T3 and T2 of the paper, regenerated",
                "", "Each cell: ours (paper) ×ours/paper. Settings: docs/paper-reproduction.md.",
                "", f"Computed with {COUPLING_NOTES[coupling]}."]
    duration_note(output, timing, markdown)
    all_results, timings = [], {}
    for form in forms:
        cells = []
        if table in ("t3", "all"):
            cells += tables.t3_cells(form, timing=timing)
        if table in ("t2", "all"):
            cells += tables.t2_cells(form, timing=timing)
        keep = (lambda c: True) if ros else (
            lambda c: c.table == "T2" or (c.table == "T3" and c.m == 9))
        results, wall, cpu = output.timed(f"{form}: {len(cells)} cells",
                                          lambda pr: C.run_cells(cells, keep=keep, progress=pr))
        timings[form] = {"cells": len(cells), "wall_s": wall, "cpu_s": cpu}
        output.note(f"{form}: {len(cells)} cells simulated (batched) in {wall:.1f} s wall, "
                    f"{cpu:.1f} s CPU")
        all_results += results
        show_tables(results, form, "T2", markdown)
        table_figures(output, results, form)
    section("the claims on the paper's own numbers", markdown)
    for v in verdicts.paper_verdicts():
        print(f"  {v.line()}")
        markdown.append(f"- {v.line()}")
    data = {"settings": settings(timing), "coupling": coupling, "timings": timings,
            "paper": {"T3": tables.PAPER_T3, "T2": tables.PAPER_T2},
            "cells": [r.to_json() for r in all_results],
            "verdicts": verdict_json(all_results, forms, "T2")}
    if ros:
        section("ROS 2 runs against the in-process simulation", markdown)
        lines = ros_check(all_results, output.directory)
        for line in lines:
            print(f"  {line}")
        markdown += [f"- {line}" for line in lines]
        data["ros"] = lines
    output.write("paper", data, markdown)
    return 0


# ---------------------------------------------------------------------------------------------
# --table tuners


def run_tuners(output: Output, forms, timing=None) -> int:
    """The tuner search, its re-runs on other graphs, and T2 at each tuner's best gains."""
    grid = "; ".join(f"{C.TUNER_SYMBOLS[k]}: " + ", ".join(
        f"{n} in {{{', '.join(f'{v:g}' for v in vals)}}}" for n, vals in g.items())
        for k, g in search.TUNER_GRID.items())
    markdown = ["# Tuner search on the random graph (m = 9)", "",
                f"Grid (every combination; mu = 0 makes Θ2 identical to Θ1): {grid}. On the T2 "
                f"graph (seed {search.SEARCH_SEED}); each tuner's best is re-run on the random "
                f"graphs of seeds {search.CHECK_SEEDS}. Diverged runs count as unstable points. "
                f"Computed with {COUPLING_NOTES[(timing or {}).get('coupling', 'sampled')]}."]
    duration_note(output, timing, markdown)
    coupling = (timing or {}).get("coupling", "sampled")
    data = {"settings": settings(timing), "coupling": coupling,
            "grid": search.TUNER_GRID, "seed": search.SEARCH_SEED,
            "check_seeds": search.CHECK_SEEDS, "forms": {}}
    for form in forms:
        cells = search.tuner_search_cells(form, timing=timing)
        results, wall, cpu = output.timed(f"tuner search {form}: {len(cells)} runs",
                                          lambda pr: C.run_cells(cells, progress=pr))
        summary = search.summarise_search(results, form)
        best = {k: summary.best.get(k, tables.T2_GAINS[k]) for k in tables.T2_TUNERS}
        checks = C.run_cells(search.search_cells(form, {k: [g] for k, g in best.items()},
                                                 search.CHECK_SEEDS, table="check",
                                                 timing=timing))
        summary = search.summarise_search(results, form, checks)
        output.note(f"tuner search ({form}): {len(cells)} + {len(checks)} runs in {wall:.0f} s "
                    f"wall, {cpu:.0f} s CPU (grid)")
        section(f"tuner search, {form} error form", markdown)
        for line in summary.lines():
            print(line)
            markdown.append(f"    {line}")
        best_results = C.run_cells(tables.t2_cells(form, gains=best, table="T2best",
                                                   timing=timing), keep=lambda c: True)
        for signal, title in C.SIGNALS.items():
            print(f"\nT2 with each tuner at its own best gains, {title}:")
            print(tables.t2_table(best_results, form, signal, table="T2best"))
            markdown += [f"\nT2 at each tuner's best, {title}:\n",
                         tables.t2_table(best_results, form, signal, table="T2best",
                                         markdown=True)]
            for v in verdicts.result_verdicts(best_results, form, signal, "l2_sampled",
                                              "T2best"):
                print(f"  {v.line()}")
                markdown.append(f"\n- **{'holds' if v.holds else 'FAILS'}**: {v.claim} -- "
                                f"{v.evidence}")
        diverged = sum(r.norms is None for r in results)
        print(f"{diverged} of {len(results)} grid runs diverged (unstable points)")
        markdown.append(f"\n{diverged} of {len(results)} grid runs diverged (unstable points).")
        output.figure(figures.figure_tuner_search(results, form), f"tuners_{form}.png")
        output.figure(figures.figure2b(best_results, form, table="T2best"),
                      f"fig2b_best_{form}.png")
        data["forms"][form] = {"wall_s": wall, "cpu_s": cpu, "best": summary.best,
                               "summary": summary.lines(),
                               "runs": [r.to_json() for r in results],
                               "checks": [r.to_json() for r in checks],
                               "t2_best": [r.to_json() for r in best_results]}
    output.write("tuners", data, markdown)
    return 0


# ---------------------------------------------------------------------------------------------
# --impairments


def run_impairments(output: Output, forms, timing=None) -> int:
    """The packet-loss x delay sweep: tables, a figure per form, ``impairments.json``."""
    tm = {**sweep.SWEEP_TIMING, **(timing or {}), "coupling": "sampled"}
    markdown = ["# Packet loss and delay (beyond the paper)", "",
                f"Every link (leader links included) loses each message with probability "
                f"'loss' and delays it by 'delay' rounds; Δ = {tm['delta']:g} s, dt = "
                f"{tm['dt']:g} s, T = {tm['duration']:g} s, gradient Θ, m = {sweep.SWEEP_M}, "
                f"impairment seed {sweep.SWEEP_SEED}, {COUPLING_NOTES['sampled']}. "
                f"Cells: L2 (paper convention) / L∞ of e."]
    print(COUPLING_NOTES["sampled"])
    data = {"settings": settings(tm), "coupling": "sampled", "timing": tm,
            "loss": sweep.SWEEP_LOSS,
            "delay": sweep.SWEEP_DELAY, "forms": {}}
    for form in forms:
        cells = sweep.impairment_cells(form, timing=tm)
        results, wall, cpu = output.timed(f"impairments {form}: {len(cells)} runs",
                                          lambda pr: C.run_cells(cells, progress=pr))
        output.note(f"impairment sweep ({form}): {len(cells)} runs in {wall:.0f} s wall, "
                    f"{cpu:.0f} s CPU")
        section(f"impairments, {form} error form (L2 paper convention / L∞ of e)", markdown)
        for topo in sweep.SWEEP_TOPOLOGIES:
            print(sweep.impairment_table(results, form, topo))
            markdown += [sweep.impairment_table(results, form, topo, markdown=True), ""]
        lost = [r for r in results if r.norms is None]
        text = (f"{len(lost)} of {len(results)} runs diverged" + (": " + "; ".join(
            f"{C.TOPOLOGY_NAMES[r.cell.row]} loss {r.cell.labels['loss']:.0%} delay "
            f"{r.cell.labels['delay']}" for r in lost) if lost else ""))
        print(text)
        markdown.append(text)
        output.figure(figures.figure_impairments(results, form), f"impairments_{form}.png")
        data["forms"][form] = {"wall_s": wall, "cpu_s": cpu,
                               "runs": [r.to_json() for r in results]}
    output.write("impairments", data, markdown)
    return 0


# ---------------------------------------------------------------------------------------------
# --defects


def run_defects(output: Output) -> int:
    """Print the numbers behind the paper's defects and write ``defects.md``."""
    markdown = ["# Evidence for the paper's defects (docs/paper-reproduction.md)", ""]
    for line in defects.defect_evidence():
        print(f"- {line}")
        markdown.append(f"- {line}")
    write_file(output.directory / "defects.md", "\n".join(markdown) + "\n")
    output.note(f"wrote {output.directory / 'defects.md'}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m netmrac.paper.command``: parse ``argv`` and :func:`run`."""
    parser = ArgumentParser(prog="netmrac paper", description=__doc__.splitlines()[0])
    add_arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    run_cli(main)
