"""Reading a plan.json and rebuilding the task it claims to solve, with clear input errors (the
checker, the report and the replay read plans through it).

Everything that makes a plan *uncheckable* (a missing file, broken JSON, wrong types, missing keys,
arrays whose lengths disagree with the spec's horizon, non-finite numbers) is a `PlanInputError`
listing every problem found; everything that makes a checkable plan *wrong* is a failed check of
the certificate instead.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel, ValidationError

from pivotspec.inputfiles import InputFileError, InputProblems, parse_json, read_text_bounded
from pivotspec.spec import Spec
from pivotspec.spec.physical import resolve
from pivotspec.spec.uncertainty import uncertainty_sets

from .plan import PLAN_FILE, Plan
from .problem import Problem, problem_from_spec

M = TypeVar("M", bound=BaseModel)
#: plan.json read cap: a horizon-60 plan is 48 kB, so a horizon-2000 one about 2 MB; 64 MiB leaves room for
#: hand-made ones
MAX_PLAN_BYTES = 64 << 20


class PlanInputError(InputProblems):
    """A plan that cannot be checked; ``problems`` holds one human-readable line per defect."""


def plan_path(path: Path) -> Path:
    """The plan.json of a run directory, or the given file itself."""
    if path.is_dir():
        candidate = path / PLAN_FILE
        if not os.path.lexists(candidate):  # one that is not a regular file is refused by its read, by name
            raise PlanInputError(str(path), [f"run directory has no {PLAN_FILE}"])
        return candidate
    if not path.exists():
        raise PlanInputError(str(path), ["no such file or directory"])
    return path


def _loc(loc: tuple) -> str:
    """A pydantic error location as a field path: knots.theta[3]."""
    text = ""
    for part in loc:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "(top level)"


def _validation_lines(exc: ValidationError, prefix: str = "") -> list[str]:
    lines = []
    for e in exc.errors():
        got = "" if e["type"] == "missing" else f" (got {str(e.get('input'))[:40]!r})"
        lines.append(f"{prefix}{_loc(e['loc'])}: {e['msg']}{got}")
    return lines


def read_model(path: Path, model: type[M]) -> M:
    """Parse and type-check a JSON file as the pydantic `model` (strict types: a number written as a
    string is an error); PlanInputError naming the file and every defect."""
    try:
        text = read_text_bounded(path, MAX_PLAN_BYTES, path.name)
    except InputFileError as exc:
        raise PlanInputError(str(path), [f"cannot read: {exc}"]) from None
    try:
        data = parse_json(text)
    except InputFileError as exc:
        raise PlanInputError(str(path), [str(exc)]) from None
    if not isinstance(data, dict):
        raise PlanInputError(str(path), [f"expected a JSON object, got {type(data).__name__}"])
    expected = model.model_fields["format"].default if "format" in model.model_fields else None
    if expected and data.get("format", expected) != expected:  # another format's fields may mean other things
        raise PlanInputError(
            str(path), [f"format {data['format']!r} is not {expected!r}, the only format of this file pivotspec reads"]
        )
    try:
        return model.model_validate_json(text, strict=True)
    except ValidationError as exc:
        raise PlanInputError(str(path), _validation_lines(exc)) from None


def read_plan(path: Path) -> Plan:
    """Parse and type-check a plan.json."""
    return read_model(path, Plan)


def load_plan(path: Path | str) -> tuple[Plan, Path]:
    """The Plan of a run directory or plan file, and the file it was read from."""
    file = plan_path(Path(path))
    return read_plan(file), file


def _length_problems(plan: Plan, prob: Problem) -> list[str]:
    """Array lengths that disagree with N + 1 knots, N intervals and the margin knots K."""
    n_knots, n_int, K = prob.N + 1, prob.N, list(prob.margin_knots)
    expect = {f"knots.{name}": n_knots for name in type(plan.knots).model_fields}
    expect |= {f"intervals.{name}": n_int for name in type(plan.intervals).model_fields}
    expect |= {f"margins.{m.field}": len(K) for u in uncertainty_sets() for m in u.margins}
    expect["margins.eps_cap_active"] = len(K)
    problems = []
    for field, n in expect.items():
        group, name = field.split(".")
        got = len(getattr(getattr(plan, group), name))
        if got != n:
            problems.append(f"{field} has {got} entries, expected {n} (horizon N = {prob.N}, K = {K[0]}..{K[-1]})")
    if plan.margins.knots != K:
        problems.append(f"margins.knots {plan.margins.knots[:5]}... is not the spec's margin knots {K[0]}..{K[-1]}")
    missing = [m.field for u in uncertainty_sets() for m in u.margins if m.field not in plan.margins.worst]
    if missing:
        problems.append(f"margins.worst lacks {', '.join(missing)}")
    for side in ("y_plus", "y_minus"):
        if side in plan.mpec and (not isinstance(plan.mpec[side], list) or len(plan.mpec[side]) != len(K)):
            problems.append(f"mpec.{side} must be a list of {len(K)} numbers (one per margin knot)")
    return problems


def _finite_problems(plan: Plan) -> list[str]:
    """Non-finite trajectory numbers (NaN or inf written into the JSON)."""
    problems = []
    for group in (plan.knots, plan.intervals):
        for name in type(group).model_fields:
            for k, v in enumerate(getattr(group, name)):
                if not all(math.isfinite(x) for x in (v if isinstance(v, tuple) else (v,))):
                    problems.append(f"{name}[{k}] is not a finite number ({v})")
    return problems


def _mpec_problems(plan: Plan, prob: Problem) -> list[str]:
    """The MPEC's own values, when present, must be numbers (null only for an unsolved value) and
    belong to the spec's uncertainty type and reformulation."""
    problems = []
    for name, expected in (("uncertainty", prob.uncertainty), ("reformulation", prob.reformulation)):
        if name in plan.mpec and plan.mpec[name] != expected:
            problems.append(f"mpec.{name} is {plan.mpec[name]!r} but the spec says {expected!r}")
    for name in ("t_plus", "t_minus"):
        v = plan.mpec.get(name)
        if name in plan.mpec and v is not None and not (isinstance(v, (int, float)) and not isinstance(v, bool)):
            problems.append(f"mpec.{name} must be a number or null, got {v!r}")
    for name in ("y_plus", "y_minus"):
        for k, v in enumerate(plan.mpec.get(name) or []):
            if v is not None and not (isinstance(v, (int, float)) and not isinstance(v, bool)):
                problems.append(f"mpec.{name}[{k}] must be a number or null, got {v!r}")
    return problems


def plan_task(plan: Plan, where: str = "plan") -> tuple[Spec, Problem]:
    """The task a plan claims to solve: its resolved spec and the Problem rebuilt from it, after
    checking the plan's arrays fit it (PlanInputError listing every defect, named by `where`).

    The one reader of a plan's task for every stage (the check, the report, the replay and the MPC's
    Planner). The spec goes through the loader's physical validation and default filling (a no-op
    on the resolved spec a solver writes; it lets a hand-written plan leave defaults out).
    """
    try:
        spec, issues = resolve(Spec.model_validate(plan.spec))
    except ValidationError as exc:
        raise PlanInputError(where, _validation_lines(exc, "spec.")) from None
    if issues:
        raise PlanInputError(
            where, [f"spec.{'.'.join(map(str, path))}: expected {what} (got {got})" for path, what, got in issues]
        )
    prob = problem_from_spec(spec)
    problems = _length_problems(plan, prob) + _finite_problems(plan) + _mpec_problems(plan, prob)
    if problems:
        raise PlanInputError(where, problems)
    return spec, prob


def plan_problem(plan: Plan, where: str = "plan") -> Problem:
    """The Problem of `plan_task`: what the check and the report evaluate a plan against."""
    return plan_task(plan, where)[1]
