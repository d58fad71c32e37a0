"""Physical validation and derived defaults of a spec (model.md 1.4, 2.3, 3.6, 6).

Pydantic checks types and ranges of single fields; what needs several fields together (a peg's
layout, an initial state with a static equilibrium, a reachable goal) is checked here, after the
dependent defaults are filled in.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from pivotspec import mechanics
from pivotspec.paths import PROFILE_DIR

from .models import Box, Peg, Spec


def object_geometry(obj: Box | Peg) -> mechanics.Geometry:
    """The side-view geometry of the part (body frame, origin B, SI)."""
    if isinstance(obj, Box):
        return mechanics.box_geometry(obj.length, obj.width)
    rects = [(r.length, r.width) for r in obj.rectangles]
    return mechanics.peg_geometry(rects, obj.align, obj.com_weighting)


def p_y_from_bottom(p_y: float, origin: str, w_F: float) -> float:
    """Finger position measured from the far face's bottom edge [m], from a spec value in `origin`."""
    return {"bottom": p_y, "top": w_F - p_y, "centre": w_F / 2 + p_y}[origin]


def _p_y_default(origin: str, w_F: float) -> float:
    """The paper's x_s: the finger w_F/4 above the face's bottom edge, in the spec's origin."""
    return {"bottom": w_F / 4, "top": 3 * w_F / 4, "centre": -w_F / 4}[origin]


def with_defaults(spec: Spec) -> Spec:
    """A copy of `spec` with every `None` default that depends on other fields filled (model.md 2.3,
    3.6, 6): the one place these defaults are computed. A loaded spec keeps `None` where the user
    wrote nothing, so that editing a field (say the mass) moves the defaults that depend on it;
    `Problem`, `show`, plan.json and run directories read this resolved copy."""
    geom = object_geometry(spec.object)
    weight = abs(spec.mg)
    task, limits, rob = spec.task, spec.task.limits, spec.robustness
    n = task.horizon
    start = task.start.model_copy(update={"p_y": _p_y_default(task.p_y_origin, geom.w_F) if task.start.p_y is None else task.start.p_y})
    limits = limits.model_copy(
        update={
            # 3x the average rate needed: without a bound (13a) makes theta jump in one step (model.md 2.3)
            "omega_max": limits.omega_max or 3 * (task.goal.theta - task.start.theta) / (n * task.dt),
            "f_P_max": limits.f_P_max or 10 * weight,
            "f_u": limits.f_u or 10 * weight,
        }
    )
    knots = rob.margin_knots.model_copy(update={"last": n if rob.margin_knots.last is None else rob.margin_knots.last})
    # a joint box tolerates the same fraction of the weight and of the CoM's lever arm c_x by default
    mu_A = spec.contacts.wall.mu
    joint = rob.joint.model_copy(update={
        "eps_per_mm": rob.joint.eps_per_mm or weight / (1e3 * geom.c_x),
        "eps_per_delta": rob.joint.eps_per_delta or (weight / mu_A if mu_A > 0 else weight),
    })
    rob = rob.model_copy(
        update={"margin_knots": knots, "eps_max": rob.eps_max or weight, "delta_max": rob.delta_max or spec.contacts.wall.mu, "joint": joint}
    )
    task = task.model_copy(update={"start": start, "limits": limits})
    return spec.model_copy(update={"task": task, "robustness": rob})


Issue = tuple[tuple, str, object]  # (field path, what was expected, the bad value)
Written = Callable[[tuple], bool]  # whether the user's own spec file sets a field path


def resolve(spec: Spec, written: Written | None = None) -> tuple[Spec, list[Issue]]:
    """Check what no single field shows, with the dependent defaults filled: (`spec` unchanged, issues).

    `written` (the loader's) says which fields the user's file sets: when several fields together
    cause a problem (frictions that leave no finger position with an equilibrium), the issue names
    the one the user wrote.
    """
    obj = spec.object
    if isinstance(obj, Peg):
        rects = [(r.length, r.width) for r in obj.rectangles]
        if not mechanics.peg_is_valid(rects, obj.align):
            widths = ", ".join(f"{w * 1e3:g} mm" for _, w in rects)
            why = "the wall-end (first) rectangle must be the widest so that A and B are the extreme corners (model.md 1.4)"
            return spec, [(("object", "rectangles"), why, widths)]  # no geometry to check further
    written = written or (lambda path: False)
    too_small = _scale_issues(spec, written)
    if too_small:
        return spec, too_small  # the defaults would divide by zero
    return spec, _state_issues(with_defaults(spec), written)


#: the smallest normal double: a size below it has lost its precision (or is 0), and what divides
#: by it overflows or raises ZeroDivisionError
_TINY = sys.float_info.min


