"""Physical validation and derived defaults of a spec (model.md 1.4, 2.3, 3.6, 6).

Pydantic checks types and ranges of single fields; what needs several fields together (a peg's
layout, an initial state with a static equilibrium, a reachable goal) is checked here, after the
dependent defaults are filled in.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from pivotspec import mechanics
from pivotspec.paths import known_profiles, shipped_profile

from .models import Spec
from .shapes import Shape
from .uncertainty import joint_sets, uncertainty_set, uncertainty_sets


def object_geometry(obj: Shape) -> mechanics.Geometry:
    """The side-view geometry of the part (body frame, origin B, SI): the shape's own."""
    return obj.geometry()


def _p_y_default(origin: str, w_F: float) -> float:
    """The paper's x_s: the finger w_F/4 above the face's bottom edge, in the spec's origin [m]."""
    return mechanics.p_y_in_origin(w_F / 4, origin, w_F)


def with_defaults(spec: Spec) -> Spec:
    """A copy of `spec` with every `None` default that depends on other fields filled (model.md 2.3,
    3.6, 6): the one place these defaults are computed. A loaded spec keeps `None` where the user
    wrote nothing, so that editing a field (say the mass) moves the defaults that depend on it;
    `Problem`, `show`, plan.json and run directories read this resolved copy."""
    geom = object_geometry(spec.object)
    weight = abs(spec.mg)
    task, limits, rob = spec.task, spec.task.limits, spec.robustness
    n = task.horizon
    start = task.start.model_copy(
        update={"p_y": _p_y_default(task.p_y_origin, geom.w_F) if task.start.p_y is None else task.start.p_y}
    )
    limits = limits.model_copy(
        update={
            # 3x the average rate needed: without a bound (13a) makes theta jump in one step (model.md 2.3)
            "omega_max": limits.omega_max or 3 * (task.goal.theta - task.start.theta) / (n * task.dt),
            "f_P_max": limits.f_P_max or 10 * weight,
            "f_u": limits.f_u or 10 * weight,
        }
    )
    knots = rob.margin_knots.model_copy(update={"last": n if rob.margin_knots.last is None else rob.margin_knots.last})
    # each kind's cap and each joint box's proportion k default by the kind (its `default_cap`, `default_ratio`)
    caps = {
        u.cap_field: u.default_cap(spec)
        for u in uncertainty_sets()
        if u.cap_field and getattr(rob, u.cap_field) is None
    }
    ratios = {
        u.ratio_field: u.default_ratio(spec, geom) for u in joint_sets() if getattr(rob.joint, u.ratio_field) is None
    }
    rob = rob.model_copy(update={"margin_knots": knots, **caps, "joint": rob.joint.model_copy(update=ratios)})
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
    layout = [(("object", *path), why, value) for path, why, value in spec.object.issues()]
    if layout:
        return spec, layout  # no geometry to check further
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
        why = (
            f"a weight m |g| of at least {_TINY:.3g} N, the least double precision holds in full (the force limits' "
            "defaults divide by it)"
        )
        issues.append((cause, why, f"{mass:g} kg x {abs(g):g} m/s^2 = {abs(spec.mg):g} N"))
    c_x = _lever_arm(spec.object)
    if c_x < _TINY:
        field = ("object", spec.object.size_field)
        why = (
            f"a CoM at least {_TINY:.3g} m from the wall face, the least length double precision holds in full "
            "(robustness.joint.eps_per_mm's default divides by it)"
        )
        issues.append((field, why, f"c_x = {c_x:g} m"))
    return issues


def _lever_arm(obj: Shape) -> float:
    """The CoM's distance c_x from the wall face, 0 where it underflows: a CoM of several rectangles
    divides by the sum of their areas, which is 0 for rectangles too small for double precision."""
    try:
        return object_geometry(obj).c_x
    except ZeroDivisionError:
        return 0.0


def _state_issues(spec: Spec, written: Written) -> list[Issue]:
    """Problems of the task on a valid geometry: friction, start and goal, limits, margin knots."""
    issues: list[Issue] = []
    obj, task, rob = spec.object, spec.task, spec.robustness
    geom = object_geometry(obj)
    # with_defaults filled these (the caller passes its copy)
    assert task.start.p_y is not None and task.limits.omega_max is not None
    if rob.objective == "lexicographic" and rob.uncertainty not in [u.name for u in uncertainty_sets()]:
        issues.append(
            (
                ("robustness", "objective"),
                "weighted, or an uncertainty kind with a '+' and a '-' margin for lexicographic (docs/beyond.md)",
                rob.uncertainty,
            )
        )
    if rob.uncertainty != "none":  # `none` (the benchmark) is no kind: the registry refuses the name
        issues += uncertainty_set(rob.uncertainty).spec_issues(spec)
    goal_above_start = task.start.theta < task.goal.theta
    if not goal_above_start:
        issues.append(
            (
                ("task", "goal", "theta"),
                f"a goal angle above the start angle {task.start.theta:.4g} rad",
                f"{task.goal.theta:.4g} rad",
            )
        )
    off_face = _on_face_issue(
        ("task", "start", "p_y"), task.start.p_y, task.p_y_origin, geom.w_F, task.execution.edge_distance
    )
    if off_face:
        issues.append(off_face)
    else:
        _check_start_equilibrium(spec, geom, issues, written)
    if task.cost.Q[1] > 0 and task.goal.p_y is None:
        issues.append((("task", "cost", "Q"), "Q[1] > 0 weighs p_y: also set task.goal.p_y, its target", task.cost.Q))
    if task.goal.p_y is not None and (
        off_face := _on_face_issue(("task", "goal", "p_y"), task.goal.p_y, task.p_y_origin, geom.w_F)
    ):
        issues.append(off_face)
    reach = task.limits.omega_max * task.dt * task.horizon
    if goal_above_start and reach < task.goal.theta - task.start.theta - 1e-12:  # else a follow-on of the goal's error
        issues.append(
            (
                ("task", "limits", "omega_max"),
                f"omega_max * dt * N >= {task.goal.theta - task.start.theta:.4g} rad so that the goal is reachable",
                f"{reach:.4g} rad",
            )
        )
    if shipped_profile(spec.solver) is None:
        issues.append((("solver",), f"the name of a solver profile in solvers/ ({known_profiles()})", spec.solver))
    knots = rob.margin_knots
    assert knots.last is not None  # with_defaults filled it
    if not knots.first <= knots.last <= task.horizon:
        issues.append(
            (
                ("robustness", "margin_knots"),
                f"0 <= first <= last <= N = {task.horizon}",
                f"first={knots.first}, last={knots.last}",
            )
        )
    return issues


