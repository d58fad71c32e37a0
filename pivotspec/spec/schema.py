"""JSON Schema of the spec language, for editors (yaml-language-server) and `pivotspec schema`."""

from __future__ import annotations

import json

from .models import Spec

def json_schema() -> dict:
    """The spec language's JSON Schema; `extends` is allowed here since editors see unmerged files."""
    schema = Spec.model_json_schema()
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
