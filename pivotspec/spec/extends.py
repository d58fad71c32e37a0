"""`extends:` resolution: deep merge of a spec over its bases, keeping every value's position.

Mappings merge key by key; lists and scalars of the extending file replace the base's. A value
keeps the position of the file that supplied it, so errors point into the right file.
"""

from __future__ import annotations

from pathlib import Path

from .errors import SpecError, SpecIssue, short_value
from .yamlio import Document, read_yaml

EXTENDS = "extends"
VERSION = "pivotspec"


def _merge(base: Document, over: Document, path: tuple = ()) -> None:
    """Merge `over` into `base` in place at `path` (both documents' data share the path)."""
    target = base.data if not path else _get(base.data, path)
    source = over.data if not path else _get(over.data, path)
    for key, value in source.items():
        sub = path + (key,)
        if isinstance(value, dict) and isinstance(target.get(key), dict):
            base.positions[sub] = over.positions[sub]
            _merge(base, over, sub)
            continue
        for p in [p for p in base.positions if p[: len(sub)] == sub]:
            del base.positions[p]
        target[key] = value
        base.positions.update({p: pos for p, pos in over.positions.items() if p[: len(sub)] == sub})


def _get(data, path: tuple):
    for key in path:
        data = data[key]
    return data


def _base_names(doc: Document) -> list[str]:
    """The files named by `extends:` (a string or a list)."""
    value = doc.data.get(EXTENDS)
    names = value if isinstance(value, list) else [value]
    if not names or not all(isinstance(n, str) and n.strip() for n in names):
        raise SpecError(
            [SpecIssue(doc.position((EXTENDS,)), EXTENDS, "expected a file name or a list of file names", repr(value))]
        )
    return names


def _base_path(doc: Document, path: Path, name: str) -> Path:
    """The base `name` names, relative to the extending file; a name the file system refuses (a NUL
    byte, too long, a symlink loop) is an error at `extends:`, as a missing base is."""
    try:
        base = (path.parent / name).resolve()
        found = base.exists()
    except (OSError, RuntimeError, ValueError) as exc:  # RuntimeError: a symlink loop before Python 3.13
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise SpecError(
            [SpecIssue(doc.position((EXTENDS,)), EXTENDS, f"cannot open base spec {short_value(name)}: {why}")]
        ) from None
    if not found:  # a base that is no regular file is refused by read_yaml
        raise SpecError([SpecIssue(doc.position((EXTENDS,)), EXTENDS, f"base spec {base} not found")])
    return base


def resolve_extends(path: Path | str, _chain: tuple[Path, ...] = ()) -> Document:
    """Read `path` and merge it over its bases, depth first; cycles and missing bases are errors."""
    path = Path(path)
    doc = read_yaml(path)
    if VERSION not in doc.data:
        raise SpecError(
            [SpecIssue(doc.position(()), VERSION, "missing the version field; expected 'pivotspec: 1' first")]
        )
    if EXTENDS not in doc.data:
        return doc
    chain = _chain + (path.resolve(),)
    merged: Document | None = None
    for name in _base_names(doc):
        base_path = _base_path(doc, path, name)
        if base_path in chain:
            cycle = " -> ".join(p.name for p in chain + (base_path,))
            raise SpecError([SpecIssue(doc.position((EXTENDS,)), EXTENDS, f"'extends' cycle: {cycle}")])
        base = resolve_extends(base_path, chain)
        if merged is None:
            merged = base
        else:
            _merge(merged, base)
    del doc.data[EXTENDS]
    assert merged is not None  # _base_names gives at least one name where the document has EXTENDS
    _merge(merged, doc)
    merged.positions[()] = doc.positions[()]
    return merged
