"""The claims of Section 5: computed from the numbers, never hard-coded."""
import copy
import math

import pytest
from paper_fakes import fake_results

from netmrac.paper import verdicts as V
from netmrac.paper.tables import PAPER_T2, PAPER_T3, T3_M, T3_TOPOLOGIES

L2 = {t: dict(zip(T3_M, PAPER_T3["l2"][t])) for t in T3_TOPOLOGIES}
LINF = {t: dict(zip(T3_M, PAPER_T3["linf"][t])) for t in T3_TOPOLOGIES}
CLAIMS = [v.claim for v in V.paper_verdicts()]


def test_every_claim_holds_on_the_papers_own_numbers():
    verdicts = V.paper_verdicts()
    assert len(verdicts) == 5 and all(v.holds for v in verdicts)


def flipped(change) -> dict[str, bool]:
    l2, linf = copy.deepcopy(L2), copy.deepcopy(LINF)
    t2 = copy.deepcopy(PAPER_T2)
    change(l2, linf, t2)
    return {v.claim: v.holds for v in V.verdicts(l2, linf, t2["l2"], t2["linf"])}


@pytest.mark.parametrize("claim, change", [
    (0, lambda l2, linf, t2: l2["path"].__setitem__(1, 80.0)),
    (1, lambda l2, linf, t2: l2["star"].__setitem__(7, 73.0)),          # L2 up at 5 -> 7
    (1, lambda l2, linf, t2: linf["star"].__setitem__(9, 31.0)),        # L_inf down at 7 -> 9
    (2, lambda l2, linf, t2: l2["cyclic"].__setitem__(11, 120.0)),
    (3, lambda l2, linf, t2: linf["path"].__setitem__(5, 29.0)),        # below Cyclic's 29.59
    (3, lambda l2, linf, t2: l2["path"].__setitem__(13, 160.0)),        # above Cyclic's 156.17
    (3, lambda l2, linf, t2: linf["cyclic"].__setitem__(13, 200.0)),    # no longer the highest
    (4, lambda l2, linf, t2: t2["linf"].__setitem__("ht2", 60.0)),
    (4, lambda l2, linf, t2: t2["l2"].__setitem__("ht1", math.inf)),    # a diverged run
])
def test_changing_one_number_flips_exactly_its_claim(claim, change):
    holds = flipped(change)
    assert holds == {c: c != CLAIMS[claim] for c in CLAIMS}


def test_verdicts_show_the_numbers_and_skip_claims_without_data():
    star = V.verdicts(L2, LINF)[1]
    assert "76.88, 73.68" in star.evidence and star.line().startswith("holds: Star")
    assert [v.claim for v in V.verdicts({}, {}, PAPER_T2["l2"], PAPER_T2["linf"])] == \
        [CLAIMS[4]]


def test_results_feed_the_verdicts():
    verdicts = V.result_verdicts(fake_results(1.5, diverge={("ht1", 9)}), "local", "e")
    assert [v.holds for v in verdicts] == [True, True, True, True, False]
    assert "div" in verdicts[4].evidence
    assert V.result_verdicts(fake_results(), "laplacian", "e") == []   # no cells of that form
