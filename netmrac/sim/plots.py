"""Figures of a trajectory (outputs, errors, inputs, gains, per-agent norm bars) and of several.

One figure per kind (:data:`KINDS`), plus :func:`plot_overlay`, which compares several runs by
their network errors. Every agent has its own colour from a qualitative palette
(:func:`agent_palette`: tab10, then tab20's light hues, then tab20b/tab20c) and the line style
of its layer q (hops from the leader), the same style in every figure. The legend sits outside
the axes, so it covers no data at m = 13 and beyond; above :data:`LEGEND_AGENTS` agents it
lists the layers. θ*_i (Eq. 23) is a dotted line in the agent's colour on each gain's plot;
beyond :data:`GAINS_AS_ERRORS` agents the gains plot shows θ_i − θ*_i around a zero line instead.
Titles name the run and, when the trajectory is a cut of it (``--from``/``--to``, or a run that
ended early), its time window. Signal values are in the plant's arbitrary units (a.u.); gains
are ratios of them (dimensionless).

Matplotlib is imported when a figure is made, and no backend is chosen here:
:func:`trajectory_figures` makes pyplot figures (inline in a notebook), :func:`plot_trajectory`
and :func:`write_overlay` write PNG files from figures outside pyplot, so they work without a
display and leave the user's backend and open figures alone. Matplotlib >= 3.6.
"""
from __future__ import annotations

from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from netmrac.base.errors import one_line
from netmrac.base.files import make_dir, output_name, write_with
from netmrac.sim.norms import trajectory_norms

KINDS = ("outputs", "errors", "inputs", "gains", "norms")
OVERLAY = "overlay"             # file stem of the comparison figure of several runs
DPI = 110
WIDTH = 9.0                     # in, plot area plus legend
DASHES = ["-", (0, (5, 1.5)), (0, (3, 1, 1, 1)), (0, (5, 1, 1, 1, 1, 1)), (0, (9, 2)),
          (0, (2, 1))]          # line style of the layers q = 1, 2, ... (dots: theta* only)
HATCHES = ["", "//", "..", "xx", "\\\\", "oo"]    # norm bars: hatch of the layers
TIME_LABEL = "time t [s]"
LEGEND_ROWS = 20                # entries per legend column before a second column starts
LEGEND_AGENTS = 40              # more agents: the legend lists layers, not agents
HEIGHTS = {"outputs": 4.6, "errors": 6.4, "inputs": 4.6, "norms": 6.0,
           OVERLAY: 6.4}        # in; gains: by p
REFERENCE_STYLE = {"color": "0.45", "lw": 1.4, "ls": (0, (1, 1.5))}
LEADER_STYLE = {"color": "black", "lw": 2.0, "ls": (0, (4, 2))}
STAR_STYLE = {"lw": 1.7, "dash_capstyle": "round"}     # theta*: lines of round dots
STAR_DOT = 2.4                  # dot spacing (x line width); coinciding theta*: dots take turns
STAR_REACH = 0.75               # a gain axis widens by up to this x its range to take in theta*
STAR_LISTED = 13                # theta* beyond the axis: values listed up to this many agents
GAINS_AS_ERRORS = 5             # more agents: the gains plot shows theta_i - theta*_i


