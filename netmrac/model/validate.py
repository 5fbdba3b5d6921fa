"""One validator per contract, shared by the scenario loader and every node's parameters.

A scenario file and the ROS params the launcher writes from it describe the same things
(timing, transfer functions, the reference, a node's in-weights, node names); each is checked
here, once, so that a params file written by hand is held to the scenario's rules: lists are
lists, numbers are in range, Delta is a multiple of dt, parallel lists have one length. Every
rejection is one :class:`ConfigError` line naming the source, the field, the problem and what
is allowed.

Values arrive raw (as read from YAML or ROS); :data:`MISSING` marks a value that is absent.
"""
from __future__ import annotations

import array
import math
import re
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from netmrac.base.errors import ConfigError, quote
from netmrac.base.yamlfile import check_number, check_numbers, describe
from netmrac.graph.graph import TOLERANCE
from netmrac.model.defaults import (COUPLINGS, MAX_COEFFICIENT, MAX_DT, MAX_GAIN, MAX_ROUNDS,
                                    MAX_SIGNAL, MAX_TIMEOUT, MAX_WINDOW, MIN_DELTA, REFERENCE_KINDS,
                                    RK4_REAL_LIMIT, TUNERS)
from netmrac.model.reference import Reference, Sinusoid
from netmrac.model.transfer import TransferFunction, assumption1_problems

class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()   # a value that is absent (``is missing``)
RATIO_TOLERANCE = 1e-9      # relative, on Delta / dt being an integer
ROUNDS_TOLERANCE = 1e-6     # relative, on T / Delta being an integer


@dataclass(frozen=True)
class Timing:
    """dt (RK4 step), Delta = substeps * dt (round / record period), T = rounds * Delta, and
    how the agents hear each other. Build one with :func:`check_timing`.

    ``coupling``: ``sampled`` holds r, y_l and the neighbours' values over a round (what a
    node computes); ``continuous`` integrates the whole network as one ODE, every RK4 stage
    seeing every signal at its own time (in process only; Delta then only sets the records).
    """

    dt: float
    delta: float
    duration: float
    coupling: str = "sampled"

    @property
    def substeps(self) -> int:
        """RK4 steps per communication round (Delta / dt)."""
        return int(round(self.delta / self.dt))

    @property
    def rounds(self) -> int:
        """Communication rounds of the run (T / Delta)."""
        return int(round(self.duration / self.delta))


class TimedConfig:
    """A node's configuration that carries a :class:`Timing` as ``timing``: its dt, Delta,
    rounds and substeps read through (agent and leader params alike)."""

    timing: Timing

    @property
    def dt(self) -> float:
        return self.timing.dt

    @property
    def delta(self) -> float:
        return self.timing.delta

    @property
    def rounds(self) -> int:
        return self.timing.rounds

    @property
    def substeps(self) -> int:
        return self.timing.substeps


@dataclass(frozen=True)
class TunerSpec:
    """Tuner kind (gradient Eq. 22, ht1 Eqs. 34-35, ht2 Eq. 33) and its gains gamma, beta, mu."""

    kind: str
    gamma: float
    beta: float
    mu: float


def missing(source: str, field: str, doc: str = "see the format in the README") -> ConfigError:
    """The error of an absent required value."""
    return ConfigError(source, field, "is missing", doc)


def check_list(value: Any, source: str, field: str) -> list:
    """``value`` as a list; a scalar or text where a list belongs is one ConfigError line."""
    if isinstance(value, (list, tuple, array.array)):
        return list(value)
    raise ConfigError(source, field, f"must be a list, got {describe(value)}", "[v1, v2, ...]")


