"""The one round protocol (netmrac.agent.rounds.RoundDriver) without ROS: fake node shells.

The driver is plain Python; a shell only moves what it sends and records. Fed the inputs of a
round in any order (a neighbour's later rounds first, the leader's blocks late), a driver takes
every round in order, once, sends y(t_{k+1}) after round k, and records what its core computes
from the same inputs.
"""
from __future__ import annotations

import numpy as np
import pytest

import netmrac as nm
from netmrac.agent.params import agent_configs
from netmrac.agent.rounds import TICK_OFFSET_S, RoundDriver, make_core
from netmrac.agent.straight_line import StraightLineCore
from netmrac.base.errors import NodeFailure
from netmrac.model.impairments import LEADER_OUTPUT, REFERENCE, Input
from netmrac.wire.timeline import delta_ns


class Shell:
    """What RoundDriver needs of an AgentNode, keeping what it is given."""

    def __init__(self, cfg, batch_size=4):
        self.cfg = cfg
        self.delta_ns = delta_ns(cfg.delta)
        self.batch_size = batch_size
        self.started = True
        self.sent_y, self.sent_e, self.rows, self.batches, self.said = [], [], [], [], []
        self.batch = []
        self.outputs_heard = [REFERENCE] + ([LEADER_OUTPUT] if cfg.leader_weight > 0 else []) \
            + [Input("y", j) for j in sorted(cfg.in_weights)]

    def get_name(self):
        return f"agent_{self.cfg.agent_id}"

    def has_y_listeners(self):
        return True

    def has_e_listeners(self):
        return self.cfg.ctrl.error_form == "laplacian"

    def send_y(self, stamp, y):
        self.sent_y.append((stamp // self.delta_ns, y))

    def send_e(self, stamp, e):
        self.sent_e.append((stamp // self.delta_ns, e))

    def start_batch(self):
        pass

    def record(self, stamp, row):
        self.rows.append((stamp // self.delta_ns, list(row)))
        self.batch.append(stamp // self.delta_ns)

    def send_batch(self, k):
        if self.batch:
            self.batches.append((self.batch[0], k))
            assert self.batch[-1] == k
            self.batch = []

    def check_publishers(self):
        pass

    def say(self, text):
        self.said.append(text)


def scenario(**sections):
    return nm.load_scenario("default").with_(timing={"dt": 0.001, "delta": 0.002,
                                                     "duration": 0.04}, **sections)


def driver_of(s, ids, **kw):
    configs = agent_configs(s, ids)
    shells = [Shell(c) for c in configs]
    return RoundDriver(shells, make_core(configs), start_timeout=60.0, **kw), shells


def leader_rows(s):
    from netmrac.sim.network import leader_outputs
    r, y_l = leader_outputs(s)
    return list(zip(r.tolist(), y_l.tolist()))


def test_a_lone_agent_takes_each_round_once_in_order_whatever_order_its_inputs_come_in():
    s = scenario()
    driver, (shell,) = driver_of(s, [3])
    reference = StraightLineCore(agent_configs(s, [3]))
    lead = leader_rows(s)
    rounds = s.timing.rounds
    rng = np.random.default_rng(3)
    y = {j: rng.normal(size=rounds + 1).tolist() for j in driver.core.remote_y}
    # every neighbour's y of rounds 0..K arrives before the leader's blocks, newest first
    for k in reversed(range(rounds + 1)):
        for slot, j in enumerate(driver.core.remote_y):
            driver.put(slot, k, y[j][k])
    # a neighbour's y means time has started: y(t_0) is out; no round without the leader's r
    assert shell.rows == [] and [k for k, _ in shell.sent_y] == [0]
    for k0 in range(0, rounds + 1, 4):
        driver.put_block(k0, lead[k0:k0 + 4])
    assert driver.finished
    assert [k for k, _ in shell.rows] == list(range(rounds + 1))
    assert [k for k, _ in shell.sent_y] == list(range(rounds + 1))    # y(0) .. y(K)
    for k, row in shell.rows:
        expected = reference.step(lead[k][0], [y[j][k] for j in reference.remote_y], lead[k][1],
                                  advance=k < rounds)[0]
        assert row == expected
    assert shell.batches[0] == (0, 3) and shell.batches[-1][1] == rounds


def test_a_repeated_or_old_sample_changes_nothing():
    s = scenario()
    driver, (shell,) = driver_of(s, [3])
    lead = leader_rows(s)
    driver.put_block(0, lead[:4])
    driver.put(0, 0, 1.0)
    driver.put(0, 0, 99.0)                 # a repeat of round 0 from the same input
    driver.put(1, 0, 2.0)
    assert [k for k, _ in shell.rows] == [0]
    driver.put(0, 0, 5.0)                  # a round already taken
    assert [k for k, _ in shell.rows] == [0] and driver.round == 1


def test_the_laplacian_form_sends_e_before_it_needs_its_listeners_e():
    s = scenario(adaptation={"error": "laplacian"})
    driver, (shell,) = driver_of(s, [3])
    lead = leader_rows(s)
    driver.put_block(0, lead[:4])
    for slot in range(driver.ny):
        driver.put(slot, 0, 0.5)
    assert [k for k, _ in shell.sent_e] == [0] and shell.rows == []   # waits for e_k(t_0)
    for slot in range(driver.ny, driver.ny + driver.ne):
        driver.put(slot, 0, 0.1)
    assert [k for k, _ in shell.rows] == [0] and [k for k, _ in shell.sent_e] == [0]


def test_a_group_takes_its_members_rounds_together_and_sends_only_what_crosses():
    s = scenario(graph="star_5")
    driver, shells = driver_of(s, [1, 2, 3])
    lead = leader_rows(s)
    assert driver.core.remote_y == [4, 5]
    for k0 in range(0, s.timing.rounds + 1, 4):
        driver.put_block(k0, lead[k0:k0 + 4])
        for k in range(k0, min(k0 + 4, s.timing.rounds + 1)):
            driver.put(0, k, 0.2)
            driver.put(1, k, 0.3)
    assert driver.finished
    assert all([k for k, _ in sh.rows] == list(range(s.timing.rounds + 1)) for sh in shells)


def test_a_silent_input_fails_naming_its_topic_and_the_round(monkeypatch):
    import netmrac.agent.rounds as rounds_module

    s = scenario(graph="star_5")
    driver, _ = driver_of(s, [3])
    driver.put_block(0, leader_rows(s)[:4])
    driver.put(0, 0, 0.1)                 # agent 2's y of round 0; agent 4's never comes
    now = [rounds_module.time.monotonic() + 1000.0]
    monkeypatch.setattr(rounds_module.time, "monotonic", lambda: now[0])
    topics = {Input("y", 2): "/agent_2/y", Input("y", 4): "/agent_4/y"}
    with pytest.raises(NodeFailure, match=r"agent_3: round 0: nothing heard on /agent_4/y "
                                          r"for 10 s"):
        driver.watch(lambda key: topics.get(key, "/netmrac/leader_block"))


@pytest.mark.parametrize("spread", [0.0, 1.0])
def test_real_time_ticks_at_the_agents_slot_count_late_rounds(monkeypatch, spread):
    import netmrac.agent.rounds as rounds_module

    monkeypatch.setattr(rounds_module, "TICK_SPREAD", spread)

    s = scenario(graph="star_5")
    clock = [100.0]
    monkeypatch.setattr(rounds_module.time, "monotonic", lambda: clock[0])
    configs = agent_configs(s, [3])
    configs = [c.__class__(**{**c.__dict__, "mode": "realtime"}) for c in configs]
    shell = Shell(configs[0])
    driver = RoundDriver([shell], make_core(configs), start_timeout=60.0)
    delta = s.timing.delta
    wait = driver.start(100.0)            # the leader started just now
    phase = spread * (3 - 1) / 5 * delta + TICK_OFFSET_S
    assert wait == pytest.approx(phase)
    driver.put_block(0, leader_rows(s)[:4])
    clock[0] = 100.0 + phase + 1e-6
    driver.tick()
    assert [k for k, _ in shell.rows] == [0] and driver.missed == 0
    clock[0] = 100.0 + 3 * delta + phase + 1e-6      # rounds 1 and 2 are late, 3 on time
    driver.tick()
    assert [k for k, _ in shell.rows] == [0, 1, 2, 3] and driver.missed == 2
    names = driver.core.names + [f"age_{key.source_name}" for key in shell.outputs_heard]
    row = dict(zip(names + ["missed"], shell.rows[-1][1]))
    assert row["missed"] == 2            # the count before this round
    assert row["age_r"] == pytest.approx(phase + 1e-6)    # round 3's r: block held ahead
    assert row["age_2"] == pytest.approx(3 * delta + phase + 1e-6)   # nothing heard: round 0
