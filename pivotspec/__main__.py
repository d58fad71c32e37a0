"""`python -m pivotspec` is the `pivotspec` command."""

from pivotspec.launch import main

main()
