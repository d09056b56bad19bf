"""`report` on a conditions study: the figure, the claims per condition with their margins, the
protocol's rows beside their nearest condition; in report.md, report.html (headless Chromium)
and the terminal."""

from __future__ import annotations

import math
import re

import pytest
from sweep_helpers import TINY

from bullet_search.cli.main import main
from bullet_search.experiments.conditions_figure import conditions_figure
from bullet_search.experiments.conditions_report import (
    explain_rows,
    inside_share,
    nearest_condition,
    place_shares,
    reference_cells,
)
from bullet_search.experiments.conditions_stats import (
    Cell,
    CellKey,
    claim_rows,
    claim_tally,
    condition_stats,
    margins,
)
from bullet_search.experiments.store import Store
from bullet_search.experiments.summary import PAPER_COVERAGE, group_stats
from bullet_search.world import load_world
from tests.browser.cdp import inspect_page


def test_margins_are_the_claims_differences():
    sos, ars, prs = Cell(80.0, 7.0, 10, 3), Cell(70.0, 12.5, 10, 3), Cell(40.0, 4.0, 10, 3)
    m = margins(sos, ars, prs)
    assert (m.sos_over_ars, m.ars_over_prs, m.sos_std_below_ars, m.prs_most_even) == (
        10.0,
        30.0,
        5.5,
        3.0,
    )
    # the claim fails where SOS's std is above ARS's, and PRS is not the most even
    m = margins(Cell(80.0, 9.0, 1, 1), Cell(81.0, 8.0, 1, 1), Cell(40.0, 8.5, 1, 1))
    assert (m.sos_over_ars, m.sos_std_below_ars, m.prs_most_even) == (-1.0, -1.0, -0.5)


def _cells():
    out = {}
    for start, base in (("centre", 85.0), ("wall", 65.0)):
        for cover in (0, 9):
            for strategy, drop, std in (("sos", 0, 8.0), ("ars", 10, 12.0), ("prs", 40, 5.0)):
                key = CellKey("grid", "", 8, start, cover, strategy)
                out[key] = Cell(base - drop - cover, std + (start == "wall") * 10, 30, 3)
    out[CellKey("grid", "", 8, "wall", 9, "sos")] = Cell(45.0, 25.0, 30, 3)  # SOS < ARS here
    return out


def test_claim_rows_and_tally_per_condition():
    rows = claim_rows(_cells())
    assert [r[2:4] for r in rows] == [
        ["centre", "0"],
        ["centre", "9"],
        ["wall", "0"],
        ["wall", "9"],
    ]
    assert rows[0][5:] == [
        "85.0 ± 8.0",
        "75.0 ± 12.0",
        "45.0 ± 5.0",
        "+10.00 yes",
        "+30.00 yes",
        "+4.00 yes",
        "+3.00 yes",
    ]
    # wall, 9 %: SOS 45 ± 25, ARS 46 ± 22, PRS 16 ± 15
    assert rows[3][8:] == ["-1.00 no", "+30.00 yes", "-3.00 no", "+7.00 yes"]
    assert claim_tally(_cells()) == [
        ["grid", "8", "centre", "2/2", "2/2", "2/2", "2/2"],
        ["grid", "8", "wall", "1/2", "2/2", "1/2", "2/2"],
    ]


def test_figure_has_a_panel_per_start_a_line_per_strategy_and_the_paper():
    fig = conditions_figure(_cells(), "grid", "", 8, "t")
    axes = fig.axes
    assert [ax.get_title() for ax in axes] == ["start: centre", "start: wall"]
    lines = axes[1].get_lines()
    data = [tuple(map(tuple, (ln.get_xdata(), ln.get_ydata()))) for ln in lines]
    assert ((0, 9), (65.0, 45.0)) in data  # SOS at the wall: 65 at 0 %, 45 at 9 %
    flat = {ln.get_ydata()[0] for ln in lines if tuple(ln.get_xdata()) == (0, 1)}
    assert flat == {PAPER_COVERAGE[(8, s)][0] for s in ("sos", "ars", "prs")}  # axhline
    bands = axes[0].collections
    assert len(bands) == 3  # ± std per strategy
    top = bands[0].get_paths()[0].vertices[:, 1].max()
    assert top == pytest.approx(85.0 + 8.0)


def test_inside_share_on_known_geometry():
    assert inside_share(24.0, 30.0, (12.0, 15.0)) == pytest.approx(1.0)
    assert inside_share(24.0, 30.0, (12.0, 0.0)) == pytest.approx(0.5)
    assert inside_share(24.0, 30.0, (0.0, 0.0)) == pytest.approx(0.25)
    # a disc 2.5 m from a wall: the segment beyond it is r²(a - sin a cos a), cos a = 2.5 / 8
    a = math.acos(2.5 / 8.0)
    segment = 64.0 * (a - math.sin(a) * math.cos(a)) / (math.pi * 64.0)
    assert inside_share(24.0, 30.0, (12.0, 2.5)) == pytest.approx(1 - segment, abs=1e-3)
    shares = place_shares()
    assert shares["centre"] == pytest.approx(1.0)
    assert shares["wall"] == pytest.approx(1 - segment, abs=1e-3)
    assert shares["corner"] < shares["wall"] < shares["centre"]


