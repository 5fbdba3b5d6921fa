"""Delays and packet loss on the links a follower hears (beyond the paper; Section 6 names them).

A *link* is one directed channel ``sender -> receiver`` for one signal: the output y_j that
agent i hears (Eq. 3), the leader output y_l for a first-layer agent, and e_k for the Laplacian
error form (Eq. 22, agent i hears the errors of the agents k that listen to it). The model sits
where the receiver takes the value in: :meth:`Link.take` gets the value sent at round k and
returns the value the receiver uses at round k. The reference r is not impaired.

Per message sent at round s (drawn once, in round order, from the link's own generator):

* it is lost with probability ``drop``, and always once the sender or the link is silent
  (sent at ``s * Delta >= from``);
* otherwise it arrives at round ``s + delay + U{0..random_delay}``.

At round k the receiver uses the freshest message that has arrived (largest s with arrival
<= k), i.e. it holds the last delivered value; an overtaken stale message is ignored. Before
anything has arrived it uses the round-0 value (what a node knows from the start). With
``drop = 0``, ``delay = random_delay = 0`` and no silence a link is the identity.

The generator of a link is seeded from (seed, receiver, sender, channel), so the draws do not
depend on how agents are spread over processes nor on the order links are built: the ROS node
and the in-process simulation (:class:`NetworkLinks`) use the same :class:`Link` objects.
"""
from __future__ import annotations

import math
from typing import Iterable

import numpy as np

from netmrac.graph.graph import LEADER
from netmrac.model.defaults import MAX_ROUNDS
from netmrac.model.impairments import (CHANNELS, Impairments, Input, LinkImpairment, Sender,
                                      link_name)

NEVER = np.iinfo(np.int64).max // 4   # arrival round of a lost message
BLOCK = 1024                           # messages drawn per generator call

def _sender_code(sender: Sender) -> int:
    return 0 if sender == LEADER else int(sender)


class Link:
    """One impaired channel ``sender -> receiver``; the receiver calls :meth:`take` each round.

    Parameters
    ----------
    imp : LinkImpairment
    seed : int
        The scenario's impairment seed.
    receiver, sender : agent ids (sender may be ``"leader"``)
    channel : ``"y"`` or ``"e"``
    silent_round : int or None
        First round whose message is lost for good (None: never).
    """

    def __init__(self, imp: LinkImpairment, seed: int, receiver: int, sender: Sender,
                 channel: str = "y", silent_round: int | None = None):
        if channel not in CHANNELS:
            raise ValueError(f"channel {channel!r} is not one of {CHANNELS}")
        self.imp, self.receiver, self.sender, self.channel = imp, receiver, sender, channel
        self.silent_round = silent_round
        self._random = imp.drop > 0 or imp.random_delay > 0
        self._rng = np.random.default_rng(
            [seed, receiver, _sender_code(sender), CHANNELS.index(channel)])
        self._arrival = np.zeros(0, dtype=np.int64)
        # take() state: ring buffer of the last delay + random_delay + 1 values
        self._size = imp.delay + imp.random_delay + 1
        self._buffer = np.zeros(self._size)
        self._next = 0
        self._best = -1
        self._held = 0.0

    @property
    def identity(self) -> bool:
        """True when every value is used in the round it is sent."""
        return self.imp.trivial and self.silent_round is None

    @property
    def last_source(self) -> int:
        """Send round of the value the last :meth:`take` returned (0 before any arrival)."""
        return max(self._best, 0)

    def lost(self, k: int) -> bool:
        """True when the message sent at round k never arrives (dropped or silenced)."""
        return bool(self.arrivals(k + 1)[k] >= NEVER)

    def arrivals(self, rounds: int) -> np.ndarray:
        """Arrival round of the messages sent at rounds 0..rounds-1 (:data:`NEVER` if lost)."""
        while self._arrival.size < rounds:
            s = np.arange(self._arrival.size, self._arrival.size + BLOCK, dtype=np.int64)
            arrive = s + self.imp.delay
            if self._random:
                u = self._rng.random((BLOCK, 2))       # [drop draw, delay draw] per message
                extra = np.minimum((u[:, 1] * (self.imp.random_delay + 1)).astype(np.int64),
                                   self.imp.random_delay)
                arrive = np.where(u[:, 0] < self.imp.drop, NEVER, arrive + extra)
            if self.silent_round is not None:
                arrive = np.where(s >= self.silent_round, NEVER, arrive)
            self._arrival = np.concatenate((self._arrival, arrive))
        return self._arrival[:rounds]

    def source_rounds(self, rounds: int) -> np.ndarray:
        """For rounds k = 0..rounds-1 the send round of the value used (0 before any arrival)."""
        arrive = self.arrivals(rounds)
        sent = np.flatnonzero(arrive < rounds)
        best = np.full(rounds, -1, dtype=np.int64)
        np.maximum.at(best, arrive[sent], sent)
        return np.maximum(np.maximum.accumulate(best), 0)

    def take(self, k: int, value: float) -> float:
        """The value the receiver uses at round k, given the value sent at round k.

        Rounds must be taken in order 0, 1, 2, ... (one call per round).
        """
        if k != self._next:
            raise ValueError(f"link {link_name(self.receiver, self.sender)} ({self.channel}): "
                             f"round {k} taken, expected round {self._next}")
        self._next += 1
        self._buffer[k % self._size] = value
        if k == 0:
            self._held = float(value)
        arrive = self.arrivals(k + 1)
        for s in range(k - self.imp.delay, max(k - self._size, self._best), -1):
            if arrive[s] <= k:
                self._best, self._held = s, float(self._buffer[s % self._size])
                break
        return self._held


