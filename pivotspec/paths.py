"""Where the package's declarative files live (a leaf module).

The solver profiles ship inside the package (`pivotspec/solvers/*.yaml`, package data), so an
installed pivotspec finds them wherever it runs; the repository's top-level `solvers` is a link
to that folder.
"""

from pathlib import Path

#: Solver profiles shipped with the package.
PROFILE_DIR = Path(__file__).resolve().parent / "solvers"
