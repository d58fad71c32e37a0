"""The content of certificate.json (docs/certificate.md) as pydantic models."""

from __future__ import annotations

import math
from typing import Literal, Sequence

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .tolerances import Tolerance

CERTIFICATE_FORMAT = "pivotspec-certificate/1"
Verdict = Literal["pass", "warn", "fail"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Check(_Strict):
    """One check: the worst value over the plan, its tolerance, the verdict and where it occurs."""

    name: str
    value: float | None = Field(description="worst residual or disagreement, in `unit`; null: not comparable (see detail)")
    tolerance: float
    unit: str
    verdict: Verdict
    knot: int | None = Field(description="where the worst value occurs: a knot, or interval k (knot k to k+1)")
    at: Literal["knot", "interval"] | None
    source: str = Field(description="where the tolerance comes from")
    detail: str = ""

    def line(self) -> str:
        """One line for a report: name, location, value against tolerance."""
        where = "" if self.knot is None else f" at {self.at} {self.knot}"
        value = "not comparable" if self.value is None else f"{self.value:.3g} {self.unit}"
        extra = f" ({self.detail})" if self.detail else ""
        return f"{self.name}{where}: {value} (tolerance {self.tolerance:g} {self.unit}){extra}"


class LPSolve(_Strict):
    """One LP outcome: status and optimum (null unless optimal)."""

    status: str
    value: float | None
    iterations: int | None = None
    polished: bool | None = None


class LPRecord(_Strict):
    """The lower-level LP of one type, direction and knot, solved every way (per-knot table)."""

    knot: int
    kind: Literal["mass", "com", "friction"]
    sign: Literal["+", "-"]
    closed_form: LPSolve
    binding: str | None = Field(description="row that attains the closed-form optimum: A, B, cap (null: none)")
    solvers: dict[str, LPSolve]
    plan: float | None = Field(description="the margin stored in plan.margins")
    mpec: float | None = Field(None, description="the MPEC's own lower-level value y (planned type only)")


class Certificate(_Strict):
    """Independent verification of one plan: every check, the LP table and one verdict."""

    format: str = CERTIFICATE_FORMAT
    verdict: Literal["certified", "failed"]
    plan: str = Field(description="the plan's spec name")
    plan_status: str = Field(description="status the solver gave the plan (recorded, not trusted)")
    uncertainty: str
    profile: str = Field(description="solver profile whose tolerances apply")
    failures: list[str] = Field(description="one line per failed check")
    warnings: list[str] = Field(description="one line per warning (does not fail the certificate)")
    checks: list[Check]
    lp: list[LPRecord]
    solver_options: dict[str, dict]
    versions: dict[str, str]

    def check(self, name: str) -> Check:
        """The check called ``name``."""
        return next(c for c in self.checks if c.name == name)


def worst_check(name: str, violation: Sequence[float], tol: Tolerance, unit: str, *,
                at: Literal["knot", "interval"], index: Sequence[int] | None = None, detail: str = "") -> Check:  # fmt: skip
    """A check from non-negative violations per knot or interval: fails where the largest exceeds tol.

    NaN counts as the worst possible value (a residual that cannot be evaluated never passes).
    """
    v = np.asarray(violation, dtype=float)
    index = list(range(len(v))) if index is None else list(index)
    if v.size == 0:
        return Check(name=name, value=0.0, tolerance=tol.value, unit=unit, verdict="pass", knot=None, at=None,
                     source=tol.source, detail=detail)  # fmt: skip
    i = int(np.argmax(np.where(np.isnan(v), np.inf, v)))
    value = float(v[i])
    ok = math.isfinite(value) and value <= tol.value
    where = index[i] if value != 0 else None  # an exact zero everywhere has no worst place
    return Check(name=name, value=value if math.isfinite(value) else None, tolerance=tol.value, unit=unit,
                 verdict="pass" if ok else "fail", knot=where, at=None if where is None else at, source=tol.source,
                 detail=detail if math.isfinite(value) else f"{detail}; value is {value}".lstrip("; "))  # fmt: skip
