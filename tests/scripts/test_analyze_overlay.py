"""``netmrac analyze BAG1 BAG2 --plot DIR`` also draws overlay.png, comparing the bags."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate

matplotlib = pytest.importorskip("matplotlib")
pytestmark = pytest.mark.slow  # writes 11 PNGs per test

KINDS = ("errors", "gains", "inputs", "norms", "outputs")


@pytest.fixture(scope="module")
def bags(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """Synthetic bags of default.yaml on a star and a path, as runs/<run>/bag."""
    root = tmp_path_factory.mktemp("runs")
    out = []
    for graph in ("star_3", "path_5"):
        scenario = load_scenario("default", graph=graph, duration=0.4)
        out.append(write_bag_from_trajectory(simulate(scenario), scenario,
                                             root / f"run-{graph}" / "bag"))
    return out


def analyze(capsys, *args) -> tuple[int, str]:
    from netmrac.cli.main import main

    with pytest.raises(SystemExit) as done:
        main(["analyze", *map(str, args)])
    return done.value.code, capsys.readouterr().err


def test_two_bags_give_an_overlay(bags, tmp_path: Path, capsys) -> None:
    code, err = analyze(capsys, *bags, "--plot", tmp_path)
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [f"run-{g}_{k}.png" for g in ("star_3", "path_5") for k in KINDS] + ["overlay.png"])
    height, width = matplotlib.image.imread(tmp_path / "overlay.png").shape[:2]
    assert width > 900 and height > 600


def test_the_overlay_is_what_the_bags_hold(bags, tmp_path: Path, monkeypatch, capsys) -> None:
    """The figure analyze writes: a line per bag, labelled with the bag label, its window."""
    from netmrac.analysis.summary import analyse_bag
    from netmrac.sim import plots

    made = []
    real = plots.plot_overlay

    def keep(trajectories, labels, **kw):
        fig = real(trajectories, labels, **kw)
        made.append(fig)
        return fig

    monkeypatch.setattr(plots, "plot_overlay", keep)
    code, err = analyze(capsys, *bags, "--plot", tmp_path, "--from", "0.1", "--to", "0.3")
    assert code == 0, err
    (fig,) = made
    top, bottom = fig.axes
    assert "t = 0.1–0.3 s" in top.get_title()
    labels = [t.get_text().split("\n")[0] for t in fig.legends[0].get_texts()]
    assert labels == ["run-star_3", "run-path_5"]
    for k, bag in enumerate(bags):
        traj = analyse_bag(bag, 0.1, 0.3).trajectory
        np.testing.assert_allclose(top.get_lines()[k].get_ydata(),
                                   np.linalg.norm(traj.e, axis=1))
        np.testing.assert_allclose(bottom.get_lines()[k].get_ydata(),
                                   np.linalg.norm(traj.tracking, axis=1))


def test_one_bag_gives_no_overlay(bags, tmp_path: Path, capsys) -> None:
    code, err = analyze(capsys, bags[0], "--plot", tmp_path, "--json")
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f"{k}.png" for k in KINDS)
