"""Problem -> Pyomo MPEC: the trajectory (eq. 13), the robust bilevel objective (eqs. 15-17), good
initial points, and the map back from a solved model to a `Plan` (pivotspec.model)."""

from .lowerlevel import LowerLevelLP
from .model import CompiledMPEC, compile_problem, plan_from_model

__all__ = ["CompiledMPEC", "LowerLevelLP", "compile_problem", "plan_from_model"]
