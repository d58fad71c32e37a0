"""Reading YAML into plain data while remembering where every key and item stands.

PyYAML's composer gives nodes with marks; we convert them ourselves so that duplicate keys are an
error (not last-wins), alias expansion is bounded (no "billion laughs"), nesting depth is bounded
before the recursive composer sees it and again through aliases (which must not form a cycle), and
every field path maps to its line and column.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pivotspec.inputfiles import InputFileError, read_bytes_bounded

from .errors import Position, SpecError, SpecIssue, file_position, path_str, short_value

MAX_BYTES = 1 << 20
MAX_DEPTH = 32
MAX_NODES = 20_000

Path_ = tuple  # a field path: keys (str) and list indices (int)


@dataclass
class Document:
    """Plain data of one (merged) spec plus the position of every path in it.

    `positions[path]` is the position of the key (for mapping entries) or the item (for list
    items) at `path`; `positions[()]` is the start of the document.
    """

    data: Any
    positions: dict[Path_, Position] = field(default_factory=dict)

    def position(self, path: Path_) -> Position:
        """The position of `path`, or of its nearest ancestor that has one."""
        path = tuple(path)
        while path and path not in self.positions:
            path = path[:-1]
        return self.positions.get(path) or next(iter(self.positions.values()))


def _issue(pos: Position, message: str, fieldpath: Path_ = ()) -> SpecError:
    return SpecError([SpecIssue(pos, path_str(fieldpath), message)])


def _mark_position(name: str, mark) -> Position:
    return Position(name, mark.line + 1, mark.column + 1)


def _decode(name: str, raw: bytes) -> str:
    """Bytes -> text, refusing binary content with the line where it starts."""
    nul = raw.find(b"\x00")
    if nul >= 0:
        line = raw[:nul].count(b"\n") + 1
        raise _issue(file_position(name, line), "file contains binary data (a NUL byte); expected UTF-8 YAML text")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise _issue(file_position(name, line), "file is not UTF-8 text; expected a YAML spec") from None


def _prescan(name: str, text: str) -> None:
    """Bound nesting depth and event count with the iterative parser, before composing."""
    depth = 0
    for count, event in enumerate(yaml.parse(text, Loader=yaml.SafeLoader)):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_DEPTH:
                raise _issue(
                    _mark_position(name, event.start_mark), f"nesting deeper than {MAX_DEPTH} levels; a spec is shallow"
                )
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1
        if count > MAX_NODES:
            raise _issue(_mark_position(name, event.start_mark), f"more than {MAX_NODES} YAML nodes; a spec is short")


_PLAIN_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")


class _Converter:
    """Node graph -> plain data with positions; aliases expanded under a node budget."""

    def __init__(self, name: str, loader: yaml.SafeLoader):
        self.name = name
        self.loader = loader
        self.budget = MAX_NODES
        self.positions: dict[Path_, Position] = {}
        self.open: set[int] = set()  # ids of the collection nodes being converted: the path's ancestors

    def pos(self, node) -> Position:
        return _mark_position(self.name, node.start_mark)

    def construct(self, node, path: Path_) -> Any:
        """A scalar's value; one that YAML's resolver matched but cannot build (`2001-13-45` as a
        date, an integer of 5000 digits, `!!int 12a`) is an error at its node, not a traceback."""
        try:
            return self.loader.construct_object(node, deep=True)
        except yaml.YAMLError:  # the constructor's own errors carry their mark: read_yaml reports them
            raise
        except Exception as exc:  # noqa: BLE001 - the constructors raise ValueError, OverflowError, binascii.Error, ...
            raise _issue(self.pos(node), _unbuildable(node, exc), path) from None

    def convert(self, node, path: Path_) -> Any:
        self.budget -= 1
        if self.budget < 0:  # blame the top-level entry whose aliases blew up
            raise _issue(
                self.positions.get(path[:1], self.pos(node)),
                "YAML aliases expand to too many nodes (alias bomb?); write the data out",
                path[:1],
            )
        if isinstance(node, yaml.ScalarNode):
            return self.construct(node, path)
        if node.tag not in _PLAIN_TAGS:
            raise _issue(self.pos(node), f"unsupported YAML tag {node.tag!r}; a spec holds plain data", path)
        # the prescan bounded the text's nesting; aliases can still nest deeper, or in a circle
        if id(node) in self.open:
            raise _issue(
                self.positions.get(path, self.pos(node)),
                "a YAML alias refers to a node that contains it (a cycle); write the data out",
                path,
            )
        if len(path) >= MAX_DEPTH:  # blamed on the top-level entry, as the alias bomb is
            raise _issue(
                self.positions.get(path[:1], self.pos(node)),
                f"nesting deeper than {MAX_DEPTH} levels through YAML aliases; a spec is shallow",
                path[:1],
            )
        self.open.add(id(node))
        try:
            return self._mapping(node, path) if isinstance(node, yaml.MappingNode) else self._sequence(node, path)
        finally:
            self.open.discard(id(node))

    def _sequence(self, node, path: Path_) -> list:
        items = []
        for i, child in enumerate(node.value):
            self.positions.setdefault(path + (i,), self.pos(child))
            items.append(self.convert(child, path + (i,)))
        return items

    def _mapping(self, node, path: Path_) -> dict:
        if any(k.tag == "tag:yaml.org,2002:merge" for k, _ in node.value):
            raise _issue(self.pos(node), "YAML merge keys ('<<') are not supported; use 'extends:'", path)
        out: dict = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise _issue(self.pos(key_node), "mapping keys must be plain names", path)
            key = self.construct(key_node, path)
            if not isinstance(key, str):
                key = str(key)
            if key in out:
                first = self.positions[path + (key,)]
                raise _issue(
                    self.pos(key_node), f"duplicate key '{key}' (first defined at line {first.line})", path + (key,)
                )
            self.positions[path + (key,)] = self.pos(key_node)
            out[key] = self.convert(value_node, path + (key,))
        return out


def _unbuildable(node, exc: Exception) -> str:
    """Why a scalar could not be built, in our words: what was expected."""
    kind = node.tag.rsplit(":", 1)[-1]  # int, float, timestamp, ...
    digits, limit = sum(c.isdigit() for c in node.value), sys.get_int_max_str_digits()  # 0: no limit
    if kind == "int" and 0 < limit < digits:  # Python refuses to convert so many digits
        return f"an integer of {digits} digits; expected a number of at most {limit} digits"
    quote = "; quote it to write text" if node.style is None else ""  # YAML guessed the type of a plain scalar
    return f"cannot read {short_value(node.value)} as a YAML {kind} ({exc}){quote}"


#: what a spec file must hold, in messages
SPEC_MAPPING = "a mapping starting with 'pivotspec: 1'"


def read_yaml(path: Path | str, what: str = "spec", expected: str = SPEC_MAPPING) -> Document:
    """Read one YAML file into a `Document`; any problem becomes a `SpecError` with its line.
    `what` and `expected` name the kind of file and its content in messages (a spec by default)."""
    name = str(path)
    try:
        raw = read_bytes_bounded(path, MAX_BYTES, f"{what} (a short YAML file)")
    except InputFileError as exc:
        raise _issue(file_position(name), str(exc)) from None
    text = _decode(name, raw)
    if not text.strip() or all(not ln.strip() or ln.lstrip().startswith("#") for ln in text.splitlines()):
        raise _issue(file_position(name), f"file is empty; expected {expected}")
    try:
        _prescan(name, text)
        loader = yaml.SafeLoader(text)
        try:
            node = loader.get_single_node()
            converter = _Converter(name, loader)
            converter.positions[()] = file_position(name)
            data = converter.convert(node, ())
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        pos = _mark_position(name, mark) if mark else file_position(name)
        problem = ", ".join(filter(None, (exc.context, exc.problem))) or "invalid YAML"
        raise _issue(pos, f"YAML syntax error: {problem}") from None
    except yaml.reader.ReaderError as exc:
        line = text[: exc.position].count("\n") + 1
        raise _issue(
            file_position(name, line), f"unprintable character {exc.character!r}; expected YAML text"
        ) from None
    except yaml.YAMLError as exc:  # any other parser complaint, still reported with the file
        raise _issue(file_position(name), f"YAML error: {exc}") from None
    if not isinstance(data, dict):
        raise _issue(file_position(name), f"the document is a {type(data).__name__}; expected {expected}")
    return Document(data, converter.positions)
