"""Spec -> Pyomo MPEC: the trajectory (eq. 13), the robust bilevel objective (eqs. 15-17), good
initial points, and the map back from a solved model to a `Plan`."""

from .lowerlevel import LowerLevelLP
from .model import compile_problem, plan_from_model
from .plan import PLAN_FORMAT, Plan
from .problem import Problem, problem_from_spec

__all__ = ["LowerLevelLP", "PLAN_FORMAT", "Plan", "Problem", "compile_problem", "plan_from_model", "problem_from_spec"]
