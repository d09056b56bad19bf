"""Where the repository's data folders are (``worlds/`` and ``urdf/`` beside the package)."""

from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
WORLDS_DIR = REPO_ROOT / "worlds"
URDF_DIR = REPO_ROOT / "urdf"