def agent_links(imp: Impairments, agent_id: int, *, in_neighbours: Iterable[int],
                hears_leader: bool, out_neighbours: Iterable[int] = (),
                delta: float) -> dict[Input, Link]:
    """The links agent ``agent_id`` takes its inputs through, keyed by :class:`Input`.

    ``Input("y", j)`` for each in-neighbour j, ``Input("y", "leader")`` when it hears the
    leader, and ``Input("e", k)`` for each agent k that listens to it (pass ``out_neighbours``
    only with the Laplacian error form). This is what a node builds once, from its own
    configuration.
    """
    inputs = [Input("y", LEADER)] if hears_leader else []
    inputs += [Input("y", j) for j in in_neighbours] + [Input("e", k) for k in out_neighbours]
    return {key: _make_link(imp, agent_id, key.sender, key.channel, delta) for key in inputs}


def _make_link(imp: Impairments, receiver: int, sender: Sender, channel: str,
               delta: float) -> Link:
    start = imp.silent_from(receiver, sender)
    # a silence that starts after the longest possible run (MAX_ROUNDS) never starts; the
    # ratio of a huge `from` to Delta would not even convert to a round number
    after = None if start is None else start / delta
    silent_round = None if after is None or after > MAX_ROUNDS else math.ceil(after - 1e-9)
    return Link(imp.link(receiver, sender), imp.seed, receiver, sender, channel, silent_round)


class NetworkLinks:
    """Every non-identity link of one or more scenarios, applied to whole rounds at once.

    The simulation computes what the agents would hear with perfect links (Eq. 3, Eq. 22)
    and adds the deviation these links cause; identity links are left out (deviation 0).
    Agents are indexed 0..count-1 over all stacked scenarios; column ``count`` of the output
    history is y_l.
    """

    def __init__(self, count: int, rounds: int,
                 links: Iterable[tuple[Link, int, int, float]]):
        """``links``: (link, receiver index, sender column, weight w) in the stacked network."""
        self.count, self.rounds = count, rounds
        by_channel: dict[str, list] = {ch: [] for ch in CHANNELS}
        for link, recv, col, w in links:
            by_channel[link.channel].append((link, recv, col, w))
        self._ch = {}
        for ch, items in by_channel.items():
            if not items:
                continue
            src = np.array([lk.source_rounds(rounds + 1) for lk, *_ in items], dtype=np.int32)
            recv = np.array([r for _, r, _, _ in items])
            col = np.array([c for _, _, c, _ in items])
            w = np.array([w for *_, w in items])
            hist = np.zeros((rounds + 1, count + 1 if ch == "y" else count))
            self._ch[ch] = (src, recv, col, w, hist)

    @classmethod
    def for_scenario(cls, scenario, offset: int = 0, count: int | None = None) -> "NetworkLinks":
        """The links of ``scenario``, its agents at ``offset..`` of a network of ``count``."""
        return cls(count or scenario.m, scenario.timing.rounds, scenario_links(scenario, offset,
                                                                               count))

    @property
    def empty(self) -> bool:
        return not self._ch

    def _deviation(self, ch: str, k: int) -> np.ndarray:
        src, recv, col, w, hist = self._ch[ch]
        heard = hist[src[:, k], col] - hist[k, col]
        return np.bincount(recv, weights=w * heard, minlength=self.count)

    def reference_deviation(self, k: int, y: np.ndarray, y_leader: float) -> np.ndarray:
        """sum_j w_ij (y_j heard - y_j sent) at round k, per receiver i (zero when unimpaired)."""
        if "y" not in self._ch:
            return np.zeros(self.count)
        hist = self._ch["y"][4]
        hist[k, :self.count] = y
        hist[k, self.count] = y_leader
        return self._deviation("y", k)

    def error_deviation(self, k: int, e: np.ndarray) -> np.ndarray:
        """sum_k w_ki (e_k heard - e_k sent) at round k, per receiver i (Laplacian form)."""
        if "e" not in self._ch:
            return np.zeros(self.count)
        self._ch["e"][4][k] = e
        return self._deviation("e", k)


def scenario_links(scenario, offset: int = 0,
                   count: int | None = None) -> list[tuple[Link, int, int, float]]:
    """(link, receiver index, sender column, weight) of every non-identity link of a scenario."""
    imp, g = scenario.impairments, scenario.graph
    if imp == "none":
        return []
    count = count or scenario.m
    out = []
    laplacian = scenario.error_form == "laplacian"
    for i in g.agent_ids:
        links = agent_links(imp, i, in_neighbours=g.in_neighbours(i),
                            hears_leader=g.leader_weight(i) > 0,
                            out_neighbours=g.out_neighbours(i) if laplacian else (),
                            delta=scenario.timing.delta)
        for (ch, j), link in links.items():
            if link.identity:
                continue
            if ch == "y":
                col = count if j == LEADER else offset + j - 1
                w = g.leader_weight(i) if j == LEADER else g.weights[i][j]
            else:
                col, w = offset + j - 1, g.weights[j][i]      # e_j heard by i: w_ji
            out.append((link, offset + i - 1, col, w))
    return out
