"""Independent checks of a joint box (docs/joint-uncertainty.md): the plan's box is tolerated everywhere.

The contact forces at a perturbed point (eps, z) are solved here from the equilibrium equations (1)
themselves (`mechanics.newton_euler_residuals` with the weight, CoM or wall friction the box's kind
perturbs: its `perturb`), in the paper's split: f_nA from the moment about B (with its lever, which
must keep its sign), f_nB from the two force equations (the mass model, eq. 10) and, for a box
holding the CoM's conditions, from (11a)+(11b) or (11b) with that f_nA (eq. 12b). Nothing of the
kind's own bilinear conditions or closed forms is used. Then:

- `joint.box`: the largest box each knot tolerates, by bisection on these forces at the vertices,
  against the plan's per-knot box sizes;
- `joint.grid` and `joint.vertices`: the certified box (the plan's worst case) on a dense grid and
  at its four vertices of every knot: no contact force below zero;
- `joint.axes`: the plan's one-dimensional margins (the LP re-solves of the table) are at least
  the box's half-widths;
- `joint.mpec`: the MPEC's own box size t- against the bisection's worst case.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pivotspec import mechanics
from pivotspec.model import Check, LPRecord, Plan, Problem, joint_set, joint_sets

from . import lp
from .tolerances import Tolerance
from .worst import worst_check

GRID = 21  # points per axis of the dense grid (vertices included)
BISECTIONS = 60  # halvings of the box size: 2^-60 (1e-18) of the cap, far below every tolerance


def _solve_linear(residual, unknowns: int):
    """Solve residual(x) = 0 for x, residual affine in x (a list of `unknowns` arrays): by its values
    at 0 and at the unit vectors, then a batched linear solve."""
    zero = [np.zeros(())] * unknowns
    r0 = np.stack(np.broadcast_arrays(*residual(zero)), axis=-1)
    cols = []
    for i in range(unknowns):
        unit = [np.ones(()) if j == i else np.zeros(()) for j in range(unknowns)]
        cols.append(np.stack(np.broadcast_arrays(*residual(unit)), axis=-1) - r0)
    J = np.stack(np.broadcast_arrays(*cols), axis=-1)
    r0 = np.broadcast_to(r0, J.shape[:-1])
    if unknowns == 1:  # f_nA's lever may vanish (the friction box at its cap): no force there, the lever is judged
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(J[..., 0] != 0, -r0 / np.where(J[..., 0] != 0, J[..., 0], 1.0), 0.0)
    return np.linalg.solve(J, -r0[..., None])[..., 0]


def contact_forces(
    prob: Problem, kind: str, pos: mechanics.Positions, f_x: Any, f_y: Any, eps: Any, z: Any
) -> dict[str, np.ndarray]:
    """The normal forces [N] and the lever -D' [m] of f_nA at the point (eps, z) of the box `kind`."""
    mg, mu_A, shifted, com_split = joint_set(kind).perturb(prob, pos, eps, z)

    def balance(f_nA, f_nB):
        return mechanics.newton_euler_residuals(shifted, f_nA, mu_A * f_nA, f_nB, -prob.mu_B * f_nB, f_x, f_y, mg)

    # the moment about B does not see B's forces: f_nA from it alone (eqs. 7, 11c)
    moment = lambda x: (balance(x[0], 0.0)[2],)
    f_nA = _solve_linear(moment, 1)[..., 0]
    forces = {"f_nB (10)": _solve_linear(lambda x: balance(x[0], x[1])[:2], 2)[..., 1]}  # (6a), (6b) alone
    if com_split:  # the CoM model's B: (11a) + (11b) with f_nA from (11c), or (11b) alone
        if prob.com_variant == "sum":
            rest = lambda x: (sum(balance(f_nA, x[0])[:2]),)
        else:
            rest = lambda x: (balance(f_nA, x[0])[1],)
        forces["f_nB (12b)"] = _solve_linear(rest, 1)[..., 0]
    # the lever of f_nA must keep its sign for the moment equation to give f_nA >= 0 (model.md 4);
    # only a changed wall friction moves it, and the nominal lever -D is > 0
    forces["lever -D'"] = -(mu_A * shifted.A_x - shifted.A_y) * np.ones_like(f_nA)
    return {"f_nA": f_nA, **forces}


def _violation(forces: dict[str, np.ndarray], axis: tuple[int, ...]) -> np.ndarray:
    """The most negative force (as a positive violation, 0 when every contact holds), over `axis`."""
    worst = np.min(np.stack(np.broadcast_arrays(*forces.values())), axis=0)
    return np.maximum(-np.min(worst, axis=axis), 0.0)


def _onjoint_set(prob, kind, pos, f_x, f_y, s, points: np.ndarray) -> np.ndarray:
    """Per knot, the worst violation over the box of size s (array over knots) at `points` in [-1, 1]^2."""
    k = joint_set(kind).ratio(prob)
    e, zz = np.meshgrid(points, points, indexing="ij")
    col = lambda x: np.asarray(x, dtype=float)[:, None, None]  # knots first, then the grid
    pos3 = mechanics.Positions(*(col(v) for v in pos))
    s3 = col(s)
    forces = contact_forces(prob, kind, pos3, col(f_x), col(f_y), k * s3 * e, s3 * zz)
    return _violation(forces, axis=(1, 2))


