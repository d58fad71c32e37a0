"""Margin checks: every lower-level LP of every kind re-solved, compared with everything that claims it.

For each margin knot k in K, each registered uncertainty kind (mass eps in N, com r in m, friction
delta, and any kind added to the registry) and both directions, the LP rows come from the kind's
``rows`` (the shared physics of ``mechanics``) at the plan's own angle, finger
position and finger force (the shared physics); the optimum is computed by several CVXPY solvers
(one stacked problem over K per kind, direction and solver: `lp.solve_lps`) and by the closed
form, and compared with the margins stored in plan.json and, for bilevel plans, with the MPEC's
own values t+, t-, y+_k, y-_k (model.md 3.3, 3.6 item 7).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pivotspec import mechanics
from pivotspec.model import Check, LPRecord, LPSolve, Plan, Problem, UncertaintySet, uncertainty_set, uncertainty_sets

from . import lp
from .tolerances import Tolerance, margin_tolerance

SIGNS = {"+": 0, "-": 1}  # position of each direction in a kind's `margins` and the closed forms' pair
UNDEFINED = "undefined"  # status of an LP that does not exist for the task (CoM with mu_B >= 1)
PLAN_NULL = "null"  # status of a margin stored as null: no finite margin (infeasible, or undefined)
Pair = tuple[int | None, str, LPSolve, LPSolve]  # (knot, sign, reference, candidate); no knot: a stored null worst case


def knot_lps(plan: Plan, prob: Problem, u: UncertaintySet) -> list[mechanics.MarginLP]:
    """The "+" and "-" LPs of kind ``u`` at each knot of K (float rows, model.md 3.3)."""
    state = plan.knots.margin_state(prob)
    at = [mechanics.Positions(*(float(v) for v in knot)) for knot in zip(*(np.atleast_1d(v) for v in state.pos))]
    return [u.rows(prob, pos_k, float(fx), float(fy)) for pos_k, fx, fy in zip(at, state.f_x, state.f_y)]


def lp_table(plan: Plan, prob: Problem, solvers: Sequence[str]) -> list[LPRecord]:
    """Every LP at every knot of K, kind and direction: closed form, each solver, plan and MPEC values."""
    state = plan.knots.margin_state(prob)
    K, pos, f_x, f_y = state.K, state.pos, state.f_x, state.f_y
    planned = plan.mpec.get("uncertainty")
    records = []
    for u in uncertainty_sets():
        if u.undefined(prob):  # e.g. CoM (12b) with mu_B >= 1: no LP exists
            outcomes = {sign: [_undefined(solvers) for _ in K] for sign in SIGNS}
        else:
            closed = [np.atleast_1d(v) for v in u.closed_forms(prob, pos, f_x, f_y)]
            lps = knot_lps(plan, prob, u)
            outcomes = {sign: _solved(lps, sign, closed[j], solvers) for sign, j in SIGNS.items()}
        for i, k in enumerate(K):
            for sign, j in SIGNS.items():
                mpec_y = plan.mpec.get(("y_plus", "y_minus")[j]) if u.name == planned else None
                records.append(LPRecord(
                    knot=k, kind=u.name, sign=sign, **outcomes[sign][i],
                    plan=plan.margins.of(u.margins[j].field)[i],
                    mpec=None if mpec_y is None else mpec_y[i],
                ))  # fmt: skip
    return records


def _solved(lps: Sequence[mechanics.MarginLP], sign: str, closed: np.ndarray, solvers: Sequence[str]) -> list[dict]:
    """Closed form, binding row and every solver's outcome of the ``sign`` LP at each knot (one
    stacked solve per solver, `lp.solve_lps`)."""
    rows = [lps_k.rows(sign) for lps_k in lps]
    by_solver = {s.lower(): lp.solve_lps(rows, s) for s in solvers}
    out = []
    for i, rows_k in enumerate(rows):
        exact = lp.closed_form(closed[i])
        binding = mechanics.binding_row(rows_k)
        out.append({
            "closed_form": exact,
            "binding": rows_k[binding].name if exact.status == lp.OPTIMAL and binding >= 0 else None,
            "solvers": {s: sols[i] for s, sols in by_solver.items()},
        })  # fmt: skip
    return out


def _undefined(solvers: Sequence[str]) -> dict:
    """An LP that does not exist for this task: every source says so."""
    none = LPSolve(status=UNDEFINED, value=None)
    return {"closed_form": none, "binding": None, "solvers": {s.lower(): none for s in solvers}}


def _stored(value: float | None) -> LPSolve:
    """A margin stored in the plan as an LP outcome (null: no finite margin)."""
    return LPSolve(status=PLAN_NULL if value is None else lp.OPTIMAL, value=value)


def _same_status(a: LPSolve, b: LPSolve) -> bool:
    """Statuses agree; a stored null agrees with every non-optimal status."""
    if PLAN_NULL in (a.status, b.status):
        return (a.status == lp.OPTIMAL) == (b.status == lp.OPTIMAL)
    return a.status == b.status


def _describe(s: LPSolve) -> str:
    return f"{s.value:.10g}" if s.status == lp.OPTIMAL else s.status


def agreement_check(name: str, pairs: Sequence[Pair], tol: Tolerance, unit: str, what: str) -> Check:
    """Two sources agree on every LP: same status and, when optimal, |difference| <= tol.

    A status disagreement (say ``infeasible`` against a number) makes the value null and fails.
    """
    base = {"name": name, "tolerance": tol.value, "unit": unit, "source": tol.source, "at": "knot"}
    for k, sign, a, b in pairs:
        if not _same_status(a, b):
            return Check(
                **base,
                value=None,
                verdict="fail",
                knot=k,
                detail=f"{what}: status differs at knot {k} '{sign}': {_describe(a)} vs {_describe(b)}",
            )
    diffs = [(abs(a.optimum - b.optimum), k, sign) for k, sign, a, b in pairs if a.status == lp.OPTIMAL]
    if not diffs:
        return Check(**base, value=0.0, verdict="pass", knot=None, detail=f"{what}: no optimal LP to compare")
    worst, k, sign = max(diffs)
    return Check(**base, value=worst, verdict="pass" if worst <= tol.value else "fail", knot=k,
                 detail=f"{what}; worst at '{sign}'")  # fmt: skip


def _records(table: Sequence[LPRecord], kind: str) -> list[LPRecord]:
    return [r for r in table if r.kind == kind]


def lp_checks(table: Sequence[LPRecord], solvers: Sequence[str]) -> list[Check]:
    """Each solver against the closed form, and the first solver against each other one, per type."""
    checks = []
    names = [s.lower() for s in solvers]
    for kind, unit in ((u.name, u.si_unit) for u in uncertainty_sets()):
        recs, tol = _records(table, kind), margin_tolerance(kind)
        for s in names:
            pairs = [(r.knot, r.sign, r.closed_form, r.solvers[s]) for r in recs]
            checks.append(agreement_check(f"lp.{kind}.{s}", pairs, tol, unit, f"{s} vs closed form"))
        for s in names[1:]:
            pairs = [(r.knot, r.sign, r.solvers[names[0]], r.solvers[s]) for r in recs]
            checks.append(agreement_check(f"lp.{kind}.{names[0]}_vs_{s}", pairs, tol, unit, f"{names[0]} vs {s}"))
    return checks


def _lp_worst(recs: Sequence[LPRecord], solver: str, sign: str) -> tuple[LPSolve, dict[int, LPSolve]]:
    """The worst case over K of one solver and direction (null if some LP has no optimum), and each knot's outcome."""
    by_knot = {r.knot: r.solvers[solver] for r in recs if r.sign == sign}
    if any(s.status != lp.OPTIMAL for s in by_knot.values()):
        return LPSolve(status=PLAN_NULL, value=None), by_knot
    return LPSolve(status=lp.OPTIMAL, value=min(s.optimum for s in by_knot.values())), by_knot


