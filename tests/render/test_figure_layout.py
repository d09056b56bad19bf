"""Figures a paper can print: nothing clipped, no label over data or over another label,
every band and mark in a legend, one style, SVG beside the PNG.

Checked on the drawn figures with matplotlib's own extents (``get_window_extent`` after a
draw), for the run folder's plots and the report's and comparison's figures.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
from matplotlib.text import Text

from bullet_search.config import RunConfig
from bullet_search.experiments.figures import (
    compare_figure,
    error_bars_figure,
    one_shot_coverage_figure,
    one_shot_progress_figure,
    plot_error_bars,
)
from bullet_search.experiments.summary import GroupKey, GroupStats
from bullet_search.render import figstyle, style
from bullet_search.render.plots import (
    INTERRUPTED_LABEL,
    coverage_figure,
    plot_coverage,
    progress_figure,
    trajectories_figure,
)
from bullet_search.simulation.run import run
from bullet_search.world.raster import rasterize_obstacles

LONG = (
    "N = 8, grid, paper defaults (sos: world1 seed 0, ars: world1 seed 0, prs: world1 "
    "seed 0, frontier: world1 seed 0)"
)


@pytest.fixture(scope="module")
def results(request):
    """Two short grid runs of the tiny world, one with interrupted stretches."""
    from tests.conftest import make_tiny_world

    world = make_tiny_world()
    out = []
    for strategy in ("sos", "prs"):
        r = run(RunConfig(world="tiny", backend="grid", strategy=strategy, steps=60), world=world)
        inter = np.zeros_like(r.series.interrupted)
        inter[10:25, 0] = True
        inter[30:42, 1:] = True
        out.append(dataclasses.replace(r, series=dataclasses.replace(r.series, interrupted=inter)))
    return world, out


def stats(n: int = 8) -> list[GroupStats]:
    rows = [("sos", 62.3, 4.1), ("ars", 55.0, 9.7), ("prs", 38.2, 1.2), ("frontier", 4.0, 3.9)]
    return [
        GroupStats(GroupKey("grid", "", n, s), 150, 150 * n, ("world1",), m, sd, 3.0, m, m)
        for s, m, sd in rows
    ]


def drawn(fig):
    fig.canvas.draw()
    return fig, fig.canvas.get_renderer()


def texts(fig) -> list[Text]:
    """Every text that is drawn (tick labels of ticks outside the view limits are not)."""
    hidden = set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if not lo - 1e-9 <= tick.get_loc() <= hi + 1e-9:
                    hidden.update({id(tick.label1), id(tick.label2)})
    return [
        t
        for t in fig.findobj(Text)
        if t.get_visible() and t.get_text().strip() and id(t) not in hidden
    ]


def boxes(fig, renderer):
    return [(t, t.get_window_extent(renderer)) for t in texts(fig)]


def check_layout(fig, renderer, texts_inside_axes_allowed: bool = False) -> None:
    page = fig.bbox
    found = boxes(fig, renderer)
    assert found, "no text drawn"
    for t, b in found:  # nothing clipped
        assert b.x0 >= page.x0 - 1 and b.y0 >= page.y0 - 1, (t.get_text(), b, page)
        assert b.x1 <= page.x1 + 1 and b.y1 <= page.y1 + 1, (t.get_text(), b, page)
    for (t1, b1), (t2, b2) in itertools.combinations(found, 2):  # no label over a label
        overlap = min(b1.x1, b2.x1) - max(b1.x0, b2.x0), min(b1.y1, b2.y1) - max(b1.y0, b2.y0)
        assert min(overlap) <= 1.0, (t1.get_text(), t2.get_text())
    data_areas = [ax.get_window_extent(renderer) for ax in fig.axes]
    for legend in fig.legends:  # legends sit outside every axes (never over data)
        lb = legend.get_window_extent(renderer)
        for area in data_areas:
            assert not lb.overlaps(area.shrunk(0.999, 0.999)), legend
    if not texts_inside_axes_allowed:  # values live in tick labels, not over the data
        for t, b in found:
            for area in data_areas:
                inner = area.padded(-1.0)
                assert not b.overlaps(inner), (t.get_text(), b, area)


def legend_labels(fig) -> list[str]:
    return [t.get_text() for lg in fig.legends for t in lg.get_texts()]


def test_run_coverage_has_values_in_ticks_and_the_mean_in_the_legend(results):
    with figstyle.context():
        fig, renderer = drawn(coverage_figure(results[1][1]))
        check_layout(fig, renderer)
        labels = legend_labels(fig)
        assert len(labels) == 1 and labels[0].startswith("team mean")
        ticks = [t.get_text() for t in fig.axes[0].get_xticklabels()]
        assert [t.split("\n")[0] for t in ticks] == ["R0", "R1", "R2"]
        assert all(t.endswith("%") for t in ticks)


def test_run_progress_names_the_interruptions(results):
    with figstyle.context():
        fig, renderer = drawn(progress_figure(results[1][1]))
        check_layout(fig, renderer)
        labels = legend_labels(fig)
        assert labels[:3] == ["R0", "R1", "R2"]
        assert any(INTERRUPTED_LABEL in lab for lab in labels)
        strip = fig.axes[1]
        assert [t.get_text() for t in strip.get_yticklabels()] == ["R2", "R1", "R0"]
        # one bar per interrupted stretch, in each robot's colour: R0 once, R1 and R2 once
        colours = [tuple(np.round(c.get_facecolor()[0][:3], 3)) for c in strip.collections]
        assert sorted(colours) == sorted(tuple(np.round(style.robot_rgb01(i), 3)) for i in range(3))


def test_run_trajectories_fit_the_page(results):
    world, rs = results
    with figstyle.context():
        fig, renderer = drawn(trajectories_figure(rs[0], rasterize_obstacles(world), 0.05))
        # the map carries a scale bar and may carry rendezvous labels: texts inside it allowed
        check_layout(fig, renderer, texts_inside_axes_allowed=True)
        assert len(fig.legends) == 2


def test_error_bars_values_in_ticks_paper_in_legend():
    with figstyle.context():
        fig, renderer = drawn(error_bars_figure(stats(), LONG))
        check_layout(fig, renderer)
        assert legend_labels(fig) == ["this run set (mean ± std)", "paper"]
        first = fig.axes[0].get_xticklabels()[0].get_text()
        assert first == "SOS\n62.3 ± 4.1\n150 runs"


def test_one_shot_panels_fit_with_long_titles(results):
    _, rs = results
    with figstyle.context():
        fig, renderer = drawn(one_shot_coverage_figure(rs, LONG))
        check_layout(fig, renderer)
        assert legend_labels(fig)[:3] == ["R0", "R1", "R2"]
        assert "team mean" in legend_labels(fig)[-1]
        fig, renderer = drawn(one_shot_progress_figure(rs, LONG))
        check_layout(fig, renderer)
        assert any(INTERRUPTED_LABEL in lab for lab in legend_labels(fig))


def test_compare_fits_and_names_both_backends():
    grid, bullet = stats(8), [dataclasses.replace(s, coverage_mean_pct=50.0) for s in stats(8)]
    rows = [(g.key.strategy, g, b) for g, b in zip(grid, bullet, strict=True)]
    with figstyle.context():
        fig, renderer = drawn(compare_figure([("N = 8", rows), ("N = 10", rows)], LONG))
        check_layout(fig, renderer)
        assert [lab.split()[0] for lab in legend_labels(fig)] == ["grid", "bullet"]


def test_report_figures_also_written_as_svg_with_text(tmp_path, results):
    written = plot_error_bars(stats(), "N = 8", tmp_path / "e.png")
    assert [p.name for p in written] == ["e.png", "e.svg"]
    svg = (tmp_path / "e.svg").read_text()
    assert "<text" in svg and "62.3 ± 4.1" in svg  # text stays text (editable in a paper)
    run_plots = plot_coverage(results[1][0], tmp_path / "c.png")
    assert [p.name for p in run_plots] == ["c.png"]  # run folders: PNG only (cheap)


def test_one_style_everywhere(results):
    """The same font sizes and robot colours in the run's plots and the report's panels."""
    _, rs = results
    with figstyle.context():
        a = coverage_figure(rs[0])
        b = one_shot_coverage_figure(rs, "t")
        for fig in (a, b):
            ticks = fig.axes[0].get_yticklabels()
            assert ticks and all(t.get_fontsize() == figstyle.RC["ytick.labelsize"] for t in ticks)
        bar_colours = {tuple(np.round(p.get_facecolor()[:3], 3)) for p in a.axes[0].patches}
        assert bar_colours == {tuple(np.round(style.robot_rgb01(i), 3)) for i in range(3)}
