"""The pipeline with its check and its run directory: spec -> compile -> solve -> Plan -> check ->
run directory (`run`), and the one writer of a solved spec's run directory (`write_solved`).

Below the public API (pivotspec.api, which also calls batch, replay and report) so the batch and the
study, which `ps.batch` and the CLI call, can use it without an import up. The solver stack loads
inside `run`: importing this module loads no Pyomo, CasADi or CVXPY.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pivotspec.model import CERTIFICATE_FILE, PLAN_FILE, Certificate, Plan
from pivotspec.rundir import RUN_FILE, run_path, run_status, spec_yaml, write_run
from pivotspec.solve import load_profile
from pivotspec.spec import Spec

if TYPE_CHECKING:  # types only: the pipeline (Pyomo, CasADi) loads inside `run`
    from pivotspec.pipeline.solving import Solved

__all__ = ["Run", "run", "write_solved"]


@dataclass
class Run:
    """A finished compile-solve(-check): the plan, its certificate and where it was written.

    `path` is the run directory (None: not written); `solved` the plan with the problem and the MPEC
    results behind it; `certificate` the independent check (None: not checked).
    """

    path: Path | None
    solved: Solved
    certificate: Certificate | None

    @property
    def plan(self) -> Plan:
        """The plan (plan.json); after a failed solve, its last iterate with the failed status."""
        return self.solved.plan

    @property
    def solve_status(self) -> str:
        """The solver's status: `optimal`, or why there is no plan (`infeasible`, `failed`, `time_limit`)."""
        return self.solved.plan.status

    @property
    def status(self) -> str:
        """`optimal` (solved and, if checked, certified), `check_failed`, or the failed solve's status."""
        return run_status(self.solve_status, None if self.certificate is None else self.certificate.verdict)

    @property
    def certified(self) -> bool:
        """Whether the plan was checked and every check passed."""
        return self.certificate is not None and self.certificate.verdict == "certified"

    @property
    def margins(self) -> dict[str, float | None]:
        """The plan's worst cases over the margin knots K, by plan.json field, in SI units: eps_plus and
        eps_minus [N] (mass), r_plus and r_minus [m] (CoM), delta_plus and delta_minus [-] (friction),
        finger_margin [-], a joint box's size (docs/plan-format.md); None where the LP is infeasible."""
        return {field: worst.value for field, worst in self.plan.margins.worst.items()}


def run(
    spec: Spec,
    profile: str | None = None,
    out: Path | None = None,
    check: bool = True,
    time_limit: float | None = None,
    write: bool = True,
) -> Run:
    """Compile, solve and (by default) check `spec`; write its run directory atomically under `out`
    (None: the spec's output.dir) unless not `write` (`time_limit`: see `solve_spec`). The profile (a
    name in solvers/ or a YAML path) is resolved here, once, and solves and checks. A failed solve is
    a Run with its status (the CLI prints it; `solve` raises it)."""
    from pivotspec.pipeline.solving import solve_spec

    profile = profile or spec.solver
    prof = load_profile(profile)
    solved = solve_spec(spec, prof, time_limit)
    certificate = None
    if check:  # CVXPY and the LP solvers load only when a plan is checked
        from pivotspec.check import certify_plan

        certificate = certify_plan(solved.plan, prof)  # the profile solved with: a user's file is not in solvers/
    result = Run(None, solved, certificate)
    if write:
        result.path = write_solved(
            run_path(spec, profile, out), spec, profile, solved.plan, certificate, solved.wall_time
        )
    return result


def write_solved(path: Path, spec: Spec, profile: str, plan: Plan, certificate: Certificate | None, wall_time: float,
                 **extra: Any) -> Path:  # fmt: skip
    """Write a solved spec's run directory `path` atomically: spec.yaml, plan.json, certificate.json
    (if checked) and run.json (status, verdict, the profile's name, the solve's wall time [s] and
    `extra` fields); return where it went (`rundir.write_run`)."""
    verdict = None if certificate is None else certificate.verdict
    status = run_status(plan.status, verdict)
    record = {"complete": True, "status": status, "solve_status": plan.status, "verdict": verdict, "profile": profile,
              "wall_time": wall_time, **extra}  # fmt: skip
    files = {"spec.yaml": spec_yaml(spec), PLAN_FILE: plan.model_dump_json(indent=1)}
    if certificate is not None:
        files[CERTIFICATE_FILE] = certificate.model_dump_json(indent=1)
    files[RUN_FILE] = json.dumps(record, indent=1)
    return write_run(path, files, certified=status == "optimal" and certificate is not None)
