"""Issue 9 item 7: the JSON Schema uses standard keywords only, so a validator enforces every bound."""

from __future__ import annotations

import json

import jsonschema
import pytest
import yaml
from hardening_support import ROOT

SCHEMA = json.loads((ROOT / "schema/pivotspec.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
SHIPPED = sorted((ROOT / "specs").rglob("*.yaml"))


def _keys(node):
    if isinstance(node, dict):
        for key, value in node.items():
            yield key
            yield from _keys(value)
    elif isinstance(node, list):
        for item in node:
            yield from _keys(item)


def test_schema_is_valid_and_standard():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    assert not {"gt", "ge", "lt", "le"} & set(_keys(SCHEMA))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT / "specs")))
def test_shipped_specs_and_bases_are_valid(path):
    errors = [e.message for e in VALIDATOR.iter_errors(yaml.safe_load(path.read_text()))]
    assert not errors


GOOD = {"pivotspec": 1, "name": "x", "object": {"shape": "box", "mass": "140 g", "length": 0.084, "width": "20 mm"}}


@pytest.mark.parametrize(
    "where, value",
    [
        (("object", "mass"), 0),  # exclusiveMinimum 0
        (("object", "mass"), -0.1),
        (("object", "length"), "2**3 mm"),  # an expression, not a unit string
        (("object", "width"), "mm"),  # a bare unit
        (("task", "horizon"), 2001),  # maximum 2000
        (("task", "horizon"), "60"),  # an integer is an integer
        (("task", "goal"), {"theta": 1.6}),  # maximum pi/2
        (("contacts", "wall"), {"mu": 2.5}),  # maximum 2
        (("gravity",), 9.81),  # exclusiveMaximum 0
        (("robustness", "alpha"), 1.5),
    ],
)
def test_out_of_range_values_are_rejected(where, value):
    assert VALIDATOR.is_valid(GOOD)
    spec = json.loads(json.dumps(GOOD))
    node = spec
    for key in where[:-1]:
        node = node.setdefault(key, {})
    node[where[-1]] = value
    assert not VALIDATOR.is_valid(spec), (where, value)
