"""The report's conditions sections: the study itself, and the protocol explained by it.

``conditions_section``: when the store holds runs on the study's worlds (``sweep --preset
conditions``), a figure per (backend, variant, N) (``conditions_figure``) and the paper's claims
per condition with their margins (``conditions_stats``).

``explain_section``: beside each row of the protocol (runs on any other world, e.g. the paper
preset's world1-3), the nearest condition of the study and what the study measured there and
with a centred start at the same cover, with the row's largest losses (docs/metrics.md). The
study's numbers come from this store when it holds the study for that backend and N, else
from the shipped summary of a measured study (``conditions_measured``).

The nearest condition: the cover closest to the world's obstacle cover, and the start whose
*inside share* is closest to the world's: the share of a disc of ``PROFILE_RADIUS_M`` around
the centre of every place the start area can take that lies inside the world (centre 1.00,
wall 0.70, corner 0.48 in a 24 m x 30 m world; world1 1.00, world2 0.70, world3 0.82). A
start against a wall loses the part of the nearby space beyond it: the regions SOS assigns
first lie partly outside the world (worlds/README.md).
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

from shapely.geometry import Point
from shapely.geometry import box as shapely_box

from bullet_search.experiments.conditions import COVERS_PCT, START_PLACES, condition_of
from bullet_search.experiments.conditions_figure import plot_conditions
from bullet_search.experiments.conditions_stats import (
    CLAIM_HEADERS,
    TALLY_HEADERS,
    Cell,
    CellKey,
    claim_rows,
    claim_tally,
    condition_stats,
)
from bullet_search.experiments.document import Document
from bullet_search.experiments.store import Store
from bullet_search.experiments.summary import PAPER_COVERAGE, group_stats
from bullet_search.world.model import World

PROFILE_RADIUS_M = 8.0
"""The disc whose share inside the world places a start (about a third of the world's width)."""
LOSS_SHOWN = 3
Tables = list[tuple[str, list[str], list[list[str]]]]


def inside_share(width_m: float, height_m: float, centre_m: tuple[float, float]) -> float:
    """Share of the disc of ``PROFILE_RADIUS_M`` around ``centre_m`` inside the world."""
    disc = Point(centre_m).buffer(PROFILE_RADIUS_M, 64)
    return float(disc.intersection(shapely_box(0.0, 0.0, width_m, height_m)).area / disc.area)


def world_share(world: World) -> float:
    x0, y0, x1, y1 = world.start_bounds_m
    return inside_share(world.width_m, world.height_m, ((x0 + x1) / 2.0, (y0 + y1) / 2.0))


def place_shares() -> dict[str, float]:
    """Each study start's inside share in the study's 24 m x 30 m worlds."""
    from bullet_search.world.start_place import parse_start_place, start_zone_for

    out = {}
    for place in START_PLACES:
        _, zone = start_zone_for(parse_start_place(place), 24.0, 30.0, 2.0)
        out[place] = inside_share(24.0, 30.0, zone.center_m)
    return out


def nearest_condition(world: World) -> tuple[str, int, float]:
    """(start, cover %, the world's inside share) of the study condition nearest ``world``."""
    from bullet_search.world.geometry import obstacle_area_fraction

    share = world_share(world)
    shares = place_shares()
    start = min(START_PLACES, key=lambda s: (abs(shares[s] - share), START_PLACES.index(s)))
    cover_pct = 100.0 * obstacle_area_fraction(world)
    cover = min(COVERS_PCT, key=lambda c: (abs(c - cover_pct), c))
    return start, cover, share


def conditions_section(doc: Document, store: Store, out: Path) -> tuple[list[Path], Tables]:
    """The study's figures and claims table (nothing when the store holds no study run)."""
    cells = condition_stats(store)
    if not cells:
        return [], []
    doc.heading("The conditions study")
    doc.paragraph(
        "Runs on the worlds of `sweep --preset conditions`: the start (centre of the world, "
        "midway along a wall, a corner) x obstacle cover (0-12 % of the area), three "
        "generated worlds per condition (docs/experiments.md). Lines: mean coverage over "
        "every robot of every run of a condition; bands: ± its std (the paper's "
        "sustainability); dashed: the paper's value for that N."
    )
    files: list[Path] = []
    for backend, variant, n in sorted({(k.backend, k.variant, k.n_robots) for k in cells}):
        tag = "-".join(p for p in (backend, variant.replace(" ", "")) if p)
        path = out / f"conditions-{tag}-n{n}.png".replace("=", "").replace(",", "-")
        runs = sum(c.runs for k, c in cells.items() if (k.backend, k.n_robots) == (backend, n))
        title = f"coverage against obstacle cover, N = {n}, {backend}" + (
            f", {variant}" if variant else ""
        )
        files += plot_conditions(cells, backend, variant, n, title, path)
        doc.image(path, f"{title}: {runs} runs; one panel per start")
    rows, tally = claim_rows(cells), claim_tally(cells)
    doc.heading("The paper's claims per condition", 3)
    doc.paragraph(
        "Each claim's margin in points of coverage (positive: it holds by that much): SOS's "
        "mean minus ARS's, ARS's minus PRS's, ARS's std minus SOS's, and the smaller of SOS's "
        "and ARS's std minus PRS's (PRS the most even). Runs: per strategy."
    )
    doc.table(CLAIM_HEADERS, rows)
    doc.table(TALLY_HEADERS, tally)
    return files, [
        (
            "conditions study: the paper's claims per condition (margins in points)",
            CLAIM_HEADERS,
            rows,
        ),
        ("conditions study: covers in which each claim holds", TALLY_HEADERS, tally),
    ]


def reference_cells(store_cells: dict[CellKey, Cell]) -> tuple[dict[CellKey, Cell], str]:
    """The study numbers the explanation uses: this store's where it has them, else shipped."""
    from bullet_search.experiments.conditions_measured import MEASURED, SOURCE

    cells = dict(MEASURED)
    held = {(k.backend, k.variant, k.n_robots) for k in store_cells}
    cells = {k: c for k, c in cells.items() if (k.backend, k.variant, k.n_robots) not in held}
    cells.update(store_cells)
    return cells, SOURCE


EXPLAIN_HEADERS = [
    "world",
    "backend",
    "N",
    "strategy",
    "runs",
    "coverage %",
    "paper %",
    "nearest condition",
    "study there %",
    "study, centred start %",
    "largest losses (% of A(τ))",
]


def _pm(cell: Cell | None, here: bool) -> str:
    if cell is None:
        return "—"
    return f"{cell.coverage_mean_pct:.1f} ± {cell.coverage_std_pct:.1f}{'' if here else ' †'}"


def _note(world: str, n: int, mine: float, where: str, there: Cell, centred: Cell) -> str:
    """One sentence: SOS here, at the nearest condition, centred, and the paper."""
    paper = PAPER_COVERAGE[(n, "sos")][0]
    start_pts = centred.coverage_mean_pct - there.coverage_mean_pct
    return (
        f"{world}, N = {n}: SOS covers {mine:.1f} % here against the paper's {paper:.1f} "
        f"(a gap of {paper - mine:.1f} points); the study gives {there.coverage_mean_pct:.1f} "
        f"at its nearest condition ({where}) and {centred.coverage_mean_pct:.1f} with a "
        f"centred start at the same cover: the start is worth {start_pts:+.1f} points, and "
        f"the centred start still lies {paper - centred.coverage_mean_pct:.1f} below the paper."
    )


def explain_rows(
    store: Store, cells: dict[CellKey, Cell], held: set[tuple], notes: list[str] | None = None
) -> list[list[str]]:
    """One row per (world, backend, variant, N, strategy) of the runs on non-study worlds;
    ``notes`` gets a sentence per SOS row whose study numbers are known."""
    from bullet_search.errors import InputError
    from bullet_search.experiments.loss_tables import loss_groups
    from bullet_search.world import load_world

    by_world: dict[str, set[str]] = defaultdict(set)
    for run_hash, world in store.conn.execute("SELECT hash, world FROM runs WHERE status = 'ok'"):
        if condition_of(world) is None:
            by_world[world].add(run_hash)
    losses = {
        (g.world, g.backend, g.variant, g.n_robots, g.strategy): g.pct
        for g in loss_groups(store, by_world=True)
    }
    rows = []
    for name in sorted(by_world):
        try:
            start, cover, share = nearest_condition(load_world(name))
            where = f"{start}, {cover} %"
        except InputError:  # a world file gone since: no geometry, no condition
            start, cover, share, where = "", -1, 0.0, "— (world not found)"
        label = Path(name).stem if "/" in name else name
        for key, s in group_stats(store, by_world[name]).items():
            paper = PAPER_COVERAGE.get((key.n_robots, key.strategy))
            pct = losses.get((name, key.backend, key.variant, key.n_robots, key.strategy), {})
            lost = sorted(((v, b) for b, v in pct.items() if b != "covered"), reverse=True)
            here = (key.backend, key.variant, key.n_robots) in held
            group = (key.backend, key.variant, key.n_robots)
            there = cells.get(CellKey(*group, start, cover, key.strategy)) if start else None
            centred = cells.get(CellKey(*group, "centre", cover, key.strategy)) if start else None
            if notes is not None and key.strategy == "sos" and there and centred and paper:
                mine = s.coverage_mean_pct
                notes.append(_note(label, key.n_robots, mine, where, there, centred))
            rows.append(
                [
                    label,
                    key.backend + (f" ({key.variant})" if key.variant else ""),
                    str(key.n_robots),
                    key.strategy,
                    str(s.runs),
                    f"{s.coverage_mean_pct:.1f} ± {s.coverage_std_pct:.1f}",
                    f"{paper[0]:.1f} ± {paper[1]:.1f}" if paper else "—",
                    f"{where} (share {share:.2f})" if start else where,
                    _pm(there, here),
                    _pm(centred, here),
                    ", ".join(f"{b} {v:.1f}" for v, b in lost[:LOSS_SHOWN]) or "—",
                ]
            )
    return rows


def explain_section(doc: Document, store: Store) -> Tables:
    """Why the protocol's numbers are not the paper's: each row beside its nearest condition."""
    store_cells = condition_stats(store)
    cells, source = reference_cells(store_cells)
    held = {(k.backend, k.variant, k.n_robots) for k in store_cells}
    notes: list[str] = []
    rows = explain_rows(store, cells, held, notes)
    if not rows:
        return []
    doc.heading("The protocol beside the conditions study")
    shipped = any("†" in r[8] + r[9] for r in rows)
    doc.paragraph(
        "Each world of these runs placed in the conditions study: the obstacle cover "
        "nearest its own, and the start whose share of a "
        f"{PROFILE_RADIUS_M:g} m disc around the start lies inside the world like its own "
        f"({shares_text()}). The study's mean ± std there, and with a centred start at the "
        "same cover, say how much of the gap to the paper the start explains; the losses say "
        'where the rest of A(τ) went (section "Where A(τ) goes").'
        + (f" † not in this store: {source}" if shipped else "")
    )
    for note in notes:
        doc.paragraph(note)
    doc.table(EXPLAIN_HEADERS, rows)
    title = "\n".join(["the protocol beside the conditions study", *notes])
    return [(title, EXPLAIN_HEADERS, rows)]


def shares_text() -> str:
    """``centre 1.00, wall 0.70, corner 0.48``: each study start's inside share."""
    return ", ".join(f"{p} {v:.2f}" for p, v in place_shares().items())
