"""The public pipeline: spec -> compile -> solve -> Plan -> check -> run directory.

`solve_spec` is the chain of stages (pivotspec.pipeline); `run` adds the check and writes the run
directory.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from pivotspec.model import CERTIFICATE_FILE, PLAN_FILE, Certificate
from pivotspec.pipeline.solving import Solved, solve_spec
from pivotspec.rundir import RUN_FILE, run_path, run_status, spec_yaml, write_run
from pivotspec.solve import load_profile
from pivotspec.spec import Spec

__all__ = ["Run", "Solved", "run", "solve_spec"]


@dataclass
class Run:
    """A finished compile-solve(-check): where it was written and what it holds."""

    path: Path
    solved: Solved
    certificate: Certificate | None

    @property
    def status(self) -> str:
        """`optimal` (solved and, if checked, certified), `check_failed`, or the failed solve's status."""
        return run_status(self.solved.plan.status, None if self.certificate is None else self.certificate.verdict)


def run(spec: Spec, profile: str | None = None, out: Path | None = None, check: bool = True, time_limit: float | None = None) -> Run:
    """Compile, solve and (by default) check `spec`; write its run directory atomically (`time_limit`: see `solve_spec`).
    The profile (a name in solvers/ or a YAML path) is resolved here, once, and solves and checks."""
    profile = profile or spec.solver
    prof = load_profile(profile)
    solved = solve_spec(spec, prof, time_limit)
    certificate = None
    if check:  # CVXPY and the LP solvers load only when a plan is checked
        from pivotspec.check import certify_plan

        certificate = certify_plan(solved.plan, prof)  # the profile solved with: a user's file is not in solvers/
    result = Run(run_path(spec, profile, out), solved, certificate)
    record = {
        "complete": True,
        "status": result.status,
        "solve_status": solved.plan.status,
        "verdict": None if certificate is None else certificate.verdict,
        "profile": profile,
        "wall_time": solved.wall_time,
    }
    files = {"spec.yaml": spec_yaml(spec), PLAN_FILE: solved.plan.model_dump_json(indent=1)}
    if certificate is not None:
        files[CERTIFICATE_FILE] = certificate.model_dump_json(indent=1)
    files[RUN_FILE] = json.dumps(record, indent=1)
    result.path = write_run(result.path, files, certified=result.status == "optimal" and certificate is not None)
    return result
