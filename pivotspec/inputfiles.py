"""Bounded, typed reads of input files (specs and their bases, plan.json, certificates, replay
trials, solver profiles): a leaf.

An input file must be a regular file (not a directory, a device such as /dev/zero, a FIFO or a
socket) and at most a fixed size; at most `cap` + 1 bytes are ever read, so a hostile or mistaken
path cannot make pivotspec allocate more memory than the cap, or block on a pipe.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any

#: what a non-regular file is called in messages
_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISSOCK, "a socket"),
)


class InputFileError(ValueError):
    """An input file that cannot be read as one: missing, not a regular file, too large, unreadable."""


class InputProblems(Exception):
    """Input that cannot be used: `where` (a path or a name) and `problems`, one human-readable line each."""

    def __init__(self, where: str, problems: list[str]):
        self.where = where
        self.problems = problems
        super().__init__(f"{where}: " + "; ".join(problems))


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def read_bytes_bounded(path: Path | str, cap: int, what: str = "file") -> bytes:
    """The bytes of the regular file `path`, at most `cap` of them, or `InputFileError` saying why not.

    The file is opened without blocking (a FIFO with no writer would otherwise hang the open)
    and its type is checked on the open descriptor, so it cannot be swapped in between.
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise InputFileError("file not found") from None
    except OSError as exc:
        raise InputFileError(f"cannot read file: {exc.strerror}") from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise InputFileError(f"is {_kind(mode)}; expected a regular {what}")
        os.set_blocking(fd, True)
        chunks, size = [], 0
        while size <= cap:
            chunk = os.read(fd, cap + 1 - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise InputFileError(f"cannot read file: {exc.strerror}") from None
    finally:
        os.close(fd)
    if size > cap:
        raise InputFileError(f"file is larger than {cap} bytes, the limit for a {what}")
    return b"".join(chunks)


def read_text_bounded(path: Path | str, cap: int, what: str = "file") -> str:
    """The UTF-8 text of the regular file `path`, at most `cap` bytes (`read_bytes_bounded`)."""
    try:
        return read_bytes_bounded(path, cap, what).decode("utf-8")
    except UnicodeDecodeError:
        raise InputFileError(f"is not UTF-8 text; expected a {what}") from None


def parse_json(text: str) -> Any:
    """JSON text as data, or `InputFileError` naming the line and column of the defect."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputFileError(
            f"not valid JSON (truncated or hand-edited?): {exc.msg} at line {exc.lineno} column {exc.colno}"
        ) from None
    except RecursionError:  # arrays or objects nested thousands deep: no file pivotspec writes
        raise InputFileError("not valid JSON for pivotspec: nested too deeply to read") from None


def read_json_bounded(path: Path | str, cap: int, what: str = "file") -> Any:
    """The JSON data of the regular file `path`, at most `cap` bytes; `InputFileError` saying why not."""
    return parse_json(read_text_bounded(path, cap, what))
