"""MacMPEC problems, written by hand from their mathematics, solved by every available backend."""

import pytest
from mpec_support import BACKENDS, assert_literature  # first: it puts benchmarks/ (mpec_problems) on sys.path

# isort: split
from mpec_problems import MPECS

from pivotspec.solve import solve_mpec


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("problem", MPECS, ids=lambda p: p.name)
def test_macmpec_optimum(problem, backend):
    model = problem.build().model
    result = solve_mpec(model, "default", backend=backend)
    assert_literature(problem, model, result, backend)
    assert result.residuals.max_complementarity <= result.profile.tolerances.complementarity
    assert [h.eps for h in result.history][:2] == pytest.approx([0.1, 0.01])
