"""Atomic writes of result files with the modes a user's umask asks for (a leaf).

`tempfile.mkstemp` and `mkdtemp` create 0600 files and 0700 folders (private temporaries); a
result renamed into place from them would keep those modes. Results get the modes `open` and
`mkdir` would give them instead: 0666 and 0777 less the umask (0644 and 0755 by default).
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from pathlib import Path


def umask_mode(directory: bool) -> int:
    """The mode a new file (or folder) gets under the current umask."""
    mask = os.umask(0)
    os.umask(mask)
    return (0o777 if directory else 0o666) & ~mask


def not_replaceable(path: Path | str) -> str | None:
    """Why a result may not be renamed onto `path` (None: it may): `os.replace` would swap a
    device, a FIFO, a socket, a folder or a symbolic link for a regular file (run as root, an
    audit turned /dev/null into a file), so only a regular file or a new name is replaced."""
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return None
    except OSError as exc:
        return exc.strerror or str(exc)
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISLNK(mode):
        return "is a symbolic link; expected a regular file or a new file name"
    if stat.S_ISDIR(mode):
        return "is a folder; expected a file name"
    return "is not a regular file (a device, FIFO or socket); expected a regular file or a new file name"


def replace_into(tmp: Path | str, path: Path | str) -> None:
    """`os.replace(tmp, path)` unless `path` is not replaceable (`not_replaceable`): then OSError."""
    why = not_replaceable(path)
    if why:
        raise OSError(errno.EEXIST, why, str(path))
    os.replace(tmp, path)


def write_bytes_atomic(path: Path | str, data: bytes) -> Path:
    """Write `path` through a temporary file in the same folder and a rename: never half-written."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, umask_mode(directory=False))
        replace_into(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text_atomic(path: Path | str, text: str) -> Path:
    """`write_bytes_atomic` of `text` in UTF-8."""
    return write_bytes_atomic(path, text.encode("utf-8"))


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
