"""Loading specs: YAML -> merged document -> validated, resolved `Spec`, with positioned errors."""

from __future__ import annotations

import copy
import itertools
import math
import re
import types
import typing
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from .errors import SpecError, SpecIssue, path_str, short_value
from .extends import resolve_extends
from .models import RangeSweep, Spec
from .physical import resolve
from .shapes import shape_names
from .units import number_as_text_hint, range_si
from .yamlio import Document

SWEEP = "sweep"
#: variants one sweep may expand to: 10000 plans are hours of batch on a 2-core machine, and more is
#: a slip (three ranges of 1000 values are 10^9 variants, which validate would expand for days)
MAX_VARIANTS = 10_000


def _data_path(data, loc: tuple) -> tuple:
    """The path into the data that a pydantic `loc` names (union tags and validator names skipped)."""
    path: tuple = ()
    for part in loc:
        if (
            isinstance(data, dict)
            and part in data
            or isinstance(data, list)
            and isinstance(part, int)
            and 0 <= part < len(data)
        ):
            data = data[part]
        elif isinstance(data, dict) and (part == data.get("shape") or "[" in str(part)):
            continue  # a union tag or a validator's name, not a field
        else:
            if isinstance(part, str) and isinstance(data, dict):
                path += (part,)  # a missing field: report it under its own name
            break
        path += (part,)
    return path


def _model_fields(annotation, value) -> dict | None:
    """The pydantic fields of the model `annotation` stands for (the union member matching `value`)."""
    models = [a for a in _flatten(annotation) if isinstance(a, type) and issubclass(a, BaseModel)]
    for model in models:
        shape = model.model_fields.get("shape")
        if len(models) == 1 or (
            shape and isinstance(value, dict) and value.get("shape") in typing.get_args(shape.annotation)
        ):
            return model.model_fields
    return None


def _flatten(annotation) -> list:
    """All types inside an annotation (unions, Annotated, Optional)."""
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType, typing.Annotated):
        return [
            t for arg in typing.get_args(annotation)[: 1 if origin is typing.Annotated else None] for t in _flatten(arg)
        ]
    return [annotation]


def _list_item(annotation):
    """The item type of a list annotation, or None."""
    for t in _flatten(annotation):
        if typing.get_origin(t) is list:
            return typing.get_args(t)[0]
    return None


def _walk(data, path: tuple, model: type[BaseModel] = Spec):
    """(annotation, value) of the `model` field (a Spec's by default) at `path` for this data, or None if none is
    there."""
    annotation, value = model, data
    for part in path:
        if isinstance(part, int):
            annotation = _list_item(annotation)
            if annotation is None or not isinstance(value, list) or not 0 <= part < len(value):
                return None
            value = value[part]
            continue
        fields = _model_fields(annotation, value)
        if fields is None or part not in fields:
            return None
        annotation = fields[part].annotation
        value = value.get(part) if isinstance(value, dict) else None
    return annotation, value


def field_exists(data: dict, path: tuple) -> bool:
    """Whether `path` (keys and indices) names a field of the Spec model for this data (not `sweep`)."""
    return path[:1] != (SWEEP,) and _walk(data, path) is not None


_MESSAGES = {
    "missing": "required field is missing",
    "union_tag_not_found": "missing 'shape'; expected {shapes}",
    "union_tag_invalid": "unknown shape; expected {shapes}",
}


def _shapes_text() -> str:
    """The registered shapes as a message lists them: `'box' or 'peg'`."""
    names = [f"'{n}'" for n in shape_names()]
    return " or ".join(filter(None, [", ".join(names[:-1]), names[-1]]))


_REWORDING = [
    ("Value error, ", ""),
    ("Input should be greater", "expected a value greater"),
    ("Input should be less", "expected a value less"),
    ("Input should be ", "expected "),
    ("String should match pattern", "expected a string matching the pattern"),
]


def _format(err: ErrorDetails) -> str:
    """A pydantic error message in our words: what was expected."""
    msg = err["msg"]
    for theirs, reworded in _REWORDING:
        msg = msg.replace(theirs, reworded)
    ours = _MESSAGES.get(err["type"])
    return (ours.format(shapes=_shapes_text()) if ours else msg) + _yaml_number_hint(err)


def _yaml_number_hint(err: ErrorDetails) -> str:
    """Why a number the user wrote is text (`number_as_text_hint`), for a pydantic number error."""
    value = err.get("input")
    if not (err["type"].startswith(("float_", "int_")) and isinstance(value, str)):
        return ""
    return number_as_text_hint(value, integer=err["type"].startswith("int_"))


def validation_issues(doc: Document, exc: ValidationError, model: type[BaseModel] = Spec) -> list[SpecIssue]:
    """Each pydantic error of `doc`'s data (validated as `model`) as a SpecIssue: its file, line, field and what was
    expected."""
    issues = []
    for err in exc.errors(include_url=False):
        path = _data_path(doc.data, err["loc"])
        value = None if err["type"] in ("missing", "extra_forbidden") else short_value(err.get("input"))
        message = _format(err)
        if err["type"] == "extra_forbidden":
            message = f"unknown field '{path[-1]}'" + _expected_keys(doc.data, path[:-1], model)
        issues.append(SpecIssue(doc.position(path), path_str(path), message, value))
    return issues


def _expected_keys(data, parent: tuple, model: type[BaseModel]) -> str:
    """', expected one of: ...' listing the fields allowed beside an unknown key."""
    found = _walk(data, parent, model)
    fields = _model_fields(*found) if found else None
    return f"; expected one of: {', '.join(fields)}" if fields else ""


