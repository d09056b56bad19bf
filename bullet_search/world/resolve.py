"""Run configs as files, and a run's world pinned by its resolved file and content hash.

``load_config_file`` reads a YAML or JSON mapping of ``RunConfig`` keys (a run folder's
``config.json`` is one); a relative world path in it is taken relative to the file's folder.

``resolve_config`` turns ``world`` into what any directory can find again (a shipped world's
name stays a name; a file becomes its absolute path) and records the file's content hash in
``world_sha256``. A config that already carries a hash runs only on that exact file: an edited
world is a different run (the sweep store's key is the config's hash, so it runs again) and a
``config.json`` replayed after its world changed fails in one line instead of silently
producing a different result.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.world.loader import is_world_path, world_file
from bullet_search.world.safe_yaml import loads_strict_json, read_plain_yaml, read_regular_file


def file_sha256(path: Path) -> str:
    """sha256 (hex) of the file's bytes; an unreadable file is a one-line InputError."""
    # a regular file of bounded size only: a FIFO or a device must not block or exhaust memory
    return hashlib.sha256(read_regular_file(path, f"world file {path}")).hexdigest()


def resolve_config(config: RunConfig) -> RunConfig:
    """``config`` with ``world`` resolved (name, or absolute path) and ``world_sha256`` set."""
    path = world_file(config.world)
    digest = file_sha256(path)  # first: a FIFO, a missing file or a symlink loop fails here
    world = str(path.resolve()) if is_world_path(config.world) else config.world
    if config.world_sha256 is not None and config.world_sha256 != digest:
        raise InputError(
            f"world {config.world}: the file changed since this config was written (sha256 "
            f"{config.world_sha256[:12]}... recorded, {digest[:12]}... now); give --world "
            "(or drop world_sha256) to run the world as it is now"
        )
    return config.replace(world=world, world_sha256=digest)


def _read_json(path: Path, source: str) -> Any:
    """Strict JSON (no NaN/Infinity) from a bounded regular file; a one-line InputError else."""

    try:
        return loads_strict_json(read_regular_file(path, source).decode("utf-8-sig"), source)
    except UnicodeDecodeError:
        raise InputError(f"{source}: not valid JSON (not UTF-8 text)") from None
    except json.JSONDecodeError as exc:
        problem = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"{source}: not valid JSON ({problem})") from None


def load_config_file(path: Path) -> RunConfig:
    """The RunConfig a YAML or JSON file describes; any problem is a one-line InputError."""
    source = f"--config {path}"
    # the world loader's safe reading: a regular file of bounded size, plain YAML only (no
    # tags, anchors or aliases), bounded nesting; JSON is a subset of YAML
    path = Path(path)
    data: Any = _read_json(path, source) if path.suffix.lower() == ".json" else None
    if data is None:
        data = read_plain_yaml(path, source)
    if not isinstance(data, dict):
        raise InputError(f"{source}: expected a mapping of run settings, got {type(data).__name__}")
    world = data.get("world")
    if isinstance(world, str) and is_world_path(world) and not Path(world).is_absolute():
        data["world"] = str((path.parent / world).resolve())
    try:
        return RunConfig.from_dict(data)
    except TypeError as exc:  # a wrong type the validation did not name
        raise InputError(f"{source}: {exc}") from None
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None
