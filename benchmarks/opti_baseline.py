"""The fair baseline of benchmarks/solve_bench.py: gear-1 bilevel-mass written by hand with CasADi's Opti.

What a competent CasADi user writes for the plan pivotspec's default pipeline computes (issue 25):

1. **Primary**: the bilevel problem (17), max t+ + alpha t-, over the eq. (13) trajectory with
   cos/sin of theta inline, the finger's slip rates of interval k complementing the cone of knot
   k+1 (`finger_pairing: implicit`, pivotspec's default; knot 0 gets the plain cone
   |f_tP| <= mu_P f_nP), and the *aligned* lower levels: a margin variable y_k per knot k in K and
   direction with its LP rows a_j y_k <= b_j, and t <= y_k.
2. **Selection** (docs/selection.md): a second Opti problem over the same trajectory with
   t_held = (1 - 1e-7) t* of the primary, by the rule `--selection` names (pivotspec's default
   `margins`, or `effort`):
   - `margins`: a margin variable y[side, k] per knot k of K and direction, t_held <= y, with the
     LP rows a_j(x_k) y <= b_j(x_k) (contact A, contact B, the cap y <= eps_max), minimising
     sum_{side, k} ((c_side - y[side, k]) / c_side)^2 + 0.1 (13a), c_side = min(2 t_held, eps_max);
     y in N, unscaled like the primary's, started at c (pivotspec scales the rows and y by 1/|mg| and
     starts y at t_held: written so here, the first stage took 351 iterations instead of 172);
   - `effort`: the rows a_j(x_k) t_held <= b_j(x_k) (no margin variables), minimising (13a);
   (13a) = sum_{k<N} Q_theta (theta_k - theta_goal)^2 + R_n f_nP,k^2 + R_t f_tP,k^2.

The only complementarity, the finger's (5), is relaxed as p_dot * cone <= eps: the primary from
eps = 1e-1 down to 1e-10 (x 0.1), the selection from 1e-4 down to 1e-10, each homotopy stage warm
started from the last one's primal point *and* multipliers (IPOPT `warm_start_init_point`). IPOPT
(the casadi wheel's) with pivotspec's pivoting profile: constr_viol_tol 1e-8, compl_inf_tol 1e-9,
mu_strategy adaptive, bound_relax_factor 0, max_iter 3000; tol 1e-8 (IPOPT's default) for the
primary, 1e-11 for the selection. Both stages start from the same quasi-static sweep pivotspec
starts from (pivotspec.compile.initial.quasi_static_sweep), read in the un-timed `--numbers` step.

Run as a user would, one process, the numbers of the problem in a JSON file:

    .venv/bin/python benchmarks/opti_baseline.py --numbers specs/gear1-bilevel-mass.yaml > /tmp/g1.json
    .venv/bin/python benchmarks/opti_baseline.py /tmp/g1.json [--out /tmp/g1-sol.json] [--tol 1e-10]
        [--selection effort] [--simple-bounds selection|both]
    .venv/bin/python benchmarks/opti_baseline.py --plan specs/gear1-bilevel-mass.yaml /tmp/g1-sol.json /tmp/g1-plan.json
    .venv/bin/python -m pivotspec check /tmp/g1-plan.json

The first and third commands use pivotspec (the spec's numbers and sweep; the plan.json format,
docs/plan-format.md); the timed second one imports only casadi and numpy. It prints one JSON line:
wall time of build + solve, the time per stage (build, IPOPT), IPOPT iterations, status, and the
worst-case margins t+, t- [N]; `--out` writes the solution arrays after the timing; `--tol` is the
primary stage's IPOPT tol (default 1e-8, pivotspec's); `--selection` the rule (default margins,
the spec's `robustness.selection`; `--numbers` records the spec's, `--selection` overrides it);
`--simple-bounds selection|both` turns on nlpsol's detect_simple_bounds in those stages (off by
default, as the baseline has always been timed; on gear 1 the primary then takes 3125 iterations
instead of 169, the selection 251 instead of 310: docs/solve-benchmark.md).

t- enters the objective times alpha = 1e-3, so tol = 1e-8 pins the primary's t- only to about
tol/alpha: on gear 1 the baseline's t-* is 2e-7 N below pivotspec's, the selection holds that, and
the `margins` plans differ by up to 3.5e-9 rad, 3.1e-9 mm and, at knots 0..N-1, 6.8e-7 N (the
same optimum, the criterion equal to 3.9e-7 relative); with `--tol 1e-10` to 2.4e-9 rad, 1.8e-10 mm,
3.2e-8 N (1.1e-8 relative). Knot N's finger force differs by 2.1e-5 N in both: outside (13a), both
margin variables at their targets there, a flat direction. (The `effort` plans: 1.9e-6 rad, 2.3e-3
mm, 2e-5 N at tol 1e-8; 4e-12 rad, 1.3e-13 m, 4.4e-11 N at 1e-10; knot N 2.3e-5 N.)
"""

