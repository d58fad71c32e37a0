"""The per-trial files of a replay, in `replay/` beside trials.json (what the report reads).

RUN_DIR/trials.json                      the trials (pivotspec-trials/1); each record names its files:
    "series": "replay/trial-<seed>.json"     the measured-against-planned time series (series.py)
    "frames": [{"file": "replay/trial-<seed>-frame-<i>.png", "t": s, "theta_deg": deg,
                "extent": [x_min, x_max, y_min, y_max] (m, the plan-world window the frame shows)}, ...]
RUN_DIR/replay/                          written whole into a temporary folder, then renamed into
                                         place (a replay replaces the previous replay's files)
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

REPLAY_DIR = "replay"


def _files_of(result: dict) -> dict[str, bytes]:
    """A trial's files (name inside replay/ -> bytes); its record then names them instead of holding them."""
    files = {}
    seed = result["seed"]
    series = result.pop("series", None)
    if series is not None:
        name = f"trial-{seed}.json"
        files[name] = json.dumps(series, separators=(",", ":")).encode()
        result["series"] = f"{REPLAY_DIR}/{name}"
    frames = result.pop("frames", None)
    if frames is not None:
        result["frames"] = []
        for i, frame in enumerate(frames):
            name = f"trial-{seed}-frame-{i}.png"
            files[name] = frame.pop("png")
            result["frames"].append({"file": f"{REPLAY_DIR}/{name}", **frame})
    return files


def write_trial_files(run_dir: Path, results: list[dict]) -> None:
    """Move the series and frames out of the trial records into `run_dir/replay/` (atomically, as a
    whole folder); the records keep the relative paths. Without any, an old replay/ is removed."""
    files: dict[str, bytes] = {}
    for result in results:
        files |= _files_of(result)
    target, tmp, old = (
        run_dir / f"{prefix}{REPLAY_DIR}" for prefix in ("", f".{os.getpid()}.new-", f".{os.getpid()}.old-")
    )
    for scratch in (tmp, old):
        shutil.rmtree(scratch, ignore_errors=True)  # left by an interrupted replay of this process id
    try:
        if files:
            tmp.mkdir()  # mkdir, not mkdtemp: the umask sets the folder's permissions, as for any file
            for name, data in files.items():
                (tmp / name).write_bytes(data)
        if target.exists():
            os.replace(target, old)
        if files:
            os.replace(tmp, target)
    finally:
        for scratch in (tmp, old):
            shutil.rmtree(scratch, ignore_errors=True)
