"""The cells of the paper's experiments: the m = 1 cell, the base scenario, the package data."""
import pytest

from netmrac.model.shipped import scenario_path
from netmrac.paper import cells as C
from netmrac.paper.tables import PAPER_T3
from netmrac.sim.network import simulate


@pytest.mark.slow
def test_the_m1_cell_is_within_2_percent_of_the_paper_in_its_convention():
    cell = C.cell_norms(simulate(C.paper_scenario("star", 1)))
    assert cell["e"]["l2_sampled"] == pytest.approx(PAPER_T3["l2"]["star"][0], rel=0.02)
    assert cell["e"]["linf"] == pytest.approx(PAPER_T3["linf"]["star"][0], rel=0.02)
    assert cell["e"]["l2"] == pytest.approx(cell["e"]["l2_sampled"] / 10, rel=0.01)
    assert C.paper_scenario("cyclic", 1).graph.weights == C.paper_scenario("path", 1).graph.weights


def test_cells_start_from_the_shipped_paper_m1_scenario():
    assert C.BASE_SCENARIO == scenario_path("paper_m1") and C.BASE_SCENARIO.is_file()
    s = C.paper_scenario("random", 9, error_form="laplacian", tuner={"kind": "ht1", "beta": 10.0},
                         timing={"duration": 2.0})
    assert s.m == 9 and s.error_form == "laplacian" and s.timing.duration == 2.0
    assert s.tuner.kind == "ht1" and s.tuner.gamma == 0.95      # the rest from paper_m1


def test_package_data_is_read_as_a_fresh_copy():
    data = C.paper_data("settings")
    data["random_seed"] = 99
    assert C.paper_data("settings")["random_seed"] == C.RANDOM_SEED == 0


def test_a_diverged_result_loses_every_comparison_and_says_why():
    r = C.CellResult(C.Cell("T3", "star", 1, "local", None), None, "diverged at t = 1 s")
    assert r.value("e", "linf") == float("inf") and not r.settled
    assert r.to_json() == {"table": "T3", "row": "star", "m": 1, "error_form": "local",
                           "diverged": "diverged at t = 1 s"}
    assert C.format_values([1.0, float("inf")]) == "1.00, div"
