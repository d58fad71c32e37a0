"""`certify_plan`: every check of a plan -> one `Certificate`; `write_certificate` writes it atomically."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

from pivotspec.model import Certificate, Plan, PlanInputError, plan_problem
from pivotspec.outputfiles import write_text_atomic
from pivotspec.solve import SolverProfile

from . import lp
from .executability import executability_checks
from .joint import joint_checks
from .margins import lp_checks, lp_table, mpec_checks, plan_margin_checks
from .residuals import plan_arrays, residual_checks
from .selection import selection_checks
from .tolerances import residual_tolerances

log = logging.getLogger(__name__)


def certify_plan(
    plan: Plan, profile: str | Path | SolverProfile | None = None, solvers: Sequence[str] = lp.SOLVERS
) -> Certificate:
    """Check ``plan`` independently of the solver that made it.

    Tolerances come from the solver profile ``profile``, a name in ``solvers/``, a YAML path or a profile
    (default: the one named in ``plan.solver["profile"]``, else "default"); LPs are re-solved with ``solvers``
    (CVXPY names, the first one is compared with every other). Verdict: ``certified`` iff no check fails
    (warnings do not fail). Raises `PlanInputError` for a plan that cannot be checked.
    """
    prob = plan_problem(plan, where=f"plan {plan.spec.get('name', '?')!r}")
    log.info("check: re-solving the lower-level LPs of %s", prob.name)
    name = profile or plan.solver.get("profile") or "default"
    try:
        tol = residual_tolerances(name)
    except (FileNotFoundError, ValueError) as exc:
        raise PlanInputError(f"plan {prob.name!r}", [f"solver profile {name!r}: {exc}"]) from None
    table = lp_table(plan, prob, solvers)
    checks = (
        residual_checks(plan, prob, tol)
        + lp_checks(table, solvers)
        + plan_margin_checks(plan, table, solvers)
        + mpec_checks(plan, table, solvers)
        + joint_checks(plan, prob, table, tol)
        + selection_checks(plan, prob)
    )
    executable = executability_checks(plan, prob, plan_arrays(plan), tol)
    failures = [c.line() for c in checks + executable if c.verdict == "fail"]
    # the status is recorded, not trusted; a plan its solver did not call optimal deserves a word
    status_warning = (
        []
        if plan.status == "optimal"
        else [f"plan status is {plan.status!r}, not 'optimal': the solver did not claim this plan"]
    )
    return Certificate(
        verdict="failed" if failures else "certified",
        plan=prob.name,
        plan_status=plan.status,
        plan_digest=plan.digest(),
        uncertainty=prob.uncertainty,
        profile=str(name),
        failures=failures,
        warnings=status_warning + [c.line() for c in checks + executable if c.verdict == "warn"],
        checks=checks,
        executability=executable,
        lp=table,
        solver_options={s.lower(): lp.SOLVER_OPTIONS[s] for s in solvers},
        versions=lp.solver_versions(),
    )


def write_certificate(cert: Certificate, path: Path | str) -> Path:
    """Write certificate.json atomically (temporary file in the same folder, then os.replace), with
    the umask's mode (0644 by default)."""
    return write_text_atomic(path, cert.model_dump_json(indent=1))