def box_sizes(prob: Problem, kind: str, pos, f_x, f_y) -> np.ndarray:
    """The largest tolerated box per knot, by bisection on the vertex forces (boxes nest, so the
    tolerated sizes are an interval); nan where the nominal point itself loses a contact."""
    u = joint_set(kind)
    eps_cap, z_cap = u.cap(prob), u.z_cap(prob)
    assert eps_cap is not None  # a joint box's eps cap is eps_max, which spec.with_defaults fills
    caps = [eps_cap / u.ratio(prob)] + ([z_cap] if z_cap is not None else [])
    n = len(np.atleast_1d(f_x))
    lo, hi = np.zeros(n), np.full(n, min(caps))
    vertices = np.array([-1.0, 1.0])
    top_ok = _onjoint_set(prob, kind, pos, f_x, f_y, hi, vertices) == 0
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        ok = _onjoint_set(prob, kind, pos, f_x, f_y, mid, vertices) == 0
        lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
    nominal = _onjoint_set(prob, kind, pos, f_x, f_y, np.zeros(n), vertices) == 0
    return np.where(~nominal, np.nan, np.where(top_ok, min(caps), lo))


def joint_checks(plan: Plan, prob: Problem, table: list[LPRecord], tol: dict[str, Tolerance]) -> list[Check]:
    """Every check of a plan's joint box; none for a plan of another kind."""
    kind = prob.uncertainty
    if kind not in [u.name for u in joint_sets()]:  # a plan of an LP kind, or the benchmark
        return []
    u = joint_set(kind)
    z_field = u.margins[1].field
    state = plan.knots.margin_state(prob)
    K, pos, f_x, f_y = state.K, state.pos, state.f_x, state.f_y
    margin_tol = Tolerance(u.tolerance, u.tolerance_source)
    force_tol = tol["equilibrium"]
    own = box_sizes(prob, kind, pos, f_x, f_y)
    stored = np.array([np.nan if v is None else v for v in plan.margins.of(z_field)], dtype=float)
    checks = [worst_check("joint.box", np.abs(own - stored), margin_tol, u.si_unit, at="knot", index=K,
                          detail=f"plan's box size {z_field} vs bisection on the vertex contact forces")]  # fmt: skip
    s_c = plan.margins.worst[z_field].value
    if s_c is None:
        return checks + [
            Check(
                name="joint.grid",
                value=None,
                tolerance=force_tol.value,
                unit="N",
                verdict="fail",
                knot=None,
                at=None,
                source=force_tol.source,
                detail="the plan claims no box (a lost contact)",
            )
        ]
    s = np.full(len(K), s_c)
    grid = _onjoint_set(prob, kind, pos, f_x, f_y, s, np.linspace(-1.0, 1.0, GRID))
    vertices = _onjoint_set(prob, kind, pos, f_x, f_y, s, np.array([-1.0, 1.0]))
    half = f"eps in +-{u.ratio(prob) * s_c:.6g} N, z in +-{s_c:.6g} {u.si_unit}"
    checks.append(
        worst_check(
            "joint.grid",
            grid,
            force_tol,
            "N",
            at="knot",
            index=K,
            detail=f"most negative contact force on a {GRID}x{GRID} grid of the certified box ({half})",
        )
    )
    checks.append(worst_check("joint.vertices", vertices, force_tol, "N", at="knot", index=K,
                              detail="most negative contact force at the certified box's four vertices"))  # fmt: skip
    checks.append(_axes_check(table, kind, K, (u.ratio(prob) * s_c, s_c), margin_tol))
    t = plan.mpec.get("t_minus")
    if plan.mpec.get("uncertainty") == kind and t is not None:
        checks.append(
            worst_check(
                "joint.mpec",
                [max(t - np.nanmin(own), 0.0)],
                margin_tol,
                u.si_unit,
                at="knot",
                index=[K[int(np.nanargmin(own))]],
                detail="the MPEC's box size t- above the bisection's worst case",
            )
        )
    return checks


def _axes_check(table: list[LPRecord], kind: str, K: list[int], half: tuple[float, float], tol: Tolerance) -> Check:
    """Each one-dimensional margin of the box's two kinds (every LP re-solve, both signs) >= its half-width."""
    shortfall = np.zeros(len(K))
    where = {k: i for i, k in enumerate(K)}
    axes = joint_set(kind).axes
    for axis, width in zip(axes, half):
        # the eps half-width is in N, the LP tolerance of the z kind in its own unit: compare relative to it
        scale = width / half[1] if half[1] > 0 else 1.0
        for r in table:
            if r.kind != axis:
                continue
            for solve in r.solvers.values():
                value = solve.optimum if solve.status == lp.OPTIMAL else -np.inf
                shortfall[where[r.knot]] = max(shortfall[where[r.knot]], (width - value) / scale)
    return worst_check(
        "joint.axes",
        shortfall,
        tol,
        joint_set(kind).si_unit,
        at="knot",
        index=K,
        detail=(
            f"one-dimensional margins of {' and '.join(axes)} (LP re-solves) below the box's half-widths, in units of z"
        ),
    )
