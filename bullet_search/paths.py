"""Where the shipped data folders are: ``worlds/`` (world YAML files) and ``urdf/`` (bodies).

In the repository both folders sit at the top, beside the package. A built wheel carries them
inside the package as ``bullet_search/data/worlds`` and ``bullet_search/data/urdf`` (the build
build step in ``setup.py``), found here with ``importlib.resources``; an
editable install or a checkout on ``PYTHONPATH`` has no ``data/`` and uses the repository's
folders. ``asset(...)`` names a missing file in one line instead of a raw ``FileNotFoundError``.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from bullet_search.errors import InputError

PACKAGE_DIR = Path(__file__).resolve().parent
REPO_ROOT = PACKAGE_DIR.parent  # a checkout's root (meaningless in an installed wheel)


def data_dir(name: str) -> Path:
    """The shipped folder ``name`` ("worlds" or "urdf"): inside the package, else the checkout's.

    An installed wheel keeps its files on disk, so the resource is a real folder (a package
    imported from a zip archive is not supported: its data files are reported missing).
    """
    # one segment at a time: an editable install's namespace path (a leftover
    # site-packages/bullet_search/ beside the checkout) joins one name per call
    packaged = files("bullet_search").joinpath("data").joinpath(name)
    if isinstance(packaged, Path) and packaged.is_dir():
        return packaged
    return REPO_ROOT / name


WORLDS_DIR = data_dir("worlds")
URDF_DIR = data_dir("urdf")


def asset(path: Path) -> Path:
    """``path`` if it is a file, else a one-line InputError naming the missing data file."""
    if not path.is_file():
        raise InputError(
            f"missing data file {path} (this bullet-search installation lacks its "
            f"{path.parent.name}/ folder; reinstall the package)"
        )
    return path
