"""JSON Schema of the spec language, for editors (yaml-language-server) and `pivotspec schema`.

pydantic writes the bounds of a unit-accepting field (a number or a string) as its own `gt`, `le`,
... keys, which no JSON Schema validator knows; they are rewritten here into the standard
keywords (`exclusiveMinimum`, `maximum`, ...) on the number branch, and the string branch gets the
pattern of a unit string (`units.QUANTITY`), so editors enforce both.
"""

from __future__ import annotations

import json

from .models import Spec
from .units import QUANTITY

#: pydantic's constraint names -> JSON Schema keywords
_BOUNDS = {"gt": "exclusiveMinimum", "ge": "minimum", "lt": "exclusiveMaximum", "le": "maximum"}


def _standard_bounds(node) -> None:
    """Rewrite non-standard bound keys (in place, recursively) onto the numeric branches they bound."""
    if isinstance(node, list):
        for item in node:
            _standard_bounds(item)
        return
    if not isinstance(node, dict):
        return
    bounds = {_BOUNDS[k]: node.pop(k) for k in list(node) if k in _BOUNDS}
    branches = node.get("anyOf", [node])
    for branch in branches:
        if branch.get("type") in ("number", "integer"):
            branch.update(bounds)
        elif branch.get("type") == "string" and "pattern" not in branch and _is_quantity(node):
            branch["pattern"] = QUANTITY
    for value in node.values():
        _standard_bounds(value)


def _is_quantity(node: dict) -> bool:
    """A unit-accepting field: a number or a string (only quantities, and sweep ranges of them, are)."""
    return sorted(b.get("type", "") for b in node.get("anyOf", [])) == ["number", "string"]


def json_schema() -> dict:
    """The spec language's JSON Schema; `extends` is allowed here since editors see unmerged files."""
    schema = Spec.model_json_schema()
    _standard_bounds(schema)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "pivotspec spec"
    schema["properties"]["extends"] = {
        "description": "base spec file(s), relative to this file, deep-merged under this one",
        "anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}],
    }
    # a base file may leave out what the extending file supplies
    schema["required"] = ["pivotspec"]
    return schema


def json_schema_text() -> str:
    """The schema as committed in `schema/pivotspec.schema.json` (stable key order, newline)."""
    return json.dumps(json_schema(), indent=2, sort_keys=True) + "\n"
