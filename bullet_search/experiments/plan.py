"""What a sweep runs: the cross product of worlds x strategies x N x seeds x backends.

A ``Cross`` is one product; a plan is a list of crosses (the paper preset is two: the 150-run
statistics and the one-shot runs; the conditions preset one per start and obstacle cover,
``experiments/conditions.py``), expanded to ``RunConfig``s without duplicates, in order.
Everything is validated here, before anything is written: empty axes, unknown worlds and
strategies, robot counts the start area cannot hold, an empty time budget.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bullet_search.config import BACKENDS, RunConfig, did_you_mean
from bullet_search.errors import InputError
from bullet_search.experiments.codec import config_hash
from bullet_search.experiments.conditions import ConditionWorld
from bullet_search.validation import MAX_SEED

PAPER_STRATEGIES = ("sos", "ars", "prs")
PAPER_WORLDS = ("world1", "world2", "world3")
PAPER_STATS_ROBOTS = (8, 10)
PAPER_ONE_SHOT_ROBOTS = (2, 3, 4, 7)
PAPER_SEEDS = tuple(range(50))
PAPER_K = 0.6
PRESETS = ("paper", "conditions")


@dataclass(frozen=True)
class Cross:
    """One cross product; ``base`` holds the other RunConfig fields (k, steps, ...)."""

    worlds: tuple[str, ...]
    strategies: tuple[str, ...]
    robots: tuple[int, ...]
    seeds: tuple[int, ...]
    backends: tuple[str, ...]
    base: dict[str, Any] = field(default_factory=dict)
    pending: dict[str, ConditionWorld] = field(default_factory=dict, compare=False)
    """Generated worlds not written yet (``--dry-run``), by absolute path: hashed in memory."""

    def configs(self) -> list[RunConfig]:
        """Every combination, in the order backend, world, N, strategy, seed.

        Each world is resolved and pinned by its content hash (``resolve_config``), so the
        store's key changes when a world file is edited: the edited world runs again.
        """
        from bullet_search.world.resolve import resolve_config

        def resolved(config: RunConfig) -> RunConfig:
            if config.world in self.pending:  # what resolve_config gives once it is written
                return config.replace(world_sha256=self.pending[config.world].sha256)
            return resolve_config(config)

        return [
            resolved(
                RunConfig.from_dict(
                    {**self.base, "world": w, "strategy": s, "robots": n, "seed": seed}
                    | {"backend": b}
                )
            )
            for b in self.backends
            for w in self.worlds
            for n in self.robots
            for s in self.strategies
            for seed in self.seeds
        ]


def expand(crosses: Iterable[Cross]) -> list[RunConfig]:
    """All configs of all crosses, each once (by config hash), in order."""
    crosses = list(crosses)
    total = sum(
        len(c.worlds) * len(c.strategies) * len(c.robots) * len(c.seeds) * len(c.backends)
        for c in crosses
    )
    if total > MAX_SWEEP_RUNS:
        raise InputError(f"the sweep has {total} runs, at most {MAX_SWEEP_RUNS} at once")
    seen: set[str] = set()
    out: list[RunConfig] = []
    for cross in crosses:
        for config in cross.configs():
            h = config_hash(config)
            if h not in seen:
                seen.add(h)
                out.append(config)
    return out


# --- parsing the command line's axes ---------------------------------------------------------
MAX_AXIS_VALUES = 100_000
"""Most values one axis (seeds, robot counts) may list; the whole sweep has its own limit."""
MAX_SWEEP_RUNS = 1_000_000


def _int(text: str, option: str) -> int:
    text = text.strip()
    if not (text.isascii() and text.lstrip("+-").isdigit()):
        raise InputError(f"{option} {text[:30]!r}: expected an integer")
    if len(text) > 20:
        raise InputError(f"{option} {text[:30]!r}: at most {MAX_SEED} (a signed 64-bit integer)")
    value = int(text)
    if value < 0:
        raise InputError(f"{option} {text!r}: must not be negative")
    if value > MAX_SEED:
        raise InputError(f"{option} {text!r}: at most {MAX_SEED} (a signed 64-bit integer)")
    return value


def _items(text: str, option: str) -> list[str]:
    items = [part.strip() for part in str(text).split(",")]
    if not any(items):
        raise InputError(f"{option} is empty: give at least one value")
    if not all(items):
        raise InputError(f"{option} {text!r}: empty item in the list")
    return items


def parse_int_ranges(text: str, option: str) -> list[int]:
    """Comma-separated integers and ranges: ``a-b`` inclusive, ``a:b`` half open (Python)."""
    out: list[int] = []
    for item in _items(text, option):
        if ":" in item or (item.count("-") == 1 and not item.startswith("-")):
            sep = ":" if ":" in item else "-"
            lo_text, hi_text = item.split(sep, 1)
            lo, hi = _int(lo_text, option), _int(hi_text, option)
            span = range(lo, hi + 1 if sep == "-" else hi)
            if len(span) + len(out) > MAX_AXIS_VALUES:
                raise InputError(f"{option} {item!r}: more than {MAX_AXIS_VALUES} values")
            values = list(span)
            if not values:
                raise InputError(f"{option} {item!r}: empty range")
            out += values
        else:
            out.append(_int(item, option))
        if len(out) > MAX_AXIS_VALUES:
            raise InputError(f"{option}: more than {MAX_AXIS_VALUES} values")
    return out


def parse_seeds(text: str) -> tuple[int, ...]:
    """``10`` = ten seeds 0..9; ``0-49`` (inclusive); ``5:10`` = 5..9; ``3,7,11`` those seeds."""
    items = _items(text, "--seeds")
    if len(items) == 1 and items[0].isascii() and items[0].isdigit():
        count = _int(items[0], "--seeds")
        if count == 0:
            raise InputError("--seeds 0: no seeds to run (a count; for seed 0 alone use 0-0)")
        if count > MAX_AXIS_VALUES:
            raise InputError(f"--seeds {count}: at most {MAX_AXIS_VALUES} seeds in one sweep")
        return tuple(range(count))
    return tuple(sorted(set(parse_int_ranges(text, "--seeds"))))


def parse_robots(text: str) -> tuple[int, ...]:
    """``8,10`` or ``2-4``: team sizes, each >= 1."""
    values = parse_int_ranges(text, "--robots")
    if any(v < 1 for v in values):
        raise InputError(f"--robots {text!r}: a team needs at least 1 robot")
    return tuple(dict.fromkeys(values))


def parse_names(text: str, option: str) -> tuple[str, ...]:
    return tuple(dict.fromkeys(_items(text, option)))


def parse_backends(text: str) -> tuple[str, ...]:
    """``grid``, ``bullet``, ``grid,bullet`` or ``both``."""
    names = parse_names(text, "--backend")
    if names == ("both",):
        return ("grid", "bullet")
    for name in names:
        if name not in BACKENDS:
            raise InputError(
                f"--backend: unknown backend '{name}'{did_you_mean(name, BACKENDS)}; "
                f"choose from {', '.join(BACKENDS)} or both"
            )
    return names


# --- the preset and the plain cross -----------------------------------------------------------
@dataclass(frozen=True)
class Axes:
    """What the user gave on the command line (None: not given)."""

    worlds: tuple[str, ...] | None = None
    strategies: tuple[str, ...] | None = None
    robots: tuple[int, ...] | None = None
    seeds: tuple[int, ...] | None = None
    backends: tuple[str, ...] | None = None
    base: dict[str, Any] = field(default_factory=dict)
    db: Path | None = None  # the store: the conditions preset's worlds live beside it


DEFAULTS = Cross(
    worlds=("world2",),
    strategies=PAPER_STRATEGIES,
    robots=(3,),
    seeds=tuple(range(10)),
    backends=("grid",),
)


def plain_plan(axes: Axes) -> list[Cross]:
    """One cross of the given axes (defaults: world2 x sos,ars,prs x N=3 x 10 seeds x grid)."""
    return [
        Cross(
            worlds=axes.worlds or DEFAULTS.worlds,
            strategies=axes.strategies or DEFAULTS.strategies,
            robots=axes.robots or DEFAULTS.robots,
            seeds=axes.seeds or DEFAULTS.seeds,
            backends=axes.backends or DEFAULTS.backends,
            base=dict(axes.base),
        )
    ]


def paper_plan(axes: Axes) -> list[Cross]:
    """The paper's protocol (section IV), narrowed by whatever axes were given.

    Statistics: world1-3 x sos, ars, prs x N = 8, 10 x seeds 0-49 (150 runs per strategy and
    N). One-shot: the first world x the strategies x N = 2, 3, 4, 7 x the first seed. Given
    worlds, strategies and seeds replace the preset's; given robot counts keep only those
    team sizes (each must be one of the paper's). k defaults to 0.6.
    """
    all_n = PAPER_ONE_SHOT_ROBOTS + PAPER_STATS_ROBOTS
    if axes.robots is not None:
        foreign = [n for n in axes.robots if n not in all_n]
        if foreign:
            raise InputError(
                f"--robots {','.join(map(str, foreign))}: the paper preset has "
                f"N = {', '.join(map(str, sorted(all_n)))}"
            )
    keep = set(axes.robots or all_n)
    worlds = axes.worlds or PAPER_WORLDS
    strategies = axes.strategies or PAPER_STRATEGIES
    seeds = axes.seeds or PAPER_SEEDS
    backends = axes.backends or DEFAULTS.backends
    base = {"k": PAPER_K, **axes.base}
    crosses = []
    stats_n = tuple(n for n in PAPER_STATS_ROBOTS if n in keep)
    if stats_n:
        crosses.append(Cross(worlds, strategies, stats_n, seeds, backends, base))
    one_n = tuple(n for n in PAPER_ONE_SHOT_ROBOTS if n in keep)
    if one_n:
        crosses.append(Cross(worlds[:1], strategies, one_n, seeds[:1], backends, base))
    return crosses


def conditions_plan(axes: Axes) -> list[Cross]:
    """The conditions study (``experiments/conditions.py``), one cross per start and cover.

    Its worlds are generated in memory; those not yet beside ``axes.db`` ride in the crosses'
    ``pending`` until ``write_pending`` writes them (a differing file there is an error, never
    replaced). Given strategies and seeds
    replace the preset's, given robot counts keep only those team sizes (2 and 8); the
    worlds are the study's own, so ``--worlds`` is refused. k defaults to 0.6.
    """
    from bullet_search.experiments import conditions as study

    if axes.worlds is not None:
        raise InputError(
            "--worlds: the conditions preset generates its own worlds (see docs/experiments.md)"
        )
    if axes.robots is not None:
        foreign = [n for n in axes.robots if n not in study.ROBOTS]
        if foreign:
            raise InputError(
                f"--robots {','.join(map(str, foreign))}: the conditions preset has "
                f"N = {', '.join(map(str, study.ROBOTS))}"
            )
    folder = study.worlds_folder(axes.db if axes.db is not None else Path("runs/sweep.db"))
    worlds = study.study_worlds(folder)
    waiting = {str(w.path): w for w in study.check_existing(worlds)}
    robots = tuple(n for n in study.ROBOTS if axes.robots is None or n in axes.robots)
    strategies = axes.strategies or study.STRATEGIES
    seeds = axes.seeds or study.SEEDS
    backends = axes.backends or DEFAULTS.backends
    base = {"k": study.K, **axes.base}
    crosses = []
    for start in study.START_PLACES:
        for cover in study.COVERS_PCT:
            cell = [w for w in worlds if (w.start, w.cover_pct) == (start, cover)]
            paths = tuple(str(w.path) for w in cell)
            cell_seeds = seeds if len(cell) > 1 else study.shifted_seeds(seeds, 3)
            mine = {p: waiting[p] for p in paths if p in waiting}
            crosses.append(Cross(paths, strategies, robots, cell_seeds, backends, base, mine))
    return crosses


def write_pending(crosses: Sequence[Cross]) -> int:
    """Write the generated worlds the crosses still wait for (after every check passed); the
    configs keep their keys, which hashed the same text. Returns how many files were written."""
    from bullet_search.experiments.conditions import write_worlds

    waiting = {p: w for c in crosses for p, w in c.pending.items()}
    return write_worlds(list(waiting.values()))


def build_plan(preset: str | None, axes: Axes) -> list[Cross]:
    if preset is None:
        return plain_plan(axes)
    if preset == "paper":
        return paper_plan(axes)
    if preset == "conditions":
        return conditions_plan(axes)
    raise InputError(
        f"unknown preset '{preset}'{did_you_mean(preset, PRESETS)}; "
        f"choose from {', '.join(PRESETS)}"
    )


# --- validation ------------------------------------------------------------------------------
def resolve_world(name: str) -> str:
    """A shipped world's name as is; a world file as its absolute path (a stable key)."""
    from bullet_search.world.loader import list_worlds

    if name in list_worlds():
        return name
    return str(Path(name).expanduser().resolve())


def validate(crosses: Sequence[Cross], registry: Any | None = None) -> list[Cross]:
    """Check every axis before anything runs; return the crosses with world files resolved.

    Unknown strategies are named together (the paper preset needs sos, ars and prs).
    """
    from bullet_search.metrics.budget import search_time_steps
    from bullet_search.strategies.registry import default_registry
    from bullet_search.world import load_world, start_poses

    registry = registry or default_registry()
    known = registry.names()
    wanted = list(dict.fromkeys(s for c in crosses for s in c.strategies))
    missing = [s for s in wanted if s not in known]
    if missing:
        hint = "".join(did_you_mean(s, known) for s in missing[:1]) if len(missing) == 1 else ""
        raise InputError(
            f"strategy not registered: {', '.join(missing)}{hint}; registered: "
            f"{', '.join(known)} (choose with --strategies)"
        )
    for name in wanted:
        registry.get(name)
    worlds: dict[str, Any] = {}
    out = []
    for cross in crosses:
        for part in (cross.worlds, cross.strategies, cross.robots, cross.seeds, cross.backends):
            if not part:
                raise InputError("the sweep is empty: an axis has no values")
        resolved = []
        for name in cross.worlds:
            if name not in worlds:
                waiting = cross.pending.get(name)
                worlds[name] = load_world(name) if waiting is None else waiting.world
            resolved.append(resolve_world(name))
        probe = RunConfig.from_dict(
            {
                **cross.base,
                "world": resolved[0],
                "strategy": cross.strategies[0],
                "robots": cross.robots[0],
                "seed": cross.seeds[0],
                "backend": cross.backends[0],
            }
        )
        for strategy in cross.strategies:  # declared, typed parameters: checked now
            registry.get(strategy).parse_params(probe.strategy_params)
        for name in cross.worlds:
            world = worlds[name]
            for n in cross.robots:
                start_poses(world, n)
                tau = search_time_steps(
                    world.cols,
                    world.rows,
                    probe.sensing_range_cells,
                    probe.motion_scale,
                    n,
                    probe.k,
                )
                if tau < 1:
                    raise InputError(
                        f"the time budget is empty: tau = {tau} steps for {n} "
                        f"robots with k = {probe.k} in {world.name}"
                    )
        out.append(
            Cross(
                tuple(resolved),
                cross.strategies,
                cross.robots,
                cross.seeds,
                cross.backends,
                dict(cross.base),
                cross.pending,
            )
        )
    return out


def check_backends_available(backends: Iterable[str]) -> None:
    """Every backend named must import (e.g. PyBullet for "bullet") before runs start."""
    from bullet_search.backends import backend_class

    for name in sorted(set(backends)):
        try:
            backend_class(name)
        except ImportError as exc:
            raise InputError(
                f"the {name} backend is not available here ({exc}); use --backend grid"
            ) from None
