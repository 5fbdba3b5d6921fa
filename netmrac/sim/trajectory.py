"""The one trajectory format: what the in-process simulation returns and what bags are read into."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable

import numpy as np

from netmrac.sim.report import norms_report

if TYPE_CHECKING:                      # pragma: no cover
    from matplotlib.figure import Figure

    from netmrac.model.scenario import Scenario


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)
class Trajectory:
    """Samples of one run at the communication instants t_k = k Delta.

    Returned by :func:`netmrac.simulate`, :func:`netmrac.simulate_batch` and
    :func:`netmrac.load_run`; built by keyword only. Equality is identity (the fields are
    arrays); compare fields with :func:`numpy.testing.assert_allclose`.

    Attributes
    ----------
    t : ndarray, shape (K,)
        Simulation time t_k in s.
    r, y_leader : ndarray, shape (K,)
        Reference r and leader output y_l (Eq. 2).
    y, e, u : ndarray, shape (K, m)
        Follower outputs y_i, consensus errors e_i (Eq. 3) and inputs u_i.
    theta : ndarray, shape (K, m, p)
        Adaptive gains theta_i (Eq. 16a).
    agent_ids : tuple of int
        Agent ids in column order.
    layers : ndarray, shape (m,)
        Hop distance q of each agent from the leader.
    meta : dict
        Run description (scenario, graph, mode, delta, tuner, error form, ...).
    extra : dict
        Further per-sample signals by name, e.g. ``xi`` (K, m, p), ``age`` (K, m).
    scenario : Scenario or None
        The scenario that ran (``None`` for a bag without its run files); gives theta*.

    Examples
    --------
    >>> import netmrac as nm
    >>> traj = nm.simulate(nm.load_scenario("paper_m1", duration=1.0))
    >>> traj.y.shape, traj.theta.shape
    ((1001, 1), (1001, 1, 4))
    """

    t: np.ndarray
    r: np.ndarray
    y_leader: np.ndarray
    y: np.ndarray
    e: np.ndarray
    u: np.ndarray
    theta: np.ndarray
    agent_ids: tuple[int, ...]
    layers: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)
    scenario: Scenario | None = None

    def __repr__(self) -> str:
        span = f"t = {self.t[0]:g}..{self.t[-1]:g} s" if len(self.t) else "no samples"
        return (f"<Trajectory {self.meta.get('scenario', '?')!s} on {self.meta.get('graph', '?')!s}"
                f" ({self.meta.get('mode', '?')!s}): m = {self.m}, p = {self.theta.shape[-1]}, "
                f"{len(self.t)} samples, {span}>")

    @property
    def tracking(self) -> np.ndarray:
        """Tracking error y_i - y_l, shape (K, m)."""
        return self.y - self.y_leader[:, None]

    @property
    def run_dir(self) -> Path | None:
        """The run folder of a run from :func:`netmrac.launch` (``meta["run_dir"]``), else None."""
        where = self.meta.get("run_dir")
        return Path(where) if where else None

    @property
    def m(self) -> int:
        """Number of agents (columns)."""
        return len(self.agent_ids)

    @property
    def theta_star(self) -> np.ndarray:
        """Matching gains theta*_i (Eq. 23) of the agents, shape (m, p); NaN where unknown."""
        star = np.full(self.theta.shape[1:], np.nan)
        if self.scenario is not None:
            for col, i in enumerate(self.agent_ids):
                known = self.scenario.agent(i).theta_star
                if known is not None and len(known) == star.shape[1]:
                    star[col] = known
        return star

    def window(self, t0: float | None = None, t1: float | None = None) -> Trajectory:
        """The samples with t0 <= t <= t1 (None = open end).

        Parameters
        ----------
        t0, t1 : float, optional
            First and last time kept, in s.

        Returns
        -------
        Trajectory
            A new trajectory; ``meta`` is copied, ``extra`` signals are cut too.

        Raises
        ------
        ConfigError
            A bound that is not a finite number, t1 before t0, or a window that holds no
            sample (its norms would read as perfect tracking).
        """
        _check_window(self.t, t0, t1)
        keep = np.ones(self.t.shape, bool)
        if t0 is not None:
            keep &= self.t >= t0 - 1e-12
        if t1 is not None:
            keep &= self.t <= t1 + 1e-12
        cut = {k: _cut(v, keep) for k, v in self.extra.items()}
        return Trajectory(t=self.t[keep], r=self.r[keep], y_leader=self.y_leader[keep],
                          y=self.y[keep], e=self.e[keep], u=self.u[keep],
                          theta=self.theta[keep], agent_ids=self.agent_ids, layers=self.layers,
                          meta=dict(self.meta), extra=cut, scenario=self.scenario)

    def norms(self) -> dict[str, Any]:
        """L2, L-infinity and sampled L2 norms of the consensus and tracking errors.

        Returns
        -------
        dict
            The JSON shape of ``netmrac simulate --json``: ``network`` and ``agents.<id>``
            each ``{l2, linf, l2_sampled}`` for e_i, ``tracking`` of the same shape for
            y_i - y_l, and ``meta``. ``l2_sampled`` is the paper's convention (samples every
            0.01 s), about 10 x ``l2``.

        Examples
        --------
        >>> import netmrac as nm
        >>> net = nm.simulate(nm.load_scenario("paper_m1")).norms()["network"]
        >>> round(net["l2_sampled"], 2), round(net["linf"], 2)
        (77.19, 27.08)
        """
        return norms_report(self)

    def step_info(self, *, settling_threshold: float = 0.02,
                  rise_limits: tuple[float, float] = (0.1, 0.9)) -> dict[str, Any]:
        """Step-response characteristics of each y_i against the leader, python-control style.

        The definitions of ``control.step_info`` applied to the samples of y_i, with the
        steady-state value the leader's final output y_l(T) (what y_i is to reach), and of
        y_l itself against its own final value. Meaningful for a step reference; time counts
        from the step (``reference.start``).

        Parameters
        ----------
        settling_threshold : float
            Relative error band of the settling time (python-control's
            ``SettlingTimeThreshold``, default 2 %).
        rise_limits : (float, float)
            Fractions of the final value between which the rise time is measured
            (``RiseTimeLimits``, default 10 % to 90 %).

        Returns
        -------
        dict
            ``{"<agent id>": {...}, ..., "leader": {...}}``, each with python-control's keys
            ``RiseTime``, ``SettlingTime``, ``SettlingMin``, ``SettlingMax``, ``Overshoot``
            and ``Undershoot`` (in %), ``Peak``, ``PeakTime``, ``SteadyStateValue``; NaN where
            a level is never reached (``SettlingTime`` NaN: not settled by T).

        See Also
        --------
        netmrac.sim.metrics.step_metrics : the definitions, for any (t, y).

        Examples
        --------
        >>> import netmrac as nm
        >>> info = nm.simulate(nm.load_scenario("paper_m1")).step_info()
        >>> round(info["leader"]["Overshoot"], 1), round(info["leader"]["PeakTime"], 3)
        (25.0, 0.693)
        """
        from netmrac.sim.metrics import trajectory_step_info

        return trajectory_step_info(self, settling_threshold=settling_threshold,
                                    rise_limits=rise_limits)

    def to_pandas(self):
        """The samples as a pandas DataFrame: one row per t_k, one column per signal.

        Columns ``t``, ``r``, ``y_l``, then per agent i ``y[i]``, ``e[i]``, ``u[i]``,
        ``theta_r[i]``, ``theta_z[i]``, ... (``xi_r[i]``, ... for a high-order tuner): the
        signal names of the tables, plots and bags (:mod:`netmrac.model.signals`).
        ``DataFrame.attrs`` holds the run description (``meta``).

        Returns
        -------
        pandas.DataFrame

        Raises
        ------
        ImportError
            pandas is not installed (it is optional: ``pip install pandas``).

        Examples
        --------
        >>> import netmrac as nm
        >>> df = nm.simulate(nm.load_scenario("paper_m1", duration=1.0)).to_pandas()  # doctest: +SKIP
        >>> list(df.columns[:6])                                                     # doctest: +SKIP
        ['t', 'r', 'y_l', 'y[1]', 'e[1]', 'u[1]']
        """
        from netmrac.sim.frames import to_pandas

        return to_pandas(self)

    def to_csv(self, path: str | Path | None = None) -> str | Path:
        """The columns of :meth:`to_pandas` as CSV (needs no pandas).

        Parameters
        ----------
        path : str or Path, optional
            File to write (replaced whole, never through a link); None returns the text.

        Returns
        -------
        str or Path
            The CSV text, or ``path``.

        Examples
        --------
        >>> import netmrac as nm
        >>> text = nm.simulate(nm.load_scenario("paper_m1", duration=0.01)).to_csv()
        >>> text.splitlines()[0]
        't,r,y_l,y[1],e[1],u[1],theta_r[1],theta_z[1],theta_w[1],theta_y[1]'
        """
        from netmrac.sim.frames import to_csv

        return to_csv(self, path)

    def plot(self, which: str | Iterable[str] | None = None, *,
             theta_star: np.ndarray | None = None) -> dict[str, Figure]:
        """Matplotlib figures of the run; nothing is written, no backend is chosen.

        Parameters
        ----------
        which : str or list of str, optional
            Figures to make, from ``"outputs"`` (y_i and y_l), ``"errors"`` (e_i and
            y_i - y_l), ``"inputs"`` (u_i), ``"gains"`` (theta_i, with theta* lines) and
            ``"norms"`` (per-agent bars). Default: all of them.
        theta_star : ndarray, shape (m, p), optional
            Gains to mark on the gain plots; default :attr:`theta_star`.

        Returns
        -------
        dict of str to matplotlib.figure.Figure
            Figures by kind, in the order above; they are pyplot figures (shown inline in a
            notebook, by ``plt.show()`` in a script).

        Examples
        --------
        >>> import netmrac as nm
        >>> figs = nm.simulate(nm.load_scenario("paper_m1", duration=1.0)).plot("gains")
        >>> list(figs)
        ['gains']
        """
        from netmrac.sim.plots import trajectory_figures

        star = self.theta_star if theta_star is None else _check_theta_star(self, theta_star)
        _check_plottable(self)
        return trajectory_figures(self, which, theta_star=star)

    def save_plots(self, directory: str | Path, prefix: str = "", *,
                   theta_star: np.ndarray | None = None) -> list[Path]:
        """Write every figure of :meth:`plot` as ``<directory>/<prefix><kind>.png``.

        Works without a display and leaves pyplot's figures and backend alone.

        Parameters
        ----------
        directory : path
            Created if missing.
        prefix : str
            Prepended to each file name (e.g. a bag's name when several are plotted).
        theta_star : ndarray, shape (m, p), optional
            Gains to mark on the gain plots; default :attr:`theta_star`.

        Returns
        -------
        list of Path
            The files written.

        Examples
        --------
        >>> import netmrac as nm
        >>> traj = nm.simulate(nm.load_scenario("paper_m1", duration=1.0))
        >>> [p.name for p in traj.save_plots("figures", "m1_")]   # doctest: +SKIP
        ['m1_outputs.png', 'm1_errors.png', 'm1_inputs.png', 'm1_gains.png', 'm1_norms.png']
        """
        from netmrac.sim.plots import plot_trajectory

        star = self.theta_star if theta_star is None else _check_theta_star(self, theta_star)
        _check_plottable(self)
        return plot_trajectory(self, directory, prefix, theta_star=star)


def _cut(value, keep):
    """Select samples of an extra signal: an array, or a nested dict of arrays (ages)."""
    if isinstance(value, dict):
        return {k: _cut(v, keep) for k, v in value.items()}
    return value[keep]


# -- the API's edge: one ConfigError line for an argument that cannot mean anything -----------

def _check_window(t: np.ndarray, t0, t1) -> None:
    """Bounds of :meth:`Trajectory.window`: None or finite numbers, t0 <= t1, some sample."""
    from numbers import Real

    from netmrac.base.errors import ConfigError, quote

    where, allowed = "Trajectory.window", "a finite time in s, or None (an open end)"
    for name, value in (("t0", t0), ("t1", t1)):
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, Real):
            raise ConfigError(where, name, f"is {quote(value)}", allowed)
        if not np.isfinite(float(value)):
            raise ConfigError(where, name, f"is {float(value)}", allowed)
    if t0 is not None and t1 is not None and t1 < t0:
        raise ConfigError(where, "t1", f"is {float(t1):g} s, before t0 = {float(t0):g} s",
                          "t1 >= t0")
    lo = -np.inf if t0 is None else float(t0) - 1e-12
    hi = np.inf if t1 is None else float(t1) + 1e-12
    if len(t) and not ((t >= lo) & (t <= hi)).any():
        raise ConfigError(where, "", f"[{_bound(t0, '-inf')}, {_bound(t1, 'inf')}] s holds no "
                          f"sample: the run covers {t[0]:.6g}..{t[-1]:.6g} s",
                          "a window that overlaps the run")


def _bound(value, open_end: str) -> str:
    return open_end if value is None else f"{float(value):g}"


def _check_plottable(traj: Trajectory) -> None:
    from netmrac.base.errors import ConfigError

    if not len(traj.t):
        raise ConfigError("Trajectory.plot", "", "the trajectory holds no sample",
                          "a trajectory with at least one sample (a window inside the run)")


def _check_theta_star(traj: Trajectory, theta_star) -> np.ndarray:
    """``theta_star`` as an (m, p) float array (NaN: not drawn), or one ConfigError line."""
    from netmrac.base.errors import ConfigError, quote

    shape = traj.theta.shape[1:]
    allowed = f"numbers of shape (m, p) = {tuple(int(n) for n in shape)}; NaN is not drawn"
    try:
        star = np.array(theta_star, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError("Trajectory.plot", "theta_star", f"is {quote(theta_star)}",
                          allowed) from None
    if star.shape != shape:
        raise ConfigError("Trajectory.plot", "theta_star", f"has shape {star.shape}", allowed)
    if np.isinf(star).any():
        raise ConfigError("Trajectory.plot", "theta_star", "holds inf", allowed)
    return star
