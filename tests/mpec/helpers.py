"""Assertions shared by the MPEC test modules."""

import pyomo.environ as pe

from conftest import SOLUTION_TOL, objective_tol


def assert_literature(problem, model, result, backend):
    """Status, backend, objective and solution against the problem's literature values."""
    assert result.status == "optimal", result.message
    assert result.backend == backend
    assert abs(result.objective - problem.objective) <= objective_tol(problem.objective), (
        result.objective, problem.objective)
    values = {name: pe.value(model.find_component(name)) for name in problem.solution}
    errors = [max(abs(values[k] - v) for k, v in sol.items()) for sol in problem.solutions()]
    assert min(errors) <= SOLUTION_TOL, (values, problem.solutions())
