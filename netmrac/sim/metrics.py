"""Time-domain metrics of a run: python-control's ``step_info`` of y_i against y_l.

:func:`step_metrics` applies the definitions of ``control.step_info`` (python-control 0.10) to
sampled data (t, y) with a steady-state value ``final``:

* ``RiseTime``: from the first sample with sgn(final)·(y - 0.1 final) >= 0 to the first with
  sgn(final)·(y - 0.9 final) >= 0 (``rise_limits``);
* ``SettlingTime``: the time of the sample after the last one with |y / final - 1| >= 0.02
  (``settling_threshold``); NaN if the last sample is still outside;
* ``SettlingMin`` / ``SettlingMax``: min / max of y from the 90 % rise on, and of final;
* ``Overshoot``: 100 (max sgn(final)·y - |final|) / |final| in %, 0 if none;
* ``Undershoot``: -100 y_min / final in %, where y_min is the sample most opposite to final,
  0 if y never has the opposite sign;
* ``Peak`` / ``PeakTime``: max |y| and the time of the first such sample;
* ``SteadyStateValue``: final.

A follower's target is the leader: y_i is measured against y_l's final value y_l(T), and the
leader's own response against its own (the row ``"leader"``). Time counts from the step.
"""
from __future__ import annotations

from typing import Any

import numpy as np

KEYS = ("RiseTime", "SettlingTime", "SettlingMin", "SettlingMax", "Overshoot", "Undershoot",
        "Peak", "PeakTime", "SteadyStateValue")
"""The keys of python-control's ``step_info``, in its order."""


def step_metrics(t: np.ndarray, y: np.ndarray, final: float, *,
                 settling_threshold: float = 0.02,
                 rise_limits: tuple[float, float] = (0.1, 0.9)) -> dict[str, float]:
    """python-control's ``step_info`` of samples ``y`` at times ``t`` with steady state ``final``.

    Parameters
    ----------
    t, y : ndarray, shape (K,)
        Times and values; ``t`` increasing.
    final : float
        The steady-state value the response is measured against.
    settling_threshold : float
        Relative band of the settling time (python-control's ``SettlingTimeThreshold``).
    rise_limits : (float, float)
        Fractions of ``final`` between which the rise time is taken (``RiseTimeLimits``).

    Returns
    -------
    dict
        :data:`KEYS` to floats; NaN (inf for the peak) where undefined, e.g. ``final`` = 0 or
        not finite, or a level never reached.
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    out = dict.fromkeys(KEYS, float("nan"))
    out["Peak"] = out["PeakTime"] = float("inf")
    if not np.isfinite(final) or final == 0 or not len(t):
        return out
    sign = np.sign(final)
    lower = np.flatnonzero(sign * (y - rise_limits[0] * final) >= 0)
    upper = np.flatnonzero(sign * (y - rise_limits[1] * final) >= 0)
    if len(lower) and len(upper):
        out["RiseTime"] = float(t[upper[0]] - t[lower[0]])
        after = y[upper[0]:]
        out["SettlingMin"] = float(min(after.min(), final))
        out["SettlingMax"] = float(max(after.max(), final))
    outside = np.flatnonzero(np.abs(y / final - 1.0) >= settling_threshold)
    settled = 0 if not len(outside) else outside[-1] + 1
    if settled < len(t):
        out["SettlingTime"] = float(t[settled])
    beyond = np.abs((sign * y).max()) - abs(final)
    out["Overshoot"] = float(abs(100.0 * beyond / final)) if beyond > 0 else 0.0
    most_opposite = y[(sign * y).argmin()]
    out["Undershoot"] = float(-100.0 * most_opposite / final) if sign * most_opposite < 0 \
        else 0.0
    peak = int(np.abs(y).argmax())
    out["Peak"], out["PeakTime"] = float(abs(y[peak])), float(t[peak])
    out["SteadyStateValue"] = float(final)
    return out


def trajectory_step_info(traj, *, settling_threshold: float = 0.02,
                         rise_limits: tuple[float, float] = (0.1, 0.9)) -> dict[str, Any]:
    """:func:`step_metrics` of every y_i against y_l(T), and of y_l itself (``"leader"``).

    Time counts from the step (``reference.start`` of a step reference, else t_0). Keys: the
    agent ids as strings (as in :meth:`Trajectory.norms`), then ``"leader"``.
    """
    start = 0.0
    ref = getattr(traj.scenario, "reference", None) if traj.scenario is not None else None
    if ref is not None and ref.kind == "step":
        start = float(ref.start)
    keep = traj.t >= start - 1e-12
    t = traj.t[keep] - start
    final = float(traj.y_leader[keep][-1]) if keep.any() else float("nan")
    opts = {"settling_threshold": settling_threshold, "rise_limits": rise_limits}
    info = {str(i): step_metrics(t, traj.y[keep, col], final, **opts)
            for col, i in enumerate(traj.agent_ids)}
    info["leader"] = step_metrics(t, traj.y_leader[keep], final, **opts)
    return info


STEP_HEAD = ["", "rise [s]", "settling [s]", "overshoot [%]", "undershoot [%]", "peak",
             "peak time [s]", "final"]


def step_info_rows(info: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Head and rows of a step-metrics table: the leader first, then the agents."""
    def cells(m: dict[str, float]) -> list[str]:
        keys = ("RiseTime", "SettlingTime", "Overshoot", "Undershoot", "Peak", "PeakTime",
                "SteadyStateValue")
        return ["-" if m[k] is None or not np.isfinite(m[k]) else f"{m[k]:.4g}" for k in keys]

    order = ["leader"] + [k for k in info if k != "leader"]
    return STEP_HEAD, [[("leader y_l" if k == "leader" else f"agent {k}")] + cells(info[k])
                       for k in order if k in info]


def step_info_table(info: dict[str, Any], *, markdown: bool = False) -> str:
    """The step metrics as a plain or Markdown table (what ``summary.md`` shows)."""
    from netmrac.sim.report import format_rows

    head, rows = step_info_rows(info)
    return format_rows(head, rows, markdown=markdown)
