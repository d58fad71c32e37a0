"""Solving and certifying the shipped specs in worker processes (imported by conftest.py).

Each spec is solved once per test session; the two halves run in two processes because a solve
takes 1-25 s and the suite should stay within a few minutes on two cores.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from pivotspec.api import solve_spec
from pivotspec.check import SOLVERS, certify_plan
from pivotspec.solve import SolverProfile
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "specs").glob("*.yaml"))


def solve_and_certify(spec_path: str, profile_json: str, solvers: tuple[str, ...] = SOLVERS) -> tuple[str, str]:
    """(plan JSON, certificate JSON) of one spec file, solved with the given profile, its LPs
    re-solved with ``solvers``."""
    plan = solve_spec(load_spec(spec_path), SolverProfile.model_validate_json(profile_json)).plan
    return plan.model_dump_json(), certify_plan(plan, solvers=solvers).model_dump_json()


def solve_all(
    paths: list[Path], profile: SolverProfile, workers: int = 2, solvers: tuple[str, ...] = SOLVERS
) -> dict[str, tuple[str, str]]:
    """Spec stem -> (plan JSON, certificate JSON) for every path, ``workers`` processes in parallel."""
    # spawn, not fork: the parent has casadi/IPOPT and BLAS threads loaded
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {p.stem: pool.submit(solve_and_certify, str(p), profile.model_dump_json(), solvers) for p in paths}
        return {name: f.result() for name, f in futures.items()}
