"""The baseline of benchmarks/solve_bench.py: gear-1 pivoting written by hand with CasADi's Opti.

What a researcher would otherwise write: the same eq. (13) trajectory and, for the bilevel-mass
problem, the same `aligned` robust rows (docs/reformulations.md), the same Scholtes relaxation
homotopy with primal and dual warm starts, and the same IPOPT (CasADi's) with the same options.
Only the modelling layer differs: CasADi expressions written directly instead of Pyomo -> NL.
It uses no pivotspec code but the Problem numbers. Its start is the simple one a hand-written
script uses (theta linear, finger still, forces zero): measured, it converges better from there
than from pivotspec's quasi-static sweep (3879 iterations, Maximum_Iterations_Exceeded, for the
gear-1 benchmark), so the comparison gives the baseline its better start.
"""

from __future__ import annotations

import math
import time

import casadi as ca
import numpy as np


def _fk(p, c, s, p_y):
    """Positions relative to B (model.md 1.3) from cos, sin and the finger coordinate."""
    g = p.geom
    rot = lambda x, y: (x * c - y * s, x * s + y * c)  # noqa: E731
    A = rot(0.0, g.w_wall)
    C = rot(g.c_x, g.c_y)
    P = rot(g.L, g.y_F + p_y)
    return A, C, P


def build(p, robust: bool):
    """Opti problem of `p` (a pivotspec Problem): (opti, eps parameter, objective, trajectory vars)."""
    opti = ca.Opti()
    N = p.N
    theta, p_y = opti.variable(N + 1), opti.variable(N + 1)
    f_nP, f_tP, f_nA, f_nB = (opti.variable(N + 1) for _ in range(4))
    omega, pd_p, pd_m = opti.variable(N), opti.variable(N), opti.variable(N)
    eps = opti.parameter()
    traj = {"theta": theta, "p_y": p_y, "f_nP": f_nP, "f_tP": f_tP, "f_nA": f_nA, "f_nB": f_nB, "omega": omega, "p_dot_plus": pd_p, "p_dot_minus": pd_m}
    t_p, t_m = (opti.variable(), opti.variable()) if robust else (None, None)
    for k in range(N + 1):
        c, s = ca.cos(theta[k]), ca.sin(theta[k])
        A, C, P = _fk(p, c, s, p_y[k])
        f_x = -f_nP[k] * c - f_tP[k] * s
        f_y = -f_nP[k] * s + f_tP[k] * c
        D = p.mu_A * A[0] - A[1]
        opti.subject_to(f_nA[k] - p.mu_B * f_nB[k] + f_x == 0)
        opti.subject_to(p.mu_A * f_nA[k] + f_nB[k] + p.mg + f_y == 0)
        opti.subject_to(D * f_nA[k] + C[0] * p.mg + P[0] * f_y - P[1] * f_x == 0)
        if robust and k in p.margin_knots:
            b1 = C[0] * p.mg + P[0] * f_y - P[1] * f_x
            b2 = p.mu_A * f_x - f_y - p.mg
            cap = p.caps["mass"]
            opti.subject_to([-C[0] * t_p <= b1, t_p <= b2, t_p <= cap])  # "+" rows at y = t+
            opti.subject_to([C[0] * t_m <= b1, -t_m <= b2, t_m <= cap])  # "-" rows at y = t-
    opti.subject_to(opti.bounded(0, theta, math.pi / 2))
    opti.subject_to(opti.bounded(0, p_y, p.geom.w_F))
    opti.subject_to(opti.bounded(0, f_nP, p.f_P_max))
    opti.subject_to(opti.bounded(-p.f_P_max, f_tP, p.f_P_max))
    opti.subject_to(opti.bounded(0, f_nA, p.f_u))
    opti.subject_to(opti.bounded(0, f_nB, p.f_u))
    opti.subject_to(opti.bounded(0, omega, p.omega_max))
    opti.subject_to([pd_p >= 0, pd_m >= 0])
    for k in range(N):
        j = k + 1 if p.implicit_pairing else k
        opti.subject_to(theta[k + 1] == theta[k] + p.dt * omega[k])
        opti.subject_to(p_y[k + 1] == p_y[k] + p.dt * (pd_p[k] - pd_m[k]))
        cone_p, cone_m = p.mu_P * f_nP[j] - f_tP[j], p.mu_P * f_nP[j] + f_tP[j]
        opti.subject_to([cone_p >= 0, cone_m >= 0, pd_p[k] * cone_p <= eps, pd_m[k] * cone_m <= eps])
    k0 = 0 if p.implicit_pairing else N
    opti.subject_to([p.mu_P * f_nP[k0] - f_tP[k0] >= 0, p.mu_P * f_nP[k0] + f_tP[k0] >= 0])
    opti.subject_to([theta[0] == p.theta_start, p_y[0] == p.p_y_start, theta[N] == p.theta_goal])
    if robust:
        opti.subject_to([t_p >= 0, t_m >= 0])
        objective = -(t_p + p.alpha * t_m)
    else:
        objective = sum(p.Q[0] * (theta[k] - p.theta_goal) ** 2 + p.R[0] * f_nP[k] ** 2 + p.R[1] * f_tP[k] ** 2 for k in range(N))
    opti.minimize(objective)
    return opti, eps, objective, traj


def solve(p, robust: bool, ipopt: dict, schedule: list[float], start: dict | None = None) -> dict:
    """Build and solve with the homotopy, from `start` (trajectory arrays by pivotspec's names,
    e.g. the benchmark result's "values") or the simple start."""
    began = time.perf_counter()
    opti, eps, objective, traj = build(p, robust)
    if start is None:
        opti.set_initial(traj["theta"], np.linspace(p.theta_start, p.theta_goal, p.N + 1))
        opti.set_initial(traj["p_y"], p.p_y_start)
        opti.set_initial(traj["omega"], (p.theta_goal - p.theta_start) / (p.N * p.dt))
    for name, value in (start or {}).items():
        opti.set_initial(traj[name], value)
    opti.solver("ipopt", {"expand": True, "print_time": False, "error_on_fail": False}, dict(ipopt))
    iterations, status = 0, "not run"
    for e in schedule:
        opti.set_value(eps, e)
        sol = opti.solve_limited()  # a failed stage is recorded, the next starts from its iterate
        stats = sol.stats()
        iterations += stats["iter_count"]
        status = stats["return_status"]
        opti.set_initial(opti.x, sol.value(opti.x))
        opti.set_initial(opti.lam_g, sol.value(opti.lam_g))
    return {
        "time": time.perf_counter() - began,
        "iterations": iterations,
        "status": status,
        "objective": float(-sol.value(objective) if robust else sol.value(objective)),
        "values": {name: sol.value(var) for name, var in traj.items()},
    }
