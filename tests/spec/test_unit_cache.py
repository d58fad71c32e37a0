"""pint's on-disk definitions cache (`pivotspec.spec.units._registry`) under processes that start
together on an empty cache, as parallel runs and the suite's workers do, and with a cache file
that was cut short."""

from __future__ import annotations

import os
import subprocess
import sys

# every dimension of a spec, and the SI magnitude it must give
READ = (
    "from pivotspec.spec.units import to_si; "
    "print(to_si('140 g', 'mass'), to_si('84 mm', 'length'), to_si('45 deg/s', 'angular velocity'))"
)
EXPECTED = "0.14 0.084 0.7853981633974483"


def _start(cache_home) -> subprocess.Popen:
    env = {**os.environ, "XDG_CACHE_HOME": str(cache_home)}  # platformdirs' cache root on Linux
    return subprocess.Popen(
        [sys.executable, "-c", READ], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def _outputs(procs) -> list[tuple[int, str, str]]:
    return [(p.wait(), *(s.strip() for s in p.communicate())) for p in procs]


def test_processes_started_together_on_an_empty_cache_all_read_units(tmp_path):
    """Before the cache appeared by one rename, 2 of 36 such processes read a truncated pickle."""
    for round_ in range(3):
        home = tmp_path / f"cache{round_}"
        assert _outputs([_start(home) for _ in range(8)]) == [(0, EXPECTED, "")] * 8
        folders = [p.name for p in (home / "pivotspec").iterdir()]
        assert len(folders) == 1 and folders[0].startswith("pint-"), folders  # no builds left aside


def test_a_truncated_cache_file_falls_back_to_parsing_and_is_rebuilt(tmp_path):
    assert _outputs([_start(tmp_path)]) == [(0, EXPECTED, "")]
    (folder,) = (tmp_path / "pivotspec").iterdir()
    sizes = {p.name: p.stat().st_size for p in folder.glob("*.pickle")}
    for name in sizes:
        (folder / name).write_bytes((folder / name).read_bytes()[:100])
    assert _outputs([_start(tmp_path)]) == [(0, EXPECTED, "")]  # parsed: the cut file is removed
    assert not folder.exists()
    assert _outputs([_start(tmp_path)]) == [(0, EXPECTED, "")]  # the next process builds it anew
    rebuilt = {p.name: p.stat().st_size for p in folder.glob("*.pickle")}
    assert rebuilt.keys() == sizes.keys() and min(rebuilt.values()) > 100, rebuilt  # whole files again