def test_nearest_condition_of_the_shipped_worlds():
    assert nearest_condition(load_world("world1"))[:2] == ("centre", 9)
    assert nearest_condition(load_world("world2"))[:2] == ("wall", 9)
    assert nearest_condition(load_world("world3"))[:2] == ("wall", 9)
    assert nearest_condition(load_world("open"))[:2] == ("centre", 0)


def test_reference_cells_prefer_the_store():
    shipped, source = reference_cells({})
    assert isinstance(source, str) and source
    mine = {CellKey("grid", "", 8, "wall", 9, "sos"): Cell(1.0, 2.0, 3, 3)}
    merged, _ = reference_cells(mine)
    held = [k for k in merged if (k.backend, k.variant, k.n_robots) == ("grid", "", 8)]
    assert held == list(mine)  # the store holds that group: none of the shipped cells stay
    others = {
        k: c for k, c in shipped.items() if (k.backend, k.variant, k.n_robots) != ("grid", "", 8)
    }
    assert all(merged[k] == c for k, c in others.items())


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """A tiny study (N = 8, 1 seed, 4 steps) and the same runs on world2, with the report."""
    tmp = tmp_path_factory.mktemp("conditions")
    db = tmp / "s.db"
    common = ["--db", str(db), "--robots", "8", "--seeds", "1", "--jobs", "2", *TINY]
    assert main(["sweep", "--preset", "conditions", *common]) == 0
    assert main(["sweep", "--worlds", "world2", "--strategies", "sos,ars,prs", *common]) == 0
    return tmp, db


def test_report_of_a_study(study, capsys):
    tmp, db = study
    capsys.readouterr()
    out = tmp / "rep"
    assert main(["report", "--db", str(db), "--out", str(out), "--no-videos"]) == 0
    printed = capsys.readouterr().out
    with Store.open(db, readonly=True) as store:
        cells = condition_stats(store)
        assert len(cells) == 3 * 5 * 3  # starts x covers x strategies, N = 8
        world2 = group_stats(store, {r.hash for r in store.rows() if r.world == "world2"})
        rows = explain_rows(store, cells, {("grid", "k=0.05, steps=4", 8)})
    md = (out / "report.md").read_text()
    assert (out / "conditions-grid-k0.05-steps4-n8.png").stat().st_size > 10_000
    claims = [line for line in md.splitlines() if re.match(r"\| grid \(k=0.05", line)]
    assert len([c for c in claims if c.count("|") == 13]) == 15  # one per condition
    assert "conditions study: the paper's claims per condition" in printed
    assert printed.count(" yes") + printed.count(" no") >= 15 * 4
    # the protocol's world2 rows beside their nearest condition, with the study's numbers there
    assert {r[0] for r in rows} == {"world2"} and len(rows) == 3
    for row in rows:
        strategy = row[3]
        there = cells[CellKey("grid", "k=0.05, steps=4", 8, "wall", 9, strategy)]
        centred = cells[CellKey("grid", "k=0.05, steps=4", 8, "centre", 9, strategy)]
        assert row[7].startswith("wall, 9 %")
        assert row[8] == f"{there.coverage_mean_pct:.1f} ± {there.coverage_std_pct:.1f}"
        assert row[9] == f"{centred.coverage_mean_pct:.1f} ± {centred.coverage_std_pct:.1f}"
        mine = next(s for k, s in world2.items() if k.strategy == strategy)
        assert row[5] == f"{mine.coverage_mean_pct:.1f} ± {mine.coverage_std_pct:.1f}"
    assert "The protocol beside the conditions study" in md
    assert "| world2 | grid (k=0.05, steps=4) | 8 | sos |" in md
    assert "the protocol beside the conditions study" in printed
    sos = next(r for r in rows if r[3] == "sos")
    there = cells[CellKey("grid", "k=0.05, steps=4", 8, "wall", 9, "sos")].coverage_mean_pct
    centred = cells[CellKey("grid", "k=0.05, steps=4", 8, "centre", 9, "sos")]
    note = f"world2, N = 8: SOS covers {sos[5].split(' ± ')[0]} % here against the paper's 83.1"
    assert note in md and note in printed
    assert f"the start is worth {centred.coverage_mean_pct - there:+.1f} points" in md


def test_conditions_report_in_headless_chromium(study):
    tmp, db = study
    out = tmp / "rep-browser"
    assert main(["report", "--db", str(db), "--out", str(out), "--no-videos", "-q"]) == 0
    page = out / "report.html"
    html = page.read_text()
    assert "The conditions study" in html and "<th>std SOS &lt; ARS</th>" in html
    assert "<th>nearest condition</th>" in html
    seen = inspect_page(page, out / "screenshot.png")
    assert seen.console_errors == []
    alts = [img["alt"] for img in seen.images]
    assert any(a.startswith("coverage against obstacle cover, N = 8") for a in alts)
    for img in seen.images:
        assert img["complete"] and img["w"] > 0 and img["h"] > 0, img
    assert seen.tables >= 7
