"""Installed versions of the packages a result depends on (recorded in plans and certificates)."""

from __future__ import annotations

import functools
from importlib import metadata


def package_versions(names: tuple[str, ...]) -> dict[str, str]:
    """Distribution name -> installed version, or "not installed" (a new dict each call)."""
    return dict(_versions(names))


@functools.cache  # installed packages do not change in a process; a Planner asks every re-solve
def _versions(names: tuple[str, ...]) -> dict[str, str]:
    found = {}
    for name in names:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "not installed"
    return found
