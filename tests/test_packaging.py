"""The built wheel carries its worlds and robot: installed outside the checkout, it runs.

The wheel is built from this checkout (``pip wheel``, no build isolation: setuptools, the
build backend, comes with the ``test`` extra, so nothing is downloaded) and installed without
dependencies into a fresh virtual environment that reuses this environment's installed
packages through a ``.pth`` line (fast and offline; a ``.pth`` inside a path added that way is
not processed, so this environment's editable install of the checkout stays invisible). Every
command then runs from another directory with ``PYTHONPATH`` unset, so only the wheel's files
can be found. A second wheel is built with ``CC=/bin/false``: no C compiler, pure Python.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import zipfile
from pathlib import Path

import pytest
import yaml


def _head() -> str | None:
    """The checkout's commit, which a wheel built from it records (None: no git or checkout)."""
    repo = Path(__file__).resolve().parent.parent
    if shutil.which("git") is None or not (repo / ".git").exists():
        return None
    done = subprocess.run(
        ["git", "-C", str(repo), "rev-parse", "HEAD"], capture_output=True, text=True
    )
    return done.stdout.strip() if done.returncode == 0 else None


BUILT_FROM = _head()

REPO = Path(__file__).resolve().parent.parent
SHIPPED = {"worlds/world1.yaml", "worlds/world2.yaml", "worlds/world3.yaml", "urdf/robot.urdf"}
SHIPPED |= {"urdf/box.urdf.template", "urdf/cylinder.urdf.template"}


def _clean_env(venv: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "BULLET_SEARCH"))}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(venv)
    return env


