"""The public pipeline: spec -> compile -> solve -> Plan -> check -> run directory.

`solve_spec` is the chain of stages (pivotspec.pipeline); `run` adds the check and writes the run
directory.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from pivotspec.model import CERTIFICATE_FILE, PLAN_FILE, Certificate, Plan
from pivotspec.pipeline.solving import Solved, solve_spec
from pivotspec.rundir import RUN_FILE, run_path, run_status, spec_yaml, write_run
from pivotspec.solve import load_profile
from pivotspec.spec import Spec

__all__ = ["Run", "Solved", "run", "solve_spec", "write_solved"]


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
    result.path = write_solved(result.path, spec, profile, solved.plan, certificate, solved.wall_time)
    return result


def write_solved(path: Path, spec: Spec, profile: str, plan: Plan, certificate: Certificate | None, wall_time: float,
                 **extra) -> Path:  # fmt: skip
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
