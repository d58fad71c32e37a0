"""The strict pydantic base of every spec model (spec/models.py and the shapes of spec/shapes/)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class _Model(BaseModel):
    """Strict base: unknown keys are errors, NaN/inf refused, values re-validated on copy, no type
    coercion (an integer is an integer, not the string '60'; a number is not a string)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_assignment=True, strict=True)
