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
