"""Trajectory figures: the kinds, the legend on matplotlib 3.6 and later, files without pyplot,
r, agent colours, theta* for every agent and gain, windows in titles, the overlay of runs."""
from __future__ import annotations

import numpy as np
import pytest

from netmrac.base.errors import ConfigError
from netmrac.model.scenario import load_scenario
from netmrac.sim import plots
from netmrac.sim.network import simulate

matplotlib = pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def traj():
    return simulate(load_scenario("default", duration=0.3))


def test_selected_kinds():
    assert plots.selected_kinds(None) == list(plots.KINDS)
    assert plots.selected_kinds("gains") == ["gains"]
    assert plots.selected_kinds(("norms", "outputs")) == ["outputs", "norms"]
    with pytest.raises(ConfigError, match="'gain'.*allowed: outputs, errors"):
        plots.selected_kinds(["gain", "outputs"])


def test_figures_outside_pyplot(traj):
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    figs = plots.trajectory_figures(traj, theta_star=traj.theta_star, pyplot=False)
    assert plt.get_fignums() == before
    assert [f.get_size_inches()[0] for f in figs.values()] == [plots.WIDTH] * len(plots.KINDS)
    assert len(figs["gains"].axes) == traj.theta.shape[2]
    assert all(len(f.legends) == 1 for f in figs.values())


@pytest.mark.slow
@pytest.mark.parametrize("outside", [True, False], ids=["outside-legend", "matplotlib-3.6"])
def test_the_legend_is_in_the_file(traj, tmp_path, monkeypatch, outside):
    """matplotlib >= 3.7 makes room with loc="outside ..."; before, a tight bounding box does."""
    if outside and not plots._outside_legend():
        pytest.skip("matplotlib < 3.7")
    monkeypatch.setattr(plots, "_outside_legend", lambda: outside)
    paths = plots.plot_trajectory(traj, tmp_path, "x_", theta_star=traj.theta_star)
    assert [p.name for p in paths] == [f"x_{k}.png" for k in plots.KINDS]
    height, width = matplotlib.image.imread(paths[0]).shape[:2]
    assert height == pytest.approx(plots.HEIGHTS["outputs"] * plots.DPI, rel=0.15)
    if outside:       # constrained layout keeps the legend inside the 9 in figure
        assert width == round(plots.WIDTH * plots.DPI)
        fig = plots.trajectory_figures(traj, "outputs", pyplot=False)["outputs"]
        fig.canvas.draw()
        assert fig.legends[0].get_window_extent().x1 <= fig.bbox.x1 + 1
    else:             # the legend hangs right of the figure; the tight box takes it in
        assert width > plots.WIDTH * plots.DPI + 50


def test_styles_follow_layers():
    layers = np.array([1, 1, 2, 3, 2])
    styles = plots.agent_styles(layers)
    assert len(styles) == 5 and len({s["color"] for s in styles}) == 5
    assert styles[0]["linestyle"] == styles[1]["linestyle"] == "-"   # layer 1: solid
    assert styles[2]["linestyle"] == styles[4]["linestyle"] != styles[3]["linestyle"]
    # colours follow the legend order (layer, then column): agent 5 (q = 2) before agent 4
    palette = plots.agent_palette(5)
    assert [styles[c]["color"] for c in (0, 1, 2, 4, 3)] == palette
    assert plots.gain_names(4) == [r"$\theta_{r,i}$", r"$\theta_{z,i}$", r"$\theta_{w,i}$",
                                   r"$\theta_{y,i}$"]


# ------------------------------------------------------------------ what the figures show
@pytest.fixture(scope="module")
def traj13():
    from netmrac.graph.generators import make_graph

    scenario = load_scenario("default", duration=0.3).with_(graph=make_graph("random", 13))
    return simulate(scenario)


def test_outputs_draw_the_reference_and_the_leader(traj):
    ax = plots.trajectory_figures(traj, "outputs", pyplot=False)["outputs"].axes[0]
    drawn = [line.get_ydata() for line in ax.get_lines()]
    assert any(np.array_equal(y, traj.r) for y in drawn)
    assert any(np.array_equal(y, traj.y_leader) for y in drawn)
    assert "reference $r$" in [t.get_text() for t in ax.figure.legends[0].get_texts()]


@pytest.mark.parametrize("m", [5, 13, 54])
def test_every_agent_has_its_own_colour(m):
    layers = np.sort(np.random.default_rng(m).integers(1, 4, m))
    styles = plots.agent_styles(layers)
    assert len({s["color"] for s in styles}) == m
    dashes = {}
    for s, q in zip(styles, layers):          # one line style per layer, layers told apart
        dashes.setdefault(int(q), set()).add(str(s["linestyle"]))
    assert all(len(d) == 1 for d in dashes.values())
    assert len({d.pop() for d in dashes.values()}) == len(dashes)


def test_a_star_graph_is_not_one_hue(traj, traj13):
    for tr in (traj, traj13):
        ax = plots.trajectory_figures(tr, "outputs", pyplot=False)["outputs"].axes[0]
        colours = {line.get_color() for line in ax.get_lines()[:tr.m]}
        assert len(colours) == tr.m
        assert len(plots.agent_palette(100)) == 100        # m = 100: the palette goes round


