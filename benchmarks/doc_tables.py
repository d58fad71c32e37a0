"""Write a benchmark's table into its doc, between the markers `<!-- NAME -->` and `<!-- /NAME -->`."""

from __future__ import annotations

from pathlib import Path


def write_between(doc: Path, name: str, lines: list[str]) -> None:
    """Replace what stands between the doc's two markers of `name` with `lines`; the rest stays."""
    text = doc.read_text()
    begin, end = f"<!-- {name} -->", f"<!-- /{name} -->"
    start, stop = text.index(begin) + len(begin), text.index(end)
    doc.write_text(text[:start] + "\n" + "\n".join(lines) + "\n" + text[stop:])