from __future__ import annotations

import json
import math
import sys
import time

#: relaxation of the finger's complementarity, stage by stage (pivotspec's pivoting profile)
SCHEDULE = tuple(10.0**-e for e in range(1, 11))  # 1e-1 .. 1e-10
#: the selection stage's (pivotspec's `selection.eps_start` 1e-4, down to the same eps_end)
SELECTION_SCHEDULE = tuple(10.0**-e for e in range(4, 11))  # 1e-4 .. 1e-10
#: the primary optimum is held at (1 - SLACK) t* (docs/selection.md)
SLACK = 1e-7
#: pivotspec's pivoting profile (pivotspec/solvers/pivoting.yaml)
IPOPT = {"constr_viol_tol": 1e-8, "compl_inf_tol": 1e-9, "mu_strategy": "adaptive", "bound_relax_factor": 0.0,
         "max_iter": 3000, "warm_start_init_point": "yes", "print_level": 0, "sb": "yes"}  # fmt: skip
PRIMARY_TOL, SELECTION_TOL = 1e-8, 1e-11
#: the `margins` rule (pivotspec.compile.selection): targets TARGET x t_held (at most the cap), and
#: MARGINS_EFFORT x (13a)
TARGET, MARGINS_EFFORT = 2.0, 1e-1
RULES = ("margins", "effort")
KNOT_VARS = ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB")
INTERVAL_VARS = ("omega", "p_dot_plus", "p_dot_minus")


def problem_numbers(spec_path: str) -> dict:
    """The numbers a hand-written model needs, read from a pivotspec spec (SI units), and the
    quasi-static sweep pivotspec starts from."""
    from pivotspec.compile.initial import quasi_static_sweep
    from pivotspec.model import problem_from_spec
    from pivotspec.spec import load_spec

    p = problem_from_spec(load_spec(spec_path))
    assert p.implicit_pairing and p.p_y_goal is None and p.selection in RULES, "the baseline writes gear 1's defaults"
    g = p.geom
    sweep = quasi_static_sweep(p)
    return {
        "name": p.name, "N": p.N, "dt": p.dt, "w_wall": g.w_wall, "L": g.L, "y_F": g.y_F, "w_F": g.w_F,
        "c_x": g.c_x, "c_y": g.c_y, "mu_A": p.mu_A, "mu_B": p.mu_B, "mu_P": p.mu_P_plan, "mg": p.mg,
        "f_P_max": p.f_P_max, "f_u": p.f_u, "omega_max": p.omega_max, "theta_start": p.theta_start,
        "theta_goal": p.theta_goal, "p_y_start": p.p_y_start, "K": list(p.margin_knots), "alpha": p.alpha,
        "eps_max": p.caps["mass"], "Q_theta": p.Q[0], "R_n": p.R[0], "R_t": p.R[1], "selection": p.selection,
        "sweep": {name: sweep[name].tolist() for name in KNOT_VARS + INTERVAL_VARS},
    }  # fmt: skip