def check_timing(dt: Any, delta: Any, *, source: str, duration: Any = MISSING,
                 rounds: Any = MISSING, coupling: Any = "sampled",
                 prefix: str = "timing.") -> Timing:
    """Validate dt, Delta, the run length (a duration in s, or whole ``rounds``), the coupling.

    dt is in (0, MAX_DT]; Delta = k dt for an integer k >= 1 (so dt <= Delta); the run is a
    whole number K >= 1 of rounds; the run integrates at most MAX_ROUNDS RK4 steps. Fields are
    named ``<prefix>dt``, ``<prefix>delta``, ``<prefix>duration`` / ``<prefix>rounds``.
    """
    if dt is MISSING:
        raise missing(source, f"{prefix}dt")
    dt = check_number(dt, source, f"{prefix}dt", low=0.0, low_open=True, high=MAX_DT)
    delta = dt if delta is MISSING else check_round_length(delta, source, f"{prefix}delta")
    ratio = delta / dt                  # may be inf (dt = 5e-324): the cap comes first
    if not ratio <= MAX_ROUNDS:
        raise ConfigError(source, f"{prefix}delta", f"is {delta:g} s, {_times(ratio)} dt = "
                          f"{dt:g} s", f"delta / dt <= {MAX_ROUNDS:.0e} (MAX_ROUNDS integration "
                          "steps per run)")
    if abs(ratio - round(ratio)) > RATIO_TOLERANCE * ratio or round(ratio) < 1:
        raise ConfigError(source, f"{prefix}delta", f"is {delta:g} s, not a multiple of "
                          f"dt = {dt:g} s", "delta = k * dt for an integer k >= 1")
    if rounds is not MISSING:
        check_rounds(rounds, source, f"{prefix}rounds")
        count = rounds
        duration = rounds * delta
    else:
        if duration is MISSING:
            raise missing(source, f"{prefix}duration")
        duration = check_number(duration, source, f"{prefix}duration", low=0.0, low_open=True)
        count = duration / delta
        if not count * round(ratio) <= MAX_ROUNDS:
            steps = count * round(ratio)
            raise ConfigError(source, f"{prefix}duration", f"is {duration:g} s: "
                              f"{'more than 1e308' if math.isinf(steps) else f'{steps:.3g}'} "
                              f"integration steps of dt = {dt:g} s",
                              f"at most {MAX_ROUNDS:.0e} integration steps (MAX_ROUNDS; raise dt "
                              "or shorten duration)")
        if abs(count - round(count)) > ROUNDS_TOLERANCE * max(count, 1) or round(count) < 1:
            raise ConfigError(source, f"{prefix}duration", f"is {duration:g} s, not a whole "
                              f"number of rounds of delta = {delta:g} s",
                              "duration = K * delta for an integer K >= 1")
    if count * round(ratio) > MAX_ROUNDS:
        raise ConfigError(source, f"{prefix}dt", f"gives {count * round(ratio):.3g} "
                          "integration steps", f"at most {MAX_ROUNDS:.0e} steps (raise dt or "
                          "shorten duration)")
    return Timing(dt, delta, duration, check_kind(coupling, source, f"{prefix}coupling",
                                                  COUPLINGS))


def _times(ratio: float) -> str:
    """``"1e+311 times"``-like words for a ratio that may be inf."""
    return "more than 1e308 times" if math.isinf(ratio) else f"{ratio:.3g} times"


def check_window(window: Any, source: str, field: str) -> int:
    """The sync window W: an integer in 1..MAX_WINDOW (QoS depth 4 W + 16 stays small)."""
    if isinstance(window, bool) or not isinstance(window, int) or not 1 <= window <= MAX_WINDOW:
        raise ConfigError(source, field, f"is {quote(window)}", f"an integer in 1..{MAX_WINDOW} "
                          "(MAX_WINDOW rounds; the QoS depth is 4 * window + 16)")
    return window


def check_timeout(timeout: Any, source: str, field: str) -> float:
    """A sync node's wait for a neighbour in s: > 0 and at most MAX_TIMEOUT (a day)."""
    return check_number(timeout, source, field, low=0.0, low_open=True, high=MAX_TIMEOUT)


