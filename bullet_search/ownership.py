"""What the program may remove or replace: only what it can prove it wrote.

Every writer (a run folder, a report or compare folder, a picture, a world file, a video, a
results database) checks its target here *before any work*, and replaces or removes only

* a folder holding our marker file (``.bullet-search``), whose every other entry is a regular
  file listed in the marker with the size and sha256 it had when we wrote it; or
* a single file that carries our signature in its own format (a PNG ``Software`` text chunk,
  a first-line YAML comment, ffmpeg's ``comment`` tag of a video, a GIF comment block, a meta
  tag of an HTML page), or that is listed in its folder's marker.

Anything else -- hidden entries (``.git``, ``.bashrc``), sub-folders, symbolic links, files
that changed since we wrote them, a folder without the marker, the working folder or one of
its parents, a folder holding the run's own inputs -- is refused with one line
(:class:`InputError`, exit 2). Removing an old folder of ours removes its listed files by
name and then the empty folder, never a tree (:func:`remove_owned_folder`).

Temporary names carry the writing process's id (``.NAME.tmp-<pid>-<hex>``), so the next
writer into the same folder can remove the temporaries of a process that is gone
(:func:`remove_stale_temporaries`), and nothing else.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import mmap
import os
import re
import secrets
import stat
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

from bullet_search.errors import InputError

MARKER = ".bullet-search"
"""The marker file of a folder bullet-search wrote: JSON naming each file it wrote."""

SIGNATURE = "bullet-search"
"""The text a single file carries to show bullet-search wrote it."""

MARKER_MAX_BYTES = 1 << 20
"""A marker larger than this is not one of ours (ours list a few dozen files)."""

_TEMP_RE = re.compile(r"^\..+\.(?:tmp|old|partial)-(\d+)-[0-9a-f]{8}(?:\.[A-Za-z0-9]+)?$")


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def temp_name(name: str, kind: str, suffix: str = "") -> str:
    """A temporary sibling's name for ``name``: ``.NAME.KIND-<pid>-<hex>[SUFFIX]``."""
    return f".{name}.{kind}-{os.getpid()}-{secrets.token_hex(4)}{suffix}"


# --------------------------------------------------------------------------- folder markers


def file_entry(path: Path) -> dict[str, Any]:
    """The marker's record of one file: its size and sha256."""
    return {"size": path.stat().st_size, "sha256": _sha256(path)}


def write_marker(folder: Path, kind: str, names: Iterable[str], **extra: Any) -> None:
    """Write ``folder``'s marker listing ``names`` (files already written there)."""
    files = {name: file_entry(folder / name) for name in sorted(set(names))}
    data = {"written_by": SIGNATURE, "kind": kind, **extra, "files": files}
    tmp = folder / temp_name(MARKER, "tmp")
    try:
        tmp.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
        os.replace(tmp, folder / MARKER)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def read_marker(folder: Path) -> dict[str, Any] | None:
    """``folder``'s marker as written by :func:`write_marker`, or None if it has none of ours."""
    path = folder / MARKER
    try:
        info = path.lstat()
        if not stat.S_ISREG(info.st_mode) or info.st_size > MARKER_MAX_BYTES:
            return None
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("written_by") != SIGNATURE:
        return None
    files = data.get("files")
    if not isinstance(files, dict) or not isinstance(data.get("kind"), str):
        return None
    for name, entry in files.items():
        if (
            not isinstance(name, str)
            or "/" in name
            or name in ("", ".", "..", MARKER)
            or not isinstance(entry, dict)
            or not isinstance(entry.get("size"), int)
            or not isinstance(entry.get("sha256"), str)
        ):
            return None
    return data


def add_to_marker(path: Path) -> None:
    """Record ``path`` (just written) in its folder's marker, if that folder is one of ours."""
    folder = path.parent
    data = read_marker(folder)
    if data is None:
        return
    names = [*data["files"], path.name]
    extra = {k: v for k, v in data.items() if k not in ("written_by", "kind", "files")}
    write_marker(folder, data["kind"], names, **extra)


def _listed_unchanged(path: Path, entry: Mapping[str, Any]) -> bool:
    try:
        info = path.lstat()
    except OSError:
        return False
    if not stat.S_ISREG(info.st_mode) or info.st_size != entry["size"]:
        return False
    return _sha256(path) == entry["sha256"]


def _is_within(path: Path, folder: Path) -> bool:
    try:
        path.resolve().relative_to(folder.resolve())
    except (OSError, ValueError, RuntimeError):
        return False
    return True


def _check_inputs(target: Path, inputs: Iterable[Path | str | None], flag: str) -> None:
    for item in inputs:
        if item is None or not str(item):
            continue
        p = Path(item)
        if p.resolve() == target.resolve() or _is_within(p, target):
            raise InputError(
                f"{flag} {target}: holds this run's input {p}; write the output elsewhere"
            )


