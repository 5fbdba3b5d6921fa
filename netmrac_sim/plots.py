"""PNG figures of a trajectory: outputs, errors, inputs, gains, per-agent norm bars.

Agents are coloured by their layer q (hops from the leader); legends stay readable at m = 13
by labelling agents compactly in several columns.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .norms import trajectory_norms  # noqa: E402


def _colours(layers: np.ndarray):
    cmap = plt.get_cmap("viridis")
    top = max(int(layers.max()), 1)
    shade = {}
    out = []
    for q in layers:
        k = shade.get(q, 0)
        shade[q] = k + 1
        base = np.array(cmap(0.1 + 0.8 * (q - 1) / max(top - 1, 1)))
        out.append(np.clip(base[:3] * (1.0 - 0.12 * (k % 4)), 0, 1))
    return out


def _per_agent(ax, traj, data, ylabel, title):
    for k, (i, col) in enumerate(zip(traj.agent_ids, _colours(traj.layers))):
        ax.plot(traj.t, data[:, k], color=col, lw=1.0, label=f"{i} (q={traj.layers[k]})")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)


def _legend(ax, m):
    ax.legend(fontsize=7, ncol=max(1, int(np.ceil(m / 7))), loc="best", title="agent",
              title_fontsize=7)


def plot_trajectory(traj, out_dir: str | Path, prefix: str = "") -> list[Path]:
    """Write outputs, errors, inputs, gains and norm-bar PNGs into ``out_dir``; return paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    title = f"{traj.meta.get('scenario', '')} / {traj.meta.get('graph', '')}"
    paths = []

    def save(fig, name):
        path = out / f"{prefix}{name}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    _per_agent(ax, traj, traj.y, "output y_i", f"Outputs against the leader — {title}")
    ax.plot(traj.t, traj.y_leader, "k--", lw=1.6, label="leader y_l")
    _legend(ax, traj.m)
    save(fig, "outputs")

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    _per_agent(axes[0], traj, traj.e, "consensus error e_i", f"Errors — {title}")
    _per_agent(axes[1], traj, traj.tracking, "tracking error y_i - y_l", "")
    _legend(axes[0], traj.m)
    save(fig, "errors")

    fig, ax = plt.subplots(figsize=(8, 4))
    _per_agent(ax, traj, traj.u, "input u_i", f"Control inputs — {title}")
    _legend(ax, traj.m)
    save(fig, "inputs")

    p = traj.theta.shape[2]
    fig, axes = plt.subplots(p, 1, figsize=(8, 1.8 * p + 1), sharex=True)
    names = ["theta_r (r)"] + [f"theta_z{k}" for k in range((p - 2) // 2)] + \
        [f"theta_w{k}" for k in range((p - 2) // 2)] + ["theta_y (y)"]
    names = (names + ["theta_bias"])[:p] if p % 2 else names
    for j, ax in enumerate(np.atleast_1d(axes)):
        _per_agent(ax, traj, traj.theta[:, :, j], names[j], "Adaptive gains" if j == 0 else "")
    _legend(np.atleast_1d(axes)[0], traj.m)
    save(fig, "gains")

    norms = trajectory_norms(traj)
    ids = [str(i) for i in traj.agent_ids]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    cols = _colours(traj.layers)
    for ax, key, label in ((axes[0], "l2", "L2 = sqrt(int e^2 dt)"), (axes[1], "linf", "L_inf")):
        ax.bar(ids, [norms["agents"][i][key] for i in ids], color=cols)
        ax.set_xlabel("agent (colour = layer q)")
        ax.set_ylabel(label)
        ax.set_title(f"consensus error: {label}")
        ax.grid(alpha=0.3, axis="y")
    save(fig, "norms")
    return paths
