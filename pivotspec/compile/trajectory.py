"""The contact-implicit trajectory of eq. (13) as a Pyomo model (model.md 2).

Knots k = 0..N carry the state (theta, p_y), the finger force (f_nP, f_tP) and the external
normal forces (f_nA, f_nB; the frictions are eliminated by the slipping law (4)). Intervals
k = 0..N-1 carry the rotation rate omega and the finger slip rates p_dot+ and p_dot-.
"""

from __future__ import annotations

import math

import pyomo.environ as pyo
from pyomo.mpec import Complementarity, complements

from pivotspec import mechanics

from pivotspec.model import Problem


def finger_force(m: pyo.ConcreteModel, k: int):
    """World finger force (f_x, f_y) [N] at knot k as Pyomo expressions (model.md 1.5)."""
    return mechanics.finger_force_cs(m.cos_theta[k], m.sin_theta[k], m.f_nP[k], m.f_tP[k])


def positions(m: pyo.ConcreteModel, prob: Problem, k: int) -> mechanics.Positions:
    """FK positions relative to B [m] at knot k as Pyomo expressions (model.md 1.3, eq. 13b)."""
    return mechanics.fk_cs(prob.geom, m.cos_theta[k], m.sin_theta[k], m.p_y[k])


def _variables(m: pyo.ConcreteModel, prob: Problem) -> None:
    m.K = pyo.Set(initialize=list(prob.knots), ordered=True)
    m.I = pyo.Set(initialize=list(prob.intervals), ordered=True)
    # state polytope X (model.md 2.3)
    m.theta = pyo.Var(m.K, bounds=(0.0, math.pi / 2), doc="angle of the part from flat [rad]")
    # cos and sin of theta as variables tied by one equation each (the "i_k in FK(x_k)" of 13b):
    # every other row becomes a polynomial, so its derivatives stay small and cheap
    m.cos_theta = pyo.Var(m.K, bounds=(0.0, 1.0), initialize=1.0, doc="cos(theta) [-]")
    m.sin_theta = pyo.Var(m.K, bounds=(0.0, 1.0), initialize=0.0, doc="sin(theta) [-]")
    m.p_y = pyo.Var(m.K, bounds=(0.0, prob.geom.w_F), doc="finger position from the far face's bottom edge [m]")
    # input polytope U and the external normal force bounds
    m.f_nP = pyo.Var(m.K, bounds=(0.0, prob.f_P_max), doc="finger normal force [N]")
    m.f_tP = pyo.Var(m.K, bounds=(-prob.f_P_max, prob.f_P_max), doc="finger tangential force [N]")
    m.f_nA = pyo.Var(m.K, bounds=(0.0, prob.f_u), doc="wall normal force at A [N]")
    m.f_nB = pyo.Var(m.K, bounds=(0.0, prob.f_u), doc="floor normal force at B [N]")
    m.omega = pyo.Var(m.I, bounds=(0.0, prob.omega_max), doc="rotation rate [rad/s]; >= 0 by (4)")
    m.p_dot_plus = pyo.Var(m.I, bounds=(0.0, None), doc="finger slip rate toward +t_P [m/s]")
    m.p_dot_minus = pyo.Var(m.I, bounds=(0.0, None), doc="finger slip rate toward -t_P [m/s]")


def _equilibrium(m: pyo.ConcreteModel, prob: Problem) -> None:
    m.cos_link = pyo.Constraint(m.K, rule=lambda m, k: m.cos_theta[k] == pyo.cos(m.theta[k]))
    m.sin_link = pyo.Constraint(m.K, rule=lambda m, k: m.sin_theta[k] == pyo.sin(m.theta[k]))

    # eq. (1) with the slipping law (4) substituted, at every knot including k = N (model.md 2.1)
    def rule(m, k, i):
        f_x, f_y = finger_force(m, k)
        res = mechanics.equilibrium_residuals_pos(positions(m, prob, k), m.f_nA[k], m.f_nB[k], f_x, f_y, prob.mu_A, prob.mu_B, prob.mg)
        return res[i] == 0

    m.equilibrium = pyo.Constraint(m.K, [0, 1, 2], rule=rule)


def _kinematics(m: pyo.ConcreteModel, prob: Problem) -> None:
    # theta_{k+1} = theta_k + dt omega_k and p_y,k+1 = p_y,k + dt (p_dot+ - p_dot-) (model.md 2.3)
    m.theta_step = pyo.Constraint(m.I, rule=lambda m, k: m.theta[k + 1] == m.theta[k] + prob.dt * m.omega[k])
    m.p_y_step = pyo.Constraint(
        m.I, rule=lambda m, k: m.p_y[k + 1] == m.p_y[k] + prob.dt * (m.p_dot_plus[k] - m.p_dot_minus[k])
    )


def _finger(m: pyo.ConcreteModel, prob: Problem) -> None:
    # eq. (5): sliding toward +t_P forces f_tP = +mu_P f_nP and vice versa; cone at the unpaired knot
    def plus(m, k):
        j = prob.paired_knot(k)
        return complements(m.p_dot_plus[k] >= 0, prob.mu_P * m.f_nP[j] - m.f_tP[j] >= 0)

    def minus(m, k):
        j = prob.paired_knot(k)
        return complements(m.p_dot_minus[k] >= 0, prob.mu_P * m.f_nP[j] + m.f_tP[j] >= 0)

    m.finger_plus = Complementarity(m.I, rule=plus)
    m.finger_minus = Complementarity(m.I, rule=minus)
    k0 = prob.unpaired_knot
    m.cone = pyo.Constraint([1, -1], rule=lambda m, s: prob.mu_P * m.f_nP[k0] - s * m.f_tP[k0] >= 0)


def _boundary(m: pyo.ConcreteModel, prob: Problem) -> None:
    # x_s = [theta_0, p_y,0] and theta_N = theta_goal; p_y,N free (model.md 2.3)
    m.theta[0].fix(prob.theta_start)
    m.p_y[0].fix(prob.p_y_start)
    m.theta[prob.N].fix(prob.theta_goal)


def tracking_cost(m: pyo.ConcreteModel, prob: Problem):
    """The benchmark cost (13a): sum_k (x_k - x_g)' Q (x_k - x_g) + u_k' R u_k, k = 0..N-1 (SI)."""
    q_theta, q_p = prob.Q
    r_n, r_t = prob.R
    cost = sum(q_theta * (m.theta[k] - prob.theta_goal) ** 2 + r_n * m.f_nP[k] ** 2 + r_t * m.f_tP[k] ** 2 for k in prob.intervals)
    if prob.p_y_goal is not None:  # the paper has no p_y goal (Q_22 = 0, model.md 6 #9); ours is optional
        cost += sum(q_p * (m.p_y[k] - prob.p_y_goal) ** 2 for k in prob.intervals)
    return cost


def build_trajectory(prob: Problem) -> pyo.ConcreteModel:
    """A Pyomo model with every constraint of (13b), (13c): FK, equilibrium, finger, bounds, boundary."""
    m = pyo.ConcreteModel(name=prob.name)
    _variables(m, prob)
    _equilibrium(m, prob)
    _kinematics(m, prob)
    _finger(m, prob)
    _boundary(m, prob)
    return m