def plan_margin_checks(plan: Plan, table: Sequence[LPRecord], solvers: Sequence[str]) -> list[Check]:
    """plan.margins (per knot and worst case with its knot) against every solver's LP optimum."""
    checks = []
    names = [s.lower() for s in solvers]
    for u in uncertainty_sets():
        kind, unit = u.name, u.si_unit
        recs, tol = _records(table, kind), margin_tolerance(kind)
        pairs = [(r.knot, r.sign, r.solvers[s], _stored(r.plan)) for r in recs for s in names]
        checks.append(agreement_check(f"margins.{kind}.plan", pairs, tol, unit, "plan.margins vs LP re-solves"))
        worst_pairs = []
        for sign, j in SIGNS.items():
            stored = plan.margins.worst[u.margins[j].field]
            for s in names:
                lp_worst, by_knot = _lp_worst(recs, s, sign)
                worst_pairs.append((stored.knot, sign, lp_worst, _stored(stored.value)))
                if stored.value is not None and stored.knot in by_knot:  # the stored knot attains the LP worst case
                    worst_pairs.append((stored.knot, sign, lp_worst, by_knot[stored.knot]))
        checks.append(agreement_check(f"margins.{kind}.worst", worst_pairs, tol, unit,
                                      "plan.margins.worst (value, knot) vs LP worst case over K"))  # fmt: skip
    return checks