def build_spec(doc: Document) -> Spec:
    """Validate a merged document into a resolved `Spec`, or raise `SpecError` listing all issues."""
    try:
        spec = Spec.model_validate(doc.data)
    except ValidationError as exc:
        raise SpecError(sorted(validation_issues(doc, exc), key=_order)) from None
    spec, problems = resolve(spec, written=lambda path: _in_user_file(doc, path))
    if problems:
        raise SpecError([_physical_issue(doc, path, msg, value) for path, msg, value in problems])
    return spec


def _in_user_file(doc: Document, path: tuple) -> bool:
    """Whether the user's own file (not a base) sets `path` (a sweep entry counts as the user's)."""
    return path in doc.positions and doc.positions[path].file == doc.positions[()].file


def _physical_issue(doc: Document, path: tuple, msg: str, value) -> SpecIssue:
    """A physical-check issue at the line that set `path`; a field no file sets is a default: the
    issue then points at the user's file and says so (not at an unrelated line of a base)."""
    if path in doc.positions:
        return SpecIssue(doc.position(path), path_str(path), msg, str(value))
    return SpecIssue(
        doc.positions[()],
        path_str(path),
        f"{msg}; {path_str(path)} is not set in the spec, so its default applies",
        str(value),
    )


def _order(issue: SpecIssue):
    return (issue.position.file, issue.position.line, issue.position.column)


def load_spec(path: Path | str) -> Spec:
    """Load one spec file (with its bases) into a resolved `Spec`; a sweep is validated, not expanded."""
    doc = resolve_extends(path)
    spec = build_spec(doc)
    if spec.sweep:
        sweep_variants(doc)  # all variants must be valid for the file to be valid
    return spec


def load_specs(path: Path | str) -> list[Spec]:
    """Load a spec file into the concrete specs it stands for: itself, or every sweep variant."""
    doc = resolve_extends(path)
    spec = build_spec(doc)
    return sweep_variants(doc) if spec.sweep else [spec]


def _sweep_values(values) -> list[tuple]:
    """(value, label) of every value one sweep entry stands for: a range's values are SI numbers,
    given to the field with their SI unit (`range_si`) and named by the number."""
    if isinstance(values, list):
        return [(v, v) for v in values]
    rng = RangeSweep.model_validate(values)
    lo, hi, unit = range_si(rng.start, rng.stop)
    numbers = [float(x) for x in np.linspace(lo, hi, rng.num)]
    return [(x if unit is None else f"{x!r} {unit}", x) for x in numbers]


def parse_path(text: str) -> tuple:
    """`object.rectangles[0].width` -> ('object', 'rectangles', 0, 'width')."""
    out: list = []
    for part in text.split("."):
        name, *indices = part.replace("]", "").split("[")
        out.append(name)
        out.extend(int(i) for i in indices if i.isdigit())
    return tuple(out)


def sweep_variants(doc: Document) -> list[Spec]:
    """Expand `sweep:` into one resolved Spec per combination (cartesian product, file order).

    Each variant is named `<name>--<field>=<value>...`; an invalid variant's errors point at the
    sweep entry that produced it.
    """
    sweep = doc.data[SWEEP]
    issues: list[SpecIssue] = []
    axes = []
    for key, values in sweep.items():
        path = parse_path(key)
        if not field_exists(doc.data, path):
            issues.append(
                SpecIssue(
                    doc.position((SWEEP, key)),
                    f"{SWEEP}.{key}",
                    "sweep over a field that does not exist in the spec language",
                )
            )
            continue
        try:
            vals = _sweep_values(values)
        except ValueError as exc:
            issues.append(SpecIssue(doc.position((SWEEP, key)), f"{SWEEP}.{key}", str(exc)))
            continue
        if not vals:
            issues.append(SpecIssue(doc.position((SWEEP, key)), f"{SWEEP}.{key}", "expected at least one value"))
        axes.append((key, path, vals))
    count = math.prod(len(vals) for _, _, vals in axes)
    if count > MAX_VARIANTS:
        counts = " x ".join(str(len(vals)) for _, _, vals in axes)
        issues.append(
            SpecIssue(
                doc.position((SWEEP,)),
                SWEEP,
                f"expands to {counts} = {count} variants; at most {MAX_VARIANTS} (split it into several sweep files)",
            )
        )
    if issues:
        raise SpecError(issues)
    variants = []
    for combo in itertools.product(*[[(key, path, v) for v in vals] for key, path, vals in axes]):
        data = copy.deepcopy(doc.data)
        del data[SWEEP]
        positions = dict(doc.positions)
        label = []
        for key, path, (value, shown) in combo:
            _set(data, path, value)
            positions.update({p: doc.position((SWEEP, key)) for p in list(positions) if p[: len(path)] == path})
            positions[path] = doc.position((SWEEP, key))
            label.append(f"{path[-1]}={shown}")
        data["name"] = re.sub(r"[^A-Za-z0-9_.=-]", "", f"{data.get('name', 'spec')}--" + "--".join(label))
        try:
            variants.append(build_spec(Document(data, positions)))
        except SpecError as exc:
            issues.extend(exc.issues)
    if issues:
        raise SpecError(issues)
    return variants


def _set(data, path: tuple, value) -> None:
    for part in path[:-1]:
        data = data.setdefault(part, {}) if isinstance(data, dict) else data[part]
    data[path[-1]] = value
