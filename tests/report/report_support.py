"""Checks shared by the report tests: files that decode, links that resolve, a page that stands alone."""

from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from PIL import Image

from pivotspec.api import run
from pivotspec.report.style import DPI
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]


def cli(*args: str) -> subprocess.CompletedProcess:
    """`pivotspec ARGS` as a user runs it (a whole process), output captured."""
    return subprocess.run(
        [sys.executable, "-m", "pivotspec", *args], check=False, capture_output=True, text=True, cwd=ROOT, timeout=300
    )


def solve(spec_text_or_path, out: Path, name: str = "spec.yaml") -> Path:
    """Solve and check a spec (a shipped file, or YAML text extending one) into `out`; the run directory."""
    path = Path(spec_text_or_path) if not str(spec_text_or_path).lstrip().startswith("pivotspec:") else None
    if path is None:
        path = out / name
        path.write_text(spec_text_or_path)
    return run(load_spec(path), out=out / "runs").path


RUN_FIGURES = ("report-margins", "report-forces", "report-motion", "report-filmstrip")


def assert_png(path: Path, width_in: float) -> None:
    """A PNG that decodes, `width_in` inches wide at the report's DPI, and is not blank."""
    with Image.open(path) as img:
        img.load()
        assert img.size[0] == round(width_in * DPI), (path, img.size)
        pixels = np.asarray(img.convert("L"), dtype=float)
    assert pixels.std() > 10, f"{path} looks blank (pixel std {pixels.std():.2f})"
    assert (pixels < 64).mean() > 0.005, f"{path} has almost no dark (drawn) pixels"


def assert_svg(path: Path) -> None:
    root = ET.parse(path).getroot()
    assert root.tag.endswith("svg")
    assert len(list(root.iter())) > 100, f"{path} holds almost nothing"


def md_links(md: Path) -> list[str]:
    """Every link and image target of a Markdown file."""
    return re.findall(r"\]\(([^)\s]+)\)", md.read_text())


def assert_links_exist(md: Path) -> list[str]:
    links = md_links(md)
    assert links, "report.md links no figure"
    missing = [link for link in links if not (md.parent / link).is_file()]
    assert not missing, f"report.md links files that do not exist: {missing}"
    return links


def assert_self_contained(page: Path, n_images: int) -> None:
    """No reference outside the file: no http(s) URL, every src= a data URI, no href, no link tag."""
    text = page.read_text()
    assert "http:" not in text and "https:" not in text
    srcs = re.findall(r"""src\s*=\s*["']?([^"'\s>]*)""", text, re.IGNORECASE)
    assert len(srcs) == n_images and all(s.startswith("data:image/") for s in srcs), [s[:40] for s in srcs]
    assert not re.search(r"\bhref\s*=|<link\b|@import|url\(", text, re.IGNORECASE)
