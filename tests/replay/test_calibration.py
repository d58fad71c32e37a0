"""The calibration's criterion (benchmarks/calibrate_replay.py) and what it wrote: the shipped
profiles carry the calibrated constants, and `stiff` / `soft` are the default's stiffness times 2 and
0.5 with everything else equal."""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import pytest

from pivotspec.replay import load_replay_profile
from pivotspec.replay.fingers import finger
from pivotspec.replay.fingers.arm import ArmSection

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import calibrate_replay as cal


def _trials(as_planned: int, pivoted: int, drive: float, n: int = 8) -> list[dict]:
    return [{"as_planned": i < as_planned, "pivoted": i < pivoted, "drive": {"rms": drive}} for i in range(n)]


NAMES = ("floating", "iiwa")  # the criterion over two fingers (any registered ones would do)


def _grid(best: dict[tuple, list[dict]], rest: list[dict]) -> dict[tuple, list[dict]]:
    keys = itertools.product(NAMES, cal.STIFFNESS, *cal.SHARED)
    return {k: best.get(k, rest) for k in keys}


def test_more_as_planned_beats_a_smaller_drive():
    shared = tuple(values[-1] for values in cal.SHARED)
    best = {("floating", 60.0, *shared): _trials(5, 5, 0.9), ("iiwa", 15.0, *shared): _trials(4, 6, 0.5)}
    got = cal.choose(names=NAMES, grouped=_grid(best, _trials(3, 8, 0.01)))
    assert got[:2] == (shared, {"floating": 60.0, "iiwa": 15.0})


def test_pivoted_then_the_smallest_drive_then_the_smaller_constants_break_ties():
    shared = (cal.LEAD_KNOTS[1], cal.CONE_FRACTION[0], cal.RADIUS[-1])
    best = {
        ("floating", 30.0, *shared): _trials(2, 6, 0.3),
        ("iiwa", 60.0, *shared): _trials(2, 6, 0.2),
        ("iiwa", 30.0, *shared): _trials(2, 6, 0.25),
    }
    got = cal.choose(names=NAMES, grouped=_grid(best, _trials(2, 5, 0.1)))
    assert got[:2] == (shared, {"floating": 30.0, "iiwa": 60.0})
    # all equal: the smallest stiffness, lead, cone fraction and radius
    got = cal.choose(names=NAMES, grouped=_grid({}, _trials(2, 5, 0.1)))
    assert got[:2] == (tuple(values[0] for values in cal.SHARED), {f: cal.STIFFNESS[0] for f in NAMES})


@pytest.mark.parametrize("name", sorted(cal.LEVELS))
def test_the_shipped_profiles_are_the_calibration_at_three_stiffness_levels(name):
    text = (ROOT / "pivotspec/replay/profiles" / f"{name}.yaml").read_text()
    assert text.startswith("# Written by benchmarks/calibrate_replay.py")
    default, level = load_replay_profile("default"), load_replay_profile(name)
    factor = cal.LEVELS[name]
    for kind in cal.FINGERS:  # every registered finger has its calibrated section at this level
        k = cal.shipped_stiffness()[kind]
        assert (
            level.section(kind).model_dump()
            == default.section(kind).model_copy(update=finger(kind).calibration_fields(k, factor)).model_dump()
        )
        assert kind in text.splitlines()[2]  # the description names it
    assert level.schedule == default.schedule and level.fingertip_radius == default.fingertip_radius
    arm = level.section("iiwa")
    assert isinstance(arm, ArmSection) and arm.damping == (finger("iiwa").stiff_damping if factor > 1 else 10.0)
