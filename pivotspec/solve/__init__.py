"""MPEC -> NLP solving: relaxation homotopy on IPOPT (CasADi in process, or AMPL), certified.

Public API: ``solve_mpec``, ``MPECResult``, ``load_profile`` (and ``SolverProfile``). The solver
names load Pyomo and CasADi on first use only, so that reading a profile (the checker's
tolerances) stays light.
"""

from importlib import import_module

from .profiles import SolverProfile, load_profile

_LAZY = {"MPECResult": ".mpec", "solve_mpec": ".mpec", "MPECError": ".reformulation"}

__all__ = ["MPECError", "MPECResult", "SolverProfile", "load_profile", "solve_mpec"]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
