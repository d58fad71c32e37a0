"""Shared setup of the MPEC engine tests: the problem library path, the available backends,
tolerances and the literature assertion (a module, not conftest.py, so imports are unambiguous)."""

import sys
from pathlib import Path

import pyomo.environ as pe
import pytest

# The problem library lives with the benchmark so both use the same problems.
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from pivotspec.solve.backends import find_ampl_ipopt

AMPL = find_ampl_ipopt()
BACKENDS = [
    "nl",
    "translator",
    pytest.param(
        "ampl",
        marks=pytest.mark.skipif(
            AMPL is None,
            reason="no AMPL ipopt executable (set PIVOTSPEC_IPOPT or put an ASL ipopt on PATH)",
        ),
    ),
]


def objective_tol(reference: float) -> float:
    """1e-6 relative, on a scale of at least 1 (several optima are 0)."""
    return 1e-6 * max(1.0, abs(reference))


#: At a degenerate MPEC solution the objective is flat to second order in the degenerate
#: directions, so IPOPT's tol = 1e-8 pins the point only to about sqrt(1e-8) = 1e-4.
SOLUTION_TOL = 1e-4


def assert_literature(problem, model, result, backend):
    """Status, backend, objective and solution against the problem's literature values."""
    assert result.status == "optimal", result.message
    assert result.backend == backend
    assert abs(result.objective - problem.objective) <= objective_tol(problem.objective), (
        result.objective,
        problem.objective,
    )
    values = {name: pe.value(model.find_component(name)) for name in problem.solution}
    errors = [max(abs(values[k] - v) for k, v in sol.items()) for sol in problem.solutions()]
    assert min(errors) <= SOLUTION_TOL, (values, problem.solutions())