def _scale_issues(spec: Spec, written: Written) -> list[Issue]:
    """Sizes double precision cannot divide by: the force limits' defaults and the start's statics
    divide by the weight |mg|, the default joint box by the CoM's distance c_x from the wall face."""
    issues: list[Issue] = []
    mass, g = spec.object.mass, spec.gravity
    if abs(spec.mg) < _TINY:
        cause = ("gravity",) if written(("gravity",)) and not written(("object", "mass")) else ("object", "mass")
        why = f"a weight m |g| of at least {_TINY:.3g} N, the least double precision holds in full (the force limits' defaults divide by it)"
        issues.append((cause, why, f"{mass:g} kg x {abs(g):g} m/s^2 = {abs(spec.mg):g} N"))
    c_x = _lever_arm(spec.object)
    if c_x < _TINY:
        field = ("object", "length") if isinstance(spec.object, Box) else ("object", "rectangles")
        why = f"a CoM at least {_TINY:.3g} m from the wall face, the least length double precision holds in full (robustness.joint.eps_per_mm's default divides by it)"
        issues.append((field, why, f"c_x = {c_x:g} m"))
    return issues


def _lever_arm(obj: Box | Peg) -> float:
    """The CoM's distance c_x from the wall face, 0 where it underflows: a peg's CoM divides by the
    sum of its rectangles' areas, which is 0 for rectangles too small for double precision."""
    try:
        return object_geometry(obj).c_x
    except ZeroDivisionError:
        return 0.0


def _lp_kinds() -> list[str]:
    # the kinds with a "+" and a "-" LP (not `none`, not a joint box); the registry loads after the spec
    from pivotspec.model.uncertainty import uncertainty_sets

    return [u.name for u in uncertainty_sets()]


def _state_issues(spec: Spec, written: Written) -> list[Issue]:
    """Problems of the task on a valid geometry: friction, start and goal, limits, margin knots."""
    issues: list[Issue] = []
    obj, task, rob = spec.object, spec.task, spec.robustness
    geom = object_geometry(obj)
    mu_B = spec.contacts.floor.mu
    # with_defaults filled these (the caller passes its copy)
    assert rob.delta_max is not None and task.start.p_y is not None and task.limits.omega_max is not None
    if rob.objective == "lexicographic" and rob.uncertainty not in _lp_kinds():
        issues.append((("robustness", "objective"), "weighted, or an uncertainty kind with a '+' and a '-' margin for lexicographic (docs/beyond.md)", rob.uncertainty))
    if rob.uncertainty in ("com", "mass+com") and rob.com_bound == "sum" and mu_B >= 1:
        issues.append((("contacts", "floor", "mu"), "mu_B < 1 for CoM uncertainty: (12b) divides by 1 - mu_B (model.md 3.6 item 4)", mu_B))
    if rob.uncertainty == "friction" and not rob.delta_max > 0:  # its default is mu_A, so mu_A = 0 leaves no cap
        issues.append((("contacts", "wall", "mu"), "mu_A > 0, or a robustness.delta_max > 0: the friction LPs' cap delta_max defaults to mu_A (model.md 4)", spec.contacts.wall.mu))
    goal_above_start = task.start.theta < task.goal.theta
    if not goal_above_start:
        issues.append((("task", "goal", "theta"), f"a goal angle above the start angle {task.start.theta:.4g} rad", f"{task.goal.theta:.4g} rad"))
    off_face = _on_face_issue(("task", "start", "p_y"), task.start.p_y, task.p_y_origin, geom.w_F, task.execution.edge_distance)
    if off_face:
        issues.append(off_face)
    else:
        _check_start_equilibrium(spec, geom, issues, written)
    if task.cost.Q[1] > 0 and task.goal.p_y is None:
        issues.append((("task", "cost", "Q"), "Q[1] > 0 weighs p_y: also set task.goal.p_y, its target", task.cost.Q))
    if task.goal.p_y is not None and (off_face := _on_face_issue(("task", "goal", "p_y"), task.goal.p_y, task.p_y_origin, geom.w_F)):
        issues.append(off_face)
    reach = task.limits.omega_max * task.dt * task.horizon
    if goal_above_start and reach < task.goal.theta - task.start.theta - 1e-12:  # else a follow-on of the goal's error
        issues.append(
            (("task", "limits", "omega_max"), f"omega_max * dt * N >= {task.goal.theta - task.start.theta:.4g} rad so that the goal is reachable", f"{reach:.4g} rad")
        )
    if not _is_shipped_profile(spec.solver):
        known = ", ".join(sorted(p.stem for p in PROFILE_DIR.glob("*.yaml")))
        issues.append((("solver",), f"the name of a solver profile in solvers/ ({known})", spec.solver))
    knots = rob.margin_knots
    assert knots.last is not None  # with_defaults filled it
    if not knots.first <= knots.last <= task.horizon:
        issues.append((("robustness", "margin_knots"), f"0 <= first <= last <= N = {task.horizon}", f"first={knots.first}, last={knots.last}"))
    return issues


