"""Independent re-solve of one-dimensional lower-level LPs with CVXPY and several solvers.

An LP here is ``maximise y s.t. a_j y <= b_j`` (rows from the registered kinds' ``rows``, the shared
physics; non-negativity is one of the rows, so y itself is a free variable). The LPs of one kind
and direction at every knot are solved as one stacked problem (`solve_lps`), an ill-posed one
alone (`solve_lp`). Each row count (stacked: and knot count) gets one parametrised CVXPY problem
(DPP), so the next LPs only change parameter values. A problem also remembers only the last
solver it was compiled for, so each solver gets its own: alternating solvers on one problem would
canonicalise it again at every solve. Statuses are CVXPY's (``optimal``, ``infeasible``,
``unbounded``, ``*_inaccurate``, ``user_limit``) plus ``solver_error``; an infeasible or unbounded
LP never has a value.
"""

from __future__ import annotations

import copy
import sys
import threading
import warnings
from collections.abc import Sequence
from importlib import metadata
from typing import TYPE_CHECKING

import numpy as np

from pivotspec import mechanics
from pivotspec.model import LPSolve
from pivotspec.versions import package_versions


def _import_cvxpy():
    """CVXPY, imported without Pyomo's post-import hook on SciPy.

    In a process that has Pyomo (compile-solve, a batch's solver), the first import of SciPy, which
    is CVXPY's, makes Pyomo import scipy.stats, .spatial and .integrate, which nothing here uses:
    170 modules and most of the check's import time (docs/solve-benchmark.md). The hook is put
    back afterwards, so Pyomo still loads them the first time it asks for SciPy itself.
    """
    finder = getattr(sys.modules.get("pyomo.common.dependencies"), "DeferredImportCallbackFinder", None)
    hooks = getattr(finder, "_callbacks", {})
    held = hooks.pop("scipy", None)
    try:
        import cvxpy
    finally:
        if held is not None:
            hooks["scipy"] = held
    return cvxpy


if TYPE_CHECKING:  # the module _import_cvxpy returns, for the checker: annotations name its classes
    import cvxpy as cp
else:
    cp = _import_cvxpy()

#: The solvers and their settings, by our name (the certificate's key, lower-cased). OSQP is a
#: first-order QP method: an LP is a QP with P = 0; tight eps with polishing (an active-set
#: refinement) gives vertex accuracy, and its infeasibility certificates are mapped to CVXPY's
#: statuses. Its default rho update interval is timed from the setup time, which on these tiny
#: problems is noise: some CoM LPs then stall at max_iter with a dual residual of 1
#: (docs/certificate.md), a fixed interval converges in a few hundred iterations and makes the
#: result deterministic. Clarabel is an interior-point method, HiGHS a simplex code (its serial
#: dual simplex, one thread, through CVXPY's own HiGHS interface: about twice as fast per LP as
#: SciPy's `linprog`, docs/solve-benchmark.md; with the pinned cvxpy>=1.9 and highspy>=1.16 HiGHS
#: prints no banner to file descriptor 1, which older pairs did when the first instance was made).
_POLISH = "polishing" if int(metadata.version("osqp").split(".")[0]) >= 1 else "polish"  # renamed in OSQP 1.0
SOLVER_OPTIONS: dict[str, dict] = {
    "OSQP": {"eps_abs": 1e-10, "eps_rel": 1e-10, _POLISH: True, "max_iter": 200_000, "adaptive_rho_interval": 25},
    # 1e-10, not tighter: at the degenerate vertices a bilevel optimum creates (two rows active at
    # once, e.g. the cap and contact A), 1e-11 and 1e-12 end "almost solved" (optimal_inaccurate)
    "CLARABEL": {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10},
    "HIGHS": {"highs_options": {"solver": "simplex", "simplex_strategy": 1, "threads": 1}},
}
SOLVERS = tuple(SOLVER_OPTIONS)
CVXPY_SOLVER = {"OSQP": "OSQP", "CLARABEL": "CLARABEL", "HIGHS": "HIGHS"}
OPTIMAL = "optimal"

#: Python distributions whose versions a certificate records.
VERSIONED = ("cvxpy", "osqp", "clarabel", "highspy", "numpy")


def closed_form(value: float) -> LPSolve:
    """A closed-form optimum as an LP outcome: nan means infeasible, inf unbounded (mechanics' convention)."""
    if np.isnan(value):
        return LPSolve(status="infeasible", value=None)
    if np.isinf(value):
        return LPSolve(status="unbounded", value=None)
    return LPSolve(status=OPTIMAL, value=float(value))


# an inaccurate solution is reported by its status instead; one filter set at import, since
# warnings.catch_warnings around each solve is not thread-safe
warnings.filterwarnings("ignore", message="Solution may be inaccurate", category=UserWarning)
_local = threading.local()  # one set of CVXPY problems per thread: a solve mutates its problem


def _cached(key: tuple, build) -> tuple:
    """This thread's CVXPY problem for ``key``, built by ``build()`` the first time (DPP: later solves
    only set parameter values, no canonicalisation)."""
    cache = _local.__dict__.setdefault("problems", {})
    if key not in cache:
        cache[key] = build()
    return cache[key]


def _parametrised(m: int, solver: str) -> tuple[cp.Problem, cp.Parameter, cp.Parameter, cp.Variable]:
    """max y s.t. a * y <= b with m rows, a and b parameters (built once per row count, solver and thread)."""

    def build():
        a, b, y = cp.Parameter(m), cp.Parameter(m), cp.Variable()
        return cp.Problem(cp.Maximize(y), [cp.multiply(a, y) <= b]), a, b, y

    return _cached((m, solver), build)