def _trajectory(opti, p: dict, eps):
    """Variables and rows of (13b), (13c) with the implicit finger pairing; per knot the mass LP's
    rows (a_y, b) as functions of the margin y: [(a, b)] for "+" and "-"."""
    import casadi as ca

    N, mg, mu_A, mu_B, mu_P = p["N"], p["mg"], p["mu_A"], p["mu_B"], p["mu_P"]
    v = {name: opti.variable(N + 1) for name in KNOT_VARS} | {name: opti.variable(N) for name in INTERVAL_VARS}
    theta, p_y, f_nP, f_tP, f_nA, f_nB = (v[n] for n in KNOT_VARS)
    omega, pd_p, pd_m = (v[n] for n in INTERVAL_VARS)
    rows = {}
    for k in range(N + 1):
        c, s = ca.cos(theta[k]), ca.sin(theta[k])
        A_x, A_y = -p["w_wall"] * s, p["w_wall"] * c
        C_x = p["c_x"] * c - p["c_y"] * s
        h = p["y_F"] + p_y[k]
        P_x, P_y = p["L"] * c - h * s, p["L"] * s + h * c
        f_x = -f_nP[k] * c - f_tP[k] * s  # finger force in the world
        f_y = -f_nP[k] * s + f_tP[k] * c
        f_tA, f_tB = mu_A * f_nA[k], -mu_B * f_nB[k]  # slipping law (4)
        moment = P_x * f_y - P_y * f_x
        opti.subject_to(f_nA[k] + f_tB + f_x == 0)
        opti.subject_to(f_tA + f_nB[k] + mg + f_y == 0)
        opti.subject_to(A_x * f_tA - A_y * f_nA[k] + C_x * mg + moment == 0)
        if k in p["K"]:
            b1 = C_x * mg + moment  # contact A kept
            b2 = mu_A * f_x - f_y - mg  # contact B kept
            rows[k] = {"plus": [(-C_x, b1), (1.0, b2)], "minus": [(C_x, b1), (-1.0, b2)]}
    opti.subject_to(opti.bounded(0, theta, math.pi / 2))
    opti.subject_to(opti.bounded(0, p_y, p["w_F"]))
    opti.subject_to(opti.bounded(0, f_nP, p["f_P_max"]))
    opti.subject_to(opti.bounded(-p["f_P_max"], f_tP, p["f_P_max"]))
    opti.subject_to(opti.bounded(0, f_nA, p["f_u"]))
    opti.subject_to(opti.bounded(0, f_nB, p["f_u"]))
    opti.subject_to(opti.bounded(0, omega, p["omega_max"]))
    opti.subject_to([pd_p >= 0, pd_m >= 0])
    for k in range(N):
        opti.subject_to(theta[k + 1] == theta[k] + p["dt"] * omega[k])
        opti.subject_to(p_y[k + 1] == p_y[k] + p["dt"] * (pd_p[k] - pd_m[k]))
        cone_p, cone_m = mu_P * f_nP[k + 1] - f_tP[k + 1], mu_P * f_nP[k + 1] + f_tP[k + 1]  # implicit: knot k+1
        opti.subject_to([cone_p >= 0, cone_m >= 0, pd_p[k] * cone_p <= eps, pd_m[k] * cone_m <= eps])
    opti.subject_to([mu_P * f_nP[0] - f_tP[0] >= 0, mu_P * f_nP[0] + f_tP[0] >= 0])  # the unpaired knot 0
    opti.subject_to([theta[0] == p["theta_start"], p_y[0] == p["p_y_start"], theta[N] == p["theta_goal"]])
    return v, rows


def build_primary(p: dict):
    """The bilevel problem (17), aligned lower levels: (opti, eps, t+, t-, trajectory variables)."""
    import casadi as ca

    opti = ca.Opti()
    eps = opti.parameter()
    v, rows = _trajectory(opti, p, eps)
    t = {"plus": opti.variable(), "minus": opti.variable()}
    for side in ("plus", "minus"):
        y = opti.variable(len(p["K"]))
        v[f"y_{side}"] = y
        for i, k in enumerate(p["K"]):
            opti.subject_to([a * y[i] <= b for a, b in rows[k][side]])
            opti.subject_to([y[i] <= p["eps_max"], y[i] >= 0, t[side] <= y[i]])
        opti.subject_to(t[side] >= 0)
    opti.minimize(-(t["plus"] + p["alpha"] * t["minus"]))
    return opti, eps, t, v


def _effort(p: dict, v: dict):
    """(13a): sum_{k<N} Q_theta (theta_k - theta_goal)^2 + R_n f_nP,k^2 + R_t f_tP,k^2."""
    import casadi as ca

    N = p["N"]
    return (p["Q_theta"] * ca.sumsqr(v["theta"][:N] - p["theta_goal"]) + p["R_n"] * ca.sumsqr(v["f_nP"][:N])
            + p["R_t"] * ca.sumsqr(v["f_tP"][:N]))  # fmt: skip


def margin_targets(p: dict, held: dict) -> dict:
    """c by side: TARGET x t_held, at most the cap eps_max (pivotspec.compile.selection.margin_targets)."""
    return {side: min(TARGET * t if t > 0 else abs(p["mg"]), p["eps_max"]) for side, t in held.items()}


