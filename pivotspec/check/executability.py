"""Whether a plan can be executed by a real finger (docs/execution.md): the certificate's
`executability` section.

Each check measures one property over the whole plan (every knot or interval, k = 0 included):
the worst finger-cone usage, the nearest approach of the contact to an edge of the far face, the
largest slide rate, the largest finger-force rates and rotation-rate change, and the terminal
step. Against a limit the spec sets (`task.execution`) a violation fails the certificate; where
the spec sets none, a value beyond the documented threshold (`WARN`) is a warning.
"""

from __future__ import annotations

import numpy as np

from pivotspec import mechanics
from pivotspec.model import Check, Plan, Problem

from .tolerances import Tolerance

#: Thresholds of the warnings for plans whose spec sets no execution limit (docs/execution.md).
WARN = {
    "finger_cone_usage": 0.9,  # [-] |f_tP| / (mu_P f_nP): a 10 % margin at the finger
    "edge_distance": 0.002,  # [m] a fingertip of 2 mm radius or more rolls over a nearer edge
    "slide_rate": 0.05,  # [m/s] the finger slides 5 mm in 0.1 s
    "force_rate": 20.0,  # [N/s] 2 N per 0.1 s knot
    "omega_rate": 2.0,  # [rad/s^2] a rotation rate that changes by 0.2 rad/s in 0.1 s
    "terminal_step": 2.0,  # [rad/s^2] the same, onto the last interval
}
SOURCE = "docs/execution.md"


def _check(name: str, values: np.ndarray, index, limit: float | None, tol: Tolerance, unit: str, *, at: str,
           upper: bool, what: str) -> Check:  # fmt: skip
    """Worst value of `values` (largest if `upper`, else smallest) against the spec's limit or the warning threshold."""
    if values.size == 0 or np.isnan(values).all():  # e.g. no knot where the finger pushes (a hand-written plan)
        return Check(name=name, value=None, tolerance=limit or 0.0, unit=unit, verdict="pass", knot=None, at=None,
                     source=SOURCE, detail=f"{what}: nothing to measure")  # fmt: skip
    i = int(np.nanargmax(values) if upper else np.nanargmin(values))
    value = float(values[i])
    bound, verdict_if_beyond = (limit, "fail") if limit is not None else (WARN[name.split(".")[1]], "warn")
    beyond = value > bound + tol.value if upper else value < bound - tol.value
    source = (
        f"task.execution limit, held to {tol.source}"
        if limit is not None
        else f"warning threshold ({SOURCE}); the spec sets no limit"
    )
    side = "at most" if upper else "at least"
    return Check(
        name=name,
        value=value,
        tolerance=bound,
        unit=unit,
        verdict=verdict_if_beyond if beyond else "pass",
        knot=int(np.asarray(index)[i]),
        at=at,
        source=source,
        detail=f"{what}; {side} {bound:g} {unit}",
    )


def executability_checks(plan: Plan, prob: Problem, x: dict[str, np.ndarray], tol: dict[str, Tolerance]) -> list[Check]:
    """The executability section of a certificate (arrays `x` by plan field name, SI)."""
    knots, intervals = np.arange(prob.N + 1), np.arange(prob.N)
    f_nP, f_tP, dt = x["f_nP"], x["f_tP"], prob.dt
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # a hand-written plan's 1e308 N is inf here
        usage = np.where(f_nP > 0, np.abs(f_tP) / (prob.mu_P * f_nP), np.nan)  # 1 - the finger margin, real mu_P
        force_rate = np.maximum(np.abs(np.diff(f_nP)), np.abs(np.diff(f_tP))) / dt
        omega_rate = np.abs(np.diff(x["omega"])) / dt
    margin_limit = None if prob.finger_margin is None else 1.0 - prob.finger_margin
    edge = np.minimum(x["p_y"], prob.geom.w_F - x["p_y"])
    slide = np.maximum(x["p_dot_plus"], x["p_dot_minus"])
    b, c = tol["bounds"], tol["constraint"]
    checks = [
        _check(
            "execution.finger_cone_usage",
            usage,
            knots,
            margin_limit,
            c,
            "-",
            at="knot",
            upper=True,
            what="|f_tP| / (mu_P f_nP) with the real mu_P (E1, E6)",
        ),
        _check(
            "execution.edge_distance",
            edge,
            knots,
            prob.edge_distance,
            b,
            "m",
            at="knot",
            upper=False,
            what="distance of the finger contact from the nearer edge of the far face (E2)",
        ),
        _check(
            "execution.slide_rate",
            slide,
            intervals,
            prob.slide_rate_max,
            b,
            "m/s",
            at="interval",
            upper=True,
            what="finger slide rate along the face (E3)",
        ),
        _check(
            "execution.force_rate",
            force_rate,
            intervals,
            prob.force_rate_max,
            c,
            "N/s",
            at="interval",
            upper=True,
            what="change of a finger force component per second (E4)",
        ),
        _check(
            "execution.omega_rate",
            omega_rate,
            intervals[:-1],
            prob.omega_rate_max,
            c,
            "rad/s^2",
            at="interval",
            upper=True,
            what="change of the rotation rate per second (E5)",
        ),
        _check(
            "execution.terminal_step",
            omega_rate[-1:],
            intervals[-2:-1],
            prob.omega_rate_max,
            c,
            "rad/s^2",
            at="interval",
            upper=True,
            what="change of the rotation rate onto the last interval, the step onto the goal (E5)",
        ),
    ]
    return checks + [_stored_finger_margin(plan, prob, x, c)]


def _stored_finger_margin(plan: Plan, prob: Problem, x: dict[str, np.ndarray], tol: Tolerance) -> Check:
    """plan.margins.finger_margin against its recomputation (E6); plans written before it existed have none."""
    base = {
        "name": "margins.finger_margin.plan",
        "unit": "-",
        "tolerance": tol.value,
        "source": tol.source,
        "at": "knot",
    }
    K = list(prob.margin_knots)
    stored = plan.margins.finger_margin
    if not stored:
        return Check(
            **base, value=None, verdict="pass", knot=None, detail="the plan stores no finger margin (older plan format)"
        )
    exact = np.atleast_1d(mechanics.finger_margin(x["f_nP"][K], x["f_tP"][K], prob.mu_P))
    if len(stored) != len(K):
        return Check(
            **base, value=None, verdict="fail", knot=None, detail=f"{len(stored)} values for {len(K)} margin knots"
        )
    got = np.array([np.nan if v is None else v for v in stored])
    diff = np.where(np.isnan(exact) & np.isnan(got), 0.0, np.abs(got - exact))
    i = int(np.argmax(np.where(np.isnan(diff), np.inf, diff)))
    ok = bool(np.isfinite(diff[i]) and diff[i] <= tol.value)
    return Check(
        **base,
        value=float(diff[i]) if np.isfinite(diff[i]) else None,
        verdict="pass" if ok else "fail",
        knot=K[i],
        detail="stored finger margin vs 1 - |f_tP| / (mu_P f_nP)",
    )
