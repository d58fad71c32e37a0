"""Run directories: one per (resolved spec, solver profile), written atomically.

`runs/<name>-<hash>/` holds `spec.yaml` (the resolved spec, SI), `plan.json`, `certificate.json`
and `run.json` (status, verdict, times). The whole directory is written under a temporary name
and renamed into place, so an interrupted run never leaves a half result, and `run.json`'s
`complete` flag tells a batch that the run need not be repeated.

A certified run is only ever replaced by a certified one: a rerun that is not certified (a failed
solve or check, or `--no-check`) is written beside it as `<name>-<hash>.uncertified/`, and the
certified run stays. run.json's `verdict` follows the run's certificate.json (`record_verdict`,
called by `pivotspec check` when it rewrites that certificate).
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

from pivotspec import interrupt
from pivotspec.inputfiles import InputFileError, read_json_bounded
from pivotspec.outputfiles import umask_mode, write_text_atomic
from pivotspec.spec import Spec, with_defaults

RUN_FILE, SPEC_FILE = "run.json", "spec.yaml"
#: suffix of a rerun that did not replace the certified run of the same key
UNCERTIFIED = ".uncertified"


def run_key(spec: Spec, profile: str) -> str:
    """`<name>-<10 hex>`: the hash covers the resolved spec and the profile, not the file it came from."""
    payload = json.dumps({"spec": with_defaults(spec).model_dump(mode="json"), "profile": profile}, sort_keys=True)
    return f"{spec.name}-{hashlib.sha256(payload.encode()).hexdigest()[:10]}"


def run_path(spec: Spec, profile: str, out: Path | None = None) -> Path:
    """Where the run of `spec` with `profile` lives (`out` overrides the spec's `output.dir`)."""
    return Path(out if out is not None else spec.output.dir) / run_key(spec, profile)


def run_status(solve_status: str, verdict: str | None) -> str:
    """A run's status: `optimal` (solved and, if checked, certified), `check_failed`, or the failed solve's status."""
    if solve_status == "optimal" and verdict is not None and verdict != "certified":
        return "check_failed"
    return solve_status


def _record(path: Path) -> dict:
    """run.json of a run directory ({} if there is none or it is unreadable)."""
    try:
        data = read_json_bounded(path / RUN_FILE, 1 << 20, RUN_FILE)
    except InputFileError:
        return {}
    return data if isinstance(data, dict) else {}


def is_complete(path: Path) -> bool:
    """Whether a run directory holds a finished result (successful or failed)."""
    return _record(path).get("complete") is True


def is_certified(path: Path) -> bool:
    """Whether a run directory holds a complete, solved and certified run."""
    record = _record(path)
    return record.get("complete") is True and record.get("status") == "optimal" and record.get("verdict") == "certified"


def write_run(path: Path, files: dict[str, str], certified: bool = True) -> Path:
    """Write `files` (name -> text) as the run directory `path`, atomically replacing an old one;
    return where it went: `path`, or `path` + UNCERTIFIED when `path` holds a certified run and
    this one is not `certified` (the certified run is kept).

    A signal (pivotspec/interrupt.py) before the swap leaves `path` as it was; the swap itself is
    not interrupted halfway.
    """
    if not certified and is_certified(path):
        path = path.with_name(path.name + UNCERTIFIED)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent))
    try:
        for name, text in files.items():
            (tmp / name).write_text(text)
        os.chmod(tmp, umask_mode(directory=True))  # mkdtemp made it 0700
        interrupt.check()
        with interrupt.deferred(raise_after=False):
            _swap(tmp, path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return path


def _swap(tmp: Path, path: Path) -> None:
    """Put the folder `tmp` in place of `path` (moved aside first, removed after)."""
    if not path.exists():
        os.replace(tmp, path)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{path.name}.old.", dir=path.parent))
    os.replace(path, old / path.name)
    os.replace(tmp, path)
    shutil.rmtree(old, ignore_errors=True)


def record_verdict(run_dir: Path, verdict: str) -> bool:
    """Make run.json of `run_dir` say `verdict` (and the status that follows) after its certificate.json
    was rewritten; False if `run_dir` has no run.json (a plan outside a run directory)."""
    record = _record(run_dir)
    if not record:
        return False
    record.update(verdict=verdict, status=run_status(record.get("solve_status", "failed"), verdict))
    write_text_atomic(run_dir / RUN_FILE, json.dumps(record, indent=1))
    return True


def remove_leftovers(path: Path) -> list[Path]:
    """Delete the temporary directories an interrupted `write_run` of `path` left beside it; return them."""
    # mkdtemp's prefixes above, 8 random characters
    own = re.compile(rf"\.{re.escape(path.name)}\.(old\.)?[a-z0-9_]{{8}}")
    found = [p for p in path.parent.glob(f".{path.name}.*") if own.fullmatch(p.name)]
    for leftover in found:
        shutil.rmtree(leftover, ignore_errors=True)
    return found


def spec_yaml(spec: Spec) -> str:
    """The resolved spec as YAML in SI units (what `pivotspec show` prints)."""
    return yaml.safe_dump(with_defaults(spec).model_dump(mode="json", exclude={"sweep"}), sort_keys=False)
