"""L2 and L-infinity norms of error signals, per agent and for the network (Section 5).

``l2`` = sqrt(integral |f|^2 dt) (trapezoidal rule on the samples), ``linf`` = sup |f|, and
``l2_sampled`` = sqrt(sum_k |f(t_k)|^2) over samples every 0.01 s -- the paper's convention
(MATLAB ``norm`` of the sampled error), about 10x the continuous L2.
The network signal is the Euclidean norm of the stacked error vector at each instant.
"""
from __future__ import annotations

import numpy as np

from netmrac.base.errors import ConfigError

_trapezoid = getattr(np, "trapezoid", None) or np.trapz   # numpy >= 2 | 1.26 (Ubuntu 24.04)

PAPER_SAMPLE_PERIOD = 0.01   # s
_HUGE = 1e150                # |f| beyond this: squares would overflow, so f is scaled first


def _paper_samples(t: np.ndarray, f: np.ndarray) -> np.ndarray:
    """f at t = 0, 0.01, 0.02, ... (exact samples when the grid contains them, else linear)."""
    if t.size < 2:
        return f
    step = (t[-1] - t[0]) / (t.size - 1)
    stride = PAPER_SAMPLE_PERIOD / step
    if abs(stride - round(stride)) < 1e-6 and round(stride) >= 1:
        return f[:: int(round(stride))]
    grid = np.arange(t[0], t[-1] + 1e-12, PAPER_SAMPLE_PERIOD)
    return np.stack([np.interp(grid, t, col) for col in np.atleast_2d(f.T)], axis=-1) \
        if f.ndim > 1 else np.interp(grid, t, f)


def norms(t: np.ndarray, f: np.ndarray) -> dict[str, float]:
    """The three norms of a scalar signal f(t) sampled at t."""
    f = np.asarray(f, dtype=float)
    linf = float(np.max(np.abs(f))) if f.size else 0.0
    scale = linf if linf > _HUGE else 1.0         # no square overflows into inf
    g = f / scale if scale != 1.0 else f
    sq = g * g
    l2 = float(np.sqrt(_trapezoid(sq, t))) * scale if t.size > 1 else 0.0
    return {"l2": l2, "linf": linf,
            "l2_sampled": float(np.sqrt(np.sum(_paper_samples(t, g) ** 2))) * scale}


def _row_norms(errors: np.ndarray) -> np.ndarray:
    """|e(t_k)|_2 of each row, without overflow for huge entries."""
    top = float(np.max(np.abs(errors))) if errors.size else 0.0
    if top > _HUGE:
        return np.linalg.norm(errors / top, axis=1) * top
    return np.linalg.norm(errors, axis=1)


def error_norms(t: np.ndarray, errors: np.ndarray, agent_ids) -> dict:
    """{"network": norms of |e(t)|_2, "agents": {id: norms of e_i}} for errors (K, m)."""
    return {"network": norms(t, _row_norms(errors)),
            "agents": {str(i): norms(t, errors[:, k]) for k, i in enumerate(agent_ids)}}


def check_norm_inputs(traj) -> None:
    """A trajectory whose norms mean something: at least one sample, finite times, errors
    and outputs; else one :class:`ConfigError` line naming the signal, the agent and t (a
    NaN sample would give ``nan`` norms, an empty window 0.0, which reads as perfect)."""
    if not len(traj.t):
        raise ConfigError("trajectory", "", "holds no sample, so it has no norms",
                          "a trajectory with at least one sample (a window inside the run)")
    for name, values in (("t", traj.t), ("y_leader", traj.y_leader), ("y", traj.y),
                         ("e", traj.e)):
        values = np.asarray(values, dtype=float)
        bad = ~np.isfinite(values)
        if bad.any():
            k = int(np.argmax(bad.reshape(len(values), -1).any(axis=1)))
            row = np.atleast_1d(values[k])
            col = int(np.argmax(~np.isfinite(row)))
            who = f" of agent {traj.agent_ids[col]}" if values.ndim > 1 else ""
            when = f"t = {float(traj.t[k]):.6g} s" if name != "t" else f"sample {k}"
            raise ConfigError("trajectory", name, f"holds {row[col]}{who} at {when}",
                              "finite samples (a run stops where it diverges)")


def trajectory_norms(traj) -> dict:
    """Norms of the consensus error e_i (top level) and of the tracking error y_i - y_l."""
    check_norm_inputs(traj)
    result = error_norms(traj.t, traj.e, traj.agent_ids)
    result["tracking"] = error_norms(traj.t, traj.tracking, traj.agent_ids)
    return result