def _check_not_cwd(target: Path, flag: str) -> None:
    try:
        cwd = Path.cwd().resolve()
    except OSError:
        return
    if cwd == target.resolve() or _is_within(cwd, target):
        raise InputError(f"{flag} {target}: the working folder or one of its parents")


def check_owned_folder(
    out: Path, kind: str, inputs: Iterable[Path | str | None] = (), flag: str = "--out"
) -> Path:
    """Raise InputError unless ``out`` may be written as a folder of ``kind``.

    ``out`` may be missing, an empty folder, or a folder of ours of the same kind whose every
    entry is listed in its marker and unchanged since we wrote it. Nothing is written.
    """
    out = Path(out)
    try:
        info = out.lstat()
    except FileNotFoundError:
        _check_inputs(out, inputs, flag)
        return out
    except OSError as exc:
        raise InputError(f"{flag} {out}: cannot use it ({exc.strerror or exc})") from None
    if stat.S_ISLNK(info.st_mode):
        raise InputError(f"{flag} {out}: is a symbolic link; give the folder itself")
    if not stat.S_ISDIR(info.st_mode):
        raise InputError(f"{flag} {out}: exists and is not a folder")
    _check_not_cwd(out, flag)
    _check_inputs(out, inputs, flag)
    try:
        names = sorted(os.listdir(out))
    except OSError as exc:
        raise InputError(f"{flag} {out}: cannot read it ({exc.strerror or exc})") from None
    if not names:
        return out
    marker = read_marker(out)
    if marker is None:
        raise InputError(
            f"{flag} {out}: a folder bullet-search did not write (it holds {names[0]!r}); "
            "give a new or empty folder"
        )
    if marker["kind"] != kind:
        raise InputError(
            f"{flag} {out}: a {marker['kind']} folder, not a {kind} folder; give another folder"
        )
    for name in names:
        if name == MARKER:
            continue
        entry = marker["files"].get(name)
        if entry is None:
            raise InputError(
                f"{flag} {out}: holds {name!r}, which bullet-search did not write there; "
                "give a new or empty folder"
            )
        if not _listed_unchanged(out / name, entry):
            raise InputError(
                f"{flag} {out}: {name!r} changed since bullet-search wrote it; "
                "give a new or empty folder"
            )
    return out


def remove_owned_folder(folder: Path) -> bool:
    """Remove ``folder``'s listed, unchanged files by name, the marker, then the empty folder.

    Returns True when the folder is gone; anything not proven ours stays where it is (and so
    does the folder holding it).
    """
    marker = read_marker(folder)
    if marker is not None:
        for name, entry in marker["files"].items():
            path = folder / name
            if _listed_unchanged(path, entry):
                with contextlib.suppress(FileNotFoundError):
                    path.unlink()
        with contextlib.suppress(FileNotFoundError):
            (folder / MARKER).unlink()
    try:
        folder.rmdir()
    except OSError:
        return False
    return True


def remove_unfinished_folder(folder: Path, known: Iterable[str]) -> None:
    """Remove a temporary folder this process made: the regular files named ``known``, any
    marker or temporary file of ours, then the folder if empty."""
    names = set(known) | {MARKER}
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    for entry in entries:
        ours = entry.name in names or _TEMP_RE.match(entry.name) is not None
        if ours and entry.is_file(follow_symlinks=False):
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
    with contextlib.suppress(OSError):
        folder.rmdir()


# --------------------------------------------------------------------------- single files


def _png_software(path: Path) -> str | None:
    """The PNG's ``Software`` tEXt value (first 64 KiB searched), or None."""
    with path.open("rb") as fh:
        head = fh.read(1 << 16)
    if not head.startswith(b"\x89PNG\r\n\x1a\n"):
        return None
    pos = 8
    while pos + 8 <= len(head):
        length = int.from_bytes(head[pos : pos + 4], "big")
        kind = head[pos + 4 : pos + 8]
        body = head[pos + 8 : pos + 8 + length]
        if kind == b"tEXt" and b"\x00" in body:
            key, value = body.split(b"\x00", 1)
            if key == b"Software":
                return value.decode("latin-1")
        if kind in (b"IDAT", b"IEND"):
            return None
        pos += 12 + length
    return None


def _gif_comment(path: Path) -> bytes | None:
    """The first comment block of a GIF, right after its colour table (where we put it)."""
    with path.open("rb") as fh:
        head = fh.read(1 << 12)
    if head[:6] not in (b"GIF87a", b"GIF89a") or len(head) < 13:
        return None
    pos = 13 + (3 * 2 ** ((head[10] & 7) + 1) if head[10] & 0x80 else 0)
    if head[pos : pos + 2] != b"\x21\xfe" or pos + 3 > len(head):
        return None
    size = head[pos + 2]
    return head[pos + 3 : pos + 3 + size]


