"""The impairment sweep: its cells carry the loss and delay they are labelled with."""
import pytest

from netmrac.paper import sweep as W


@pytest.mark.slow
def test_the_sweep_is_what_the_docs_say():
    cells = W.impairment_cells("laplacian")
    assert len(cells) == len(W.SWEEP_LOSS) * len(W.SWEEP_DELAY) * len(W.SWEEP_TOPOLOGIES)
    lossy = [c for c in cells if c.labels == {"loss": 0.2, "delay": 5}][0].scenario
    assert lossy.impairments.default.drop == 0.2 and lossy.impairments.default.delay == 5
    assert lossy.timing.delta == W.SWEEP_TIMING["delta"] == 0.01 and lossy.error_form == "laplacian"
    assert W.SWEEP_TOPOLOGIES == ("star", "cyclic", "path", "random") and W.SWEEP_M == 9
