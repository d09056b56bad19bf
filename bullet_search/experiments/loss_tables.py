"""Where A(τ) goes, over a store: the loss buckets (docs/metrics.md) as tables and stacked bars.

Each robot of an ok run stored its buckets in % of A(τ) (``robots.losses_json``); a group's
breakdown is the mean over its robots, so the buckets of a group add up to 100 % just as each
robot's do, and ``covered`` is the group's mean coverage.
"""

from __future__ import annotations

import json
import re
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.experiments.document import Document
from bullet_search.metrics.bonus import split_bonus
from bullet_search.metrics.losses import BUCKETS
from bullet_search.ownership import SIGNATURE

LABELS = {
    "covered": "covered (free, first)",
    "obstacle": "obstacle cells (first)",
    "others": "others were first",
    "own": "own cells again",
    "outside": "beyond the world",
    "shadow": "shadow (occluded)",
    "slow": "slow (< γ per step)",
    "turning": "turning in place",
    "idle": "idle",
    "yielding": "yielding to robots",
    "meeting": "meeting (ΔT)",
    "rendezvous": "rendezvous (PRS)",
    "interrupted": "other interruptions",
    "unrun": "steps not run",
    "slack": "rasterisation slack",
}
COLOURS = {
    "covered": "#2b8a3e",
    "obstacle": "#8ce99a",
    "others": "#1c7ed6",
    "own": "#74c0fc",
    "outside": "#868e96",
    "shadow": "#495057",
    "slow": "#fcc419",
    "turning": "#ffd8a8",
    "idle": "#e03131",
    "yielding": "#f08c00",
    "meeting": "#9c36b5",
    "rendezvous": "#e599f7",
    "interrupted": "#f783ac",
    "unrun": "#dee2e6",
    "slack": "#ced4da",
}


@dataclass(frozen=True)
class LossGroup:
    """Mean buckets (% of A(τ)) of the robots of one group of runs."""

    backend: str
    variant: str
    n_robots: int
    strategy: str
    world: str  # "" when pooled over worlds
    runs: int
    robots: int
    pct: dict[str, float]


def loss_groups(
    store: Any, by_world: bool = False, hashes: set[str] | None = None
) -> list[LossGroup]:
    """Mean loss buckets per (backend, variant, N, strategy[, world]) of the ok runs."""
    from bullet_search.experiments.summary import strategy_sort_key

    sql = (
        "SELECT r.hash, r.backend, r.variant, r.n_robots, r.strategy, r.world, b.losses_json "
        "FROM robots b JOIN runs r ON r.hash = b.hash WHERE r.status = 'ok'"
    )
    rows: dict[tuple, list[dict[str, float]]] = defaultdict(list)
    runs: dict[tuple, set[str]] = defaultdict(set)
    for h, backend, variant, n, strategy, world, losses in store.conn.execute(sql):
        if losses is None or (hashes is not None and h not in hashes):
            continue
        key = (backend, variant, n, strategy, world if by_world else "")
        rows[key].append(json.loads(losses))
        runs[key].add(h)
    out = []
    for key in sorted(rows, key=lambda k: (k[0], k[1], k[2], strategy_sort_key(k[3]), k[4])):
        group = rows[key]
        pct = {b: float(np.mean([g.get(b, 0.0) for g in group])) for b in BUCKETS}
        out.append(LossGroup(*key, runs=len(runs[key]), robots=len(group), pct=pct))
    return out


def shown_buckets(groups: list[LossGroup], at_least_pct: float = 0.005) -> list[str]:
    """The buckets that are not zero in every group, in ``BUCKETS`` order."""
    return [b for b in BUCKETS if any(abs(g.pct[b]) >= at_least_pct for g in groups)]


def loss_table(groups: list[LossGroup]) -> tuple[list[str], list[list[str]]]:
    """Headers and rows: one row per group, one column per shown bucket (% of A(τ)); the
    lane bonus (negative slack or shadow, ``metrics/bonus.py``) in a column of its own."""
    split = [split_bonus(g.pct) for g in groups]
    buckets = [b for b in shown_buckets(groups) if any(abs(p[b]) >= 0.005 for p, _ in split)]
    with_bonus = any(bonus >= 0.005 for _, bonus in split)
    with_world = any(g.world for g in groups)
    headers = ["backend", "N", "strategy", *(["world"] if with_world else []), "runs", *buckets]
    headers += ["bonus"] if with_bonus else []
    rows = []
    for g, (pct, bonus) in zip(groups, split, strict=True):
        rows.append(
            [
                g.backend + (f" ({g.variant})" if g.variant else ""),
                str(g.n_robots),
                g.strategy,
                *([g.world] if with_world else []),
                str(g.runs),
                *(f"{pct[b]:.2f}" for b in buckets),
                *([f"{bonus:.2f}"] if with_bonus else []),
            ]
        )
    return headers, rows


