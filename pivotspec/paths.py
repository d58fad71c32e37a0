"""Where the repository's declarative files live, relative to the package (a leaf module)."""

from pathlib import Path

#: Solver profiles shipped with the repository (`<repo>/solvers/*.yaml`).
PROFILE_DIR = Path(__file__).resolve().parents[1] / "solvers"
