"""One look for every matplotlib figure (run folder, report, compare): fonts, layout, saving.

Colours come from ``render.style`` (shared with the video's OpenCV panels). Every figure is made
with matplotlib's constrained layout, so titles, tick labels and legends are fitted inside the
canvas; legends go outside the axes (``legend_outside``) and numbers go into tick labels, so no
label sits over data. ``save`` writes the PNG and, for papers, an SVG beside it (text kept as
text). matplotlib is imported only when a figure is drawn.
"""

from __future__ import annotations

import contextlib
import math
import textwrap
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, cast

from bullet_search.ownership import SIGNATURE

DPI = 110
FONT_PT = 8.0
TITLE_PT = 9.0
SMALL_PT = 7.0
RC: dict[str, Any] = {
    "font.family": "DejaVu Sans",
    "font.size": FONT_PT,
    "axes.titlesize": TITLE_PT,
    "axes.labelsize": FONT_PT,
    "figure.titlesize": TITLE_PT,
    "xtick.labelsize": SMALL_PT + 0.5,
    "ytick.labelsize": SMALL_PT + 0.5,
    "legend.fontsize": SMALL_PT,
    "legend.title_fontsize": SMALL_PT,
    "legend.frameon": False,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.grid": False,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "svg.fonttype": "none",  # text stays text in the SVG
    "svg.hashsalt": "bullet-search",  # the same figure gives the same SVG
    "figure.constrained_layout.h_pad": 0.06,
    "figure.constrained_layout.w_pad": 0.06,
}
FORMATS = (".png", ".svg")


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (imported on first use: a costly import)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


_FIGURE_KW = frozenset({"figsize", "dpi", "facecolor", "edgecolor", "frameon", "linewidth"})


@contextlib.contextmanager
def context() -> Iterator[Any]:
    """The project's rc settings for the block; yields matplotlib."""
    import matplotlib

    with matplotlib.rc_context(cast(Any, RC)):
        yield matplotlib


def subplots(nrows: int = 1, ncols: int = 1, **kwargs: Any) -> tuple[Any, Any]:
    """``plt.subplots`` with constrained layout (call inside ``context()``), on a private
    ``Figure`` with an Agg canvas: what pyplot would build, without importing pyplot
    (~20 MiB and ~0.1 s) or keeping the figure in its global registry."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig_kw = {k: kwargs.pop(k) for k in list(kwargs) if k in _FIGURE_KW}
    fig = Figure(layout="constrained", **fig_kw)
    FigureCanvasAgg(fig)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def wrap(text: str, width_in: float, font_pt: float = TITLE_PT) -> str:
    """Wrap each line of ``text`` so it fits ``width_in`` inches at ``font_pt`` points."""
    chars = max(20, int(width_in * 72.0 / (0.58 * font_pt)))
    return "\n".join(textwrap.fill(line, chars) for line in text.splitlines())


def legend_outside(
    fig: Any, handles: Sequence[Any], loc: str = "outside right upper", **kw: Any
) -> Any:
    """A figure legend outside the axes (constrained layout makes room for it)."""
    return fig.legend(handles=list(handles), loc=loc, **kw)


def legend_rows(
    fig: Any, handles: Sequence[Any], max_cols: int = 8, loc: str = "outside lower center"
) -> Any:
    """A figure legend in balanced rows read left to right (R0 R1 R2 / R3 R4 team mean).

    Matplotlib fills a legend column by column, so 9 entries in 8 columns left one entry alone
    on the second row; here the rows are as even as they can be, in reading order.
    """
    items = list(handles)
    rows = max(1, math.ceil(len(items) / max_cols))
    ncol = max(1, math.ceil(len(items) / rows))
    from matplotlib.patches import Patch

    items += [Patch(visible=False, label=" ")] * (rows * ncol - len(items))
    ordered = [items[r * ncol + c] for c in range(ncol) for r in range(rows)]
    return fig.legend(handles=ordered, loc=loc, ncol=ncol)


def save(
    fig: Any, path: Path, formats: Sequence[str] = FORMATS, png_compress_level: int = 6
) -> list[Path]:
    """Write ``path`` (PNG) and the other formats beside it; return the paths.

    ``png_compress_level`` is zlib's level for the PNG (1: fast, larger file, same pixels).
    """
    path = Path(path)
    written = []
    for suffix in formats:
        target = path.with_suffix(suffix)
        if suffix == ".png":
            _save_png(fig, target, png_compress_level)
        else:
            fig.savefig(target, metadata=_metadata(suffix))
        written.append(target)
    return written


def _save_png(fig: Any, target: Path, compress_level: int) -> None:
    """The PNG ``fig.savefig`` writes, from one draw instead of two.

    With a layout engine, ``savefig`` draws once to lay out and again to render; a canvas
    draw lays out and renders in one pass (the same positions), and the PNG is its buffer,
    saved as ``FigureCanvasAgg.print_png`` saves it.
    """
    import matplotlib.image
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig) if not isinstance(fig.canvas, FigureCanvasAgg) else fig.canvas
    canvas.draw()
    matplotlib.image.imsave(
        target,
        canvas.buffer_rgba(),
        format="png",
        origin="upper",
        dpi=fig.dpi,
        pil_kwargs={"compress_level": compress_level},
        metadata={"Software": SIGNATURE},
    )


def _metadata(suffix: str) -> dict[str, Any] | None:
    if suffix == ".svg":
        return {"Date": None, "Creator": SIGNATURE}
    if suffix == ".pdf":
        return {"CreationDate": None, "Creator": SIGNATURE}
    return None