def build_selection(p: dict, held: dict, rule: str = "margins"):
    """The selection problem of `rule` with every knot's LP admitting t_held: (opti, eps, trajectory
    variables; for `margins` also y_plus, y_minus, the margin variables)."""
    import casadi as ca

    opti = ca.Opti()
    eps = opti.parameter()
    v, rows = _trajectory(opti, p, eps)
    if rule == "effort":
        for k in p["K"]:
            for side in ("plus", "minus"):
                opti.subject_to([a * held[side] <= b for a, b in rows[k][side]])
        opti.minimize(_effort(p, v))
        return opti, eps, v
    # margins: y in N as the primary's (no scaling: |mg| = 1.37 N; y and the rows in units of |mg|,
    # pivotspec's scaling, took 514 iterations against 310), started at its target c (at t_held,
    # pivotspec's start, 410): the fastest of the formulations tried (docs/solve-benchmark.md)
    target = margin_targets(p, held)
    shortfall = 0
    for side in ("plus", "minus"):
        y = opti.variable(len(p["K"]))
        v[f"y_{side}"] = y
        opti.subject_to(opti.bounded(held[side], y, p["eps_max"]))  # t_held <= y <= the cap
        for i, k in enumerate(p["K"]):
            opti.subject_to([a * y[i] <= b for a, b in rows[k][side]])
        opti.set_initial(y, target[side])
        shortfall += ca.sumsqr((target[side] - y) / target[side])
    opti.minimize(shortfall + MARGINS_EFFORT * _effort(p, v))
    return opti, eps, v


def _from_sweep(opti, v: dict, p: dict) -> None:
    for name in KNOT_VARS + INTERVAL_VARS:
        opti.set_initial(v[name], p["sweep"][name])


def _homotopy(opti, eps, schedule, tol: float, simple_bounds: bool = False) -> tuple[object, dict]:
    """The relaxation schedule, every stage from the last one's primal point and multipliers;
    `simple_bounds`: nlpsol's detect_simple_bounds (Opti passes opti.bounded(...) of a variable as
    a row of g otherwise)."""
    opts = {"expand": True, "print_time": False, "record_time": True, "error_on_fail": False}
    opti.solver("ipopt", {**opts, **({"detect_simple_bounds": True} if simple_bounds else {})}, {**IPOPT, "tol": tol})
    iterations, ipopt_time, status, sol = 0, 0.0, "not run", None
    for e in schedule:
        opti.set_value(eps, e)
        sol = opti.solve_limited()  # a failed stage is recorded, the next starts from its iterate
        stats = sol.stats()
        iterations += stats["iter_count"]
        ipopt_time += stats["t_wall_total"]
        status = stats["return_status"]
        opti.set_initial(opti.x, sol.value(opti.x))
        opti.set_initial(opti.lam_g, sol.value(opti.lam_g))
    return sol, {"iterations": iterations, "ipopt_time": ipopt_time, "status": status}


def solve(
    p: dict, primary_tol: float = PRIMARY_TOL, rule: str | None = None, simple_bounds: str = ""
) -> tuple[dict, dict]:
    """Build and solve both stages from the sweep; (the printed record, the solution arrays).
    `rule`: the selection rule (default: the spec's, `p["selection"]`, else margins); `simple_bounds`:
    the stages with nlpsol's detect_simple_bounds ("", "selection" or "both")."""
    import numpy as np

    rule = rule or p.get("selection", "margins")

    began = time.perf_counter()
    opti, eps, t, v = build_primary(p)
    _from_sweep(opti, v, p)
    built = time.perf_counter()
    sol, primary = _homotopy(opti, eps, SCHEDULE, primary_tol, simple_bounds == "both")
    t_star = {side: float(sol.value(t[side])) for side in t}
    primary["build_time"] = built - began
    primary["objective"] = float(sol.value(opti.f))

    began2 = time.perf_counter()
    held = {side: (1.0 - SLACK) * max(t_star[side], 0.0) for side in t_star}
    opti2, eps2, v2 = build_selection(p, held, rule)
    _from_sweep(opti2, v2, p)  # the primary's own start, not its plan (docs/selection.md)
    built2 = time.perf_counter()
    sol2, selection = _homotopy(opti2, eps2, SELECTION_SCHEDULE, SELECTION_TOL, simple_bounds in ("both", "selection"))
    selection["build_time"] = built2 - began2
    selection["value"] = float(sol2.value(opti2.f))
    selection["rule"] = rule
    record = {
        "problem": p["name"], "time": time.perf_counter() - began,
        "ipopt_time": primary["ipopt_time"] + selection["ipopt_time"],
        "iterations": primary["iterations"] + selection["iterations"],
        "status": selection["status"], "t_plus": t_star["plus"], "t_minus": t_star["minus"],
        "stages": {"primary": primary, "selection": selection},
    }  # fmt: skip
    arrays = {name: np.atleast_1d(sol2.value(v2[name])).tolist() for name in KNOT_VARS + INTERVAL_VARS}
    arrays["primary"] = {name: np.atleast_1d(sol.value(v[name])).tolist() for name in KNOT_VARS + INTERVAL_VARS}
    margins = {side: np.atleast_1d(sol2.value(v2[f"y_{side}"])).tolist() for side in t_star if f"y_{side}" in v2}
    return record, {
        **arrays,
        "t_star": t_star,
        "held": held,
        "value": selection["value"],
        "status": selection["status"],
        "rule": rule,
        "margins": margins,
    }


