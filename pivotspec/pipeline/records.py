"""What plan.json records of a pipeline's solves: the package versions and every stage's MPEC record."""

from __future__ import annotations

import dataclasses
import platform

from pivotspec.solve.mpec import MPECResult
from pivotspec.versions import package_versions

VERSIONED = (
    "pivotspec",
    "pyomo",
    "casadi",
    "numpy",
    "scipy",
    "cvxpy",
    "osqp",
    "clarabel",
    "highspy",
    "pydantic",
    "pybullet",
)


def versions() -> dict[str, str]:
    """Python and the versions of the packages results depend on."""
    return {"python": platform.python_version(), **package_versions(VERSIONED)}


def stage_record(name: str, r: MPECResult) -> dict:
    """What plan.json keeps of one MPEC solve."""
    return {
        "stage": name,
        "status": r.status,
        "message": r.message,
        "objective": r.objective,
        "backend": r.backend,
        "profile": r.profile.name,
        "iterations": r.iterations,
        "final_relaxation": r.final_relaxation,
        "compile_time": r.compile_time,
        "solve_time": r.solve_time,
        "history": [dataclasses.asdict(h) for h in r.history],
        "residuals": dataclasses.asdict(r.residuals),
        "tolerances": r.profile.tolerances.model_dump(),
    }


def plan_solver_record(stages: list[tuple[str, MPECResult]], final: MPECResult) -> dict:
    """plan.json's `solver`: the status of the `final` stage (the one whose point is the plan), the
    sums over the stages and every stage's record."""
    return {
        "status": final.status,
        "backend": final.backend,
        "profile": final.profile.name,
        "iterations": sum(r.iterations for _, r in stages),
        "compile_time": sum(r.compile_time for _, r in stages),
        "solve_time": sum(r.solve_time for _, r in stages),
        "stages": [stage_record(name, r) for name, r in stages],
    }