def sign_gif(path: Path) -> None:
    """Insert our signature as a GIF comment block after the colour table (in place)."""
    data = path.read_bytes()
    if data[:6] not in (b"GIF87a", b"GIF89a") or len(data) < 13:
        raise ValueError(f"{path}: not a GIF")
    pos = 13 + (3 * 2 ** ((data[10] & 7) + 1) if data[10] & 0x80 else 0)
    text = SIGNATURE.encode("ascii")
    block = b"\x21\xfe" + bytes([len(text)]) + text + b"\x00"
    path.write_bytes(b"GIF89a" + data[6:pos] + block + data[pos:])


def _contains(path: Path, needle: bytes) -> bool:
    with path.open("rb") as fh:
        try:
            with mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as view:
                return view.find(needle) >= 0
        except ValueError:  # empty file
            return False


def _head_has(path: Path, needle: bytes, limit: int = 4096) -> bool:
    with path.open("rb") as fh:
        return needle in fh.read(limit)


def _sqlite_store(path: Path) -> bool:
    with path.open("rb") as fh:
        return fh.read(16) == b"SQLite format 3\x00"


VIDEO_TAG = f"comment={SIGNATURE}"
"""ffmpeg's ``-metadata`` value every video we encode carries."""

HTML_META = f'<meta name="generator" content="{SIGNATURE}">'
"""The tag every HTML page we write carries in its head."""

MD_STAMP = f"<!-- written by {SIGNATURE} -->"
"""The last line of every Markdown file we write outside a marked folder."""

YAML_STAMP = f"# written by {SIGNATURE}"
"""A line of the leading comment block of every world file we write."""


def _yaml_stamped(path: Path) -> bool:
    with path.open("rb") as fh:
        head = fh.read(1 << 16)
    for line in head.splitlines():
        if not line.startswith(b"#"):
            return False
        if line.rstrip() == YAML_STAMP.encode("ascii"):
            return True
    return False


def carries_signature(path: Path) -> bool:
    """Whether the regular file ``path`` carries our signature in its own format."""
    suffix = path.suffix.lower()
    try:
        if suffix == ".png":
            return (_png_software(path) or "").startswith(SIGNATURE)
        if suffix == ".gif":
            return _gif_comment(path) == SIGNATURE.encode("ascii")
        if suffix in (".mp4", ".webm"):
            return _contains(path, SIGNATURE.encode("ascii"))
        if suffix in (".yaml", ".yml"):
            return _yaml_stamped(path)
        if suffix in (".html", ".htm"):
            return _head_has(path, HTML_META.encode("ascii"))
        if suffix == ".svg":
            return _head_has(path, SIGNATURE.encode("ascii"))
        if suffix == ".md":
            return _contains(path, MD_STAMP.encode("ascii"))
        if suffix in (".db", ".sqlite", ".sqlite3"):
            return _sqlite_store(path)
        if suffix == ".parquet":  # pyarrow keeps the schema's metadata in the footer
            return _contains(path, SIGNATURE.encode("ascii"))
    except OSError:
        return False
    return False


def check_owned_file(
    path: Path | str, inputs: Iterable[Path | str | None] = (), flag: str = "--out"
) -> Path:
    """Raise InputError unless ``path`` is missing or a regular file we provably wrote.

    Proof is our signature in the file's own format, or an unchanged entry in its folder's
    marker. The folder must exist (it is not made here). Nothing is written.
    """
    path = Path(path)
    if not path.name or path.name in (".", ".."):
        raise InputError(f"{flag} {path}: give a file name")
    try:
        info = path.lstat()
    except FileNotFoundError:
        _check_inputs(path, inputs, flag)
        return path
    except OSError as exc:
        raise InputError(f"{flag} {path}: cannot use it ({exc.strerror or exc})") from None
    if stat.S_ISLNK(info.st_mode):
        raise InputError(f"{flag} {path}: is a symbolic link; bullet-search will not replace it")
    if stat.S_ISDIR(info.st_mode):
        raise InputError(f"{flag} {path}: is a folder")
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{flag} {path}: exists and is not a regular file")
    _check_inputs(path, inputs, flag)
    marker = read_marker(path.parent)
    entry = marker["files"].get(path.name) if marker is not None else None
    if entry is not None and _listed_unchanged(path, entry):
        return path
    if carries_signature(path):
        return path
    if path.suffix.lower() in UNSIGNED_SUFFIXES:
        raise InputError(
            f"{flag} {path}: exists; a {path.suffix} file carries no mark of who wrote it, so "
            "bullet-search never replaces one: remove it yourself or give another name"
        )
    raise InputError(
        f"{flag} {path}: exists and bullet-search did not write it; "
        "remove it yourself or give another name"
    )


