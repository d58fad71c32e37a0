"""`Problem`: the numbers a spec compiles to (MuJoCo's spec -> model split).

A `Spec` is what the user wrote; a `Problem` is the same pivoting task as plain SI numbers with
every default resolved, the geometry built and the p_y origin folded away (p_y is measured from
the far face's bottom edge from here on). The Pyomo builders and the plan extraction read only
this object.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from pivotspec import mechanics
from pivotspec.spec import Spec, object_geometry, with_defaults
from pivotspec.spec.uncertainty import joint_sets, uncertainty_sets


@dataclass(frozen=True)
class Problem:
    """A pivoting task in SI units (model.md 2 and 3); see the field comments for meaning."""

    name: str
    geom: mechanics.Geometry
    mu_A: float  # wall friction (contact A)
    mu_B: float  # floor friction (contact B)
    mu_P: float  # finger friction (contact P)
    mg: float  # signed weight m g [N], < 0
    N: int  # intervals; knots 0..N
    dt: float  # time step [s]
    theta_start: float  # [rad]
    theta_goal: float  # [rad]
    p_y_start: float  # finger position from the far face's bottom edge [m]
    p_y_goal: float | None  # target of the Q[1] term, same origin [m]; None: untracked
    Q: tuple[float, float]  # diag Q of (13a) [rad^-2, m^-2]
    R: tuple[float, float]  # diag R of (13a) [N^-2]
    omega_max: float  # rotation-rate bound [rad/s]
    f_P_max: float  # finger force bound [N]
    f_u: float  # bound on f_nA, f_nB [N]
    implicit_pairing: bool  # finger slip of interval k pairs with knot k+1 (True) or k
    uncertainty: str  # none, or a registered uncertainty kind (pivotspec.spec.uncertainty)
    alpha: float  # weight of the "-" margin
    margin_knots: tuple[int, ...]  # K
    reformulation: str  # kkt | aligned
    caps: dict[
        str, float | None
    ]  # LP kind -> cap of its LPs, in its si_unit (eps_max N, delta_max -; None: no cap row)
    com_variant: str  # "sum" (12b as printed) or "11b"
    # execution limits (docs/execution.md); None: off
    finger_margin: float | None = None  # m_P: the finger law (5) is planned with (1 - m_P) mu_P [-]
    edge_distance: float | None = None  # d: d <= p_y <= w_F - d [m]
    slide_rate_max: float | None = None  # bound on p_dot+, p_dot- [m/s]
    force_rate_max: float | None = None  # bound on |f_nP,k+1 - f_nP,k| / dt and the same for f_tP [N/s]
    omega_rate_max: float | None = None  # bound on |omega_k+1 - omega_k| / dt [rad/s^2]
    # beyond the paper (docs/beyond.md, docs/joint-uncertainty.md)
    objective: str = "weighted"  # weighted (t+ + alpha t-) | lexicographic (then t- with t+ held)
    primary_fraction: float = 1.0  # F: the lexicographic second solve holds t+ >= F x its first optimum [-]
    # joint box -> k, its eps half-width per unit of its z half-width
    # [N per si_unit: N/m for mass+com, N for mass+friction]
    ratios: dict[str, float] = dataclasses.field(default_factory=dict)
    selection: str = "margins"  # margins | effort | smooth: which max-min plan is the plan | none (docs/selection.md)

    @property
    def mu_P_plan(self) -> float:
        """The finger friction the plan's slip law and cone (5) use: (1 - m_P) mu_P, so that the
        real finger keeps the relative friction margin m_P (docs/execution.md, eq. E1)."""
        return mechanics.planned_finger_mu(self.mu_P, self.finger_margin)

    @property
    def knots(self) -> range:
        return range(self.N + 1)

    @property
    def intervals(self) -> range:
        return range(self.N)

    def paired_knot(self, k):
        """The knot whose finger forces interval k's slip rates complement (model.md 2.3); k may be
        an index array."""
        return k + 1 if self.implicit_pairing else k

    @property
    def unpaired_knot(self) -> int:
        """The one knot no interval pairs with; it gets the plain friction cone."""
        return 0 if self.implicit_pairing else self.N


def problem_from_spec(spec: Spec) -> Problem:
    """Compile a `Spec` into a `Problem`, with the defaults that depend on other fields filled from
    the spec's current values (`with_defaults`)."""
    spec = with_defaults(spec)
    geom = object_geometry(spec.object)
    task, rob = spec.task, spec.robustness
    knots = rob.margin_knots
    limits = task.limits
    # with_defaults filled them
    assert (
        task.start.p_y is not None
        and limits.omega_max is not None
        and limits.f_P_max is not None
        and limits.f_u is not None
    )
    assert knots.last is not None
    return Problem(
        name=spec.name,
        geom=geom,
        mu_A=spec.contacts.wall.mu,
        mu_B=spec.contacts.floor.mu,
        mu_P=spec.contacts.finger.mu,
        mg=spec.mg,
        N=task.horizon,
        dt=task.dt,
        theta_start=task.start.theta,
        theta_goal=task.goal.theta,
        p_y_start=mechanics.p_y_from_bottom(task.start.p_y, task.p_y_origin, geom.w_F),
        p_y_goal=None if task.goal.p_y is None else mechanics.p_y_from_bottom(task.goal.p_y, task.p_y_origin, geom.w_F),
        Q=(task.cost.Q[0], task.cost.Q[1]),
        R=(task.cost.R[0], task.cost.R[1]),
        omega_max=limits.omega_max,
        f_P_max=limits.f_P_max,
        f_u=limits.f_u,
        implicit_pairing=task.finger_pairing == "implicit",
        uncertainty=rob.uncertainty,
        alpha=rob.alpha,
        margin_knots=tuple(range(knots.first, knots.last + 1)),
        reformulation=rob.reformulation,
        caps={u.name: getattr(rob, u.cap_field) if u.cap_field else None for u in uncertainty_sets()},
        com_variant=rob.com_bound,
        objective=rob.objective,
        primary_fraction=rob.primary_fraction,
        ratios={u.name: u.ratio_si * getattr(rob.joint, u.ratio_field) for u in joint_sets()},
        selection=rob.selection,
        **task.execution.model_dump(),
    )