def _venv_with_wheel(base: Path, env: dict[str, str] | None = None) -> Path:
    """Build the checkout's wheel into ``base`` (``env``: the build's environment) and
    install it into a fresh venv there that reuses this environment's packages."""
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input"]
    subprocess.run(
        [*pip, "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(base), str(REPO)],
        check=True,
        capture_output=True,
        env=env,
    )
    (wheel,) = base.glob("bullet_search-*.whl")
    venv = base / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    site = subprocess.run(
        [
            str(venv / "bin" / "python"),
            "-c",
            "import sysconfig; print(sysconfig.get_path('purelib'))",
        ],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    reuse = {sysconfig.get_path("purelib"), sysconfig.get_path("platlib")}
    (Path(site) / "_reuse_test_env.pth").write_text("\n".join(sorted(reuse)) + "\n")
    subprocess.run(
        [*pip, "--python", str(venv / "bin" / "python"), "install", "--no-deps", "--no-index"]
        + ["-q", str(wheel)],
        check=True,
        capture_output=True,
    )
    return venv


@pytest.fixture(scope="module")
def wheel_venv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A fresh venv outside the checkout with the freshly built wheel installed."""
    return _venv_with_wheel(tmp_path_factory.mktemp("wheel"))


def _cli(venv: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(venv / "bin" / "bullet-search"), *args],
        cwd=cwd,
        env=_clean_env(venv),
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_wheel_imports_from_the_venv_and_finds_its_data(wheel_venv: Path, tmp_path: Path) -> None:
    code = (
        "import bullet_search, bullet_search.paths as p, json; print(json.dumps("
        "[bullet_search.__file__, str(p.WORLDS_DIR), str(p.URDF_DIR)]))"
    )
    out = subprocess.run(
        [str(wheel_venv / "bin" / "python"), "-c", code],
        cwd=tmp_path,
        env=_clean_env(wheel_venv),
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    module, worlds, urdf = (Path(p) for p in json.loads(out))
    assert module.is_relative_to(wheel_venv)  # the wheel, not the checkout
    assert worlds == module.parent / "data" / "worlds"
    assert urdf == module.parent / "data" / "urdf"
    assert (urdf / "robot.urdf").is_file()


def test_worlds_list_and_runs_from_another_directory(wheel_venv: Path, tmp_path: Path) -> None:
    listing = _cli(wheel_venv, tmp_path, "worlds", "list")
    assert listing.returncode == 0, listing.stderr
    for name in ("world1", "world2", "world3"):
        assert name in listing.stdout
    common = ["--steps", "50", "--quiet", "--no-plots", "--world", "world2", "--strategy", "sos"]
    for backend in ("grid", "bullet"):
        out = tmp_path / backend
        done = _cli(wheel_venv, tmp_path, "run", *common, "--backend", backend, "--out", str(out))
        assert done.returncode == 0, done.stderr
        result = json.loads((out / "result.json").read_text())
        assert (result["world"], result["backend"], result["steps_run"]) == ("world2", backend, 50)
        assert result["team"]["union_cells"] > 0
        # not a checkout: the commit the wheel was built from (setup.py's build step), if any
        assert result["provenance"]["source_revision"] == BUILT_FROM
        assert done.stdout == f"{out}\n"  # -q: the run folder alone
        config = json.loads((out / "config.json").read_text())
        assert config["world"] == "world2" and len(config["world_sha256"]) == 64


def test_wheel_metadata_licence_and_citation(wheel_venv: Path, tmp_path: Path) -> None:
    code = (
        "import json; from importlib.metadata import metadata, files;"
        "m = metadata('bullet-search');"
        "print(json.dumps([m['License-Expression'], m.get_all('Classifier'), m['Version'],"
        " [str(f) for f in files('bullet-search') if 'licenses' in str(f)]]))"
    )
    out = subprocess.run(
        [str(wheel_venv / "bin" / "python"), "-c", code],
        cwd=tmp_path,
        env=_clean_env(wheel_venv),
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    licence, classifiers, version, licence_files = json.loads(out)
    assert licence == "MIT"
    assert (
        "Typing :: Typed" in classifiers and "Programming Language :: Python :: 3.11" in classifiers
    )
    assert licence_files == ["bullet_search-0.1.0.dist-info/licenses/LICENSE"]
    citation = yaml.safe_load((REPO / "CITATION.cff").read_text())
    assert citation["version"] == version and citation["license"] == licence
    assert (REPO / "LICENSE").read_text().startswith("MIT License")


def test_wheel_carries_the_compiled_kernels(wheel_venv: Path, tmp_path: Path) -> None:
    """Built with this machine's C compiler: the extension is in the wheel and used."""
    version = _cli(wheel_venv, tmp_path, "--version")
    assert version.returncode == 0, version.stderr
    assert version.stdout.strip() == "bullet-search 0.1.0 (compiled C kernels)"
    off = subprocess.run(
        [str(wheel_venv / "bin" / "bullet-search"), "--version"],
        cwd=tmp_path,
        env={**_clean_env(wheel_venv), "BULLET_SEARCH_KERNELS": "0"},
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert off.stdout.strip() == "bullet-search 0.1.0 (pure Python: BULLET_SEARCH_KERNELS=0)"


def test_wheel_builds_and_runs_without_a_c_compiler(
    tmp_path_factory: pytest.TempPathFactory, tmp_path: Path
) -> None:
    """``CC=/bin/false``: the build goes on without the kernels (one line on its log), the
    wheel holds no extension, and the install runs in pure Python and says so."""
    base = tmp_path_factory.mktemp("nocc")
    env = {**os.environ, "CC": "/bin/false", "LDSHARED": "/bin/false"}
    venv = _venv_with_wheel(base, env)
    (wheel,) = base.glob("bullet_search-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
    assert not any(n.endswith((".so", ".pyd")) for n in names)
    assert "bullet_search/data/worlds/world2.yaml" in names
    version = _cli(venv, tmp_path, "--version")
    assert version.stdout.strip() == (
        "bullet-search 0.1.0 (pure Python: the C kernels were not built)"
    ), version.stdout + version.stderr
    out = tmp_path / "run"
    args = ["--steps", "20", "--no-plots", "--backend", "grid", "--world", "world2"]
    args += ["--strategy", "sos"]
    done = _cli(venv, tmp_path, "run", *args, "-q", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert json.loads((out / "result.json").read_text())["steps_run"] == 20
    debug = _cli(venv, tmp_path, "run", *args, "-v", "--out", str(tmp_path / "run-v"))
    assert debug.returncode == 0, debug.stderr
    said = [ln for ln in debug.stderr.splitlines() if "compiled kernels not available" in ln]
    assert len(said) == 1, debug.stderr[-2000:]  # one debug line names the pure-Python path


def test_sdist_carries_the_data_folders(tmp_path: Path) -> None:
    from setuptools import build_meta

    cwd = Path.cwd()
    os.chdir(REPO)
    try:
        name = build_meta.build_sdist(str(tmp_path))
    finally:
        os.chdir(cwd)
    with tarfile.open(tmp_path / name) as tar:
        members = {m.split("/", 1)[1] for m in tar.getnames() if "/" in m}
    assert members >= SHIPPED | {"pyproject.toml", "LICENSE", "bullet_search/py.typed"}
    assert members >= {"setup.py", "csrc/_kernels.c", "constraints.txt", "MANIFEST.in"}
    assert not any(m.startswith((".venv/", "runs/")) or m.endswith(".so") for m in members)