UNSIGNED_SUFFIXES = (".csv", ".json", ".txt")
"""Formats with no place for a signature: an existing file of these is never replaced."""


# --------------------------------------------------------------------------- temporaries


def _pid_alive(pid: int) -> bool:
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_temporaries(folder: Path, name: str, known: Iterable[str] = ()) -> list[str]:
    """Remove temporaries ``.NAME.{tmp,old,partial}-<pid>-<hex>`` in ``folder`` left by a
    process that is gone; folders only as far as they hold files of ours. Returns the names
    removed. Nothing else is touched."""
    removed: list[str] = []
    prefix = f".{name}."
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        if not entry.name.startswith(prefix):
            continue
        match = _TEMP_RE.match(entry.name)
        if match is None or _pid_alive(int(match.group(1))):
            continue
        if entry.is_file(follow_symlinks=False):
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(entry.name)
        elif entry.is_dir(follow_symlinks=False):
            path = Path(entry.path)
            if read_marker(path) is not None:
                gone = remove_owned_folder(path)
            else:
                remove_unfinished_folder(path, known)
                gone = not path.exists()
            if gone:
                removed.append(entry.name)
    return removed


# --------------------------------------------------------------------------- publishing


def _make_parents(folder: Path) -> list[Path]:
    """mkdir -p ``folder``; return the folders made, deepest first (to undo on failure)."""
    made: list[Path] = []
    probe = folder
    while not probe.exists():
        made.append(probe)
        if probe == probe.parent:
            break
        probe = probe.parent
    folder.mkdir(parents=True, exist_ok=True)
    return made


def _undo_parents(made: list[Path]) -> None:
    for folder in made:
        try:
            folder.rmdir()
        except OSError:
            return


def _new_temp_folder(parent: Path, name: str) -> Path:
    """A new empty folder ``parent/.NAME.tmp-<pid>-<hex>`` with the usual permissions."""
    while True:
        folder = parent / temp_name(name, "tmp")
        try:
            folder.mkdir()
        except FileExistsError:
            continue
        return folder


def publish_owned_folder(
    out: Path,
    kind: str,
    fill: Callable[[Path], None],
    known: Iterable[str] = (),
    inputs: Iterable[Path | str | None] = (),
    marker: Mapping[str, Any] | None = None,
) -> Path:
    """Write a folder of ``kind`` atomically: ``fill(tmp)`` a temporary sibling, mark it (every
    file ``fill`` wrote, with its sha256), then give it the name ``out``.

    ``out`` must pass :func:`check_owned_folder` (again after ``fill``, in case something was
    put there meanwhile). An existing ``out`` is moved aside only after ``fill`` succeeded and
    then removed by name (:func:`remove_owned_folder`), never as a tree; on any error (full
    disk, interrupt) the temporary folder is removed and ``out`` is left as it was. Stale
    temporaries of dead processes beside ``out`` are removed first. ``known`` names the files
    ``fill`` may write (what an interrupted temporary folder is cleaned of).
    """
    out = check_owned_folder(Path(out), kind, inputs)
    parent = out.absolute().parent
    known = set(known)
    made = _make_parents(parent)
    remove_stale_temporaries(parent, out.name, known)
    tmp = _new_temp_folder(parent, out.name)
    old: Path | None = None
    try:
        fill(tmp)
        names = [p.name for p in tmp.iterdir() if p.name != MARKER]
        write_marker(tmp, kind, names, **dict(marker or {}))
        if out.exists():
            check_owned_folder(out, kind, inputs)
            old = parent / temp_name(out.name, "old")
            os.rename(out, old)
        try:
            os.rename(tmp, out)
        except BaseException:
            if old is not None:
                os.rename(old, out)
                old = None
            raise
    except BaseException:
        written = set(known)
        with contextlib.suppress(OSError):
            written |= {p.name for p in tmp.iterdir()}  # all written by fill, in our new folder
        remove_unfinished_folder(tmp, written)
        _undo_parents(made)
        raise
    if old is not None:
        remove_owned_folder(old)
    return out


def replace_file(path: Path | str, data: bytes, flag: str = "--out") -> Path:
    """Write ``data`` as ``path`` via a temporary sibling and a rename (mode from the umask).

    ``path`` must be missing or ours (:func:`check_owned_file`, checked again just before the
    rename); the file is recorded in its folder's marker when that folder is one of ours. An
    unwritable folder is an InputError; on any error the temporary file is removed.
    """
    path = check_owned_file(Path(path), flag=flag)
    remove_stale_temporaries(path.parent, path.name)
    tmp = path.with_name(temp_name(path.name, "tmp"))
    try:
        with open(tmp, "xb") as fh:
            fh.write(data)
        check_owned_file(path, flag=flag)
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(exc, OSError):
            raise InputError(f"{flag} {path}: cannot write there ({exc.strerror or exc})") from None
        raise
    add_to_marker(path)
    return path
