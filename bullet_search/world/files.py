"""File modes of what the program writes through a temporary file.

``tempfile.mkstemp`` makes its file 0600 (private), so a file written that way and renamed
into place would keep mode 0600 while everything else the program writes is 0644 (0666 less
the umask, as ``open`` makes it). ``usual_mode`` gives the temporary file that mode first.
"""

from __future__ import annotations

import os
from pathlib import Path


def umask() -> int:
    """The process's umask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def usual_mode(path: str | Path) -> None:
    """Give ``path`` the mode a plain ``open(path, "w")`` would have given it."""
    os.chmod(path, 0o666 & ~umask())
