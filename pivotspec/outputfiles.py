"""Atomic writes of result files with the modes a user's umask asks for (a leaf).

`tempfile.mkstemp` and `mkdtemp` create 0600 files and 0700 folders (private temporaries); a
result renamed into place from them would keep those modes. Results get the modes `open` and
`mkdir` would give them instead: 0666 and 0777 less the umask (0644 and 0755 by default).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def umask_mode(directory: bool) -> int:
    """The mode a new file (or folder) gets under the current umask."""
    mask = os.umask(0)
    os.umask(mask)
    return (0o777 if directory else 0o666) & ~mask


def write_text_atomic(path: Path | str, text: str) -> Path:
    """Write `path` through a temporary file in the same folder and `os.replace`: never half-written."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, umask_mode(directory=False))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def folder_problem(folder: Path | str) -> str | None:
    """Why `folder` could not be created or written, or None if it could; nothing is created."""
    folder = Path(folder)
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        return f"cannot create it ({existing} is not a folder)"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"{existing} is not writable"
    return None
