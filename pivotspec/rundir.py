"""Run directories: one per (resolved spec, solver profile), written atomically.

`runs/<name>-<hash>/` holds `spec.yaml` (the resolved spec, SI), `plan.json`, `certificate.json`
and `run.json` (status, verdict, times). The whole directory is written under a temporary name
and renamed into place, so an interrupted run never leaves a half result, and `run.json`'s
`complete` flag tells a batch that the run need not be repeated.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import tempfile
from pathlib import Path

import yaml

from pivotspec.spec import Spec, with_defaults

RUN_FILE, SPEC_FILE = "run.json", "spec.yaml"


def run_key(spec: Spec, profile: str) -> str:
    """`<name>-<10 hex>`: the hash covers the resolved spec and the profile, not the file it came from."""
    payload = json.dumps({"spec": with_defaults(spec).model_dump(mode="json"), "profile": profile}, sort_keys=True)
    return f"{spec.name}-{hashlib.sha256(payload.encode()).hexdigest()[:10]}"


def run_path(spec: Spec, profile: str, out: Path | None = None) -> Path:
    """Where the run of `spec` with `profile` lives (`out` overrides the spec's `output.dir`)."""
    return Path(out if out is not None else spec.output.dir) / run_key(spec, profile)


def is_complete(path: Path) -> bool:
    """Whether a run directory holds a finished result (successful or failed)."""
    try:
        return json.loads((path / RUN_FILE).read_text()).get("complete") is True
    except (OSError, ValueError, AttributeError):
        return False


def write_run(path: Path, files: dict[str, str]) -> Path:
    """Write `files` (name -> text) as the run directory `path`, atomically replacing an old one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent))
    try:
        for name, text in files.items():
            (tmp / name).write_text(text)
        if path.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{path.name}.old.", dir=path.parent))
            os.replace(path, old / path.name)
            os.replace(tmp, path)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return path


def remove_leftovers(path: Path) -> list[Path]:
    """Delete the temporary directories an interrupted `write_run` of `path` left beside it; return them."""
    own = re.compile(rf"\.{re.escape(path.name)}\.(old\.)?[a-z0-9_]{{8}}")  # mkdtemp's prefixes above, 8 random characters
    found = [p for p in path.parent.glob(f".{path.name}.*") if own.fullmatch(p.name)]
    for leftover in found:
        shutil.rmtree(leftover, ignore_errors=True)
    return found


def spec_yaml(spec: Spec) -> str:
    """The resolved spec as YAML in SI units (what `pivotspec show` prints)."""
    return yaml.safe_dump(with_defaults(spec).model_dump(mode="json", exclude={"sweep"}), sort_keys=False)
