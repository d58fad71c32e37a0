"""Backend selection: which route turns the relaxed MPEC into an IPOPT solve.

* ``nl``: Pyomo NL writer -> CasADi ``import_nl`` -> IPOPT in process (fast, presolved).
* ``translator``: Pyomo expressions -> CasADi SX -> IPOPT in process (no NL file).
* ``ampl``: an AMPL ``ipopt`` executable (``PIVOTSPEC_IPOPT`` or ``ipopt`` on PATH with an ASL banner).
* ``auto``: ``ampl`` if one is found and the profile prefers it, else ``nl`` with ``translator``
  as automatic fallback for whatever the NL import rejects.
"""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
from dataclasses import dataclass

from pivotspec import interrupt

from .engines import AmplEngine, CasadiEngine
from .nl_backend import compile_nl
from .profiles import SolverProfile
from .reformulation import MPECError, MPECReformulation
from .translator import compile_translator


@functools.cache
def _asl_ipopt(path: str) -> bool:
    """Does ``path -v`` print an AMPL/ASL banner (and not, say, a Python wrapper's)?"""
    try:
        # any exit: the banner decides
        out = subprocess.run([path, "-v"], capture_output=True, text=True, timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return False
    return "ASL" in out.stdout + out.stderr


def find_ampl_ipopt() -> str | None:
    """Path of a usable AMPL ``ipopt`` executable, or None."""
    for candidate in (os.environ.get("PIVOTSPEC_IPOPT"), shutil.which("ipopt")):
        if candidate and os.path.isfile(candidate) and _asl_ipopt(candidate):
            return candidate
    return None


@dataclass
class BuiltEngine:
    """A compiled engine, the backend that actually runs and why (fallback reason)."""

    engine: CasadiEngine | AmplEngine
    backend: str
    note: str = ""


def _casadi(nlp, profile: SolverProfile, rescalable: bool = False) -> CasadiEngine:
    return CasadiEngine(nlp, profile.ipopt, profile.time_limit, nlp.start_point(profile.warm_start), rescalable)


def build_engine(
    reform: MPECReformulation, profile: SolverProfile, eps0: float, rescalable: bool = False
) -> BuiltEngine:
    """Compile the relaxed clone (product rows at ``eps0``) for the profile's backend; `rescalable`:
    a CasADi engine whose scale factors can change between solves (`CasadiEngine.rescale`)."""
    choice = profile.backend
    if choice in ("ampl", "auto"):
        exe = find_ampl_ipopt()
        if choice == "ampl" and exe is None:
            raise MPECError(
                "backend 'ampl' requested but no AMPL ipopt found (set PIVOTSPEC_IPOPT or put an "
                "ASL-linked ipopt on PATH)"
            )
        if exe is not None and (choice == "ampl" or profile.prefer_ampl):
            return BuiltEngine(AmplEngine(reform, exe, profile.ipopt, profile.time_limit), "ampl")
    if choice == "translator":
        return BuiltEngine(_casadi(compile_translator(reform, eps0), profile, rescalable), "translator")
    try:
        return BuiltEngine(_casadi(compile_nl(reform, eps0), profile, rescalable), "nl")
    except MPECError:
        raise
    except Exception as exc:  # any NL write/import failure falls back
        interrupt.check()  # CasADi turns a signal into its own error: that is no reason to fall back
        if choice == "nl":
            raise
        note = f"nl route failed ({type(exc).__name__}: {exc}); used the SX translator"
        return BuiltEngine(_casadi(compile_translator(reform, eps0), profile, rescalable), "translator", note)


__all__ = ["BuiltEngine", "build_engine", "find_ampl_ipopt"]
