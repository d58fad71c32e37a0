"""Joint boxes of two errors at once: mass and CoM, mass and wall friction (docs/joint-uncertainty.md).

A box eps in [-k s, k s] x z in [-s, s] (z = the CoM shift r [m] or the wall-friction error
delta_A [-]; k = `ratio`, N per unit of z) is tolerated at a knot iff every contact condition
g(eps, z) >= 0 of the paper's split holds on the whole box. Each g is affine in eps for fixed z and
affine in z for fixed eps (bilinear), so its minimum over the box is at one of the four vertices:
the robust counterpart is exact with the vertex conditions and no lower level at all. The box size
s*_k of a knot is the largest s whose vertex conditions hold; the plan reports its two half-widths
k s*_k and s*_k. These kinds are pivotspec's own (the paper's Remark 1 leaves mass + CoM open).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, NamedTuple

import numpy as np

from pivotspec import mechanics
from pivotspec.mechanics.kinematics import D, finger_moment

from ._base import MarginInfo, ProblemLike, UncertaintySet, register, uncertainty_set

if TYPE_CHECKING:
    from ..models import Spec
    from ..physical import Issue

#: the four vertices (sign of eps, sign of z)
VERTICES = ((1, 1), (1, -1), (-1, 1), (-1, -1))


@dataclass(frozen=True)
class Condition:
    """One contact condition g(eps, z) >= 0; `uses` names the errors it depends on (a condition of
    eps alone needs only the two eps-vertices), `fn(prob, pos, f_x, f_y, eps, z)` evaluates it."""

    name: str
    uses: str  # "eps", "z" or "eps,z"
    fn: Callable[..., Any]


def _signs(uses: str) -> list[tuple[int, int]]:
    """The vertices a condition has to be held at: every vertex, or one per sign of the error it uses."""
    if uses == "eps,z":
        return list(VERTICES)
    return [(1, 1), (-1, 1)] if uses == "eps" else [(1, 1), (1, -1)]


def _first_negative(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The least s >= 0 where q(s) = a + b s + c s^2 turns negative (inf: never), for q(0) = a >= 0;
    nan where a < 0 (the nominal point already loses the contact). Roots by the stable formula."""
    disc = b * b - 4 * a * c
    sq = np.sqrt(np.maximum(disc, 0.0))
    t = -0.5 * (b + np.copysign(sq, b))
    with np.errstate(divide="ignore", invalid="ignore"):
        roots = (
            np.where(c != 0, t / np.where(c != 0, c, 1.0), np.inf),
            np.where(t != 0, a / np.where(t != 0, t, 1.0), np.inf),
        )
    best = np.full(np.shape(a), np.inf)
    for r in roots:
        with np.errstate(invalid="ignore"):  # an infinite root times c = 0
            slope = b + 2 * c * r
        crosses = (disc >= 0) & np.isfinite(r) & (r >= 0) & ((slope < 0) | ((slope == 0) & (c < 0)))
        best = np.where(crosses, np.minimum(best, r), best)
    return np.where(a < 0, np.nan, best)


class Perturbed(NamedTuple):
    """The part at a point (eps, z) of a joint box, as the equilibrium equations (1) see it:
    weight `mg` [N], wall friction `mu_A` [-], positions `pos` relative to B [m] (the CoM's C_x
    moved), and whether contact B is also judged by the CoM model's split (12b) (`com_split`:
    the box holds the CoM LPs' conditions)."""

    mg: Any
    mu_A: Any
    pos: mechanics.Positions
    com_split: bool


