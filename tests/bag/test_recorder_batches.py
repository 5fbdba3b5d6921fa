"""The recorder's check of each source's batches: a gap or a repeat ends the run in one line,
and in real time the line says why a batch goes missing (nothing paces a real-time run)."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

pytest.importorskip("rclpy")

from netmrac.base.errors import NodeFailure  # noqa: E402
from netmrac.bag.recorder import RecorderNode  # noqa: E402
from netmrac.wire.batch import BatchCodec  # noqa: E402

DELTA_NS = 1_000_000


def _batch(k0: int, n: int = 16) -> bytes:
    return BatchCodec("agent_3", ["y", "e"]).encode(k0 * DELTA_NS, [[0.0, 0.0]] * n)


@pytest.mark.parametrize("mode, k0, expected", [
    ("realtime", 192, r"/agent_3/batch: rounds 192\.\.207 after round -1 \(rounds 0\.\.191 never "
                      r"arrived: nothing paces a real-time run, and this machine cannot take "
                      r"Delta = 1 ms with this many processes \(try a larger Delta or "
                      r"--group\)\)$"),
    ("sync", 192, r"rounds 192\.\.207 after round -1 \(a batch was lost or repeated\)$"),
    ("realtime", -16, r"rounds -16\.\.-1 after round -1 \(a batch was lost or repeated\)$"),
])
def test_a_gap_in_a_sources_batches_is_one_line_naming_it(mode, k0, expected):
    recorder = SimpleNamespace(mode=mode, delta_ns=DELTA_NS, last={"/agent_3/batch": -1})
    with pytest.raises(NodeFailure, match=expected) as info:
        RecorderNode._on_batch(recorder, "/agent_3/batch", _batch(k0))
    assert "\n" not in str(info.value)