MAX_DELTA = MAX_ROUNDS * MAX_DT
"""Longest communication period in s: a round holds at most MAX_ROUNDS RK4 steps of MAX_DT."""


def check_round_length(delta: Any, source: str, field: str) -> float:
    """The communication period Delta in s: MIN_DELTA (1 us; stamps are in ns) to MAX_DELTA."""
    return check_number(delta, source, field, low=MIN_DELTA, high=MAX_DELTA)


def check_rounds(rounds: Any, source: str, field: str) -> int:
    """A run's number of rounds K: an integer in 1..MAX_ROUNDS (each round is a step at least)."""
    if isinstance(rounds, bool) or not isinstance(rounds, int) or not 1 <= rounds <= MAX_ROUNDS:
        raise ConfigError(source, field, f"is {quote(rounds)}", f"an integer in 1..{MAX_ROUNDS}")
    return rounds


def check_transfer_function(num: Any, den: Any, source: str, field: str, *,
                            leader: bool = False) -> TransferFunction:
    """A transfer function ``num/den`` (lists, highest power first) that meets Assumption 1.

    Fields are ``<field>.num`` and ``<field>.den``; ``leader`` also requires stability (Eq. 2).
    """
    for key, value in (("num", num), ("den", den)):
        if value is MISSING:
            raise missing(source, f"{field}.{key}")
    coefficients = {}
    for key, value in (("num", num), ("den", den)):
        values = check_numbers(value, source, f"{field}.{key}")
        for k, c in enumerate(values):
            if abs(c) > MAX_COEFFICIENT:      # 1e308 would overflow RK4 into numpy warnings
                raise ConfigError(source, f"{field}.{key}[{k}]", f"is out of range ({c:g})",
                                  f"|coefficient| <= {MAX_COEFFICIENT:g} (MAX_COEFFICIENT)")
        lead, largest = (values[0] if len(values) > 1 else 0.0), max(map(abs, values))
        if lead != 0.0 and largest / abs(lead) > MAX_COEFFICIENT:
            # its roots would be as large as that ratio (np.roots overflows for 5e-324)
            raise ConfigError(source, f"{field}.{key}[0]", f"is {lead:g}, too small beside the "
                              f"other coefficients (up to {largest:g})",
                              f"a leading coefficient with |c_k / c_0| <= {MAX_COEFFICIENT:g} "
                              "(MAX_COEFFICIENT), or leave a zero term out")
        coefficients[key] = tuple(values)
    tf = TransferFunction(coefficients["num"], coefficients["den"])
    problems = assumption1_problems(tf, leader=leader)
    if problems:
        key, problem, allowed = problems[0]
        raise ConfigError(source, f"{field}.{key}", problem, allowed + " (Assumption 1)")
    return tf


def check_tuner(kind: Any, gamma: Any, beta: Any, mu: Any, source: str, *,
                prefix: str = "tuner.") -> TunerSpec:
    """gamma > 0, mu >= 0, beta > 0 for the high-order tuners (>= 0 for gradient, unused),
    each at most MAX_GAIN (a larger adaptation gain overflows the first RK4 step)."""
    kind = check_kind(kind, source, f"{prefix}kind", TUNERS)
    if gamma is MISSING:
        raise missing(source, f"{prefix}gamma")
    return TunerSpec(kind, check_number(gamma, source, f"{prefix}gamma", low=0.0, low_open=True,
                                        high=MAX_GAIN),
                     check_number(beta, source, f"{prefix}beta", low=0.0,
                                  low_open=kind != "gradient", high=MAX_GAIN),
                     check_number(mu, source, f"{prefix}mu", low=0.0, high=MAX_GAIN))


def check_filter_poles(poles: Any, source: str, field: str) -> tuple[float, ...]:
    """The filter's poles: negative real numbers (Eq. 13: H(s) stable); none for n = 1."""
    values = tuple(check_numbers(check_list(poles, source, field), source, field, min_len=0))
    for k, pole in enumerate(values):
        if pole >= 0:
            raise ConfigError(source, f"{field}[{k}]", f"is {pole:g}: the filter is unstable",
                              "negative real poles (Eq. 13: H(s) stable)")
    return values


