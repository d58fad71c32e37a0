"""pivotspec: robust pivoting manipulation by bilevel optimisation of frictional stability margins.

The Python API (docs/python-api.md)::

    import pivotspec as ps
    spec = ps.load_spec("specs/gear1-bilevel-mass.yaml")
    spec.object.mass = 0.12                     # kg
    run = ps.solve(spec, out="runs")            # compile, solve, check, write runs/<name>-<hash>/
    print(run.margins, run.certified)

Every public name loads its module on first use (PEP 562), so `import pivotspec` loads no Pyomo,
CasADi, CVXPY, PyBullet or matplotlib. Stages (one folder each, imports pointing one way): spec ->
model -> compile -> solve -> pipeline -> check -> replay/report, with `mechanics` a leaf they all
use, `api` and `cli` on top.
"""

from __future__ import annotations

import sys
from importlib import import_module
from types import ModuleType
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: public name -> the module that defines it, imported when the name is first used
_LAZY = {
    **dict.fromkeys(("load_spec", "Spec", "SpecError"), "pivotspec.spec"),
    **dict.fromkeys(("Plan", "Certificate", "PlanInputError"), "pivotspec.model"),
    **dict.fromkeys(
        ("solve", "check", "replay", "batch", "report", "Run", "SolveFailed", "Replay", "Trial"), "pivotspec.api"
    ),
    **dict.fromkeys(("MpcSettings", "ReplayInputError"), "pivotspec.replay"),
    **dict.fromkeys(("BatchResult", "BatchInputError", "BatchInterrupted"), "pivotspec.batch"),
    **dict.fromkeys(("Report", "ReportInputError"), "pivotspec.report"),
}
__all__ = [
    "BatchInputError",
    "BatchInterrupted",
    "BatchResult",
    "Certificate",
    "MpcSettings",
    "Plan",
    "PlanInputError",
    "Replay",
    "ReplayInputError",
    "Report",
    "ReportInputError",
    "Run",
    "SolveFailed",
    "Spec",
    "SpecError",
    "Trial",
    "__version__",
    "batch",
    "check",
    "load_spec",
    "replay",
    "report",
    "solve",
]

if TYPE_CHECKING:
    from pivotspec.api import Replay, Run, SolveFailed, Trial, batch, check, replay, report, solve
    from pivotspec.batch import BatchInputError, BatchInterrupted, BatchResult
    from pivotspec.model import Certificate, Plan, PlanInputError
    from pivotspec.replay import MpcSettings, ReplayInputError
    from pivotspec.report import Report, ReportInputError
    from pivotspec.spec import Spec, SpecError, load_spec


def __getattr__(name: str) -> Any:
    """A public name, imported from its module on first use and kept."""
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})


class _Package(ModuleType):
    """pivotspec's module object. The API's `check`, `replay`, `batch` and `report` share their names
    with subpackages, and importing a subpackage binds it on its parent (`pivotspec.check = <module>`):
    that binding is not kept, so `ps.check` stays the function. Code reaches the subpackages by their
    full names (`from pivotspec.check import certify_plan`, `sys.modules`), which never use it."""

    def __setattr__(self, name: str, value: object) -> None:
        if isinstance(value, ModuleType) and _LAZY.get(name) == "pivotspec.api":
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
