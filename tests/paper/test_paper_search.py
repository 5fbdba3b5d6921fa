"""The fair tuner search: its grid and how it picks the best point."""
import numpy as np

from netmrac.paper import search as S
from netmrac.paper.cells import Cell, CellResult


def test_the_search_summary_picks_the_best_finite_point():
    def result(kind, gamma, value):
        cell = Cell("search", kind, 9, "local", None, {"seed": 0, "gamma": gamma})
        if value is None:
            return CellResult(cell, None, "diverged")
        return CellResult(cell, {"e": {"l2_sampled": value, "l2": 0, "linf": 0}})
    results = [result("gradient", 1.0, 200.0), result("gradient", 3.0, 150.0),
               result("gradient", 10.0, None), result("ht1", 1.0, 300.0)]
    s = S.summarise_search(results, "local")
    assert s.best == {"gradient": {"gamma": 3.0}, "ht1": {"gamma": 1.0}}
    assert s.stable["gradient"] == (2, 3) and "ht2" not in s.best
    assert any("every point diverged" in line for line in s.lines())


def test_the_grid_is_what_the_docs_say():
    assert len(S.grid_points("ht1")) == int(np.prod([len(v) for v in S.TUNER_GRID["ht1"].values()]))
    assert S.TUNER_GRID["gradient"] == {"gamma": (0.3, 0.95, 3.0, 10.0, 30.0, 100.0)}
    assert min(S.TUNER_GRID["ht2"]["mu"]) > 0          # mu = 0 would make Theta_2 = Theta_1
    assert S.SEARCH_SEED == 0 and S.CHECK_SEEDS == (1, 2)
    cells = S.search_cells("local", {"ht2": [{"gamma": 3.0, "beta": 1.0, "mu": 0.1}]}, (1, 2))
    assert [c.labels["seed"] for c in cells] == [1, 2] and cells[0].scenario.tuner.mu == 0.1
