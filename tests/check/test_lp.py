"""The LP re-solve on textbook one-dimensional LPs with known optima and statuses."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from pivotspec import mechanics
from pivotspec.check import SOLVERS, solve_lp
from pivotspec.check.lp import closed_form, solve_lps
from pivotspec.model import LPSolve

Row = mechanics.Row


@pytest.mark.parametrize("solver", SOLVERS)
def test_bounded_lp_optimum(solver):
    # max y s.t. 2 y <= 3, -y <= 0.5, y <= 10, -y <= 0  ->  y* = 1.5 (row 1 binds)
    rows = [Row(2.0, 3.0, "A"), Row(-1.0, 0.5, "B"), Row(1.0, 10.0, "cap"), Row(-1.0, 0.0, "nonneg")]
    sol = solve_lp(rows, solver)
    assert sol.status == "optimal" and abs(sol.value - 1.5) <= 1e-9
    # one LP record: the re-solve's outcome is the certificate's own, stored as it is
    assert type(sol) is LPSolve and type(solve_lps([rows], solver)[0]) is LPSolve and type(closed_form(1.5)) is LPSolve
    assert LPSolve.model_validate_json(sol.model_dump_json()) == sol


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("rows", [
    [Row(1.0, -1e-3, "B"), Row(-1.0, 0.0, "nonneg")],  # y <= -1e-3 and y >= 0
    [Row(0.0, -1.0, "A"), Row(1.0, 1.0, "cap"), Row(-1.0, 0.0, "nonneg")],  # 0 y <= -1
])  # fmt: skip
def test_infeasible_lp_is_reported_as_infeasible_not_zero(solver, rows):
    sol = solve_lp(rows, solver)
    assert sol.status == "infeasible" and sol.value is None
    assert math.isnan(mechanics.lp1d_max(rows))


@pytest.mark.parametrize("solver", SOLVERS)
def test_unbounded_mass_minus_lp_without_cap(solver):
    # model.md 3.6 item 1: with C_x < 0 (theta = 85 deg) and no cap the "-" mass LP is unbounded
    geom = mechanics.box_geometry(0.084, 0.02)
    theta = np.deg2rad(85.0)
    pos = mechanics.fk(geom, theta, 0.005)
    f_x, f_y = mechanics.finger_force(theta, 1.0, 0.2)
    rows = mechanics.mass_rows(pos, f_x, f_y, 0.3, -1.3734, eps_max=math.inf).rows("-")
    assert pos.C_x < 0
    assert solve_lp(rows, solver).status == "unbounded"
    assert closed_form(mechanics.mass_margins(pos, f_x, f_y, 0.3, -1.3734, math.inf)[1]).status == "unbounded"


def test_closed_form_statuses():
    assert closed_form(math.nan).status == "infeasible" and closed_form(math.nan).value is None
    assert closed_form(math.inf).status == "unbounded"
    assert closed_form(0.25).status == "optimal" and closed_form(0.25).value == 0.25


@pytest.mark.parametrize("solver", SOLVERS)
def test_an_lp_outcome_does_not_depend_on_the_lp_solved_before(solver):
    # the problem of a row count is reused (issue 15); a solver warm-started from the last LP
    # would reach this LP by another path, and then the certificate would depend on the order of
    # the knots (and differ between threads)
    first = [Row(2.0, 3.0, "A"), Row(-1.0, 0.5, "B"), Row(1.0, 10.0, "cap"), Row(-1.0, 0.0, "nonneg")]
    other = [Row(0.5, 4.0, "A"), Row(-3.0, 0.2, "B"), Row(1.0, 2.0, "cap"), Row(-1.0, 0.0, "nonneg")]
    alone = solve_lp(first, solver)
    for _ in range(3):
        solve_lp(other, solver)
    assert solve_lp(first, solver) == alone


def test_the_lp_solvers_write_nothing_to_standard_output():
    # HiGHS writes its banner to file descriptor 1, past sys.stdout, when the first instance is
    # made and its options come too late (older cvxpy and highspy, cvxpy pull request 2714):
    # `pivotspec check`'s own output, and anything piped from it, would start with it. A fresh
    # process, so that this is the first instance.
    code = (
        "from pivotspec import mechanics\n"
        "from pivotspec.check import SOLVERS, solve_lp\n"
        "rows = [mechanics.Row(2.0, 3.0, 'A'), mechanics.Row(-1.0, 0.0, 'nonneg')]\n"
        "for solver in SOLVERS:\n"
        "    assert solve_lp(rows, solver).status == 'optimal'\n"
    )
    done = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True)
    assert done.returncode == 0, done.stderr.decode()
    assert done.stdout == b""


def _unbounded_rows() -> list[Row]:
    # the "-" mass LP without a cap at theta = 85 deg (C_x < 0): no row bounds eps above (model.md 3.6 item 1)
    geom = mechanics.box_geometry(0.084, 0.02)
    theta = np.deg2rad(85.0)
    pos = mechanics.fk(geom, theta, 0.005)
    f_x, f_y = mechanics.finger_force(theta, 1.0, 0.2)
    return list(mechanics.mass_rows(pos, f_x, f_y, 0.3, -1.3734, eps_max=math.inf).rows("-"))


MIXED = [  # four rows each: bounded, infeasible, bounded, unbounded, bounded
    [Row(2.0, 3.0, "A"), Row(-1.0, 0.5, "B"), Row(1.0, 10.0, "cap"), Row(-1.0, 0.0, "nonneg")],
    [Row(1.0, -1e-3, "B"), Row(0.5, 1.0, "A"), Row(1.0, 1.0, "cap"), Row(-1.0, 0.0, "nonneg")],
    [Row(0.5, 4.0, "A"), Row(-3.0, 0.2, "B"), Row(1.0, 2.0, "cap"), Row(-1.0, 0.0, "nonneg")],
    _unbounded_rows() + [Row(0.0, 1.0, "A")],
    [Row(-0.2, 0.1, "A"), Row(4.0, 0.3, "B"), Row(1.0, 1.0, "cap"), Row(-1.0, 0.0, "nonneg")],
]  # fmt: skip


@pytest.mark.parametrize("solver", SOLVERS)
def test_stacked_lps_equal_the_lps_solved_alone_also_infeasible_and_unbounded_ones(solver):
    # an infeasible or unbounded block would make the whole stack so: those LPs are solved alone
    stacked, alone = solve_lps(MIXED, solver), [solve_lp(rows, solver) for rows in MIXED]
    assert (
        [s.status for s in stacked]
        == [s.status for s in alone]
        == ["optimal", "infeasible", "optimal", "unbounded", "optimal"]
    )
    for s, a, rows in zip(stacked, alone, MIXED):
        assert (s.value is None) == (a.value is None)
        if a.value is not None:
            assert abs(s.value - a.value) <= 1e-9 and abs(s.value - mechanics.lp1d_max(rows)) <= 1e-9
    # the three well-posed LPs were one solve: they share its iteration count (and OSQP's polish flag)
    assert len({(stacked[i].iterations, stacked[i].polished) for i in (0, 2, 4)}) == 1


@pytest.mark.parametrize("solver", SOLVERS)
def test_a_stack_that_is_not_optimal_is_solved_lp_by_lp(solver, monkeypatch):
    # the closed form only routes: if it called an infeasible LP well-posed, the stack ends
    # infeasible and every LP of it is solved alone, so each status is still the solver's own
    monkeypatch.setattr(mechanics, "lp1d_max", lambda rows: np.ones(np.shape(rows[0].a)))
    stacked = solve_lps(MIXED, solver)
    assert [s.status for s in stacked] == [solve_lp(rows, solver).status for rows in MIXED]
    assert stacked[1].status == "infeasible" and stacked[1].value is None
