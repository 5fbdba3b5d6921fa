"""Norm tables as text, Markdown or JSON-ready dicts (same shape for simulate and analyze)."""
from __future__ import annotations

from netmrac.sim.norms import trajectory_norms

NORM_KEYS = ("l2", "linf", "l2_sampled")


def norms_report(traj) -> dict:
    """The norms of a run in the JSON shape of ``netmrac simulate --json`` and ``analyze --json``.

    Parameters
    ----------
    traj : Trajectory
        A simulated or recorded run.

    Returns
    -------
    dict
        ``network`` and ``agents.<id>`` ``{l2, linf, l2_sampled}`` of the consensus error e_i,
        ``tracking`` of the same shape for y_i - y_l, and ``meta`` (a copy of ``traj.meta``).
    """
    report = trajectory_norms(traj)
    report["meta"] = dict(traj.meta)
    return report


def norms_table(report: dict, *, markdown: bool = False) -> str:
    """Per-agent and network rows of the consensus and tracking norms."""
    head = ["", "e: l2", "e: linf", "e: l2_sampled", "y-y_l: l2", "y-y_l: linf",
            "y-y_l: l2_sampled"]
    rows = []
    track = report["tracking"]
    for key in list(report["agents"]) + ["network"]:
        e = report["network"] if key == "network" else report["agents"][key]
        t = track["network"] if key == "network" else track["agents"][key]
        label = "network" if key == "network" else f"agent {key}"
        rows.append([label] + [f"{e[k]:.4f}" for k in NORM_KEYS] +
                    [f"{t[k]:.4f}" for k in NORM_KEYS])
    return format_rows(head, rows, markdown=markdown)


def format_rows(head: list[str], rows: list[list[str]], *, markdown: bool = False) -> str:
    """A plain aligned table, or a Markdown one. A cell is one line of printable text (a bag's
    label may come from any file name): escaped by ``one_line``, and ``|`` as ``\\|`` in
    Markdown, so no cell can end a row or add a column."""
    from netmrac.base.errors import one_line

    cell = (lambda x: one_line(x).replace("|", "\\|")) if markdown else one_line  # noqa: E731
    head = [cell(x) for x in head]
    rows = [[cell(x) for x in r] for r in rows]
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(r) + " |" for r in rows]
        return "\n".join(lines)
    widths = [max(len(str(x)) for x in col) for col in zip(head, *rows)]
    fmt = lambda r: "  ".join(str(x).rjust(w) if k else str(x).ljust(w)  # noqa: E731
                              for k, (x, w) in enumerate(zip(r, widths)))
    return "\n".join([fmt(head), "  ".join("-" * w for w in widths)] + [fmt(r) for r in rows])


def describe(meta: dict) -> str:
    """One line saying what ran (a bag's run info is escaped to one line of printable text)."""
    from netmrac.base.errors import one_line

    return one_line(f"{meta.get('scenario')} on {meta.get('graph')} (m = {meta.get('m')}), "
                    f"{meta.get('mode')}, tuner {meta.get('tuner')}, error "
                    f"{meta.get('error_form')}, dt = {meta.get('dt')}, delta = {meta.get('delta')}, "
                    f"{meta.get('coupling', 'sampled')} coupling, T = {meta.get('duration')} s")
