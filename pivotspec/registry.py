"""The one registry mechanism of pivotspec's extension points: uncertainty kinds
(`spec/uncertainty/`), shapes (`spec/shapes/`) and fingers (`replay/fingers/`) each keep a
`Registry` of their entries by name, in registration order (the order of every table and message).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

T = TypeVar("T")


class Registry(Generic[T]):
    """Entries by name, in registration order. `what` names an entry in messages ("finger");
    `missing` is the exception an unknown name raises (KeyError or ValueError, as its callers expect);
    `listeners` are called after every change (the spec rebuilds its union of shapes)."""

    def __init__(self, what: str, missing: type[Exception] = KeyError) -> None:
        self.what, self.missing = what, missing
        self._entries: dict[str, T] = {}
        self.listeners: list[Callable[[], None]] = []

    def add(self, name: str, entry: T) -> None:
        """Register `entry` as `name`; ValueError if the name is taken (a name is registered once)."""
        if name in self._entries:
            raise ValueError(f"{self.what} {name!r} is already registered")
        self._entries[name] = entry
        self._changed()

    def remove(self, name: str) -> None:
        """Forget `name` (tests that register an entry of their own clean up with it)."""
        del self._entries[name]
        self._changed()

    def get(self, name: str) -> T:
        """The entry `name`; `missing` naming the registered ones otherwise."""
        try:
            return self._entries[name]
        except KeyError:
            raise self.missing(f"unknown {self.what} {name!r}; registered: {', '.join(self._entries)}") from None

    def names(self) -> tuple[str, ...]:
        return tuple(self._entries)

    def entries(self) -> tuple[T, ...]:
        return tuple(self._entries.values())

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def _changed(self) -> None:
        for listener in self.listeners:
            listener()