def check_filter_order(poles: Sequence[float], order: int, source: str, field: str) -> None:
    """n - 1 filter poles for plants of order n (Eqs. 14-15)."""
    if len(poles) != order - 1:
        raise ConfigError(source, field, f"has {len(poles)} poles but the plants have order "
                          f"{order}", f"{order - 1} poles (filters of order n - 1, Eqs. 14-15)")


def check_plant_state(x0: Any, order: int, source: str, field: str) -> tuple[float, ...]:
    """The plant's initial state x(0): n numbers."""
    values = tuple(check_numbers(check_list(x0, source, field), source, field, **SIGNAL_BOUNDS))
    if len(values) != order:
        raise ConfigError(source, field, f"has {len(values)} entries", f"{order} (the plant order)")
    return values


def check_gains(theta: Any, order: int, bias: bool, source: str, field: str, *,
                alternatives: str = "") -> tuple[float, ...]:
    """Initial gains theta(0): p = 2n (+ 1 with bias) numbers (Eq. 16a)."""
    values = tuple(check_numbers(check_list(theta, source, field), source, field,
                                 **SIGNAL_BOUNDS))
    p = 2 * order + int(bias)
    if len(values) != p:
        raise ConfigError(source, field, f"has {len(values)} entries",
                          f"{p} = 2n{' + 1 (bias)' if bias else ''}{alternatives}")
    return values


SIGNAL_BOUNDS = {"low": -MAX_SIGNAL, "high": MAX_SIGNAL}
"""Of a reference level, disturbance, initial state or gain: a larger one puts the run past
the divergence bound at once, and the run would then be reported as diverged, blaming the
tuner or the step."""


def check_signal(value: Any, source: str, field: str) -> float:
    """A reference level, disturbance, initial state or gain: finite, |value| <= MAX_SIGNAL."""
    return check_number(value, source, field, **SIGNAL_BOUNDS)


def rk4_growth(z: complex) -> float:
    """|R(z)|, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24: the factor by which one classical RK4
    step of size dt multiplies the mode of a pole lambda, z = lambda dt."""
    return abs(1 + z * (1 + z / 2 * (1 + z / 3 * (1 + z / 4))))


def check_rk4_step(poles: Sequence[complex], dt: float, source: str, poles_field: str,
                   dt_field: str = "timing.dt") -> None:
    """Every stable pole stays stable under RK4 with step ``dt`` (|R(lambda dt)| <= 1).

    A pole too fast for the step makes RK4 grow what decays -- the run then overflows and
    looks like an adaptive-control divergence. Unstable poles (Re lambda >= 0) are left alone:
    their growth is the plant's own.
    """
    for pole in poles:
        pole = complex(pole)
        if pole.real >= 0 or rk4_growth(pole * dt) <= 1.0 + 1e-12:
            continue
        # the largest stable step for this pole, by bisection (RK4's region lies in |z| < 2.9)
        low, h = 0.0, min(dt, 2.9 / abs(pole))
        for _ in range(60):
            h_mid = (low + h) / 2
            low, h = (h_mid, h) if rk4_growth(pole * h_mid) <= 1.0 else (low, h_mid)
        shown = f"{pole.real:.4g}" if pole.imag == 0 else f"{pole:.4g}"
        raise ConfigError(source, dt_field, f"is {dt:g}: too coarse for the pole {shown} of "
                          f"{poles_field} (|lambda dt| = {abs(pole) * dt:.3g}; RK4 would make it "
                          "grow)", f"{dt_field} <= {_three_digits_down(low):.3g} (RK4 damps a "
                          "real pole up to "
                          f"|lambda dt| = {RK4_REAL_LIMIT}), or a slower pole")