def write_plan(spec_path: str, solution_path: str, plan_path: str) -> None:
    """Un-timed: the baseline's selected plan as a plan.json (docs/plan-format.md) for `pivotspec check`."""
    import numpy as np

    from pivotspec.model import Intervals, Plan, Selection, closed_form_margins, knots_from_arrays, problem_from_spec
    from pivotspec.spec import load_spec, with_defaults

    spec = load_spec(spec_path)
    with open(solution_path) as fh:
        s = json.load(fh)
    # the baseline's primary has aligned lower levels: its plan says so (the selection problem is
    # the same for kkt and aligned, docs/selection.md)
    # the rule the baseline selected by (`--selection` may differ from the spec's)
    update = {"reformulation": "aligned", "selection": s.get("rule", "effort")}
    spec = spec.model_copy(update={"robustness": spec.robustness.model_copy(update=update)})
    prob = problem_from_spec(spec)
    values = {name: np.asarray(s[name], dtype=float) for name in KNOT_VARS + INTERVAL_VARS}
    knots = knots_from_arrays(prob, values)
    K = list(prob.margin_knots)
    ok = s["status"] == "Solve_Succeeded"
    plan = Plan(
        status="optimal" if ok else "failed",
        message=f"benchmarks/opti_baseline.py: {s['status']}",
        spec=with_defaults(spec).model_dump(mode="json"),
        knots=knots,
        intervals=Intervals(
            omega=values["omega"].tolist(),
            p_dot_plus=values["p_dot_plus"].tolist(),
            p_dot_minus=values["p_dot_minus"].tolist(),
        ),
        margins=closed_form_margins(prob, knots),
        mpec={
            "objective": s["value"],
            "stage": "selection",
            "uncertainty": "mass",
            "reformulation": "aligned",
            "t_plus": s["held"]["plus"],
            "t_minus": s["held"]["minus"],
            "y_plus": [s["held"]["plus"]] * len(K),
            "y_minus": [s["held"]["minus"]] * len(K),
        },
        solver={
            "profile": "pivoting",
            "status": "optimal" if ok else "failed",
            "backend": "casadi-opti (hand-written)",
        },
        selection=Selection(
            rule=s.get("rule", "effort"),
            slack=SLACK,
            primary=s["t_star"],
            held=s["held"],
            value=s["value"],
            status="optimal" if ok else "failed",
            message=s["status"],
        ),
    )
    with open(plan_path, "w") as fh:
        fh.write(plan.model_dump_json(indent=1))


if __name__ == "__main__":
    if sys.argv[1:2] == ["--numbers"]:
        print(json.dumps(problem_numbers(sys.argv[2])))
    elif sys.argv[1:2] == ["--plan"]:
        write_plan(*sys.argv[2:5])
    else:
        with open(sys.argv[1]) as fh:
            tol = float(sys.argv[sys.argv.index("--tol") + 1]) if "--tol" in sys.argv else PRIMARY_TOL
            rule = sys.argv[sys.argv.index("--selection") + 1] if "--selection" in sys.argv else None
            assert rule in (None, *RULES), f"--selection: one of {RULES}"
            simple = sys.argv[sys.argv.index("--simple-bounds") + 1] if "--simple-bounds" in sys.argv else ""
            assert simple in ("", "selection", "both"), "--simple-bounds: selection or both"
            result, solution = solve(json.load(fh), tol, rule, simple)
        print(json.dumps(result))
        if "--out" in sys.argv:  # after the timing: the solution for --plan
            with open(sys.argv[sys.argv.index("--out") + 1], "w") as fh:
                json.dump(solution, fh)
