"""``report``: a store's runs as the paper's figures and tables (paper section IV).

Writes into one folder: error bars per strategy for each team size, one-shot panels (final
coverage per robot, coverage over time) for one representative run per strategy and N,
trajectories of the representative runs of the two smallest teams (and of any ``--run``), a
short H.264 video of the representative run of each strategy (smallest team; replayed from the
stored poses, see ``render.replay``), then ``report.md`` and ``report.html`` (images and
videos embedded) with the table of mean ± std coverage, sustainability and interruptibility
beside the paper's numbers, the same table per world, and the paper's claims checked; with runs
on the conditions study's worlds, its figures and claims per condition, and beside the
protocol's rows the nearest condition of the study (``conditions_report``). Every figure is
also written as SVG.
"""

from __future__ import annotations

import os
import re
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bullet_search.errors import InputError
from bullet_search.experiments.conditions_report import conditions_section, explain_section
from bullet_search.experiments.document import Document, write_text_atomic
from bullet_search.experiments.figures import (
    plot_error_bars,
    plot_one_shot_coverage,
    plot_one_shot_progress,
)
from bullet_search.experiments.loss_tables import losses_section
from bullet_search.experiments.store import Store
from bullet_search.experiments.store_check import check_store_rows
from bullet_search.experiments.summary import (
    PAPER_COVERAGE,
    PAPER_EXPERIMENT,
    PAPER_PRS_INTERRUPTED_N2_PCT,
    STRATEGY_ORDER,
    GroupKey,
    GroupStats,
    group_stats,
    paper_claims,
    representative_runs,
    strategy_sort_key,
)
from bullet_search.experiments.table import Num, PlusMinus
from bullet_search.ownership import check_owned_folder, publish_owned_folder

TRAJECTORY_TEAM_SIZES = 2
"""Trajectories are drawn for the representative runs of this many smallest team sizes."""
VIDEO_PANEL_PX = 240
VIDEO_FRAMES = 60
"""The report's videos: small panels, about this many frames (6 s at 10 fps) per run."""


def slug(*parts: str) -> str:
    text = "-".join(p for p in parts if p)
    return re.sub(r"[^A-Za-z0-9.]+", "-", text).strip("-")


def variant_label(variant: str) -> str:
    return variant if variant else "paper defaults"


def fmt_pm(mean: float, std: float) -> PlusMinus:
    """``78.473 ± 2.673`` as text; two numbers in CSV and JSON (experiments/table.py)."""
    return PlusMinus(mean, std, 3)


@dataclass
class Report:
    """What ``build_report`` wrote."""

    out: Path
    files: list[Path] = field(default_factory=list)
    table: list[list[Any]] = field(default_factory=list)
    extra: list[tuple[str, list[str], list[list[str]]]] = field(default_factory=list)
    """The conditions tables (title, headers, rows), also printed by ``report``."""


TABLE_HEADERS = [
    "backend",
    "variant",
    "N",
    "strategy",
    "runs",
    "robots",
    "τ",
    "coverage %",
    "explored %",
    "sustainability (std)",
    "interruptibility %",
    "paper coverage %",
    "Δ mean (ours − paper)",
]


def table_rows(stats: dict[GroupKey, GroupStats]) -> list[list[Any]]:
    """The report's main table, one row per (backend, variant, N, strategy)."""
    rows = []
    for key, s in stats.items():
        paper = PAPER_COVERAGE.get((key.n_robots, key.strategy))
        paper_text = f"{fmt_pm(*paper)} ({PAPER_EXPERIMENT[key.n_robots]})" if paper else "—"
        if (key.n_robots, key.strategy) == (2, "prs"):
            paper_text += f"; interrupted ≈ {PAPER_PRS_INTERRUPTED_N2_PCT:.0f} %"
        rows.append(
            [
                key.backend,
                variant_label(key.variant),
                key.n_robots,
                key.strategy,
                s.runs,
                s.robots,
                "/".join(map(str, s.taus)),
                fmt_pm(s.coverage_mean_pct, s.coverage_std_pct),
                fmt_explored(s),
                Num(s.coverage_std_pct, 3),
                Num(s.interrupted_mean_pct, 3),
                paper_text,
                Num(s.coverage_mean_pct - paper[0] if paper else None, 3, signed=True),
            ]
        )
    return rows


