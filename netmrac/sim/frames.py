"""A trajectory as columns: what ``Trajectory.to_pandas`` and ``Trajectory.to_csv`` give.

One row per sample t_k; columns ``t``, ``r``, ``y_l``, then per agent i ``y[i]``, ``e[i]``,
``u[i]``, ``theta_r[i]`` ... (and ``xi_r[i]`` ... for a high-order tuner): the names of
:mod:`netmrac.model.signals`, the same in the tables, the plots' labels and the bag.
"""
from __future__ import annotations

import csv
import io
import os
from pathlib import Path

import numpy as np

from netmrac.model.signals import agent_column, gain_names, xi_names


def trajectory_columns(traj) -> dict[str, np.ndarray]:
    """Column name -> (K,) array, in the documented order."""
    cols: dict[str, np.ndarray] = {"t": traj.t, "r": traj.r, "y_l": traj.y_leader}
    p = traj.theta.shape[2]
    xi = traj.extra.get("xi")
    for col, i in enumerate(traj.agent_ids):
        for name, data in (("y", traj.y), ("e", traj.e), ("u", traj.u)):
            cols[agent_column(name, i)] = data[:, col]
        for j, name in enumerate(gain_names(p)):
            cols[agent_column(name, i)] = traj.theta[:, col, j]
        if xi is not None:
            for j, name in enumerate(xi_names(p)):
                cols[agent_column(name, i)] = xi[:, col, j]
    return cols


def to_pandas(traj):
    """The columns as a :class:`pandas.DataFrame` (pandas is optional: a clear ImportError)."""
    try:
        import pandas as pd
    except ImportError:
        raise ImportError("Trajectory.to_pandas needs pandas, which is not installed "
                          "(pip install pandas); Trajectory.to_csv needs nothing") from None
    frame = pd.DataFrame(trajectory_columns(traj))
    frame.attrs.update({k: v for k, v in traj.meta.items()
                        if isinstance(v, (str, int, float, bool))})
    return frame


def to_csv(traj, path: str | os.PathLike[str] | None = None) -> str | Path:
    """Write the columns as CSV (header row, then one row per sample, full float precision).

    ``path`` None: return the text. Otherwise the file is replaced whole (temp + rename) and
    its path returned.
    """
    cols = trajectory_columns(traj)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(list(cols))
    for row in np.column_stack(list(cols.values())).tolist():
        buf.write(",".join(map(repr, row)) + "\n")     # repr: the shortest exact float text
    text = buf.getvalue()
    if path is None:
        return text
    from netmrac.base.files import write_file

    return write_file(Path(path), text, option="Trajectory.to_csv")
