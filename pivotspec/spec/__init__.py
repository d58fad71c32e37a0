"""The YAML spec language: models, loading with positioned errors, `extends`, sweeps, schema."""

from .errors import Position, SpecError, SpecIssue
from .loader import build_spec, field_exists, load_spec, load_specs, parse_path, sweep_variants
from .models import SPEC_VERSION, Spec
from .physical import object_geometry, with_defaults
from .schema import json_schema

__all__ = [
    "SPEC_VERSION",
    "Position",
    "Spec",
    "SpecError",
    "SpecIssue",
    "build_spec",
    "field_exists",
    "json_schema",
    "load_spec",
    "load_specs",
    "object_geometry",
    "parse_path",
    "sweep_variants",
    "with_defaults",
]
