"""The paper's figures, regenerated from our cells, and the figures of what we add.

* :func:`figure4` -- Fig. 4: m = 9 on the four topologies, outputs and consensus errors;
* :func:`figure2a` -- Fig. 2a: Table T3 against m, ours beside the paper's;
* :func:`figure2b` -- Fig. 2b: the random graph, the three tuners over time and their norms;
* :func:`figure_tuner_search` and :func:`figure_impairments`: the tuner search and the sweep.

Each returns a matplotlib Figure (no backend is chosen here); :func:`save_figure` writes it.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from netmrac.base.files import write_with

from netmrac.paper.cells import (GAIN_SYMBOLS, NORM_NAMES, SETTLED_TAIL, SIGNALS,
                                 TOPOLOGY_NAMES, TUNER_SYMBOLS, CellResult)
from netmrac.paper.search import SEARCH_SCORE, SEARCH_SEED
from netmrac.paper.sweep import SWEEP_LOSS, SWEEP_M, SWEEP_TIMING, SWEEP_TOPOLOGIES
from netmrac.paper.tables import PAPER_T2, PAPER_T3, T2_TUNERS, T3_M, T3_TOPOLOGIES
from netmrac.sim.plots import agent_styles
from netmrac.sim.trajectory import Trajectory


def save_figure(fig: Figure, path: Path) -> Path:
    """Write ``fig`` as a PNG (110 dpi) to ``path``, close it and return ``path``."""
    write_with(path, lambda fh: fig.savefig(fh, format="png", dpi=110))
    plt.close(fig)
    return path


def figure4(trajectories: Mapping[str, Trajectory], error_form: str) -> Figure:
    """Fig. 4: m = 9 on Star, Cyclic, Path, Random -- outputs against the leader (top) and
    consensus errors e_i (bottom); a colour per agent, a line style per layer q (hops from the
    leader)."""
    topos = [t for t in TOPOLOGY_NAMES if t in trajectories]
    fig, axes = plt.subplots(2, len(topos), figsize=(4.2 * len(topos), 8.4), sharex=True,
                             squeeze=False)
    for col, topo in enumerate(topos):
        tr = trajectories[topo]
        for k, (i, style) in enumerate(zip(tr.agent_ids, agent_styles(tr.layers))):
            label = f"{i} (q={tr.layers[k]})"
            axes[0, col].plot(tr.t, tr.y[:, k], lw=0.9, label=label, **style)
            axes[1, col].plot(tr.t, tr.e[:, k], lw=0.9, label=label, **style)
        axes[0, col].plot(tr.t, tr.y_leader, "k--", lw=1.6, label="leader $y_\\ell$")
        axes[0, col].set_title(f"{TOPOLOGY_NAMES[topo]} (m = {tr.m})")
        axes[1, col].set_xlabel("time t [s]")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
        # the first second holds the large transient; show the rest readable
        for ax, data in ((axes[0, col], tr.y), (axes[1, col], tr.e)):
            after = data[tr.t >= 1.0]
            peak = np.abs(data).max()
            late = np.abs(after).max() if after.size else peak   # a run shorter than 1 s
            limit = min(peak, 3 * late) if late > 0 else (peak or 1.0)
            ax.set_ylim(-1.1 * limit, 1.1 * limit)
    axes[0, 0].set_ylabel("output $y_i$ and leader $y_\\ell$ [a.u.]")
    axes[1, 0].set_ylabel("consensus error $e_i$ (Eq. 3) [a.u.]")
    for col in range(len(topos)):                  # layers differ per topology: one legend each
        handles, labels = axes[0, col].get_legend_handles_labels()
        axes[1, col].legend(handles, labels, fontsize=7, ncol=3, title="agent (layer q)",
                            title_fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2))
    fig.suptitle(f"Fig. 4 -- m = 9, gradient tuner Θ, {error_form} error form "
                 "(y axes clipped at 3x the peak after t = 1 s)", fontsize=11)
    fig.tight_layout()
    return fig


def figure2a(results: Sequence[CellResult], error_form: str) -> Figure:
    """Fig. 2a: L2 (paper convention) and L_inf against m per topology, ours and the paper's."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True)
    colours = {"star": "tab:blue", "cyclic": "tab:orange", "path": "tab:green"}
    for row, signal in enumerate(SIGNALS):
        for col, norm in enumerate(("l2_sampled", "linf")):
            ax = axes[row, col]
            for topo in T3_TOPOLOGIES:
                mine = sorted((r.cell.m, r.value(signal, norm)) for r in results
                              if r.cell.table == "T3" and r.cell.row == topo
                              and r.cell.error_form == error_form)
                if mine:
                    ax.plot(*zip(*mine), "o-", color=colours[topo],
                            label=f"{TOPOLOGY_NAMES[topo]} (ours)")
                paper = PAPER_T3["linf" if norm == "linf" else "l2"][topo]
                ax.plot(T3_M, paper, "s--", mfc="none", color=colours[topo], alpha=0.7,
                        label=f"{TOPOLOGY_NAMES[topo]} (paper)")
            ax.set_title(f"{NORM_NAMES[norm]} of the {SIGNALS[signal]}", fontsize=10)
            ax.set_ylabel(f"{NORM_NAMES[norm].split(' (')[0]} [a.u.]")
            ax.set_xticks(T3_M)
            ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("number of agents m")
    axes[0, 0].legend(fontsize=8, ncol=2)
    fig.suptitle(f"Fig. 2a -- Table T3 against m, gradient tuner, {error_form} error form "
                 "(paper values are for its error e)", fontsize=11)
    fig.tight_layout()
    return fig


