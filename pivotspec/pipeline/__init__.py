"""The pipeline layer: the stages of a solve composed, and a `Planner` that compiles them once.

spec -> model -> compile -> solve -> [pipeline] -> check -> replay / report / batch
"""

from .planner import Planner, PlanState, Replan

__all__ = ["PlanState", "Planner", "Replan"]
