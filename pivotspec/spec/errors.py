"""Spec errors: every problem found in a spec, with where it is and what was expected.

Errors are collected, not raised one at a time, so that a user fixing a spec sees all of its
problems in one run. `SpecError` carries the whole list.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class Position:
    """A place in a YAML file: 1-based line and column."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


@dataclass(frozen=True)
class SpecIssue:
    """One problem of a spec: where, which field, the bad value and what was expected."""

    position: Position
    field: str
    message: str
    value: str | None = None

    def __str__(self) -> str:
        where = f"{self.position}: " if self.position else ""
        what = f"{self.field}: " if self.field else ""
        got = f" (got {self.value})" if self.value is not None else ""
        return f"{where}{what}{self.message}{got}"


@dataclass
class SpecError(Exception):
    """A spec could not be loaded; `issues` lists every problem found, in file order."""

    issues: list[SpecIssue] = field(default_factory=list)

    def __post_init__(self) -> None:
        super().__init__(str(self))

    def __str__(self) -> str:
        return "\n".join(str(i) for i in self.issues)


def path_str(path: tuple) -> str:
    """A field path as users write it in `show` output and sweeps: `object.rectangles[0].width`."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def short_value(value: object, limit: int = 60) -> str:
    """A bad value, cut to a readable length for a message."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def file_position(path: Path | str, line: int = 1, column: int = 1) -> Position:
    """A position in a file that has no finer location (empty file, unreadable bytes)."""
    return Position(str(path), line, column)
