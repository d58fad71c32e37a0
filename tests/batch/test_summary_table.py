"""The batch summary table keeps every variant's name whole at any terminal width that can hold it
beside the table's borders, one per column (issue 28, part 7): the other columns give way."""

from __future__ import annotations

import pytest
from rich.console import Console

from pivotspec.batch.summary import margin_columns, summary_table

#: the README's batch demo (a name folded there as "peg1-bilevel-ma / ss") and a short one
SHIPPED = ["peg1-benchmark", "peg1-bilevel-mass", "peg2-bilevel-com", "g"]
#: the longest variant name of the shipped sweeps (53 characters)
SWEEP = ["gear1-mass-mismatch-exec--mass=140g--uncertainty=mass", "gear1-mass-mismatch--mass=100g--uncertainty=none"]


def _rendered(names: list[str], width: int) -> str:
    """The summary table of certified rows named `names`, as a terminal `width` columns wide shows it."""
    margins = {c.name: 0.123456 for c in margin_columns()}
    rows = [
        {"name": n, "status": "optimal", "verdict": "certified", **margins, "solve_time [s]": 0.7, "iterations": 367}
        for n in names
    ]
    with open("/dev/null", "w") as sink:
        console = Console(width=width, record=True, color_system=None, file=sink)
        console.print(summary_table(rows, "batch runs/x"))
    return console.export_text()


@pytest.mark.parametrize(("names", "width"), [(SHIPPED, 40), (SHIPPED, 60), (SWEEP, 80), (SWEEP, 120)])
def test_a_narrow_terminal_never_splits_a_name(names, width):
    text = _rendered(names, width)
    # the name column's cells, line by line: each name once, whole, and no fragment on a line of its own
    cells = [line.split("│")[1].strip() for line in text.splitlines() if line.startswith("│")]
    assert [c for c in cells if c] == names, f"names split at width {width}:\n{text}"


def test_the_other_columns_still_fold():
    # a wide terminal shows every header whole; a narrow one folds them, not the names
    assert "eps+* [N]" in _rendered(SHIPPED, 400) and "eps+* [N]" not in _rendered(SHIPPED, 60)