def _three_digits_down(x: float) -> float:
    """``x`` rounded down to three significant digits (advice that is itself accepted)."""
    if x <= 0 or not math.isfinite(x):
        return x
    unit = 10.0 ** (math.floor(math.log10(x)) - 2)
    return math.floor(x / unit) * unit


def check_reference_sampling(reference: Reference, dt: float, source: str,
                             field: Callable[[str], str] = lambda key: f"reference.{key}",
                             component_field: Callable[[int, str], str] | None = None) -> None:
    """The reference is resolved by the step ``dt``: sinusoids below the Nyquist frequency
    1/(2 dt), a square wave's period at least 2 dt."""
    nyquist = 0.5 / dt
    name = component_field or (lambda k, key: f"{field('components')}[{k}].{key}")
    for k, comp in enumerate(reference.components or ()):
        if comp.frequency_hz > nyquist:
            where = field("frequency_hz") if reference.kind == "sine" and component_field is None \
                and len(reference.components) == 1 else name(k, "frequency_hz")
            raise ConfigError(source, where, f"is {comp.frequency_hz:g} Hz, above the Nyquist "
                              f"frequency {nyquist:g} Hz of timing.dt = {dt:g}",
                              f"at most {nyquist:g} Hz, or a smaller timing.dt")
    if reference.kind == "square" and reference.period < 2 * dt:
        raise ConfigError(source, field("period"), f"is {reference.period:g} s, shorter than two "
                          f"steps of timing.dt = {dt:g}", f"at least {2 * dt:g} s")


def check_bool(value: Any, source: str, field: str) -> bool:
    """true or false."""
    if not isinstance(value, bool):
        raise ConfigError(source, field, f"must be true or false, got {value!r}", "true | false")
    return value


def check_kind(value: Any, source: str, field: str, choices: Sequence[str]) -> str:
    """One of ``choices``."""
    if value is MISSING:
        raise missing(source, field)
    if not isinstance(value, str):
        raise ConfigError(source, field, f"must be text, got {describe(value)}",
                          " | ".join(choices))
    if value not in choices:
        raise ConfigError(source, field, f"is {value!r}", " | ".join(choices))
    return value


def check_reference(kind: Any, source: str, *, amplitude: Any = MISSING, offset: Any = 0.0,
                    start: Any = 0.0, period: Any = MISSING, frequency_hz: Any = MISSING,
                    phase: Any = 0.0, components: Sequence[tuple[Any, Any, Any]] | None = None,
                    field: Callable[[str], str] = lambda key: f"reference.{key}",
                    component_field: Callable[[int, str], str] | None = None) -> Reference:
    """The reference r(t): step {amplitude, offset, start}, square {amplitude, offset, period},
    sine {amplitude, frequency_hz, phase, offset} or sines {components, offset}.

    ``components`` lists (amplitude, frequency_hz, phase) triples (required for ``sines``; for
    ``sine`` exactly one, or none and the top-level amplitude/frequency_hz/phase);
    ``field(key)`` names a top-level field and ``component_field(k, key)`` a component's.
    """
    kind = check_kind(kind, source, field("kind"), REFERENCE_KINDS)

    def number(key: str, value: Any, **bounds) -> float:
        if value is MISSING:
            raise missing(source, field(key))
        return check_number(value, source, field(key), **bounds)

    level = SIGNAL_BOUNDS
    offset = number("offset", offset, **level)
    if kind == "step":
        return Reference(kind, amplitude=number("amplitude", amplitude, **level), offset=offset,
                         start=number("start", start, low=0.0))
    if kind == "square":
        return Reference(kind, amplitude=number("amplitude", amplitude, **level), offset=offset,
                         period=number("period", period, low=0.0, low_open=True))
    if kind == "sine" and components is None:
        comp = Sinusoid(number("amplitude", amplitude, **level),
                        number("frequency_hz", frequency_hz, low=0.0), number("phase", phase))
        return Reference(kind, offset=offset, components=(comp,))
    if not components or (kind == "sine" and len(components) != 1):
        raise ConfigError(source, field("components"), f"has {len(components or ())} "
                          "components", "exactly one for sine" if kind == "sine"
                          else "a non-empty list [{amplitude: A, frequency_hz: F, phase: P}, ...]")
    name = component_field or (lambda k, key: f"{field('components')}[{k}].{key}")
    comps = []
    for k, (a, f, p) in enumerate(components):
        values = []
        for key, value, bounds in (("amplitude", a, level), ("frequency_hz", f, {"low": 0.0}),
                                   ("phase", p, {})):
            if value is MISSING:
                raise missing(source, name(k, key))
            values.append(check_number(value, source, name(k, key), **bounds))
        comps.append(Sinusoid(*values))
    return Reference(kind, offset=offset, components=tuple(comps))


