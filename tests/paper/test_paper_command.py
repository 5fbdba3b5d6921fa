"""``netmrac paper``: the command's outputs, its one-line errors, and no forced backend."""
import argparse
import json
import subprocess
import sys

import pytest

from netmrac.base.errors import ConfigError
from netmrac.paper import command
from netmrac.paper.tables import T2_TUNERS


def parse(*argv: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    return parser.parse_args(argv)


def test_a_bad_out_or_option_combination_is_a_config_error(tmp_path):
    bad = tmp_path / "file"
    bad.write_text("")
    with pytest.raises(ConfigError, match="--out"):
        command.run(parse("--out", str(bad)))
    with pytest.raises(ConfigError, match="--ros"):
        command.run(parse("--ros", "--impairments", "--out", str(tmp_path / "x")))
    assert not (tmp_path / "x").exists()


@pytest.mark.system
def test_the_script_rejects_a_bad_out_in_one_line(tmp_path, repo_root):
    bad = tmp_path / "file"
    bad.write_text("")
    run = subprocess.run([sys.executable, str(repo_root / "scripts" / "paper.py"), "--out",
                          str(bad)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and "--out" in run.stderr


@pytest.mark.system
@pytest.mark.slow
def test_the_command_writes_t2_tables_verdicts_and_figures(tmp_path):
    run = subprocess.run([sys.executable, "-m", "netmrac.paper.command", "--table", "t2",
                          "--error-form", "local", "--duration", "2", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "Random graph: Θ1 and Θ2 beat Θ in both norms" in run.stdout
    assert f"wrote {tmp_path / 'fig2b_local.png'}" in run.stdout
    data = json.loads((tmp_path / "paper.json").read_text())
    assert {c["row"] for c in data["cells"]} == set(T2_TUNERS)
    assert data["settings"]["base"] == "paper_m1"
    assert (tmp_path / "fig2b_local.png").stat().st_size > 10_000
    assert (tmp_path / "paper.md").read_text().count("| Random graph") == 2


def test_quiet_keeps_the_results_and_drops_the_progress(tmp_path, capsys):
    out = command.Output(tmp_path, quiet=True)
    out.write("x", {"a": 1.0}, ["# x"])
    out.timed("label", lambda progress: progress(1, 1))
    assert capsys.readouterr() == ("", "")
    assert json.loads((tmp_path / "x.json").read_text()) == {"a": 1.0}


@pytest.mark.system
@pytest.mark.slow
def test_importing_the_paper_package_chooses_no_backend():
    code = ("import matplotlib\n"
            "def refuse(*a, **k): raise SystemExit('matplotlib.use called at import')\n"
            "matplotlib.use = refuse\n"
            "import netmrac.paper.command, netmrac.paper.figures\n"
            "print('ok')\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 0 and run.stdout == "ok\n", run.stderr


@pytest.mark.parametrize("chosen, expected", [(None, ["Agg"]), ("svg", [])])
def test_the_command_selects_agg_only_when_the_user_chose_no_backend(monkeypatch, chosen,
                                                                      expected):
    import matplotlib
    used = []
    monkeypatch.setattr(matplotlib, "use", lambda name, *a, **k: used.append(name))
    if chosen is None:
        monkeypatch.delenv("MPLBACKEND", raising=False)
    else:
        monkeypatch.setenv("MPLBACKEND", chosen)
    command._select_file_backend()
    assert used == expected


def test_a_run_shorter_than_the_clipping_second_still_draws_figure_4():
    """Fig. 4 clips its y axes at 3x the peak after t = 1 s; a 0.5 s run has no such part."""
    import matplotlib
    matplotlib.use("Agg")
    from netmrac.model.scenario import load_scenario
    from netmrac.paper.figures import figure4
    from netmrac.sim.network import simulate

    traj = simulate(load_scenario("default", duration=0.5))
    fig = figure4({"star": traj}, "local")
    low, high = fig.axes[0].get_ylim()
    assert low < 0 < high and abs(high) < 1e6
