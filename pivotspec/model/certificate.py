"""The content of certificate.json (docs/certificate.md) as pydantic models."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

CERTIFICATE_FORMAT = "pivotspec-certificate/1"
CERTIFICATE_FILE = "certificate.json"  # a certificate's name in a run directory
Verdict = Literal["pass", "warn", "fail"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Check(_Strict):
    """One check: the worst value over the plan, its tolerance, the verdict and where it occurs."""

    name: str
    value: float | None = Field(
        description="worst residual or disagreement, in `unit`; null: not comparable (see detail)"
    )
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

    @property
    def optimum(self) -> float:
        """The optimum of an optimal LP, in its kind's SI unit; a ValueError for any other status."""
        if self.value is None:
            raise ValueError(f"an LP that ended {self.status} has no optimum")
        return self.value


class LPRecord(_Strict):
    """The lower-level LP of one type, direction and knot, solved every way (per-knot table)."""

    knot: int
    kind: str = Field(description="the registered uncertainty kind (pivotspec.model.uncertainty)")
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
    plan_digest: str | None = Field(
        None, description="Plan.digest() of the plan checked: replay trusts the verdict only for that plan"
    )
    uncertainty: str
    profile: str = Field(description="solver profile whose tolerances apply")
    failures: list[str] = Field(description="one line per failed check")
    warnings: list[str] = Field(description="one line per warning (does not fail the certificate)")
    checks: list[Check]
    executability: list[Check] = Field(
        default_factory=list, description="can a real finger execute the plan (docs/execution.md)"
    )
    lp: list[LPRecord]
    solver_options: dict[str, dict]
    versions: dict[str, str]

    def check(self, name: str) -> Check:
        """The check called ``name``."""
        return next(c for c in self.checks if c.name == name)