def claim_check(name: str, claims: Sequence[tuple[int | None, float | None, LPSolve]], tol: Tolerance, unit: str,
                *, warn_below: bool, what: str) -> Check:  # fmt: skip
    """An MPEC value against the LP optimum it stands for.

    Claiming more than the LP optimum (+ tol), or a value where the LP has none, fails: the MPEC
    believes in a margin the plan does not have. Claiming less by more than tol is a gap (model.md
    3.6 item 7: report both, flag a gap): a warning when ``warn_below``, else allowed.
    """
    base = {"name": name, "tolerance": tol.value, "unit": unit, "source": tol.source, "at": "knot"}
    signed = []  # (claimed - LP optimum, knot): > 0 where the MPEC claims more
    for k, claimed, sol in claims:
        if claimed is None or sol.status != lp.OPTIMAL:
            return Check(**base, value=None, verdict="fail", knot=k,
                         detail=f"{what}: MPEC {claimed} vs LP {_describe(sol)}")  # fmt: skip
        signed.append((claimed - sol.optimum, k))
    over, k_over = max(signed, default=(0.0, None))
    under, k_under = min(signed, default=(0.0, None))
    if over > tol.value:
        return Check(**base, value=over, verdict="fail", knot=k_over, detail=f"{what}: MPEC above the LP optimum")
    if not warn_below:  # only the excess counts
        return Check(**base, value=max(over, 0.0), verdict="pass", knot=k_over, detail=what)
    value, k = max((over, k_over), (-under, k_under), key=lambda vk: vk[0])
    if value > tol.value:
        return Check(
            **base, value=value, verdict="warn", knot=k, detail=f"{what}: MPEC below the LP optimum (conservative gap)"
        )
    return Check(**base, value=value, verdict="pass", knot=k, detail=what)


def mpec_checks(plan: Plan, table: Sequence[LPRecord], solvers: Sequence[str]) -> list[Check]:
    """The MPEC's own t+, t- (worst cases) and y+_k, y-_k (lower-level values) against the LP re-solves."""
    kind = plan.mpec.get("uncertainty")
    if kind not in [u.name for u in uncertainty_sets()]:  # the benchmark, or a joint box (check/joint.py)
        return []
    recs, tol, unit = _records(table, kind), margin_tolerance(kind), uncertainty_set(kind).si_unit
    # the KKT form makes every y_k the LP optimum; the aligned form and the selection problem
    # (docs/selection.md) only keep y_k feasible (y_k <= y*_k)
    selected = plan.mpec.get("stage") == "selection"
    kkt = plan.mpec.get("reformulation") == "kkt" and not selected
    checks = []
    for sign, side in (("+", "plus"), ("-", "minus")):
        t_claims, y_claims = [], []
        for s in (s.lower() for s in solvers):
            lp_worst, by_knot = _lp_worst(recs, s, sign)
            t_claims.append((None, plan.mpec.get(f"t_{side}"), lp_worst))
            y_claims += [(r.knot, r.mpec, by_knot[r.knot]) for r in recs if r.sign == sign]
        # a selected plan's t is the held margin, a lower bound by design (docs/selection.md)
        checks.append(claim_check(f"mpec.t_{side}", t_claims, tol, unit, warn_below=not selected,
                                  what=f"MPEC t{sign} vs LP worst case over K"))  # fmt: skip
        checks.append(
            claim_check(
                f"mpec.y_{side}",
                y_claims,
                tol,
                unit,
                warn_below=kkt,
                what=f"MPEC y{sign}_k vs LP optimum ({plan.mpec.get('reformulation')} reformulation)",
            )
        )
    return checks
