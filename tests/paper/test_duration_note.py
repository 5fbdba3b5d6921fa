"""paper with a T that is not the paper's says so: console, paper.md, every figure's title."""
from __future__ import annotations

import pytest

from netmrac.paper import command

matplotlib = pytest.importorskip("matplotlib")


def test_a_shorter_t_is_stated_everywhere(tmp_path, capsys):
    from matplotlib.figure import Figure

    output = command.Output(tmp_path)
    markdown: list[str] = []
    command.duration_note(output, {"coupling": "sampled", "duration": 2.0}, markdown)
    said = capsys.readouterr().out
    assert said.startswith("T = 2 s, not the paper's 20 s") and "\n" == said[-1]
    assert any("T = 2 s, not the paper's 20 s" in line for line in markdown)
    fig = Figure()
    fig.suptitle("Fig. 2b -- random graph")
    output.figure(fig, "f.png")
    assert fig._suptitle.get_text() == "Fig. 2b -- random graph [T = 2 s, paper: 20 s]"


@pytest.mark.parametrize("timing", [None, {"coupling": "sampled"}, {"duration": 20.0}])
def test_the_papers_t_says_nothing(tmp_path, capsys, timing):
    output = command.Output(tmp_path)
    markdown: list[str] = []
    command.duration_note(output, timing, markdown)
    assert capsys.readouterr().out == "" and markdown == [] and output.t_note == ""