def plot_losses(groups: list[LossGroup], title: str, path: Path) -> None:
    """Stacked bars: one bar per (N, strategy), its buckets stacked to 100 % of A(τ).

    ``slack`` (signed; slightly negative on the grid, whose disk is 2r + 1 cells wide) is drawn
    below zero when negative, so the positive stack then reaches 100 % + |slack|.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    buckets = shown_buckets(groups)
    labels = [f"N={g.n_robots}\n{g.strategy}" for g in groups]
    x = np.arange(len(groups), dtype=float)
    gap = 0.0
    for k in range(1, len(groups)):  # a little space between team sizes
        if groups[k].n_robots != groups[k - 1].n_robots:
            gap += 0.6
        x[k] += gap
    fig, ax = plt.subplots(figsize=(max(6.0, 0.75 * len(groups) + 3.5), 4.8), dpi=120)
    bottom = np.zeros(len(groups))
    negative = np.zeros(len(groups))
    for b in buckets:
        values = np.array([g.pct[b] for g in groups])
        pos = np.where(values > 0, values, 0.0)
        neg = np.where(values < 0, values, 0.0)
        ax.bar(x, pos, 0.7, bottom=bottom, color=COLOURS[b], label=LABELS[b], edgecolor="white")
        if neg.any():
            ax.bar(x, neg, 0.7, bottom=negative, color=COLOURS[b], hatch="//", edgecolor="white")
        bottom += pos
        negative += neg
    for xi, g in zip(x, groups, strict=True):
        ax.text(
            xi,
            g.pct["covered"] / 2,
            f"{g.pct['covered']:.0f}",
            ha="center",
            va="center",
            color="white",
            fontsize=8,
            fontweight="bold",
        )
    ax.axhline(100.0, color="black", lw=0.8, ls="--")
    ax.axhline(0.0, color="black", lw=0.6)
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel("% of A(τ)")
    ax.set_title(title, fontsize=10)
    ax.set_ylim(min(-5.0, float(negative.min()) - 1.0), max(105.0, float(bottom.max()) + 2.0))
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": SIGNATURE})
    plt.close(fig)


def losses_section(doc: Document, store: Any, out: Path) -> list[Path]:
    """The report's "Where A(τ) goes" section: stacked bars per backend, tables pooled and per
    world. Returns the figures written (none when no run stored its losses)."""
    pooled = loss_groups(store)
    if not pooled:
        return []
    doc.heading("Where A(τ) goes")
    doc.paragraph(
        "Every robot's A(τ) split into buckets that add up to 100 % (docs/metrics.md): "
        "what it covered first (free cells; obstacle cells first sensed make the explored "
        "reading), what others sensed before it, what it sensed again, what fell beyond the "
        "world, steps it moved less than γ, stood still, met, or travelled to a rendezvous. "
        "Mean over the robots of all runs of a bar; slack is the rasterisation difference. "
        "In the tables, bonus is the grid's lane bonus (cells beyond A(τ)'s count: its "
        "sensing disk is 2r + 1 cells wide), so the losses there add up to 100 % + bonus."
    )
    files = []
    for backend, variant in sorted({(g.backend, g.variant) for g in pooled}):
        groups = [g for g in pooled if (g.backend, g.variant) == (backend, variant)]
        tag = re.sub(r"[^A-Za-z0-9.]+", "-", "-".join(p for p in (backend, variant) if p)).strip(
            "-"
        )
        path = out / f"losses-{tag}.png"
        plot_losses(groups, f"where A(τ) goes, {backend} backend", path)
        files.append(path)
        doc.image(path, f"Loss breakdown per strategy and N, {backend} backend, % of A(τ)")
    headers, rows = loss_table(pooled)
    doc.table(headers, rows)
    per_world = loss_groups(store, by_world=True)
    if len({g.world for g in per_world}) > 1:
        doc.heading("Where A(τ) goes, per world", level=3)
        headers, rows = loss_table(per_world)
        doc.table(headers, rows)
    return files
