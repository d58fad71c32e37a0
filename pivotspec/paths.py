"""Where the package's declarative files live (a leaf module).

The solver profiles ship inside the package (`pivotspec/solvers/*.yaml`, package data), so an
installed pivotspec finds them wherever it runs; the repository's top-level `solvers` is a link
to that folder. The other way round, `pivotspec/specs` is a link to the repository's `specs`, of
which the study's default sweeps and the files they extend are package data (pyproject.toml):
they ship as the repository's files, so `extends: ../base/gear1.yaml` resolves as in the source tree.
"""

from pathlib import Path

#: Solver profiles shipped with the package.
PROFILE_DIR = Path(__file__).resolve().parent / "solvers"
#: The shipped specs the package carries (the study's default sweeps and their bases).
SPEC_DIR = Path(__file__).resolve().parent / "specs"


def shipped_profile(name: str) -> Path | None:
    """The shipped solver profile `name` (``pivotspec/solvers/<name>.yaml``), None if there is none.
    A name no file system takes (too long, a NUL byte) names none: is_file() raises for it."""
    path = PROFILE_DIR / f"{name}.yaml"
    try:
        return path if path.is_file() else None
    except (OSError, ValueError):
        return None


def known_profiles() -> str:
    """The names of the shipped solver profiles, sorted and comma-separated (for error messages)."""
    return ", ".join(sorted(p.stem for p in PROFILE_DIR.glob("*.yaml")))


def unknown_profile(name: str) -> str:
    """The error of a profile name that names no shipped profile, listing the shipped ones."""
    return f"no solver profile {name!r} in {PROFILE_DIR} (known: {known_profiles()})"