def _stacked(m: int, n: int, solver: str) -> tuple[cp.Problem, list[cp.Parameter], list[cp.Parameter], cp.Variable]:
    """max sum_k y_k s.t. a_jk * y_k <= b_jk for rows j < m and blocks k < n; a_j, b_j parameters of
    shape n (built once per row count, block count, solver and thread)."""

    def build():
        a, b, y = [cp.Parameter(n) for _ in range(m)], [cp.Parameter(n) for _ in range(m)], cp.Variable(n)
        rows = [cp.multiply(a_j, y) <= b_j for a_j, b_j in zip(a, b)]
        return cp.Problem(cp.Maximize(cp.sum(y)), rows), a, b, y

    return _cached(("stacked", m, n, solver), build)


def _run(problem: cp.Problem, solver: str) -> bool:
    """Solve ``problem`` with ``solver``'s settings; False if the solver failed (no status to read)."""
    try:
        # a copy: CVXPY's interfaces pop entries of the options they are given; no warm start,
        # so each LP is solved from scratch and its outcome does not depend on the one before
        problem.solve(solver=CVXPY_SOLVER[solver], warm_start=False, **copy.deepcopy(SOLVER_OPTIONS[solver]))
    except (cp.error.SolverError, ValueError):  # ValueError: CVXPY cannot read the solver's answer
        return False  # (HiGHS's UNKNOWN status on rows of 1e308 N)
    return True


def _iterations(stats) -> int | None:
    return None if stats is None or stats.num_iters is None else int(stats.num_iters)


def solve_lp(rows: Sequence[mechanics.Row], solver: str) -> LPSolve:
    """Solve ``max y s.t. a_j y <= b_j`` (float rows) with the solver ``solver`` (a key of SOLVER_OPTIONS).

    Thread-safe: each thread solves its own CVXPY problems."""
    problem, a, b, y = _parametrised(len(rows), solver)
    a.value = np.array([float(r.a) for r in rows])
    b.value = np.array([float(r.b) for r in rows])
    if not _run(problem, solver):
        return LPSolve(status="solver_error", value=None)
    stats = problem.solver_stats
    value = float(y.value) if problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) and y.value is not None else None
    return LPSolve(
        status=str(problem.status), value=value, iterations=_iterations(stats), polished=_polished(solver, stats)
    )


def solve_lps(lps: Sequence[Sequence[mechanics.Row]], solver: str) -> list[LPSolve]:
    """Solve LPs ``max y s.t. a_j y <= b_j`` of one row count m: one outcome per LP, as `solve_lp` gives.

    The LPs are separable, so the well-posed ones are solved as ONE stacked problem (model.md 3.3:
    the LP of every knot in K at once), max sum_k y_k s.t. a_jk y_k <= b_jk, whose block k has LP
    k's optimum: one solve instead of one per LP. An infeasible or unbounded LP would make the whole
    stack infeasible or unbounded, so `mechanics.lp1d_max` sorts them out first and they are solved
    alone. The closed form only routes, it decides no outcome: if the stack is not ``optimal`` (a
    routing mistake, or no convergence), each of its LPs is solved alone, so every status stays
    CVXPY's. The stack's iteration count and OSQP polish flag are recorded on each of its LPs.
    Thread-safe like `solve_lp`.
    """
    if not lps:
        return []
    a, b = (np.array([[float(getattr(r, f)) for r in rows] for rows in lps]).T for f in "ab")  # (m, |lps|)
    well = np.flatnonzero(np.isfinite(np.atleast_1d(mechanics.lp1d_max([mechanics.Row(*ab, "") for ab in zip(a, b)]))))
    stacked = dict(zip(well.tolist(), _solve_stacked(a[:, well], b[:, well], solver)))
    return [stacked.get(k) or solve_lp(rows, solver) for k, rows in enumerate(lps)]


def _solve_stacked(a: np.ndarray, b: np.ndarray, solver: str) -> list[LPSolve | None]:
    """Block k's outcome of the stacked problem with rows a[j, k] y_k <= b[j, k] (unit of y); all
    None unless the stack is ``optimal`` (each LP then has to be solved alone for its own status)."""
    m, n = a.shape
    if n == 0:
        return []
    problem, a_par, b_par, y = _stacked(m, n, solver)
    if solver == "OSQP":
        # OSQP is first-order: one rho for every block converges at the pace of the worst-scaled
        # one (gear1-bilevel-mass's "+" mass stack: 137,550 iterations, 0.27 s). Each row divided by
        # max(|a|, |b|) (an exact rewrite of the same LP) takes 8,250 (19 ms); the values move by at
        # most 2.6e-10 N against the rows as given (docs/solve-benchmark.md, "The check, stacked")
        norm = np.maximum(np.abs(a), np.abs(b))
        norm[norm == 0.0] = 1.0
        a, b = a / norm, b / norm
    for par, value in zip(a_par + b_par, [*a, *b]):
        par.value = value
    if not _run(problem, solver) or problem.status != cp.OPTIMAL or y.value is None:
        return [None] * n
    stats = problem.solver_stats
    iters, polished = _iterations(stats), _polished(solver, stats)
    return [LPSolve(status=OPTIMAL, value=float(v), iterations=iters, polished=polished) for v in y.value]


def _polished(solver: str, stats) -> bool | None:
    """OSQP's polish outcome (status_polish 1 = success); None for other solvers."""
    info = getattr(getattr(stats, "extra_stats", None), "info", None)
    return None if solver != "OSQP" or info is None else bool(getattr(info, "status_polish", 0) == 1)


def solver_versions() -> dict[str, str]:
    """Versions of CVXPY and the LP solvers behind a certificate."""
    return package_versions(VERSIONED)