def fmt_explored(s: GroupStats) -> PlusMinus | str:
    """Explored % of A(τ) (free and occupied cells first sensed), mean ± std, or —."""
    if s.explored_mean_pct is None or s.explored_std_pct is None:
        return "—"
    return fmt_pm(s.explored_mean_pct, s.explored_std_pct)


def paper_rows() -> list[list[Any]]:
    """The paper's coverage table (docs/paper-map.md), % of A(τ), mean ± std over robots."""
    rows: list[list[Any]] = []
    for n in sorted(PAPER_EXPERIMENT):
        rows.append(
            [f"N = {n}, {PAPER_EXPERIMENT[n]}"]
            + [fmt_pm(*PAPER_COVERAGE[(n, s)]) for s in STRATEGY_ORDER]
        )
    return rows


def _sections(stats: dict[GroupKey, GroupStats]) -> dict[tuple[str, str], dict[int, list]]:
    sections: dict[tuple[str, str], dict[int, list[GroupStats]]] = defaultdict(
        lambda: defaultdict(list)
    )
    for key, s in stats.items():
        sections[(key.backend, key.variant)][key.n_robots].append(s)
    for per_n in sections.values():
        for group in per_n.values():
            group.sort(key=lambda s: strategy_sort_key(s.key.strategy))
    return sections


def prepare_out(out: Path, kind: str = "report") -> Path:
    """Check, before any work, that ``out`` may become a ``kind`` folder: missing, empty, or
    one bullet-search wrote and nobody changed (``bullet_search.ownership``); and that a
    folder can be made beside it. Nothing is written."""
    out = check_owned_folder(Path(out), kind)
    probe = out.absolute().parent
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir() or not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(f"--out {out}: cannot write in {probe}")
    return out


def plot_run_trajectories(store: Store, run_hash: str, path: Path) -> list[Path]:
    """The trajectory plot of a stored run (poses and explored map are in the store)."""
    from bullet_search.render.plots import plot_trajectories

    result = store.load_result(run_hash)
    explored = store.explored(run_hash)
    if explored is None:
        raise InputError(f"run {run_hash[:12]}: no explored map stored")
    _, obstacles, cell_m = explored
    return plot_trajectories(result, obstacles, cell_m, path, (".png", ".svg"))


WORLD_HEADERS = [
    "world",
    "backend",
    "variant",
    "N",
    "strategy",
    "runs",
    "coverage %",
    "sustainability (std)",
    "interruptibility %",
]


def world_rows(store: Store) -> list[list[Any]]:
    """The main table split by world: one row per (world, backend, variant, N, strategy)."""
    by_world: dict[str, set[str]] = defaultdict(set)
    for row in store.rows(status="ok"):
        by_world[row.world].add(row.hash)
    rows = []
    for world in sorted(by_world):
        for key, s in group_stats(store, by_world[world]).items():
            rows.append(
                [
                    world,
                    key.backend,
                    variant_label(key.variant),
                    str(key.n_robots),
                    key.strategy,
                    str(s.runs),
                    fmt_pm(s.coverage_mean_pct, s.coverage_std_pct),
                    f"{s.coverage_std_pct:.3f}",
                    f"{s.interrupted_mean_pct:.3f}",
                ]
            )
    return rows


def write_run_video(store: Store, run_hash: str, path: Path) -> Path:
    """A short H.264 map-panel video of a stored run, replayed from its poses."""
    from bullet_search.render.replay import saved_run_from_result, write_replay
    from bullet_search.render.video import VideoOptions, auto_stride

    explored = store.explored(run_hash)
    if explored is None:
        raise InputError(f"run {run_hash[:12]}: no explored map stored")
    _, obstacles, cell_m = explored
    saved = saved_run_from_result(store.load_result(run_hash), obstacles, cell_m)
    stride = auto_stride(saved.steps_total, VIDEO_FRAMES)
    write_replay(saved, path, VideoOptions(stride=stride, size_px=VIDEO_PANEL_PX))
    return path