def _on_face_issue(path: tuple, p_y: float, origin: str, w_F: float, edge: float | None = None) -> Issue | None:
    """An issue if the finger position `p_y` (given in the spec's origin) is off the far face, or
    nearer to one of its edges than `edge` (task.execution.edge_distance)."""
    d = edge or 0.0
    lo, hi = mechanics.face_span(origin, w_F)
    lo, hi = lo + d, hi - d
    if lo <= p_y <= hi:
        return None
    where = f" at least {d * 1e3:g} mm from its edges (task.execution.edge_distance)" if d else ""
    return (path, f"a finger position on the far face{where}, in [{lo * 1e3:g}, {hi * 1e3:g}] mm", f"{p_y * 1e3:g} mm")


def _check_start_equilibrium(spec: Spec, geom: mechanics.Geometry, issues: list, written: Written) -> None:
    """The initial state must admit a static equilibrium within the force limits (model.md 2.3).

    Forces are checked in units of the weight |mg| (statics is linear in the forces), so that the
    answer does not depend on the mass's magnitude. The issue names the real cause: the force
    limits; or the frictions, when no finger position on the far face would do; or p_y itself.
    """
    task, contacts = spec.task, spec.contacts
    mu_A, mu_B, mu_P = (
        contacts.wall.mu,
        contacts.floor.mu,
        mechanics.planned_finger_mu(contacts.finger.mu, task.execution.finger_margin),
    )
    weight = abs(spec.mg)
    # with_defaults filled them
    assert task.start.p_y is not None and task.limits.f_u is not None and task.limits.f_P_max is not None
    p_y = mechanics.p_y_from_bottom(task.start.p_y, task.p_y_origin, geom.w_F)

    def equilibrium(at: float, f_u: float, f_P_max: float) -> bool:
        return (
            mechanics.static_force_interval(geom, task.start.theta, at, mu_A, mu_B, mu_P, -1.0, f_u, f_P_max)
            is not None
        )

    if equilibrium(p_y, task.limits.f_u / weight, task.limits.f_P_max / weight):
        return
    unlimited = 1e6  # "no force limit", in weights; inf would turn the interval arithmetic into nan
    if equilibrium(p_y, unlimited, unlimited):  # the geometry allows it: the force limits are what forbids it
        limits = f"f_u = {task.limits.f_u:.4g} N, f_P_max = {task.limits.f_P_max:.4g} N"
        issues.append(
            (
                ("task", "limits"),
                "force limits that admit a static equilibrium at the start state (model.md 2.3)",
                limits,
            )
        )
        return
    h_min = mechanics.h_min(geom, mu_A, mu_P)
    at_zero = task.start.theta == 0
    face = [geom.w_F * i / _FACE_SAMPLES for i in range(_FACE_SAMPLES + 1)]
    if not any(equilibrium(y, unlimited, unlimited) for y in face):  # no p_y helps: the frictions are the cause
        frictions = f"mu_A = {mu_A:g}, mu_P = {mu_P:g}"
        need = f"at theta = 0 the finger must be at least {h_min * 1e3:.3g} mm above B, " if at_zero else ""
        why = (
            f"frictions that admit a static equilibrium at the start state for some finger position: {need}"
            f"the far face spans {geom.y_F * 1e3:.3g} to {(geom.y_F + geom.w_F) * 1e3:.3g} mm above B; "
            "raise the finger's mu_P or lower the wall's mu_A (model.md 2.3)"
        )
        cause = next((p for p in _FRICTIONS if written(p)), _FRICTIONS[0])
        issues.append((cause, why, frictions))
        return
    hint = f"; at theta = 0 the finger must be at least {h_min * 1e3:.3g} mm above B" if at_zero else ""
    issues.append(
        (
            ("task", "start", "p_y"),
            f"an initial state with a static equilibrium{hint} (model.md 2.3)",
            f"{(geom.y_F + p_y) * 1e3:.3g} mm above B",
        )
    )


#: finger positions tried along the far face when p_y alone admits no equilibrium
_FACE_SAMPLES = 200
#: the frictions that decide whether any finger position holds the part (model.md 2.3), finger first
_FRICTIONS = (("contacts", "finger", "mu"), ("contacts", "wall", "mu"))
