"""LeaderModel (W_ell(s), Eq. 2): the collapsed RK4 step against a textbook RK4 and scipy."""
from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp
from scipy.signal import lsim

from netmrac.leader.model import LeaderModel
from netmrac.model.reference import Reference, Sinusoid
from netmrac.model.transfer import TransferFunction, controllable_canonical

PAPER = TransferFunction((3.0, 3.0), (1.0, 5.0, 6.0))           # 3(s + 1)/((s + 2)(s + 3))
THIRD = TransferFunction((2.0, 1.0, 4.0), (1.0, 6.0, 11.0, 6.0))  # poles -1, -2, -3
REFERENCES = {
    "step": Reference("step", amplitude=10.0, start=0.013),
    "square": Reference("square", amplitude=2.0, period=0.4, offset=0.5),
    "sines": Reference("sines", offset=-1.0, components=(Sinusoid(1.5, 2.0, 0.3),
                                                         Sinusoid(0.4, 7.0))),
}


def textbook_rk4(tf: TransferFunction, r, dt: float, steps: int, x0=None) -> np.ndarray:
    """Classical RK4 of x' = A x + B r(t), y = C x, written out stage by stage; y at 0..steps."""
    A, B, C = controllable_canonical(tf)
    x = np.zeros(tf.order) if x0 is None else np.array(x0, dtype=float)

    def f(t: float, x: np.ndarray) -> np.ndarray:
        return A @ x + B * float(r(t))

    ys = [C @ x]
    for k in range(steps):
        t = k * dt          # stage times on the grid t_k = k dt (a square wave's edge is at one)
        k1 = f(t, x)
        k2 = f(t + dt / 2, x + dt / 2 * k1)
        k3 = f(t + dt / 2, x + dt / 2 * k2)
        k4 = f((k + 1) * dt, x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        ys.append(C @ x)
    return np.array(ys)


@pytest.mark.parametrize("tf", [PAPER, THIRD], ids=["paper", "third-order"])
@pytest.mark.parametrize("kind", sorted(REFERENCES))
def test_advance_is_the_textbook_rk4(tf: TransferFunction, kind: str) -> None:
    ref, dt, steps = REFERENCES[kind], 1e-3, 1500
    x0 = np.linspace(0.5, -0.5, tf.order)
    expected = textbook_rk4(tf, ref, dt, steps, x0)
    model = LeaderModel(tf, ref, dt, x0=x0)
    got = np.concatenate([model.integrate(500, record_every=1)[:-1],
                          model.integrate(1000, record_every=1)])    # in two calls: state kept
    assert_allclose(got, expected, rtol=1e-12, atol=1e-12)
    assert model.step_index == steps and model.t == pytest.approx(steps * dt)
    assert model.output() == pytest.approx(expected[-1], rel=1e-12, abs=1e-12)


def test_record_every_k_samples_every_kth_step() -> None:
    ref, dt = REFERENCES["sines"], 1e-3
    full = LeaderModel(PAPER, ref, dt).integrate(100, record_every=1)
    every5 = LeaderModel(PAPER, ref, dt).integrate(100, record_every=5)
    assert_allclose(every5, full[::5], rtol=0, atol=0)
    assert LeaderModel(PAPER, ref, dt).integrate(10) is None


def test_stage_outputs_are_the_rk4_stage_values() -> None:
    ref, dt = REFERENCES["square"], 2e-3
    A, B, C = controllable_canonical(PAPER)
    model, plain = LeaderModel(PAPER, ref, dt), LeaderModel(PAPER, ref, dt)
    stages = model.stage_outputs(50)
    x = np.zeros(2)
    for k in range(50):
        t = k * dt
        s1 = x
        k1 = A @ s1 + B * ref(t)
        s2 = x + dt / 2 * k1
        k2 = A @ s2 + B * ref(t + dt / 2)
        s3 = x + dt / 2 * k2
        k3 = A @ s3 + B * ref(t + dt / 2)
        s4 = x + dt * k3
        assert_allclose(stages[k], [C @ s1, C @ s2, C @ s3, C @ s4], rtol=1e-12, atol=1e-12)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + A @ s4 + B * ref((k + 1) * dt))
    plain.integrate(50)
    assert_allclose(model.x, plain.x, rtol=1e-13, atol=1e-13)


def test_step_response_agrees_with_scipy_lsim_and_the_closed_form() -> None:
    """10 * 3(s + 1)/((s + 2)(s + 3)) from rest: y = 5 + 15 e^{-2t} - 20 e^{-3t}."""
    dt, steps = 1e-3, 5000
    ref = Reference("step", amplitude=10.0)
    y = LeaderModel(PAPER, ref, dt).integrate(steps, record_every=1)
    t = np.arange(steps + 1) * dt
    closed = 5 + 15 * np.exp(-2 * t) - 20 * np.exp(-3 * t)
    assert_allclose(y, closed, rtol=0, atol=1e-10)       # RK4's error at dt = 1 ms: ~1e-12
    _, y_lsim, _ = lsim((PAPER.num, PAPER.den), U=np.full_like(t, 10.0), T=t)
    assert_allclose(y, y_lsim, rtol=0, atol=1e-6)          # lsim's own discretisation
    assert 10 * PAPER.dc_gain() == pytest.approx(5.0)            # the closed form's limit


def test_sine_response_agrees_with_solve_ivp() -> None:
    ref, dt, steps = REFERENCES["sines"], 1e-3, 3000
    A, B, C = controllable_canonical(THIRD)
    t = np.arange(steps + 1) * dt
    sol = solve_ivp(lambda s, x: A @ x + B * ref(s), (0.0, t[-1]), np.zeros(3), t_eval=t,
                    method="DOP853", rtol=1e-12, atol=1e-12)
    y = LeaderModel(THIRD, ref, dt).integrate(steps, record_every=1)
    assert_allclose(y, C @ sol.y, rtol=0, atol=1e-8)


@pytest.mark.parametrize("kind", sorted(REFERENCES))
def test_blocks_of_rounds_are_the_rounds_of_the_whole_run(kind: str) -> None:
    """The leader node computes r and y_l a block at a time (outputs_every); the in-process
    simulation the whole run at once: the same y_l at every round, to the last bit."""
    ref, dt, substeps, rounds = REFERENCES[kind], 1e-3, 3, 100
    whole = LeaderModel(THIRD, ref, dt).integrate(rounds * substeps, record_every=substeps)
    model, blocks, k = LeaderModel(THIRD, ref, dt), [], 0
    while k <= rounds:
        end = min(k + 15, rounds)                  # blocks of 16, the last one shorter
        blocks.append(model.outputs_every(end + 1 - k, substeps, past_last=end < rounds))
        k = end + 1
    np.testing.assert_array_equal(np.concatenate(blocks), whole)
    assert model.step_index == rounds * substeps    # the final round: no step past it