def build_report(store: Store, out: Path, runs: Sequence[str] = (), videos: bool = True) -> Report:
    """Write the figures, videos, report.md and report.html for everything ok in the store."""
    check_store_rows(store)  # a damaged row is one line before anything is written
    stats = group_stats(store)
    if not stats:
        raise InputError(f"--db {store.path}: no finished runs to report")
    chosen = [store.resolve_hash(h) for h in runs]
    for h in chosen:
        if store.status_of(h) != "ok":
            raise InputError(f"--run {h[:12]}: that run failed, it has no trajectories")
    reps = representative_runs(store)
    for h in dict.fromkeys([*chosen, *reps.values()]):  # the runs drawn: their blobs unpack
        store.load_result(h)
        store.explored(h)
    prepare_out(out)
    written: list[Report] = []

    def fill(folder: Path) -> None:
        written.append(_write_report(store, folder, stats, chosen, reps, videos))

    publish_owned_folder(out, "report", fill, REPORT_FILES)
    return Report(out, [out / f.name for f in written[0].files], written[0].table, written[0].extra)


REPORT_FILES = ("report.md", "report.html")
"""Names every report writes (what an interrupted temporary folder is cleaned of)."""


def _write_report(
    store: Store,
    folder: Path,
    stats: dict[GroupKey, GroupStats],
    chosen: list[str],
    reps: dict[GroupKey, str],
    videos: bool,
) -> Report:
    """Everything of the report into ``folder`` (a new temporary folder)."""
    report = Report(folder)
    failed = [r for r in store.rows(status="failed")]
    doc = Document("bullet-search report")
    total_ok = sum(1 for _ in store.conn.execute("SELECT 1 FROM runs WHERE status = 'ok'"))
    doc.paragraph(
        f"Store `{store.path}`: {total_ok} finished runs, {len(failed)} failed. "
        "Coverage is in % of A(τ), mean ± std pooled over the robots of all runs of a "
        "row (population std); the std is the paper's sustainability, "
        "interruptibility is the robots' mean interrupted % of τ. "
        "The paper's numbers are from its section IV (N = 2 one shot; N = 8 and 10 "
        "over 150 runs: 50 seeds on each of three worlds)."
    )
    report.table = table_rows(stats)
    doc.heading("Coverage beside the paper")
    if any(k.variant for k in stats):
        doc.paragraph(
            'Rows whose variant is not "paper defaults" use other settings than '
            "the paper (e.g. a smaller k): their Δ is not a comparison with it."
        )
    doc.table(TABLE_HEADERS, report.table)
    report.extra += explain_section(doc, store)  # each row beside the study's condition
    doc.heading("Coverage per world")
    doc.paragraph("The table above, split by world (its rows pool the worlds).")
    doc.table(WORLD_HEADERS, world_rows(store))
    doc.heading("The paper's results (section IV)")
    doc.table(["experiment", "SOS", "ARS", "PRS"], paper_rows())

    sections = _sections(stats)
    claims_rows = []
    for (backend, variant), per_n in sections.items():
        for n in sorted(per_n):
            for claim in paper_claims(stats, backend, variant, n):
                claims_rows.append(
                    [
                        backend,
                        variant_label(variant),
                        str(n),
                        claim.text,
                        "yes" if claim.holds else "no",
                    ]
                )
    if claims_rows:
        doc.heading("The paper's claims")
        doc.table(["backend", "variant", "N", "claim", "holds here"], claims_rows)
    study_files, study_tables = conditions_section(doc, store, report.out)
    report.files += study_files
    report.extra = study_tables + report.extra
    report.files += losses_section(doc, store, report.out)  # experiments/loss_tables.py

    for (backend, variant), per_n in sections.items():
        tag = slug(backend, variant)
        doc.heading(f"{backend} backend, {variant_label(variant)}")
        for n in sorted(per_n):
            group = per_n[n]
            path = report.out / f"errorbars-{tag}-n{n}.png"
            report.files += plot_error_bars(
                group, f"N = {n}, {backend}, {variant_label(variant)}", path
            )
            doc.image(
                path,
                f"Error bars, N = {n}: coverage mean ± std per strategy "
                f"({', '.join(f'{s.key.strategy} {s.runs} runs' for s in group)})",
            )
        for n in sorted(per_n):
            keys = [s.key for s in per_n[n] if s.key in reps]
            results = [store.load_result(reps[k]) for k in keys]
            where = ", ".join(f"{r.strategy}: {r.world} seed {r.config['seed']}" for r in results)
            title = f"N = {n}, {backend}, {variant_label(variant)} ({where})"
            cov_path = report.out / f"oneshot-{tag}-n{n}-coverage.png"
            prog_path = report.out / f"oneshot-{tag}-n{n}-progress.png"
            report.files += plot_one_shot_coverage(results, title, cov_path)
            report.files += plot_one_shot_progress(results, title, prog_path)
            doc.image(cov_path, f"One shot, N = {n}: final coverage per robot ({where})")
            doc.image(
                prog_path,
                f"One shot, N = {n}: coverage over time; below, when each robot was "
                f"interrupted ({where})",
            )
        if videos:
            n = min(per_n)
            keys = [s.key for s in per_n[n] if s.key in reps]
            if keys:
                doc.heading(f"Videos, N = {n}, {backend}, {variant_label(variant)}", 3)
            for key in keys:
                row = next(store.rows(where="hash = ?", params=(reps[key],)))
                path = report.out / f"video-{tag}-n{n}-{slug(key.strategy)}.mp4"
                report.files.append(write_run_video(store, reps[key], path))
                doc.video(
                    path,
                    f"{key.strategy}, N = {n}, {row.world} seed {row.seed}, {backend}: "
                    "explored cells by robot, paths, regions/sectors and meetings "
                    f"(run {reps[key][:12]}, replayed from the stored poses)",
                )
        for n in sorted(per_n)[:TRAJECTORY_TEAM_SIZES]:
            for s in per_n[n]:
                if s.key in reps:
                    chosen.append(reps[s.key])
    traj = list(dict.fromkeys(chosen))  # first occurrences, in order
    if traj:
        doc.heading("Trajectories")
        doc.paragraph(
            "Explored cells tinted by the robot that sensed them first; ○ start, "
            "□ end. Regions, sectors, meetings and rendezvous points are drawn when "
            "the strategy reports them. Any run: `bullet-search report --run HASH`."
        )
    for h in traj:
        row = next(store.rows(where="hash = ?", params=(h,)))
        path = report.out / f"trajectories-{h[:12]}.png"
        report.files += plot_run_trajectories(store, h, path)
        doc.image(
            path,
            f"{row.strategy}, N = {row.n_robots}, {row.world} seed {row.seed}, "
            f"{row.backend} (run {h[:12]})",
        )
    if failed:
        doc.heading("Failed runs")
        doc.paragraph(
            "Not included above. Their full tracebacks are in the store's "
            "`runs.error`; `bullet-search sweep --retry-failed` runs them again."
        )
        doc.table(
            ["run", "world", "strategy", "N", "seed", "backend", "error"],
            [
                [
                    r.hash[:12],
                    r.world,
                    r.strategy,
                    r.n_robots,
                    r.seed,
                    r.backend,
                    (r.error or "").strip().splitlines()[0][:160] if r.error else "",
                ]
                for r in failed[:200]
            ],
        )
    md, page = report.out / "report.md", report.out / "report.html"
    write_text_atomic(md, doc.markdown())
    write_text_atomic(page, doc.html())
    report.files += [md, page]
    return report
