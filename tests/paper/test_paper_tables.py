"""Tables T3 and T2: the published numbers, their layout, their cells."""
from paper_fakes import fake_results

from netmrac.paper import tables as T


def test_the_published_tables_have_the_papers_shape():
    assert T.T3_M == (1, 3, 5, 7, 9, 11, 13) and T.T3_TOPOLOGIES == ("star", "cyclic", "path")
    assert T.T2_M == 9 and T.T2_TUNERS == ("gradient", "ht1", "ht2")
    for norm in ("l2", "linf"):
        assert all(len(T.PAPER_T3[norm][t]) == len(T.T3_M) for t in T.T3_TOPOLOGIES)
        assert set(T.PAPER_T2[norm]) == set(T.T2_TUNERS)
    assert T.PAPER_T3["l2"]["star"][0] == 76.88 and T.PAPER_T2["linf"]["ht2"] == 39.79
    assert T.T2_GAINS["ht1"] == {"gamma": 0.95, "beta": 10.0, "mu": 0.01}


def test_results_fill_the_tables_in_the_papers_layout():
    results = fake_results(1.5, diverge={("ht1", 9)})
    table = T.t3_table(results, "local", "e", "l2_sampled")
    assert "115.32 (76.88) ×1.50" in table and table.splitlines()[2].startswith("Star")
    assert "11.53 (76.88) ×0.15" in T.t3_table(results, "local", "e", "l2")
    t2 = T.t2_table(results, "local", "tracking", markdown=True)
    assert "diverged" in t2 and "314.28 (104.76) ×3.00" in t2 and t2.startswith("| Random")


def test_table_cells_are_one_per_row_and_column():
    t3 = T.t3_cells("local", timing={"duration": 1.0})
    assert [(c.row, c.m) for c in t3[:2]] == [("star", 1), ("star", 3)] and len(t3) == 21
    t2 = T.t2_cells("laplacian")
    assert [c.scenario.tuner.kind for c in t2] == list(T.T2_TUNERS)
    assert t2[2].labels == {"seed": 0, **T.T2_GAINS["ht2"]} and t2[2].scenario.m == 9
