"""The fair baseline of benchmarks/solve_bench.py: gear-1 bilevel-mass written by hand with CasADi's Opti.

What a competent CasADi user writes for the robust plan (issue 15): the eq. (13) trajectory with
cos/sin of theta inline, the finger's slip paired with knot k (`finger_pairing: explicit`, which on
gear 1 gives the same margins as pivotspec's default), and the *aligned* lower levels: a margin
variable y_k per knot k in K and direction with its LP rows a_j y_k <= b_j, and t <= y_k. The only
complementarity, the finger's (5), is relaxed as p_dot * cone <= eps with eps = 1e-2 .. 1e-6, each
stage warm-started from the last; IPOPT (the casadi wheel's) with its defaults and tol = 1e-8.

Run as a user would, one process, numbers of the problem in a JSON file:

    .venv/bin/python benchmarks/opti_baseline.py --numbers specs/gear1-bilevel-mass.yaml > /tmp/g1.json
    .venv/bin/python benchmarks/opti_baseline.py /tmp/g1.json
    .venv/bin/python benchmarks/opti_baseline.py /tmp/g1.json --tol 1e-10   # t- to 2e-7, see below

The first command is the only one that uses pivotspec (for the spec's numbers: geometry, mass,
frictions, limits); the timed second one imports only casadi and numpy. It prints one JSON line:
wall time of build + solve, IPOPT iterations and time, status, and the worst-case margins t+, t- [N].

t- enters the objective times alpha = 1e-3, so IPOPT's tol = 1e-8 pins it only to about tol/alpha:
on gear 1 the baseline's t- is 4.8e-6 N below pivotspec's eps-* (t+ agrees to 1.4e-7); with
`--tol 1e-10` it agrees to 2e-7 after the same 259 iterations.
"""

from __future__ import annotations

import json
import math
import sys
import time

#: relaxation of the finger's complementarity, stage by stage
SCHEDULE = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6)


def problem_numbers(spec_path: str) -> dict:
    """The numbers a hand-written model needs, read from a pivotspec spec (SI units)."""
    from pivotspec.model import problem_from_spec
    from pivotspec.spec import load_spec

    p = problem_from_spec(load_spec(spec_path))
    g = p.geom
    return {
        "name": p.name, "N": p.N, "dt": p.dt, "w_wall": g.w_wall, "L": g.L, "y_F": g.y_F, "w_F": g.w_F,
        "c_x": g.c_x, "c_y": g.c_y, "mu_A": p.mu_A, "mu_B": p.mu_B, "mu_P": p.mu_P, "mg": p.mg,
        "f_P_max": p.f_P_max, "f_u": p.f_u, "omega_max": p.omega_max, "theta_start": p.theta_start,
        "theta_goal": p.theta_goal, "p_y_start": p.p_y_start, "K": list(p.margin_knots), "alpha": p.alpha,
        "eps_max": p.caps["mass"],
    }


def build(p: dict):
    """The Opti problem: (opti, eps parameter, t+, t-, trajectory variables)."""
    import casadi as ca

    opti = ca.Opti()
    N, mg, mu_A, mu_B = p["N"], p["mg"], p["mu_A"], p["mu_B"]
    theta, p_y, f_nP, f_tP, f_nA, f_nB = (opti.variable(N + 1) for _ in range(6))
    omega, pd_p, pd_m = (opti.variable(N) for _ in range(3))
    t_p, t_m = opti.variable(), opti.variable()
    y_p, y_m = opti.variable(N + 1), opti.variable(N + 1)  # margin variables, used at k in K
    eps = opti.parameter()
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
            opti.subject_to([-C_x * y_p[k] <= b1, y_p[k] <= b2, y_p[k] <= p["eps_max"], y_p[k] >= 0, t_p <= y_p[k]])
            opti.subject_to([C_x * y_m[k] <= b1, -y_m[k] <= b2, y_m[k] <= p["eps_max"], y_m[k] >= 0, t_m <= y_m[k]])
    opti.subject_to(opti.bounded(0, theta, math.pi / 2))
    opti.subject_to(opti.bounded(0, p_y, p["w_F"]))
    opti.subject_to(opti.bounded(0, f_nP, p["f_P_max"]))
    opti.subject_to(opti.bounded(-p["f_P_max"], f_tP, p["f_P_max"]))
    opti.subject_to(opti.bounded(0, f_nA, p["f_u"]))
    opti.subject_to(opti.bounded(0, f_nB, p["f_u"]))
    opti.subject_to(opti.bounded(0, omega, p["omega_max"]))
    opti.subject_to([pd_p >= 0, pd_m >= 0, t_p >= 0, t_m >= 0])
    mu_P = p["mu_P"]
    for k in range(N):
        opti.subject_to(theta[k + 1] == theta[k] + p["dt"] * omega[k])
        opti.subject_to(p_y[k + 1] == p_y[k] + p["dt"] * (pd_p[k] - pd_m[k]))
        cone_p, cone_m = mu_P * f_nP[k] - f_tP[k], mu_P * f_nP[k] + f_tP[k]  # explicit pairing: knot k
        opti.subject_to([cone_p >= 0, cone_m >= 0, pd_p[k] * cone_p <= eps, pd_m[k] * cone_m <= eps])
    opti.subject_to([mu_P * f_nP[N] - f_tP[N] >= 0, mu_P * f_nP[N] + f_tP[N] >= 0])
    opti.subject_to([theta[0] == p["theta_start"], p_y[0] == p["p_y_start"], theta[N] == p["theta_goal"]])
    opti.minimize(-(t_p + p["alpha"] * t_m))
    traj = {"theta": theta, "p_y": p_y, "omega": omega}
    return opti, eps, t_p, t_m, traj


def solve(p: dict, schedule=SCHEDULE, tol: float = 1e-8) -> dict:
    """Build and solve from the simple start (theta linear, finger still, forces 0) with the homotopy."""
    import numpy as np

    began = time.perf_counter()
    opti, eps, t_p, t_m, traj = build(p)
    N = p["N"]
    opti.set_initial(traj["theta"], np.linspace(p["theta_start"], p["theta_goal"], N + 1))
    opti.set_initial(traj["p_y"], p["p_y_start"])
    opti.set_initial(traj["omega"], (p["theta_goal"] - p["theta_start"]) / (N * p["dt"]))
    opti.solver("ipopt", {"expand": True, "print_time": False, "record_time": True, "error_on_fail": False},
                {"tol": tol, "print_level": 0, "sb": "yes"})
    iterations, ipopt_time, status = 0, 0.0, "not run"
    for e in schedule:
        opti.set_value(eps, e)
        sol = opti.solve_limited()  # a failed stage is recorded, the next starts from its iterate
        stats = sol.stats()
        iterations += stats["iter_count"]
        ipopt_time += stats["t_wall_total"]
        status = stats["return_status"]
        opti.set_initial(opti.x, sol.value(opti.x))
        opti.set_initial(opti.lam_g, sol.value(opti.lam_g))
    return {
        "problem": p["name"], "time": time.perf_counter() - began, "ipopt_time": ipopt_time,
        "iterations": iterations, "status": status,
        "t_plus": float(sol.value(t_p)), "t_minus": float(sol.value(t_m)),
    }


if __name__ == "__main__":
    if sys.argv[1:2] == ["--numbers"]:
        print(json.dumps(problem_numbers(sys.argv[2])))
    else:
        tol = float(sys.argv[sys.argv.index("--tol") + 1]) if "--tol" in sys.argv else 1e-8
        with open(sys.argv[1]) as fh:
            result = solve(json.load(fh), tol=tol)
        print(json.dumps(result))
