"""The time series of one trial, measured against planned (what `pivotspec report --trial` draws).

Sampled at `SERIES_HZ` of simulated time (and once more at the end), columns of numbers:
  t [s], theta [rad] (measured), knot (the plan's fractional knot at the measured angle),
  planned f_nP, f_tP, f_nA, f_nB [N] (the plan at the measured angle: what the controller asked for),
  measured finger (x, y), wall (x, y), floor (x, y) [N]: the forces on the part in the plan's world
  frame, low-passed with the judge's filter (`judge.filter_tau`), the values its tracking errors use.
A 26 s trial (the longest the judge allows a gear-1 plan) is 1300 rows, about 100 kB of JSON.
A trial under MPC adds `mpc`: the record of every re-plan (mpc.py), in the order they ran.
"""

from __future__ import annotations

from .judge import ReplayJudge
from .scene import PartState
from .schedule import PlanPoint

SERIES_FORMAT = "pivotspec-trial-series/1"
SERIES_HZ = 50.0  # samples per simulated second
PLANNED = ("f_nP", "f_tP", "f_nA", "f_nB")
MEASURED = ("finger", "wall", "floor")
UNITS = {
    "t": "s",
    "theta": "rad",
    "knot": "-",
    **{f"planned_{k}": "N" for k in PLANNED},
    **{f"measured_{k}_{a}": "N" for k in MEASURED for a in "xy"},
}


class SeriesLog:
    """Collects the columns of `UNITS` at `hz` while a trial runs."""

    def __init__(self, hz: float = SERIES_HZ):
        self.period = 1.0 / hz
        self.next_t = 0.0
        self.columns: dict[str, list[float]] = {name: [] for name in UNITS}
        self.last: tuple | None = None
        self.replans: list[dict] = []

    def _add(self, t: float, part: PartState, planned: PlanPoint, judge: ReplayJudge) -> None:
        row = {"t": t, "theta": part.theta, "knot": planned.s, **{f"planned_{k}": getattr(planned, k) for k in PLANNED}}
        for name in MEASURED:
            x, y = judge.filtered[name]
            row[f"measured_{name}_x"], row[f"measured_{name}_y"] = x, y
        for name, value in row.items():
            self.columns[name].append(round(float(value), 5))

    def log(self, t: float, part: PartState, contacts, planned: PlanPoint, target, judge: ReplayJudge) -> None:
        """Called every step, after the judge has filtered the step's forces."""
        self.last = (t, part, planned, judge)
        if t + 1e-12 >= self.next_t:
            self.next_t += self.period
            self._add(t, part, planned, judge)

    def replan(self, entry: dict) -> None:
        """An MPC re-plan's record, as it runs."""
        self.replans.append(entry)

    def close(self, judge: ReplayJudge) -> None:
        """The last step, unless it was just sampled."""
        if self.last is not None and self.columns["t"][-1] != round(self.last[0], 5):
            self._add(*self.last)

    def as_dict(self) -> dict:
        mpc = {"mpc": self.replans} if self.replans else {}
        return {"format": SERIES_FORMAT, "hz": 1.0 / self.period, "units": UNITS, "columns": self.columns, **mpc}