def figure2b(results: Sequence[CellResult], error_form: str, table: str = "T2") -> Figure:
    """Fig. 2b: random graph (m = 9), the three tuners: |e(t)| and the norms against the paper."""
    mine = {r.cell.row: r for r in results
            if r.cell.table == table and r.cell.error_form == error_form}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.5), gridspec_kw={"width_ratios": [3, 2]})
    colours = {"gradient": "tab:blue", "ht1": "tab:red", "ht2": "tab:purple"}
    for kind in T2_TUNERS:
        r = mine.get(kind)
        if r is None:
            continue
        gains = ", ".join(f"{GAIN_SYMBOLS.get(k, k)} = {v:g}" for k, v in r.cell.labels.items()
                          if k != "seed")
        if r.trajectory is None:
            ax.plot([], [], color=colours[kind], label=f"{TUNER_SYMBOLS[kind]} ({gains}): "
                    "diverged" if r.norms is None else f"{TUNER_SYMBOLS[kind]}")
            continue
        tr = r.trajectory
        ax.semilogy(tr.t, np.linalg.norm(tr.e, axis=1) + 1e-12, color=colours[kind], lw=1.0,
                    label=f"{TUNER_SYMBOLS[kind]} ({gains})")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("network consensus error $|e(t)|_2$ [a.u.]")
    ax.set_ylim(1e-6, None)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title("errors over time")
    x = np.arange(2)
    width = 0.13
    for j, kind in enumerate(T2_TUNERS):
        r = mine.get(kind)
        ours = [np.nan if r is None else r.value("e", n) for n in ("l2_sampled", "linf")]
        ours = [np.nan if math.isinf(v) else v for v in ours]
        paper = [PAPER_T2["l2"][kind], PAPER_T2["linf"][kind]]
        bx.bar(x + (2 * j - 2.5) * width, ours, width, color=colours[kind],
               label=f"{TUNER_SYMBOLS[kind]} ours")
        bx.bar(x + (2 * j - 1.5) * width, paper, width, color=colours[kind], alpha=0.35,
               hatch="//", label=f"{TUNER_SYMBOLS[kind]} paper")
    bx.set_xticks(x, ["L2 (paper convention)", "L∞"])
    bx.set_yscale("log")
    bx.set_ylabel("norm of e [a.u.]")
    bx.grid(alpha=0.3, axis="y", which="both")
    bx.legend(fontsize=7, ncol=3)
    bx.set_title("norms: ours (solid) and the paper's (hatched)")
    fig.suptitle(f"Fig. 2b -- random graph m = 9, the three tuners ({table}, {error_form} "
                 "error form)", fontsize=11)
    fig.tight_layout()
    return fig