def agent_palette(n: int) -> list[tuple[float, float, float]]:
    """``n`` distinct qualitative colours: tab10 (without grey), tab20's light hues, tab20b,
    tab20c (without greys); 54 colours, then again from the start."""
    from matplotlib import colormaps

    tab10, tab20 = colormaps["tab10"].colors, colormaps["tab20"].colors
    colours = [c for k, c in enumerate(tab10) if k != 7]                 # grey: r's colour
    colours += [c for k, c in enumerate(tab20) if k % 2 and k != 15]     # light hues
    for name, count in (("tab20b", 20), ("tab20c", 16)):                # hue by hue
        shades = colormaps[name].colors
        colours += [shades[4 * (k % (count // 4)) + k // (count // 4)] for k in range(count)]
    return [tuple(float(x) for x in colours[k % len(colours)][:3]) for k in range(n)]


def layer_order(layers: np.ndarray) -> list[int]:
    """Columns sorted by layer q, then column: the order of legends and colours."""
    return sorted(range(len(layers)), key=lambda col: (int(layers[col]), col))


def agent_styles(layers: np.ndarray) -> list[dict]:
    """Line colour and style of each agent (column order): its own colour, its layer's dashes.

    Colours follow :func:`layer_order` through :func:`agent_palette`, so a legend sorted by
    layer reads the palette from the top.
    """
    qs = sorted({int(q) for q in layers})
    colours = agent_palette(len(layers))
    styles: list[dict] = [{}] * len(layers)
    for rank, col in enumerate(layer_order(layers)):
        dash = DASHES[qs.index(int(layers[col])) % len(DASHES)]
        styles[col] = {"color": colours[rank], "linestyle": dash}
    return styles


def gain_names(p: int) -> list[str]:
    """Mathtext names of theta = [theta_r, theta_z (n-1), theta_w (n-1), theta_y (, bias)]
    (:func:`netmrac.model.signals.gain_symbols`: the names of the tables and the bag)."""
    from netmrac.model.signals import gain_symbols

    return gain_symbols(p)


def selected_kinds(which: str | Iterable[str] | None) -> list[str]:
    """The kinds ``which`` names, in :data:`KINDS` order; one ConfigError line for anything
    else (an unknown name, a number)."""
    from netmrac.base.errors import ConfigError, quote

    if which is None:
        return list(KINDS)
    try:
        wanted = {which} if isinstance(which, str) else set(which)
    except TypeError:
        wanted = {which}
    unknown = [k for k in wanted if not isinstance(k, str) or k not in KINDS]
    if unknown:
        raise ConfigError("plot", "which", f"names the unknown figure "
                          f"{', '.join(sorted(quote(k) for k in unknown))}", ", ".join(KINDS))
    return [kind for kind in KINDS if kind in wanted]


def window_text(traj) -> str:
    """``"t = 1–3 s"`` when ``traj`` is a cut of its run (starts after 0 or ends before the
    planned duration in ``meta``), else ``""``."""
    if not len(traj.t):
        return ""
    t0, t1 = float(traj.t[0]), float(traj.t[-1])
    duration, delta = traj.meta.get("duration"), traj.meta.get("delta") or 0.0
    cut_end = isinstance(duration, (int, float)) and t1 < duration - 0.5 * delta - 1e-9
    return f"t = {t0:.4g}–{t1:.4g} s" if t0 > 1e-9 or cut_end else ""


def plain_text(text) -> str:
    """User text (a name, a label, a bag's run info) as matplotlib shows it literally: on one
    line (:func:`netmrac.base.errors.one_line`), ``$`` not starting mathtext."""
    return one_line(text).replace("$", r"\$")


def describe_run(traj) -> str:
    """Title text of a run: scenario, graph, m, mode and, for a cut, the time window."""
    meta = traj.meta
    what = f"{plain_text(meta.get('scenario', ''))} on {plain_text(meta.get('graph', ''))} " \
        f"(m = {traj.m}" + (f", {plain_text(meta['mode'])})" if meta.get("mode") else ")")
    span = window_text(traj)
    return f"{what}, {span}" if span else what


def trajectory_figures(traj, which: str | Iterable[str] | None = None, *,
                       theta_star: np.ndarray | None = None, pyplot: bool = True) -> dict:
    """The figures of ``traj`` by kind (see :data:`KINDS`); nothing is written.

    Parameters
    ----------
    traj : Trajectory
        The run (simulated or read from a bag).
    which : str or iterable of str, optional
        Kinds to make; default all.
    theta_star : ndarray, optional
        (m, p) matching gains theta*_i (Eq. 23), drawn as dotted lines in the agent's colour
        on the gain plots (NaN entries are left out); default ``traj.theta_star``.
    pyplot : bool
        True: figures managed by pyplot (shown inline or by ``plt.show()``; close them with
        ``plt.close``). False: plain :class:`matplotlib.figure.Figure` objects that pyplot
        does not know, for writing files without touching the backend.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
    """
    kinds = selected_kinds(which)
    styles = agent_styles(np.asarray(traj.layers))
    what = describe_run(traj)
    star = traj.theta_star if theta_star is None else np.asarray(theta_star, float)
    make = {"outputs": _outputs, "errors": _errors, "inputs": _inputs,
            "gains": lambda *a: _gains(*a, star), "norms": _norm_bars}
    heights = {**HEIGHTS, "gains": 1.7 * traj.theta.shape[2] + 1.2}
    return {kind: make[kind](_new_figure(heights[kind], pyplot), traj, styles, what)
            for kind in kinds}


def plot_trajectory(traj, out_dir: str | Path, prefix: str = "", *,
                    theta_star: np.ndarray | None = None) -> list[Path]:
    """Write the figures of ``traj`` into ``out_dir`` as ``<prefix><kind>.png``; return paths.

    Needs no display and leaves pyplot alone (the figures are not pyplot figures).

    Parameters
    ----------
    traj : Trajectory
        The run (simulated or read from a bag).
    out_dir : path
        Created if missing.
    prefix : str
        Prepended to each file name (e.g. a bag's name when several are plotted).
    theta_star : ndarray, optional
        (m, p) matching gains theta*_i (Eq. 23) for the gain plots (NaN entries are left
        out); default ``traj.theta_star``.

    Returns
    -------
    list of Path
        One PNG per kind of :data:`KINDS`, in that order.
    """
    out = Path(out_dir)
    paths = [output_name(out, f"{prefix}{kind}.png", "prefix") for kind in KINDS]
    return [_save(fig, path) for path, fig in
            zip(paths, trajectory_figures(traj, theta_star=theta_star, pyplot=False).values())]


def plot_overlay(trajectories: Sequence, labels: Sequence[str], *, pyplot: bool = True):
    """One figure comparing runs: network |e|(t) (top) and |y - y_l 1|(t) (bottom), a line per run.

    |e|(t) is the Euclidean norm of the stacked consensus errors e_i (Eq. 3) at each sample,
    |y - y_l 1|(t) that of the tracking errors; the network norms of ``netmrac analyze`` are
    norms of these curves, and the legend gives their L2 norms. The y axes are logarithmic,
    so the transient and the residual error are both readable.

    Parameters
    ----------
    trajectories : sequence of Trajectory
        The runs (any m, any time span).
    labels : sequence of str
        One name per run (e.g. :func:`netmrac.analysis.summary.bag_label`).
    pyplot : bool
        As in :func:`trajectory_figures`.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import netmrac as nm
    >>> from netmrac.sim.plots import plot_overlay
    >>> s = nm.load_scenario("default", duration=1.0)
    >>> runs = [nm.simulate(s), nm.simulate(s.with_(tuner={"gamma": 2.0}))]
    >>> fig = plot_overlay(runs, ["gamma 0.95", "gamma 2"])   # doctest: +SKIP
    """
    from matplotlib.lines import Line2D

    if len(trajectories) != len(labels):
        from netmrac.base.errors import ConfigError

        raise ConfigError("plot_overlay", "labels", f"{len(trajectories)} trajectories but "
                          f"{len(labels)} labels", "one label per trajectory")
    fig = _new_figure(HEIGHTS[OVERLAY], pyplot)
    ax = _axes_column(fig, 2)
    colours = agent_palette(len(trajectories))
    spans = {window_text(traj) for traj in trajectories}
    handles, names = [], []
    for k, (traj, label) in enumerate(zip(trajectories, labels)):
        style = {"color": colours[k], "linestyle": DASHES[k % 4], "lw": 1.3}
        ax[0].plot(traj.t, np.linalg.norm(traj.e, axis=1), **style)
        ax[1].plot(traj.t, np.linalg.norm(traj.tracking, axis=1), **style)
        norms = trajectory_norms(traj)
        span = f", {window_text(traj)}" if len(spans) > 1 and window_text(traj) else ""
        handles.append(Line2D([], [], **{**style, "lw": 1.8}))
        names.append(f"{plain_text(label)}\n{plain_text(traj.meta.get('graph', ''))}, "
                     f"m = {traj.m}{span}\n"
                     f"L2: e {norms['network']['l2']:.4g}, "
                     f"y−y$_\\ell$ {norms['tracking']['network']['l2']:.4g}")
    for a in ax:
        a.set_yscale("log")
    (span,) = spans if len(spans) == 1 else ("",)
    scenarios = {plain_text(traj.meta.get("scenario", "")) for traj in trajectories}
    title = f"Network errors of {len(trajectories)} runs" + (
        f" of {scenarios.pop()}" if len(scenarios) == 1 and "" not in scenarios else "")
    _label(ax, [r"network $\|e(t)\|$ [a.u.]",
                r"tracking $\|y(t) - y_\ell(t)\,\mathbf{1}\|$ [a.u.]"],
           title + (f", {span}" if span else ""))
    _figure_legend(fig, handles, names, title="run", handlelength=2.6, labelspacing=0.9)
    return fig


def write_overlay(trajectories: Sequence, labels: Sequence[str], out_dir: str | Path,
                  name: str = OVERLAY) -> Path:
    """Write :func:`plot_overlay` to ``<out_dir>/<name>.png`` (no display, pyplot untouched)."""
    path = output_name(out_dir, f"{name}.png", "name")
    return _save(plot_overlay(trajectories, labels, pyplot=False), path)


def _save(fig, path: Path) -> Path:
    """Write ``fig`` as a PNG (its folder created if missing); the legend stays in the file.
    Written by :func:`netmrac.base.files.write_with`: a link planted at ``path`` is replaced,
    never written through."""
    make_dir(path.parent, user_named=True)
    options = {} if _outside_legend() else {"bbox_inches": "tight"}
    write_with(path, lambda fh: fig.savefig(fh, format="png", dpi=DPI, **options))
    return path


def _new_figure(height: float, pyplot: bool):
    """A constrained-layout figure: through pyplot, or a plain one pyplot does not track."""
    if pyplot:
        import matplotlib.pyplot as plt

        return plt.figure(figsize=(WIDTH, height), layout="constrained")
    from matplotlib.figure import Figure

    return Figure(figsize=(WIDTH, height), layout="constrained")


def _outside_legend() -> bool:
    """Whether ``loc="outside ..."`` (constrained layout makes room; matplotlib >= 3.7) works."""
    import matplotlib

    return tuple(int(x) for x in matplotlib.__version__.split(".")[:2]) >= (3, 7)


def _outputs(fig, traj, styles: list[dict], what: str):
    from matplotlib.lines import Line2D

    ax = _axes_column(fig, 1)
    _lines(ax[0], traj, traj.y, styles)
    ax[0].plot(traj.t, traj.r, zorder=4, **REFERENCE_STYLE)
    ax[0].plot(traj.t, traj.y_leader, zorder=5, **LEADER_STYLE)
    _label(ax, r"output $y_i$ [a.u.]",
           f"Outputs $y_i$, leader $y_\\ell$ and reference $r$ — {what}")
    _legend(fig, traj, styles, [Line2D([], [], **LEADER_STYLE), Line2D([], [], **REFERENCE_STYLE)],
            [r"leader $y_\ell$", "reference $r$"])
    return fig


def _errors(fig, traj, styles: list[dict], what: str):
    ax = _axes_column(fig, 2)
    _lines(ax[0], traj, traj.e, styles)
    _lines(ax[1], traj, traj.tracking, styles)
    for a in ax:
        a.axhline(0.0, color="black", lw=0.6)
    _label(ax, [r"consensus error $e_i$ [a.u.]", r"tracking error $y_i - y_\ell$ [a.u.]"],
           f"Errors — {what}")
    _legend(fig, traj, styles)
    return fig


def _inputs(fig, traj, styles: list[dict], what: str):
    ax = _axes_column(fig, 1)
    _lines(ax[0], traj, traj.u, styles)
    _label(ax, r"input $u_i$ [a.u.]", f"Control inputs $u_i$ — {what}")
    _legend(fig, traj, styles)
    return fig


def _gains(fig, traj, styles: list[dict], what: str, theta_star: np.ndarray):
    if traj.m > GAINS_AS_ERRORS and np.isfinite(theta_star).all():
        return _gain_errors(fig, traj, styles, what, theta_star)
    from matplotlib.lines import Line2D

    p = traj.theta.shape[2]
    ax = _axes_column(fig, p)
    for j in range(p):
        _lines(ax[j], traj, traj.theta[:, :, j], styles)
        _star_lines(ax[j], traj, theta_star[:, j], styles)
    extra_handles, extra_labels = [], []
    if not np.isnan(theta_star).all():
        extra_handles = [Line2D([], [], color="0.3", ls=(0, (0.01, STAR_DOT)), **STAR_STYLE)]
        extra_labels = ["$\\theta^*_i$ (Eq. 23) in the\nagent's colour; grey band:\n"
                        "beyond the axis, listed"]
    _label(ax, [f"{n} [–]" for n in gain_names(p)], f"Adaptive gains $\\theta_i$ — {what}")
    _legend(fig, traj, styles, extra_handles, extra_labels)
    return fig


def _gain_errors(fig, traj, styles: list[dict], what: str, theta_star: np.ndarray):
    """theta_i - theta*_i per component: every agent's target is the zero line, so many
    agents' theta* do not stack into a band of dotted lines (m > :data:`GAINS_AS_ERRORS`)."""
    from matplotlib.lines import Line2D

    p = traj.theta.shape[2]
    ax = _axes_column(fig, p)
    error = traj.theta - theta_star[None, :, :]
    for j in range(p):
        _lines(ax[j], traj, error[:, :, j], styles)
        ax[j].axhline(0.0, color="black", lw=0.9, zorder=2.5)
    symbols = gain_names(p)
    stars = [name.replace(r"\theta", r"\theta^*", 1) for name in symbols]
    _label(ax, [f"{n} − {s} [–]" for n, s in zip(symbols, stars)],
           f"Gain errors $\\theta_i - \\theta^*_i$ (Eq. 23; 0 = matched) — {what}")
    _legend(fig, traj, styles, [Line2D([], [], color="black", lw=0.9)],
            ["$\\theta_i = \\theta^*_i$"])
    return fig


def _axes_column(fig, rows: int) -> list:
    """``rows`` axes stacked on a shared time axis."""
    return list(fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])


def _lines(ax, traj, data: np.ndarray, styles: list[dict]) -> None:
    for col in range(traj.m):
        ax.plot(traj.t, data[:, col], lw=1.1, **styles[col])


def _label(axes: list, ylabels, title: str) -> None:
    """Labels, grid and title; the time label on the bottom axes only."""
    labels = [ylabels] * len(axes) if isinstance(ylabels, str) else ylabels
    for ax, label in zip(axes, labels):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(TIME_LABEL)
    axes[0].set_title(title, fontsize=10)


def _agent_label(traj, col: int) -> str:
    return f"{traj.agent_ids[col]} (q = {int(traj.layers[col])})"


def _figure_legend(fig, handles, labels, **style) -> None:
    """A figure legend right of the axes: constrained layout makes room for it on matplotlib
    >= 3.7; before, it hangs outside the figure and files are saved with a tight bounding box."""
    where = ({"loc": "outside right center"} if _outside_legend() else
             {"loc": "center left", "bbox_to_anchor": (1.0, 0.5)})
    fig.legend(handles, labels, **where, fontsize=8, title_fontsize=8, frameon=False,
               ncol=1 + (len(labels) - 1) // LEGEND_ROWS, **style)


def _legend(fig, traj, styles: list[dict], extra_handles=(), extra_labels=()) -> None:
    """One legend for the figure, outside the axes on the right: the agents in layer order, or
    beyond :data:`LEGEND_AGENTS` agents the layers' line styles."""
    from matplotlib.lines import Line2D

    layers = np.asarray(traj.layers)
    if traj.m <= LEGEND_AGENTS:
        order = layer_order(layers)
        handles = [Line2D([], [], lw=1.6, **styles[c]) for c in order]
        labels = [_agent_label(traj, c) for c in order]
        title = "agent (layer)"
    else:
        first = {}
        for col in layer_order(layers):
            first.setdefault(int(layers[col]), col)
        handles = [Line2D([], [], lw=1.6, color="0.2", linestyle=styles[c]["linestyle"])
                   for c in first.values()]
        labels = [f"q = {q}: {int((layers == q).sum())} agents" for q in first]
        title = f"layer ({traj.m} agents,\none colour each)"
    _figure_legend(fig, handles + list(extra_handles), labels + list(extra_labels),
                   title=title, handlelength=2.6)


def _star_lines(ax, traj, star: np.ndarray, styles: list[dict]) -> None:
    """theta*_i of one gain as dotted lines in the agents' colours.

    The axis widens by up to :data:`STAR_REACH` x the gains' range to take theta* in, so the
    curves keep at least 40 % of the height. Agents whose theta* coincide share one line, their
    dots taking turns. A theta* farther out is listed, in the agent's colour, in a grey
    band added at that edge.
    """
    cols = [c for c in range(traj.m) if np.isfinite(star[c])]
    if not cols:
        return
    low, high = ax.get_ylim()
    span = high - low
    reach = (low - STAR_REACH * span, high + STAR_REACH * span)
    inside = [c for c in cols if reach[0] <= star[c] <= reach[1]]
    above = sorted((c for c in cols if star[c] > reach[1]), key=lambda c: star[c])
    below = sorted((c for c in cols if star[c] < reach[0]), key=lambda c: -star[c])
    if inside:
        values = star[inside]
        pad = 0.05 * (max(high, values.max()) - min(low, values.min()))
        low, high = min(low, values.min() - pad), max(high, values.max() + pad)
    t = (traj.t[0], traj.t[-1])
    for group in _coinciding(inside, star, 0.004 * (high - low)):
        n = len(group)
        for k, col in enumerate(group):
            dash = (STAR_DOT * k, (0.01, STAR_DOT * n - 0.01))
            ax.plot(t, [star[col]] * 2, color=styles[col]["color"], ls=dash, zorder=2.5,
                    **STAR_STYLE)
    band = 0.16 * (high - low)
    if above or below:                     # no ticks in the bands: they are not on the scale
        ax.set_ylim(low, high)
        ax.set_yticks([y for y in ax.get_yticks() if low <= y <= high])
    if above:
        ax.axhspan(high, high + band, color="0.9", lw=0, zorder=0)
        _star_list(ax, traj, star, above, styles, "upper right", "▲")
        high += band
    if below:
        ax.axhspan(low - band, low, color="0.9", lw=0, zorder=0)
        _star_list(ax, traj, star, below, styles, "lower right", "▼")
        low -= band
    ax.set_ylim(low, high)


def _coinciding(cols: list[int], star: np.ndarray, tol: float) -> list[list[int]]:
    """``cols`` grouped by theta* equal within ``tol`` (in value order)."""
    groups: list[list[int]] = []
    for col in sorted(cols, key=lambda c: star[c]):
        if groups and star[col] - star[groups[-1][-1]] <= tol:
            groups[-1].append(col)
        else:
            groups.append([col])
    return groups


def _star_list(ax, traj, star, cols: list[int], styles: list[dict], loc: str, arrow: str):
    """``θ* ▲ 10  28  54`` in the agents' colours, inside the band at one edge of the axes."""
    from matplotlib.offsetbox import AnchoredOffsetbox, HPacker, TextArea

    font = {"fontsize": 8}
    if len(cols) <= STAR_LISTED:
        parts = [TextArea(f"θ* {arrow}", textprops=font)] + [
            TextArea(f"{star[c]:.3g}", textprops={**font, "color": styles[c]["color"],
                                                   "fontweight": "bold"}) for c in cols]
    else:
        values = star[cols]
        parts = [TextArea(f"θ* {arrow} {len(cols)} agents, {values.min():.3g} … "
                          f"{values.max():.3g}", textprops=font)]
    box = AnchoredOffsetbox(loc=loc, child=HPacker(children=parts, pad=0, sep=5),
                            pad=0.05, borderpad=0.15, frameon=False)
    ax.add_artist(box)


def _norm_bars(fig, traj, styles: list[dict], what: str):
    """2 x 2 bars: consensus / tracking error (rows) by L2 / L-infinity (columns), per agent."""
    from matplotlib.patches import Patch

    norms = trajectory_norms(traj)
    ids = [str(i) for i in traj.agent_ids]
    colours = [s["color"] for s in styles]
    layers = np.asarray(traj.layers)
    qs = sorted({int(q) for q in layers})
    hatches = [HATCHES[qs.index(int(q)) % len(HATCHES)] for q in layers]
    axes = fig.subplots(2, 2, sharex=True)
    for row, (part, signal) in enumerate(((norms, r"$e_i$"),
                                          (norms["tracking"], r"$y_i - y_\ell$"))):
        for column, (key, name, unit) in enumerate((("l2", r"$L_2$", "a.u.·√s"),
                                                    ("linf", r"$L_\infty$", "a.u."))):
            ax = axes[row, column]
            ax.bar(ids, [part["agents"][i][key] for i in ids], color=colours, hatch=hatches,
                   edgecolor="black", linewidth=0.4 if len(ids) <= LEGEND_AGENTS else 0.0)
            ax.set_ylabel(f"{name} of {signal} [{unit}]")
            ax.set_title(f"{name} of {signal}; network {part['network'][key]:.4g}", fontsize=9)
            ax.grid(alpha=0.3, axis="y")
            if row == 1:
                ax.set_xlabel("agent")
            step = -(-len(ids) // 10)              # at most 10 agent labels
            ax.set_xticks(range(0, len(ids), step), ids[::step])
    layer_patches = [Patch(facecolor="white", edgecolor="black", hatch=HATCHES[k % len(HATCHES)])
                     for k in range(len(qs))]
    _figure_legend(fig, layer_patches, [f"q = {q}" for q in qs],
                   title="layer (bar colour:\nthe agent's)")
    fig.suptitle(f"Per-agent error norms — {what}", fontsize=10)
    return fig