def _star_artists(ax) -> dict:
    """theta* drawn on a gain axis: {(value, colour)} of its lines and its listed values."""
    lines = {(round(float(line.get_ydata()[0]), 9), line.get_color()) for line in ax.get_lines()
             if len(line.get_ydata()) == 2 and line.get_ydata()[0] == line.get_ydata()[1]}
    listed = set()
    for box in ax.artists:
        for area in box.get_child().get_children():
            listed.add((area.get_text(), area._text.get_color()))
    return {"lines": lines, "listed": listed}


@pytest.mark.slow
def test_many_agents_show_gain_errors_around_zero(traj13):
    """Beyond GAINS_AS_ERRORS agents the gains plot draws theta_i - theta*_i: one zero line per
    panel instead of m dotted theta* lines (which at m = 13 formed one band)."""
    axes = plots.trajectory_figures(traj13, "gains", pyplot=False)["gains"].axes
    p = traj13.theta.shape[2]
    assert len(axes) == p and traj13.m > plots.GAINS_AS_ERRORS
    for j, ax in enumerate(axes):
        assert _star_artists(ax) == {"lines": {(0.0, "black")}, "listed": set()}   # zero only
        curves = [line for line in ax.get_lines() if len(line.get_xdata()) == len(traj13.t)]
        assert len(curves) == traj13.m
        np.testing.assert_allclose(curves[0].get_ydata(),
                                   traj13.theta[:, 0, j] - traj13.theta_star[0, j])
    assert "theta_i - \\theta^*_i" in axes[0].get_title()


@pytest.mark.slow
@pytest.mark.parametrize("which", ["star-5"])
def test_theta_star_is_visible_for_every_agent_and_gain(traj, traj13, which):
    import matplotlib.colors as mcolors

    tr = traj if which == "star-5" else traj13
    star = tr.theta_star
    assert np.isfinite(star).all()
    styles = plots.agent_styles(np.asarray(tr.layers))
    axes = plots.trajectory_figures(tr, "gains", pyplot=False)["gains"].axes
    for j, ax in enumerate(axes):
        drawn = _star_artists(ax)
        low, high = ax.get_ylim()
        for col in range(tr.m):
            value, colour = star[col, j], styles[col]["color"]
            on_axis = (round(float(value), 9), colour) in drawn["lines"]
            listed = any(text == f"{value:.3g}" and mcolors.same_color(c, colour)
                         for text, c in drawn["listed"])
            assert on_axis or listed, (j, col, value)
            if on_axis:
                assert low <= value <= high
    # theta*_w of the star (10 ... 130) lies far above the gains: listed, not squashing them
    listed = _star_artists(plots.trajectory_figures(traj, "gains", pyplot=False)
                           ["gains"].axes[2])["listed"]
    assert {t for t, _ in listed} >= {"10", "28", "54", "88", "130"}


def test_no_theta_star_draws_nothing(traj):
    ax = plots.trajectory_figures(traj, "gains", theta_star=np.full(traj.theta.shape[1:], np.nan),
                                  pyplot=False)["gains"].axes[0]
    assert _star_artists(ax) == {"lines": set(), "listed": set()}


def _titles(fig) -> str:
    return " ".join([ax.get_title() for ax in fig.axes] +
                    [fig._suptitle.get_text() if fig._suptitle else ""])


@pytest.mark.slow
def test_titles_show_the_window(traj):
    whole = plots.trajectory_figures(traj, pyplot=False)
    assert all("t = " not in _titles(f) for f in whole.values())
    cut = plots.trajectory_figures(traj.window(0.1, 0.2), pyplot=False)
    assert all("t = 0.1–0.2 s" in _titles(f) for f in cut.values()), [_titles(f) for f in
                                                                       cut.values()]
    assert "t = 0.05–0.3 s" in _titles(plots.plot_overlay([traj.window(0.05)], ["a"],
                                                          pyplot=False))


@pytest.mark.slow
def test_overlay_compares_runs(traj, traj13, tmp_path):
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    fig = plots.plot_overlay([traj, traj13], ["star", "random"], pyplot=False)
    assert plt.get_fignums() == before
    top, bottom = fig.axes
    np.testing.assert_allclose(top.get_lines()[1].get_ydata(), np.linalg.norm(traj13.e, axis=1))
    np.testing.assert_allclose(bottom.get_lines()[0].get_ydata(),
                               np.linalg.norm(traj.tracking, axis=1))
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels[0].startswith("star\n") and labels[1].startswith("random\n")
    assert top.get_lines()[0].get_color() != top.get_lines()[1].get_color()
    path = plots.write_overlay([traj, traj13], ["star", "random"], tmp_path / "new")
    assert path == tmp_path / "new" / "overlay.png" and path.stat().st_size > 10_000
    with pytest.raises(ConfigError, match="2 trajectories but 1 labels"):
        plots.plot_overlay([traj, traj13], ["star"])