def figure_tuner_search(results: Sequence[CellResult], error_form: str) -> Figure:
    """L2 (paper convention) of e on the T2 graph against gamma, per tuner; for the
    high-order tuners one line per beta at the best mu; diverged points as crosses on top."""
    sig, norm = SEARCH_SCORE
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.3), sharey=True)
    mine = [r for r in results if r.cell.table == "search" and r.cell.error_form == error_form
            and r.cell.labels["seed"] == SEARCH_SEED]
    finite = [r.value(sig, norm) for r in mine if r.norms is not None]
    top = 1.5 * max(finite) if finite else 1.0
    for ax, kind in zip(axes, T2_TUNERS):
        rows = [r for r in mine if r.cell.row == kind]
        betas = sorted({r.cell.labels.get("beta", 0.0) for r in rows})
        cmap = plt.get_cmap("viridis")
        for b_index, beta in enumerate(betas):
            pts = {}
            for r in rows:
                if r.cell.labels.get("beta", 0.0) != beta:
                    continue
                g = r.cell.labels["gamma"]
                pts.setdefault(g, []).append(r)
            gammas = sorted(pts)
            best = [min(pts[g], key=lambda r: r.value(sig, norm)) for g in gammas]
            vals = [r.value(sig, norm) for r in best]
            colour = cmap(b_index / max(len(betas) - 1, 1))
            label = "gradient" if kind == "gradient" else f"β = {beta:g}"
            ax.plot([g for g, v in zip(gammas, vals) if not math.isinf(v)],
                    [v for v in vals if not math.isinf(v)], "o-", color=colour, label=label)
            div = [g for g, v in zip(gammas, vals) if math.isinf(v)]
            ax.plot(div, [top] * len(div), "x", color=colour, ms=9, mew=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("γ (adaptation gain)")
        ax.set_title(f"{TUNER_SYMBOLS[kind]} ({kind})" +
                     ("" if kind == "gradient" else ", best μ per point"))
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    axes[0].set_ylabel(f"{NORM_NAMES[norm]} of e")
    fig.suptitle(f"Tuner search on the T2 random graph (m = 9, {error_form} error form); "
                 "x on top = diverged", fontsize=11)
    fig.tight_layout()
    return fig


def figure_impairments(results: Sequence[CellResult], error_form: str) -> Figure:
    """L2 (paper convention) and L_inf of e against the link delay, one line per loss rate,
    per topology; unsettled runs as open circles, diverged runs as crosses on the top edge."""
    mine = [r for r in results if r.cell.table == "impairments" and r.cell.error_form == error_form]
    fig, axes = plt.subplots(2, len(SWEEP_TOPOLOGIES), figsize=(16, 7), sharex=True)
    cmap = plt.get_cmap("plasma")
    timing = mine[0].cell.scenario.timing if mine else None
    delta = timing.delta if timing else SWEEP_TIMING["delta"]
    for row, norm in enumerate(("l2_sampled", "linf")):
        finite = [r.value("e", norm) for r in mine if r.norms is not None]
        top = 1.3 * max(finite) if finite else 1.0
        for col, topo in enumerate(SWEEP_TOPOLOGIES):
            ax = axes[row, col]
            for k, loss in enumerate(SWEEP_LOSS):
                pts = sorted((r.cell.labels["delay"], r.value("e", norm)) for r in mine
                             if r.cell.row == topo and r.cell.labels["loss"] == loss)
                colour = cmap(0.85 * k / (len(SWEEP_LOSS) - 1))
                ok = [(d, v) for d, v in pts if not math.isinf(v)]
                if ok:
                    ax.plot(*zip(*ok), "o-", color=colour, ms=4, label=f"loss {loss:.0%}")
                loose = sorted((r.cell.labels["delay"], r.value("e", norm)) for r in mine
                               if r.cell.row == topo and r.cell.labels["loss"] == loss
                               and r.norms is not None and not r.settled)
                if loose:
                    ax.plot(*zip(*loose), "o", mfc="white", mec=colour, ms=8, mew=1.5)
                div = [d for d, v in pts if math.isinf(v)]
                ax.plot(div, [top] * len(div), "x", color=colour, ms=9, mew=2)
            ax.set_ylim(0, 1.05 * top)
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title(f"{TOPOLOGY_NAMES[topo]} (m = {SWEEP_M})")
            else:
                ax.set_xlabel(f"link delay [rounds of Δ = {delta * 1e3:g} ms]")
        axes[row, 0].set_ylabel(f"{NORM_NAMES[norm]} of e [a.u.]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    handles += [Line2D([], [], ls="", marker="o", mfc="white", mec="grey", ms=8, mew=1.5),
                Line2D([], [], ls="", marker="x", color="grey", ms=9, mew=2)]
    labels += [f"not settled (max |e| in the last s >= {SETTLED_TAIL:g})", "diverged"]
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=len(labels))
    fig.suptitle(f"Packet loss and delay on every link ({error_form} error form, gradient Θ, "
                 f"T = {timing.duration if timing else 0:g} s, dt = "
                 f"{timing.dt if timing else 0:g} s)", fontsize=11)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig
