"""Results that carry the paper's own numbers, for the table and verdict tests."""
from __future__ import annotations

from netmrac.paper.cells import Cell, CellResult
from netmrac.paper.tables import PAPER_T2, PAPER_T3, T2_M, T2_TUNERS, T3_M, T3_TOPOLOGIES


def fake_results(scale: float = 1.0, diverge: tuple = ()) -> list[CellResult]:
    """CellResults of T3 and T2 with the paper's numbers x scale (tracking = 2 x e);
    the (row, m) pairs in ``diverge`` have diverged."""
    out = []
    for table, rows in (("T3", T3_TOPOLOGIES), ("T2", T2_TUNERS)):
        for row in rows:
            for k, m in enumerate(T3_M if table == "T3" else (T2_M,)):
                l2 = PAPER_T3["l2"][row][k] if table == "T3" else PAPER_T2["l2"][row]
                linf = PAPER_T3["linf"][row][k] if table == "T3" else PAPER_T2["linf"][row]
                e = {"l2_sampled": scale * l2, "l2": scale * l2 / 10, "linf": scale * linf}
                cell = Cell(table, row, m, "local", None)
                if (row, m) in diverge:
                    out.append(CellResult(cell, None, "diverged at t = 1 s"))
                else:
                    out.append(CellResult(cell, {"e": e, "tracking": {
                        k2: 2 * v for k2, v in e.items()}}, tail=0.0))
    return out