class JointSet(UncertaintySet):
    """A box of two errors (eps, z) held at its vertices; subclasses give the conditions, the
    perturbation and where the ratio k lives in the spec."""

    lower_level = "vertex"
    cap_field = "eps_max"
    #: the LP kinds of eps and of z: on its axes the box lies inside their one-dimensional margins
    axes: ClassVar[tuple[str, str]]
    #: the `robustness.joint` field holding k, and the factor from its unit to N per si_unit
    ratio_field: ClassVar[str]
    ratio_si: ClassVar[float] = 1.0

    def default_ratio(self, spec: Spec, geom: mechanics.Geometry) -> float:
        """k in the unit of `robustness.joint.<ratio_field>` when the spec leaves it out."""
        raise NotImplementedError

    def conditions(self, prob: ProblemLike) -> tuple[Condition, ...]:
        raise NotImplementedError

    def perturb(self, prob: ProblemLike, pos: mechanics.Positions, eps: Any, z: Any) -> Perturbed:
        """The part at the point (eps [N], z [si_unit]) of the box (the checker solves eq. (1) there)."""
        raise NotImplementedError

    def ratio(self, prob: ProblemLike) -> float:
        """k: the box's eps half-width per unit of its z half-width [N per si_unit]."""
        return prob.ratios[self.name]

    def z_cap(self, prob: ProblemLike) -> Any:
        """A cap on the z half-width (si_unit), or None."""
        return None

    def cap(self, prob: ProblemLike) -> Any:
        return prob.caps["mass"]  # eps_max: the mass LPs' cap bounds the box's eps half-width too

    def vertex_conditions(
        self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any, s: Any
    ) -> list[tuple[str, Any]]:
        k, out = self.ratio(prob), []
        for cond in self.conditions(prob):
            for se, sz in _signs(cond.uses):
                where = ",".join(
                    f"{'+' if sign > 0 else '-'}{axis}" for sign, axis in ((se, "eps"), (sz, "z")) if axis in cond.uses
                )
                out.append((f"{cond.name}({where})", cond.fn(prob, pos, f_x, f_y, se * k * s, sz * s)))
        out.append(("cap eps", self.cap(prob) - k * s))
        if self.z_cap(prob) is not None:
            out.append(("cap z", self.z_cap(prob) - s))
        return out

    def _box_sizes(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> tuple[Any, Any]:
        """(s*_k from the contact conditions, s*_k with the caps) per knot; float/numpy."""
        h = self.scale(prob)
        # each vertex condition is a quadratic in s along its vertex ray: three values fix it exactly
        q0, q1, q2 = (self.vertex_conditions(prob, pos, f_x, f_y, s) for s in (0.0, h, 2 * h))
        contact = np.inf
        for (name, a), (_, v1), (_, v2) in zip(q0, q1, q2):
            if name.startswith("cap"):
                continue
            a, v1, v2 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (a, v1, v2)))
            b = (4 * v1 - v2 - 3 * a) / (2 * h)
            c = (v2 - 2 * v1 + a) / (2 * h * h)
            contact = np.minimum(contact, _first_negative(a, b, c))  # nan (a lost contact) propagates
        caps = [self.cap(prob) / self.ratio(prob)] + ([self.z_cap(prob)] if self.z_cap(prob) is not None else [])
        return contact, np.minimum(contact, min(caps))

    def closed_forms(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> tuple[Any, Any]:
        _, s = self._box_sizes(prob, pos, f_x, f_y)
        return self.ratio(prob) * s, s

    def capped(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> tuple[np.ndarray, np.ndarray]:
        contact, s = self._box_sizes(prob, pos, f_x, f_y)
        cap = np.atleast_1d(contact > s)  # the contact bound lies beyond the cap: the cap sets s* (nan: not capped)
        return cap, cap


def _A_moment(prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any, eps: Any, r: Any) -> Any:
    # eq. (1c) with weight mg + eps at C_x + r: |D| f_nA = (C_x + r)(mg + eps) + M_P [N m]
    return (pos.C_x + r) * (prob.mg + eps) + finger_moment(pos, f_x, f_y)


def _B_forces(prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any, eps: Any, z: Any) -> Any:
    # eq. (10), the mass model's f_nB from the force equations (6a), (6b): (1 + mu_A mu_B) f_nB [N]
    return mechanics.mass_b(pos, f_x, f_y, prob.mu_A, prob.mg)[1] - eps


def _B_com(prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any, eps: Any, r: Any) -> Any:
    # the CoM model's f_nB with f_nA from (11c), as (12b) ("sum": (11a)+(11b); "11b": (11b) alone),
    # times |D| > 0 to stay polynomial: |D| (1 - mu_B) f_nB or |D| f_nB [N m]
    absD, gA = -D(pos, prob.mu_A), _A_moment(prob, pos, f_x, f_y, eps, r)
    if prob.com_variant == "sum":
        return -(prob.mg + eps + f_x + f_y) * absD - (1 + prob.mu_A) * gA
    return -(prob.mg + eps + f_y) * absD - prob.mu_A * gA


@register
class MassCoM(JointSet):
    """Mass error eps [N] and CoM shift r [m] together: the box eps in [-k s, k s], r in [-s, s]."""

    name = "mass+com"
    si_unit = "m"
    tolerance = 1e-9
    tolerance_source = "issue 5: margins agree to 1e-6 mm (r); the box's eps half-width is k times it"
    extension = True
    margins = (
        MarginInfo("box_mc_eps", "box eps* (mass+com)", "N", 1.0, "tolerable mass error in the joint box, either sign"),
        MarginInfo("box_mc_r", "box r* (mass+com)", "mm", 1e3, "tolerable CoM shift in the joint box, either sign"),
    )

    axes = ("mass", "com")
    ratio_field = "eps_per_mm"
    ratio_si = 1e3  # N/mm -> N/m

    def default_ratio(self, spec: Spec, geom: mechanics.Geometry) -> float:
        return abs(spec.mg) / (1e3 * geom.c_x)  # |mg| / c_x: equal fractions of the weight and of the CoM's lever arm

    def spec_issues(self, spec: Spec) -> list[Issue]:
        return uncertainty_set("com").spec_issues(spec)  # it holds (12b), like the CoM kind

    def undefined(self, prob: ProblemLike) -> str | None:
        return uncertainty_set("com").undefined(prob)  # it holds (12b): undefined where the CoM kind is

    def scale(self, prob: ProblemLike) -> float:
        return uncertainty_set("com").scale(prob)

    def perturb(self, prob: ProblemLike, pos: mechanics.Positions, eps: Any, z: Any) -> Perturbed:
        return Perturbed(prob.mg + eps, prob.mu_A, pos._replace(C_x=pos.C_x + z), com_split=True)  # weight and CoM

    def conditions(self, prob: ProblemLike) -> tuple[Condition, ...]:
        return (
            Condition("A", "eps,z", _A_moment),
            Condition("B(10)", "eps", _B_forces),
            Condition("B(12b)", "eps,z", _B_com),
        )


def _A_friction(prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any, eps: Any, delta: Any) -> Any:
    # eq. (1c) with mu_A + delta: (|D| - A_x delta) f_nA = C_x (mg + eps) + M_P [N m] (model.md 4)
    return pos.C_x * (prob.mg + eps) + finger_moment(pos, f_x, f_y)


def _A_lever(prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any, eps: Any, delta: Any) -> Any:
    # the lever of f_nA keeps its sign: |D| - A_x delta >= 0 [m] (model.md 4's never-binding row)
    return -D(pos, prob.mu_A) - pos.A_x * delta


def _B_friction(prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any, eps: Any, delta: Any) -> Any:
    # (6a), (6b) with mu_A + delta: (1 + (mu_A + delta) mu_B) f_nB = b2 + delta f_x - eps [N]
    return mechanics.mass_b(pos, f_x, f_y, prob.mu_A, prob.mg)[1] + delta * f_x - eps


@register
class MassFriction(JointSet):
    """Mass error eps [N] and wall-friction error delta_A [-] together: eps in [-k s, k s], delta in [-s, s]."""

    name = "mass+friction"
    si_unit = "1"
    tolerance = 1e-6
    tolerance_source = "issue 5: margins agree to 1e-6 (delta); the box's eps half-width is k times it"
    extension = True
    margins = (
        MarginInfo(
            "box_mf_eps", "box eps* (mass+friction)", "N", 1.0, "tolerable mass error in the joint box, either sign"
        ),
        MarginInfo(
            "box_mf_delta",
            "box delta* (mass+friction)",
            "-",
            1.0,
            "tolerable wall-friction error in the joint box, either sign",
        ),
    )

    axes = ("mass", "friction")
    ratio_field = "eps_per_delta"

    def default_ratio(self, spec: Spec, geom: mechanics.Geometry) -> float:
        mu_A = spec.contacts.wall.mu  # |mg| / mu_A: equal fractions of the weight and of the wall friction
        return abs(spec.mg) / mu_A if mu_A > 0 else abs(spec.mg)

    def scale(self, prob: ProblemLike) -> float:
        return 1.0

    def perturb(self, prob: ProblemLike, pos: mechanics.Positions, eps: Any, z: Any) -> Perturbed:
        return Perturbed(prob.mg + eps, prob.mu_A + z, pos, com_split=False)  # weight and wall friction

    def z_cap(self, prob: ProblemLike) -> Any:
        return prob.caps["friction"]  # delta_max (default mu_A): mu_A - delta stays >= 0

    def conditions(self, prob: ProblemLike) -> tuple[Condition, ...]:
        return (
            Condition("A", "eps", _A_friction),
            Condition("A lever", "z", _A_lever),
            Condition("B", "eps,z", _B_friction),
        )