def check_id_list(value: Any, source: str, field: str, m: int, *,
                  exclude: int | None = None) -> list[int]:
    """A list of distinct agent ids 1..m (``exclude``: an id the list must not hold)."""
    ids = check_list(value, source, field)
    for j in ids:
        if isinstance(j, bool) or not isinstance(j, int) or not 1 <= j <= m:
            raise ConfigError(source, field, f"holds {j!r}", f"agent ids 1..{m}")
        if j == exclude:
            raise ConfigError(source, field, f"holds {j}: agent {j} would hear itself",
                              f"agent ids 1..{m} other than {j}")
    if len(set(ids)) != len(ids):
        raise ConfigError(source, field, f"repeats an id in {ids}", "distinct agent ids")
    return ids


def check_weights(ids: Sequence[int], weights: Any, source: str, field: str, *,
                  ids_field: str, leader_weight: float | None = None) -> dict[int, float]:
    """One weight w_ij > 0 per id; with ``leader_weight`` the row (leader included) sums to 1.

    The same rules as a graph file's rows (D = I, Section 2), with the graph's tolerance.
    """
    values = check_numbers(check_list(weights, source, field), source, field, min_len=0)
    if len(values) != len(ids):
        raise ConfigError(source, field, f"has {len(values)} weights for {len(ids)} ids in "
                          f"{ids_field}", f"one weight per id of {ids_field}")
    for k, w in enumerate(values):
        if w <= 0:
            raise ConfigError(source, f"{field}[{k}]", f"is {w:g}", "a weight > 0")
    if leader_weight is not None:
        total = math.fsum(values) + leader_weight
        if abs(total - 1.0) > TOLERANCE:
            raise ConfigError(source, field, f"sum with leader_weight to {total:.12g}",
                              "weights summing to 1 (D = I)")
    return dict(zip(ids, values))


NODE_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,254}")
"""A ROS 2 node name (rcl's rule: letters, digits, underscores; not starting with a digit)."""
TOPIC_NAME = re.compile(r"/?[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*")
"""A fully expanded ROS 2 topic name without substitutions (``/agent_1/y``)."""


def check_name_list(value: Any, source: str, field: str, *, min_len: int = 0,
                    allowed: str = "names", pattern: re.Pattern | None = None
                    ) -> tuple[str, ...]:
    """A list of distinct non-empty names (node names, topics), each matching ``pattern``."""
    names = check_list(value, source, field)
    if len(names) < min_len:
        raise ConfigError(source, field, f"has {len(names)} entries",
                          f"a list of at least {min_len} {allowed}")
    for k, name in enumerate(names):
        if not isinstance(name, str) or not name.strip() or (
                pattern is not None and not pattern.fullmatch(name)):
            raise ConfigError(source, f"{field}[{k}]", f"is {quote(name)}",
                              f"non-empty {allowed}" if pattern is None else
                              f"{allowed} matching {pattern.pattern}")
    if len(set(names)) != len(names):
        raise ConfigError(source, field, "repeats a name", f"distinct {allowed}")
    return tuple(names)
