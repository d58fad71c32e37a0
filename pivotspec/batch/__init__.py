"""Batches: many specs and sweeps through the pipeline on Dask (local processes or an existing cluster).

`run_batch` expands and validates every spec first, runs each variant in warm worker processes
(`pivotspec.batch.resolve`: one compiled Planner per problem structure, re-solved per variant, or
`pivotspec.api`'s own path where a Planner cannot express it), isolates failures (a raise, a time-out, a killed solver
is a row), resumes from complete run directories, and writes `summary.csv` and `summary.json` (docs/batch.md).
"""

from .runner import BatchInterrupted, BatchResult, run_batch
from .summary import CSV_FILE, JSON_FILE, margin_columns, summary_table
from .variants import BatchInputError, Variant, load_variants

__all__ = [
    "CSV_FILE",
    "JSON_FILE",
    "BatchInputError",
    "BatchInterrupted",
    "BatchResult",
    "Variant",
    "load_variants",
    "margin_columns",
    "run_batch",
    "summary_table",
]
