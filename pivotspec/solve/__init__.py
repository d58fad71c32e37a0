"""MPEC -> NLP solving: relaxation homotopy on IPOPT (CasADi in process, or AMPL), certified.

Public API: ``solve_mpec``, ``MPECResult``, ``load_profile`` (and ``SolverProfile``).
"""

from .mpec import MPECResult, solve_mpec
from .profiles import SolverProfile, load_profile
from .reformulation import MPECError

__all__ = ["MPECError", "MPECResult", "SolverProfile", "load_profile", "solve_mpec"]
