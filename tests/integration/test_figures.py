"""make figures (build/paper_figures): the paper's fourteen figures computed,
drawn and checked.  Every statement the paper makes about a figure still
holds (or is a known difference, explained in the table), every figure is
written and renders as a reader needs it: not blank, its plot, legend,
caption and title clear of each other and inside the picture; the
statement table lists every figure and every statement."""
import os
import re
import subprocess

import pytest

import render
from conftest import BIN, TOP

FIGURES = os.path.join(os.path.dirname(BIN), "paper_figures")
NAMES = ["fig%02d" % k for k in range(2, 16)]


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    assert os.access(FIGURES, os.X_OK), "no executable %s (run make all)" % FIGURES
    run = subprocess.run([FIGURES, "--check", "--out", str(out)], capture_output=True, text=True,
                         cwd=TOP, timeout=600)
    return out, run


def test_every_statement_holds_or_is_a_known_difference(made):
    _, run = made
    summary = re.search(r"(\d+) statements: (\d+) hold, (\d+) known not to \(explained\), "
                        r"(\d+) do not", run.stdout)
    assert summary, run.stdout[-2000:] + run.stderr[-2000:]
    _, hold, _, broken = (int(g) for g in summary.groups())
    failing = [line for line in run.stdout.splitlines() if re.match(r"Fig\. \d+ +NO ", line)]
    assert broken == 0 and not failing, "\n".join(failing)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "FAILED" not in run.stderr, run.stderr[-2000:]
    # every figure books what the paper says about it
    figs = set(re.findall(r"^(Fig\. \d+) ", run.stdout, re.M))
    assert figs == {"Fig. %d" % k for k in range(2, 16)}, sorted(figs)
    assert hold >= 60, summary.group(0)  # no statement silently dropped


def test_the_table_lists_every_figure_and_statement(made):
    out, run = made
    table = (out / "README.md").read_text()
    for name in NAMES:
        assert "(%s.svg)" % name in table, name
    rows = [r for r in table.splitlines() if re.match(r"\| Fig\. \d+ \|", r)]
    n = int(re.search(r"(\d+) statements:", run.stdout).group(1))
    assert len(rows) == n
    assert not [r for r in rows if r.endswith("| **no** |")]
    assert "../shared" not in table


@pytest.mark.parametrize("name", NAMES)
def test_figure_renders_as_a_reader_needs(made, name, tmp_path):
    out, _ = made
    text = (out / (name + ".svg")).read_text()
    assert text.startswith("<svg") and text.rstrip().endswith("</svg>")
    if not render.RSVG:
        pytest.skip("rsvg-convert is not installed (Debian package librsvg2-bin)")
    boxes = render.assert_clear_layout(text, tmp_path)
    w, h, rows = render.render(render.only(text, "plot"), tmp_path, name)
    plot = boxes["plot"]
    inked = render.count(rows, plot, lambda p: min(p) < 200)
    area = (plot[2] - plot[0] + 1) * (plot[3] - plot[1] + 1)
    assert inked > 0.01 * area, "%s: the plot is nearly blank" % name
    # series in colour, not only black axes and text
    coloured = render.count(rows, plot, lambda p: max(p) - min(p) > 80)
    assert coloured > 200, "%s: no coloured series (%d pixels)" % (name, coloured)