def _is_shipped_profile(name: str) -> bool:
    """Whether solvers/ holds the profile `name`; a name too long for a file name names none."""
    try:
        return (PROFILE_DIR / f"{name}.yaml").is_file()
    except OSError:  # is_file() answers False for a missing file, but raises for a name too long
        return False


#: the far face's extent in each p_y origin, in units of its width w_F
_FACE = {"bottom": (0.0, 1.0), "top": (0.0, 1.0), "centre": (-0.5, 0.5)}


def _on_face_issue(path: tuple, p_y: float, origin: str, w_F: float, edge: float | None = None) -> Issue | None:
    """An issue if the finger position `p_y` (given in the spec's origin) is off the far face, or
    nearer to one of its edges than `edge` (task.execution.edge_distance)."""
    d = edge or 0.0
    lo, hi = (f * w_F for f in _FACE[origin])
    lo, hi = lo + d, hi - d
    if lo <= p_y <= hi:
        return None
    where = f" at least {d * 1e3:g} mm from its edges (task.execution.edge_distance)" if d else ""
    return (path, f"a finger position on the far face{where}, in [{lo * 1e3:g}, {hi * 1e3:g}] mm", f"{p_y * 1e3:g} mm")


def planned_finger_mu(spec: Spec) -> float:
    """The finger friction a plan is made with: (1 - m_P) mu_P with an execution margin m_P."""
    return spec.contacts.finger.mu * (1.0 - (spec.task.execution.finger_margin or 0.0))


def _check_start_equilibrium(spec: Spec, geom: mechanics.Geometry, issues: list, written: Written) -> None:
    """The initial state must admit a static equilibrium within the force limits (model.md 2.3).

    Forces are checked in units of the weight |mg| (statics is linear in the forces), so that the
    answer does not depend on the mass's magnitude. The issue names the real cause: the force
    limits; or the frictions, when no finger position on the far face would do; or p_y itself.
    """
    task, contacts = spec.task, spec.contacts
    mu_A, mu_B, mu_P = contacts.wall.mu, contacts.floor.mu, planned_finger_mu(spec)
    weight = abs(spec.mg)
    assert task.start.p_y is not None and task.limits.f_u is not None and task.limits.f_P_max is not None  # with_defaults filled them
    p_y = p_y_from_bottom(task.start.p_y, task.p_y_origin, geom.w_F)

    def equilibrium(at: float, f_u: float, f_P_max: float) -> bool:
        return mechanics.static_force_interval(geom, task.start.theta, at, mu_A, mu_B, mu_P, -1.0, f_u, f_P_max) is not None

    if equilibrium(p_y, task.limits.f_u / weight, task.limits.f_P_max / weight):
        return
    unlimited = 1e6  # "no force limit", in weights; inf would turn the interval arithmetic into nan
    if equilibrium(p_y, unlimited, unlimited):  # the geometry allows it: the force limits are what forbids it
        limits = f"f_u = {task.limits.f_u:.4g} N, f_P_max = {task.limits.f_P_max:.4g} N"
        issues.append((("task", "limits"), "force limits that admit a static equilibrium at the start state (model.md 2.3)", limits))
        return
    h_min = mechanics.h_min(geom, mu_A, mu_P)
    at_zero = task.start.theta == 0
    face = [geom.w_F * i / _FACE_SAMPLES for i in range(_FACE_SAMPLES + 1)]
    if not any(equilibrium(y, unlimited, unlimited) for y in face):  # no p_y helps: the frictions are the cause
        frictions = f"mu_A = {mu_A:g}, mu_P = {mu_P:g}"
        need = f"at theta = 0 the finger must be at least {h_min * 1e3:.3g} mm above B, " if at_zero else ""
        why = (f"frictions that admit a static equilibrium at the start state for some finger position: {need}"
               f"the far face spans {geom.y_F * 1e3:.3g} to {(geom.y_F + geom.w_F) * 1e3:.3g} mm above B; "
               "raise the finger's mu_P or lower the wall's mu_A (model.md 2.3)")
        cause = next((p for p in _FRICTIONS if written(p)), _FRICTIONS[0])
        issues.append((cause, why, frictions))
        return
    hint = f"; at theta = 0 the finger must be at least {h_min * 1e3:.3g} mm above B" if at_zero else ""
    issues.append(
        (("task", "start", "p_y"), f"an initial state with a static equilibrium{hint} (model.md 2.3)", f"{(geom.y_F + p_y) * 1e3:.3g} mm above B")
    )


#: finger positions tried along the far face when p_y alone admits no equilibrium
_FACE_SAMPLES = 200
#: the frictions that decide whether any finger position holds the part (model.md 2.3), finger first
_FRICTIONS = (("contacts", "finger", "mu"), ("contacts", "wall", "mu"))
