"""`python -m pivotspec` is the `pivotspec` command."""

from pivotspec.cli import main

main()
