"""A report as a list of blocks, rendered twice: `report.md` (figures linked as files next to it)
and a self-contained `report.html` (figures inlined as base64 data URIs, no external reference)."""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass, field

MIME = {"png": "image/png", "svg": "image/svg+xml", "gif": "image/gif"}


@dataclass(frozen=True)
class Drawn:
    """A figure written next to the report: its file name, caption, and the image the HTML inlines
    (`inline_fmt` png, svg or gif; a PDF figure is inlined as its PNG rendering)."""

    file: str
    caption: str
    inline: bytes
    inline_fmt: str


@dataclass
class Document:
    """Blocks in order: ("h", level, text), ("p", text), ("list", items), ("table", headers, rows),
    ("code", text), ("figure", Drawn)."""

    title: str
    blocks: list[tuple] = field(default_factory=list)

    def h(self, level: int, text: str) -> None:
        self.blocks.append(("h", level, text))

    def p(self, text: str) -> None:
        self.blocks.append(("p", text))

    def items(self, items: list[str]) -> None:
        if items:
            self.blocks.append(("list", items))

    def table(self, headers: list[str], rows: list[list[str]]) -> None:
        self.blocks.append(("table", headers, rows))

    def code(self, text: str) -> None:
        self.blocks.append(("code", text))

    def figure(self, drawn: Drawn) -> None:
        self.blocks.append(("figure", drawn))

    def figures(self) -> list[Drawn]:
        return [b[1] for b in self.blocks if b[0] == "figure"]


def _md_cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def markdown(doc: Document) -> str:
    """The report as Markdown; figures are relative links to the files beside it."""
    out = [f"# {doc.title}", ""]
    for kind, *rest in doc.blocks:
        if kind == "h":
            out += [f"{'#' * (rest[0] + 1)} {rest[1]}", ""]
        elif kind == "p":
            out += [rest[0], ""]
        elif kind == "list":
            out += [f"- {item}" for item in rest[0]] + [""]
        elif kind == "table":
            headers, rows = rest
            out.append("| " + " | ".join(map(_md_cell, headers)) + " |")
            out.append("|" + "|".join(" --- " for _ in headers) + "|")
            out += ["| " + " | ".join(map(_md_cell, row)) + " |" for row in rows]
            out.append("")
        elif kind == "code":
            out += ["```yaml", rest[0].rstrip("\n"), "```", ""]
        elif kind == "figure":
            d = rest[0]
            out += [f"![{d.caption}]({d.file})", "", f"*{d.caption}* ([{d.file}]({d.file}))", ""]
    return "\n".join(out)


_CSS = (
    "body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;color:#111}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #999;padding:0.2em 0.5em;text-align:left}"
    "pre{background:#f4f4f4;padding:0.5em;overflow-x:auto}figure{margin:1.5em 0}img{max-width:100%}"
    "figcaption{font-style:italic}"
)


def _inline(d: Drawn) -> str:
    data = base64.b64encode(d.inline).decode("ascii")
    return f'<img alt="{html.escape(d.caption)}" src="data:{MIME[d.inline_fmt]};base64,{data}">'


def to_html(doc: Document) -> str:
    """The report as one HTML file: images inlined, styles inline, no link to anything outside."""
    e = html.escape
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{e(doc.title)}</title>",
        f"<style>{_CSS}</style>",
        "</head><body>",
        f"<h1>{e(doc.title)}</h1>",
    ]
    for kind, *rest in doc.blocks:
        if kind == "h":
            out.append(f"<h{rest[0] + 1}>{e(rest[1])}</h{rest[0] + 1}>")
        elif kind == "p":
            out.append(f"<p>{e(rest[0])}</p>")
        elif kind == "list":
            out.append("<ul>" + "".join(f"<li>{e(i)}</li>" for i in rest[0]) + "</ul>")
        elif kind == "table":
            headers, rows = rest
            head = "".join(f"<th>{e(h)}</th>" for h in headers)
            body = "".join("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in row) + "</tr>" for row in rows)
            out.append(f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
        elif kind == "code":
            out.append(f"<pre>{e(rest[0])}</pre>")
        elif kind == "figure":
            d = rest[0]
            out.append(f"<figure>{_inline(d)}<figcaption>{e(d.caption)} ({e(d.file)})</figcaption></figure>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"
