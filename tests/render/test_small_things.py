"""Text in frames and figures: ± drawn (not "+/-"), robot labels inside the frame, legends in
even rows, report.html cells that do not wrap and a page with contents."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from bullet_search.experiments.document import Document
from bullet_search.render.draw import FONT, put_text
from bullet_search.render.panel import label_origin


def _ink(text: str) -> np.ndarray:
    img = np.full((40, 200, 3), 255, np.uint8)
    put_text(img, text, (5, 28), 0.6, (0, 0, 0))
    return img.min(axis=2) < 128


def test_plus_minus_is_a_plus_over_a_bar_as_wide_as_a_plus():
    pm, plus = _ink("1.0 ± 2.0"), _ink("1.0 + 2.0")
    assert pm.sum() > plus.sum()  # the bar under the plus
    cols = lambda m: np.flatnonzero(m.any(axis=0))  # noqa: E731
    assert abs(cols(pm)[-1] - cols(plus)[-1]) <= 3  # "±" takes about the width of "+"
    assert _ink("+/-").sum() > 0 and not np.array_equal(_ink("±"), _ink("+/-"))


def test_a_robot_label_stays_inside_the_frame_at_every_edge():
    shape, ring, scale = (120, 160, 3), 6.0, 0.5
    (tw, th), base = cv2.getTextSize("R1", FONT, scale, 3)
    for centre in [(158.0, 60.0), (2.0, 60.0), (80.0, 2.0), (80.0, 118.0), (158.0, 2.0)]:
        x, y = label_origin(shape, "R1", centre, ring, scale)
        assert x >= 0 and x + tw <= shape[1], centre
        assert y - th >= 0 and y + base <= shape[0], centre
    x, _ = label_origin(shape, "R1", (158.0, 60.0), ring, scale)
    assert x + tw <= 158.0 - ring  # by the east edge: mirrored to the ring's left
    x, y = label_origin(shape, "R1", (80.0, 60.0), ring, scale)
    assert (x, y) == (int(80.0 + ring + 2), int(60.0 - ring))  # in the open: up and right


def test_legend_rows_are_even_and_read_left_to_right():
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    from bullet_search.render.figstyle import legend_rows

    fig = Figure()
    handles = [Patch(label=f"R{i}") for i in range(8)] + [Patch(label="team mean")]
    legend = legend_rows(fig, handles)
    assert legend._ncols == 5  # 9 entries: rows of 5 and 4, not 8 and 1
    texts = [t.get_text() for t in legend.get_texts()]
    # matplotlib fills by column: entry k of a 2-row legend is row k % 2, column k // 2
    rows = [[texts[c * 2 + r] for c in range(5)] for r in range(2)]
    assert rows[0] == ["R0", "R1", "R2", "R3", "R4"]
    assert rows[1][:4] == ["R5", "R6", "R7", "team mean"] and rows[1][4].strip() == ""


def test_report_page_has_contents_folding_sections_and_unbroken_cells(tmp_path: Path):
    doc = Document("t")
    for name in ("Coverage", "Per world", "Claims"):
        doc.heading(name)
        doc.table(["a", "long"], [["78.473 ± 2.673", "x " * 40]])
    page = doc.html()
    assert page.count("<details open") == 3 and page.count("</details>") == 3
    assert '<a href="#s1">Per world</a>' in page and 'id="s1"' in page
    assert '<td class="n">78.473 ± 2.673</td>' in page  # short cells never wrap
    assert "<td>x x " in page  # long text may
    assert "td.n{white-space:nowrap}" in page
