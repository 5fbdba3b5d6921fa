"""What a divergence message says: what was tried, and what the docs say about that tuner.

One text for the in-process simulation (:func:`netmrac.sim.network.simulate`) and the agent
nodes (``agent_<i>: diverged ...``). The per-tuner notes summarise measurements documented in
docs/paper-reproduction.md ("Fair tuner comparison") and are checked by
tests/model/test_divergence_advice.py:

* gradient (Θ): diverges only at adaptation gains far beyond the tuner search's best
  (γ = 100), and then as an RK4 step too coarse for γ|η|²: a smaller ``timing.dt`` runs.
* ht1 (Θ₁): with β μ |η|² large the tuner is stiff; such divergences are RK4 instabilities
  (at dt = 1e-4 the same gains run): lower ``timing.dt`` first.
* ht2 (Θ₂): fragile -- its 1/N normalisation slows adaptation while the plants are unstable;
  a closed-loop divergence that a smaller dt or γ does not cure. Faster adaptation (the
  search's best Θ₂ point, γ = 100, β = 100, μ = 0.01) or another tuner does.
"""
from __future__ import annotations

DOCS = "docs/paper-reproduction.md, \"Fair tuner comparison\""

TUNER_NOTES = {
    "gradient": ("the gradient tuner diverges only far above the tuner search's best gain "
                 "(gamma = 100), as an RK4 step too coarse for gamma |eta|^2: lower "
                 "timing.dt (or tuner.gamma)"),
    "ht1": ("HT1 is stiff when beta mu |eta|^2 is large, and its divergences there are RK4 "
            "instabilities (the same gains run at dt = 1e-4): lower timing.dt first, then "
            "tuner.beta or tuner.mu"),
    "ht2": ("HT2 is fragile: its 1/N normalisation slows adaptation while the plants are "
            "unstable, a closed-loop divergence that a smaller timing.dt or tuner.gamma does "
            "not cure; faster adaptation (the search's best HT2 point: gamma = 100, beta = 100, "
            "mu = 0.01) or tuner.kind gradient / ht1 does"),
}


def _g(value: float) -> str:
    return f"{value:g}"


def tried_text(kind: str, gamma: float, beta: float, mu: float, dt: float, delta: float,
               coupling: str = "sampled", error_form: str = "local") -> str:
    """``tried: tuner ht2 (gamma = 2.4, beta = 10, mu = 0.01), dt = 0.001 s, ...``."""
    gains = f"gamma = {_g(gamma)}" + ("" if kind == "gradient" else
                                      f", beta = {_g(beta)}, mu = {_g(mu)}")
    return (f"tried: tuner {kind} ({gains}), dt = {_g(dt)} s, delta = {_g(delta)} s, "
            f"{coupling} coupling, {error_form} error")


def tuner_note(kind: str) -> str:
    """What the docs say about diverging runs of tuner ``kind`` (with where they say it)."""
    note = TUNER_NOTES.get(kind)
    return f"{note} ({DOCS})" if note else f"see {DOCS}"


def divergence_advice(kind: str, gamma: float, beta: float, mu: float, dt: float,
                      delta: float, coupling: str = "sampled", error_form: str = "local") -> str:
    """The tail of a divergence message: what was tried; what the docs say."""
    return (f"{tried_text(kind, gamma, beta, mu, dt, delta, coupling, error_form)}; "
            f"{tuner_note(kind)}")


def scenario_advice(scenario) -> str:
    """:func:`divergence_advice` of a scenario."""
    t, tm = scenario.tuner, scenario.timing
    return divergence_advice(t.kind, t.gamma, t.beta, t.mu, tm.dt, tm.delta, tm.coupling,
                             scenario.error_form)


def config_advice(cfg) -> str:
    """:func:`divergence_advice` of an agent's node configuration (``AgentConfig``)."""
    c, tm = cfg.ctrl, cfg.timing
    return divergence_advice(c.tuner, c.gamma, c.beta, c.mu, tm.dt, tm.delta, "sampled",
                             c.error_form)
