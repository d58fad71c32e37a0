"""Test and benchmark problems for the MPEC engine, with their optima from the literature.

* ``MPECS``: classic MPECs of Leyffer's MacMPEC collection, written by hand in Pyomo from their
  mathematics (start points as in the collection where it gives one).
* ``BILEVELS``: bilevel programs with a linear lower level, built with ``LowerLevelLP``
  (Floudas et al., *Handbook of Test Problems in Local and Global Optimization*, ch. 9; Bard's
  *Practical Bilevel Optimization*; Dempe's examples), plus one infeasible bilevel program.
* ``contact_mpec(n)``: a scalable contact-implicit trajectory MPEC (two boxes, friction, a wall).

Every problem records the source of its optimum. Imported by ``tests/mpec`` and
``benchmarks/mpec_bench.py``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import pyomo.environ as pe
from pyomo.mpec import Complementarity, complements

from pivotspec.compile.lowerlevel import LowerLevelLP


@dataclass
class Instance:
    """A built model and its lower levels (empty for a plain MPEC)."""

    model: pe.ConcreteModel
    lower: list[LowerLevelLP] = field(default_factory=list)


@dataclass
class Problem:
    """A named problem: builder, literature optimum and solution (variable name -> value)."""

    name: str
    build: Callable[[], Instance]
    objective: float | None
    solution: dict[str, float]
    source: str
    #: Alternative optimal solutions (a problem with ties lists each).
    alternatives: list[dict[str, float]] = field(default_factory=list)
    feasible: bool = True

    def solutions(self) -> list[dict[str, float]]:
        return [self.solution, *self.alternatives]


def _model(**vars_) -> pe.ConcreteModel:
    m = pe.ConcreteModel()
    for name, kw in vars_.items():
        m.add_component(name, pe.Var(**kw))
    return m


NN = {"within": pe.NonNegativeReals}


# --------------------------------------------------------------------------- MacMPEC problems
def ralph1() -> Instance:
    m = _model(x=NN, y=NN)
    m.obj = pe.Objective(expr=2 * m.x - m.y)
    m.compl = Complementarity(expr=complements(m.y >= 0, m.y - m.x >= 0))
    return Instance(m)


def ralph2() -> Instance:
    m = _model(x={**NN, "initialize": 1.0}, y={**NN, "initialize": 1.0})
    m.obj = pe.Objective(expr=m.x**2 + m.y**2 - 4 * m.x * m.y)
    m.compl = Complementarity(expr=complements(m.x >= 0, m.y >= 0))
    return Instance(m)


def scholtes2() -> Instance:
    m = _model(x={**NN, "initialize": 1.0})
    m.y = pe.Var([1, 2], initialize=1.0)
    m.obj = pe.Objective(expr=(m.x + 1) ** 2 + m.y[1] ** 2 + 10 * (m.y[2] + 1) ** 2)
    m.lin_cs = pe.Constraint(expr=m.y[2] >= 0)
    m.nln_cs = Complementarity(expr=complements(0 <= -pe.exp(m.x) + m.y[1] - pe.exp(m.y[2]), m.x >= 0))
    return Instance(m)


def scholtes3() -> Instance:
    m = pe.ConcreteModel()
    m.x = pe.Var([1, 2], within=pe.NonNegativeReals, initialize=1e-4)
    m.obj = pe.Objective(expr=0.5 * ((m.x[1] - 1) ** 2 + (m.x[2] - 1) ** 2))
    m.lcp = Complementarity(expr=complements(m.x[1] >= 0, m.x[2] >= 0))
    return Instance(m)


def scholtes4() -> Instance:
    m = pe.ConcreteModel()
    m.z = pe.Var([1, 2], within=pe.NonNegativeReals, initialize={1: 0.0, 2: 1.0})
    m.z3 = pe.Var(initialize=0.0)
    m.obj = pe.Objective(expr=m.z[1] + m.z[2] - m.z3)
    m.lin1 = pe.Constraint(expr=-4 * m.z[1] + m.z3 <= 0)
    m.lin2 = pe.Constraint(expr=-4 * m.z[2] + m.z3 <= 0)
    m.compl = Complementarity(expr=complements(m.z[1] >= 0, m.z[2] >= 0))
    return Instance(m)


def _kth(objective, z0) -> Callable[[], Instance]:
    def build() -> Instance:
        m = _model(z1={**NN, "initialize": z0[0]}, z2={**NN, "initialize": z0[1]})
        m.obj = pe.Objective(expr=objective(m.z1, m.z2))
        m.compl = Complementarity(expr=complements(m.z1 >= 0, m.z2 >= 0))
        return Instance(m)

    return build


def jr2() -> Instance:
    m = _model(z1={}, z2=NN)
    m.obj = pe.Objective(expr=(m.z2 - 1) ** 2 + m.z1**2)
    m.compl = Complementarity(expr=complements(m.z2 >= 0, m.z2 - m.z1 >= 0))
    return Instance(m)


def flrs_ex1() -> Instance:
    """Fletcher, Leyffer, Ralph, Scholtes (2006), SIAM J. Optim. 17, ex. (2.2)."""
    m = _model(z1={}, z2=NN)
    m.obj = pe.Objective(expr=(m.z1 - 1) ** 2 + m.z2**2)
    m.compl = Complementarity(expr=complements(m.z2 - m.z1 >= 0, m.z2 >= 0))
    return Instance(m)


def desilva() -> Instance:
    m = pe.ConcreteModel()
    m.I = pe.RangeSet(2)
    m.x = pe.Var(m.I, bounds=(0, 2))
    m.y = pe.Var(m.I)
    m.l = pe.Var(m.I, within=pe.NonNegativeReals)
    m.obj = pe.Objective(expr=sum(m.x[i] ** 2 - 2 * m.x[i] + m.y[i] ** 2 for i in m.I))
    m.kkt = pe.Constraint(m.I, rule=lambda m, i: 2 * m.y[i] - 2 * m.x[i] + 2 * (m.y[i] - 1) * m.l[i] == 0)
    m.compl = Complementarity(m.I, rule=lambda m, i: complements(0.25 - (m.y[i] - 1) ** 2 >= 0, m.l[i] >= 0))
    return Instance(m)


def _gauvin(sense) -> Callable[[], Instance]:
    def build() -> Instance:
        m = _model(x={"bounds": (0, 15), "initialize": 7.5}, y=NN, u={**NN, "initialize": 1.0})
        f = m.x**2 + (m.y - 10) ** 2
        m.obj = pe.Objective(expr=f if sense == pe.minimize else -f, sense=sense)
        m.mcp = Complementarity(expr=complements(4 * (m.x + 2 * m.y - 30) + m.u >= 0, m.y >= 0))
        m.cap = Complementarity(expr=complements(20 - m.x - m.y >= 0, m.u >= 0))
        return Instance(m)

    return build


def bard1() -> Instance:
    m = _model(x=NN, y=NN)
    m.l = pe.Var([1, 2, 3])
    m.obj = pe.Objective(expr=(m.x - 5) ** 2 + (2 * m.y + 1) ** 2)
    m.kkt = pe.Constraint(expr=2 * (m.y - 1) - 1.5 * m.x + m.l[1] - 0.5 * m.l[2] + m.l[3] == 0)
    m.lin1 = Complementarity(expr=complements(3 * m.x - m.y - 3 >= 0, m.l[1] >= 0))
    m.lin2 = Complementarity(expr=complements(-m.x + 0.5 * m.y + 4 >= 0, m.l[2] >= 0))
    m.lin3 = Complementarity(expr=complements(-m.x - m.y + 7 >= 0, m.l[3] >= 0))
    return Instance(m)


def bard3() -> Instance:
    m = pe.ConcreteModel()
    m.N = pe.RangeSet(2)
    m.x = pe.Var(m.N, within=pe.NonNegativeReals)
    m.y = pe.Var(m.N, within=pe.NonNegativeReals)
    m.l = pe.Var(m.N, within=pe.NonNegativeReals)
    m.obj = pe.Objective(expr=-(m.x[1] ** 2) - 3 * m.x[2] - 4 * m.y[1] + m.y[2] ** 2)
    m.nlncs = pe.Constraint(expr=m.x[1] ** 2 + 2 * m.x[2] <= 4)
    m.kkt1 = pe.Constraint(expr=2 * m.y[1] + 2 * m.l[1] - 3 * m.l[2] == 0)
    m.kkt2 = pe.Constraint(expr=-5 - m.l[1] + 4 * m.l[2] == 0)
    m.lin1 = Complementarity(
        expr=complements(m.x[1] ** 2 - 2 * m.x[1] + m.x[2] ** 2 - 2 * m.y[1] + m.y[2] + 3 >= 0, m.l[1] >= 0)
    )
    m.lin2 = Complementarity(expr=complements(m.x[2] + 3 * m.y[1] - 4 * m.y[2] - 4 >= 0, m.l[2] >= 0))
    return Instance(m)


def scale1() -> Instance:
    m = pe.ConcreteModel()
    m.x = pe.Var([1, 2], within=pe.NonNegativeReals)
    m.obj = pe.Objective(expr=(100 * m.x[1] - 1) ** 2 + (m.x[2] - 1) ** 2)
    m.compl = Complementarity(expr=complements(m.x[1] >= 0, m.x[2] >= 0))
    return Instance(m)


_MAC = "Leyffer, MacMPEC collection"
MPECS: list[Problem] = [
    Problem("ralph1", ralph1, 0.0, {"x": 0, "y": 0}, f"{_MAC} (B-stationary, not strongly stationary)"),
    Problem("ralph2", ralph2, 0.0, {"x": 0, "y": 0}, f"{_MAC} (degenerate)"),
    Problem("scholtes2", scholtes2, 15.0, {"x": 0, "y[1]": 2, "y[2]": 0}, f"{_MAC} (Pyomo's scholtes2)"),
    Problem("scholtes3", scholtes3, 0.5, {"x[1]": 1, "x[2]": 0}, _MAC, alternatives=[{"x[1]": 0, "x[2]": 1}]),
    Problem("scholtes4", scholtes4, 0.0, {"z[1]": 0, "z[2]": 0, "z3": 0}, f"{_MAC} (degenerate; listed -3.07e-7)"),
    Problem("kth1", _kth(lambda a, b: a + b, (0.0, 1.0)), 0.0, {"z1": 0, "z2": 0}, _MAC),
    Problem("kth2", _kth(lambda a, b: a + (b - 1) ** 2, (1.0, 0.0)), 0.0, {"z1": 0, "z2": 1}, _MAC),
    Problem("kth3", _kth(lambda a, b: 0.5 * (a - 1) ** 2 + (b - 1) ** 2, (1.0, 1.0)), 0.5, {"z1": 0, "z2": 1}, _MAC),
    Problem("jr2", jr2, 0.5, {"z1": 0.5, "z2": 0.5}, _MAC),
    Problem("flrs_ex1", flrs_ex1, 0.5, {"z1": 0.5, "z2": 0.5}, "Fletcher-Leyffer-Ralph-Scholtes 2006, ex. 2.2"),
    Problem("desilva", desilva, -1.0, {"x[1]": 0.5, "x[2]": 0.5, "y[1]": 0.5, "y[2]": 0.5}, _MAC),
    Problem("gauvin", _gauvin(pe.minimize), 20.0, {"x": 2, "y": 14, "u": 0}, _MAC),
    Problem("gauvin_max", _gauvin(pe.maximize), -20.0, {"x": 2, "y": 14, "u": 0}, f"{_MAC}, as max -f"),
    Problem("bard1", bard1, 17.0, {"x": 1, "y": 0}, _MAC),
    Problem("bard3", bard3, -12.6787109375, {"x[1]": 0, "x[2]": 2, "y[1]": 1.875, "y[2]": 0.90625}, _MAC),
    Problem("scale1", scale1, 1.0, {"x[1]": 0.01, "x[2]": 0}, _MAC, alternatives=[{"x[1]": 0, "x[2]": 1}]),
]


# --------------------------------------------------------------------------- bilevel programs
def _bilevel(x_vars, y_vars, upper, lower_c, lower_sense, rows, upper_cons=(), start=None):
    """Build ``min upper(x, y)`` over x, y with y optimal for an LP built by ``LowerLevelLP``.

    ``x_vars``/``y_vars``: {name: Var kwargs}; ``lower_c(m)`` and ``rows(m)`` build the LP data;
    ``upper_cons(m)`` gives upper-level constraints; ``start``: {name: value} initial values.
    """
    m = _model(**x_vars, **y_vars)
    y = [getattr(m, n) for n in y_vars]
    m.obj = pe.Objective(expr=upper(m))
    m.upper = pe.ConstraintList()
    for con in upper_cons(m) if callable(upper_cons) else ():
        m.upper.add(con)
    ll = LowerLevelLP(m, "lower", y, lower_c(m), sense=lower_sense, rows=rows(m))
    for name, val in (start or {}).items():
        getattr(m, name).set_value(val)
    return Instance(m, [ll])


def yezza96() -> Instance:
    """Floudas 9.3.9 (MacMPEC ex9.2.8): bilinear lower objective max (1-4x) y, 0 <= y <= 1."""
    return _bilevel(
        {"x": {"bounds": (0, 1)}},
        {"y": {"bounds": (0, 1)}},
        upper=lambda m: -4 * m.x * m.y + 3 * m.y + 2 * m.x + 1,
        lower_c=lambda m: [1 - 4 * m.x],
        lower_sense="max",
        rows=lambda m: [],
    )


def bard91() -> Instance:
    """Floudas 9.3.10 (MacMPEC ex9.2.9): lower min 2 y1 + x y2 s.t. y1 + y2 >= x + 4."""
    return _bilevel(
        {"x": {"bounds": (2, 4)}},
        {"y1": NN, "y2": NN},
        upper=lambda m: m.x + m.y2,
        lower_c=lambda m: [2, m.x],
        lower_sense="min",
        rows=lambda m: [([-1, -1], -4 - m.x)],
    )


def liu_hart94() -> Instance:
    """Liu & Hart 1994 (Floudas 9.2.3, MacMPEC ex9.1.2): global optimum (4, 4)."""
    return _bilevel(
        {"x": NN},
        {"y": NN},
        upper=lambda m: -m.x - 3 * m.y,
        lower_c=lambda m: [1],
        lower_sense="min",
        rows=lambda m: [([1], 3 + m.x), ([2], 12 - m.x), ([-1], 12 - 4 * m.x)],
        start={"x": 3.5, "y": 2.0},
    )


def bard98() -> Instance:
    """Bard, Practical Bilevel Optimization (1998), the book's running linear example."""
    return _bilevel(
        {"x": NN},
        {"y": NN},
        upper=lambda m: m.x - 4 * m.y,
        lower_c=lambda m: [1],
        lower_sense="min",
        rows=lambda m: [([-1], -3 + m.x), ([1], 2 * m.x), ([1], 12 - 2 * m.x), ([-2], 4 - 3 * m.x)],
    )


def mersha_dempe06() -> Instance:
    """Mersha & Dempe 2006 (Optimization 55), example with upper constraints on y."""
    return _bilevel(
        {"x": NN},
        {"y": NN},
        upper=lambda m: -m.x - 2 * m.y,
        upper_cons=lambda m: [2 * m.x - 3 * m.y >= -12, m.x + m.y <= 14],
        lower_c=lambda m: [1],
        lower_sense="max",
        rows=lambda m: [([1], -3 + 3 * m.x), ([1], 30 - 3 * m.x)],
        start={"x": 7.0, "y": 5.0},  # from (0, 0) the homotopy ends at the local optimum (3, 6)
    )


def bard_falk82() -> Instance:
    """Bard & Falk 1982 (Floudas 9.2.4, MacMPEC ex9.1.3): two leaders' and three followers' variables."""
    return _bilevel(
        {"x1": NN, "x2": NN},
        {"y1": NN, "y2": NN, "y3": NN},
        upper=lambda m: -8 * m.x1 - 4 * m.x2 + 4 * m.y1 - 40 * m.y2 - 4 * m.y3,
        lower_c=lambda m: [1, 1, 2],
        lower_sense="min",
        rows=lambda m: [
            ([-1, 1, 1], 1),
            ([-1, 2, -0.5], 1 - 2 * m.x1),
            ([2, -1, -0.5], 1 - 2 * m.x2),
        ],
    )


def clark_westerberg90() -> Instance:
    """Clark & Westerberg 1990 (Floudas 9.2.2, MacMPEC ex9.1.1 with its kt2 typo corrected)."""
    return _bilevel(
        {"x": NN},
        {"y1": {"bounds": (0, 4)}, "y2": {}},
        upper=lambda m: -m.x - 3 * m.y1 + 2 * m.y2,
        lower_c=lambda m: [1, 0],
        lower_sense="max",
        rows=lambda m: [
            ([1, 4], 16 + 2 * m.x),
            ([3, -2], 48 - 8 * m.x),
            ([1, -3], -12 + 2 * m.x),
        ],
    )


def anandalingam_white90() -> Instance:
    """Anandalingam & White 1990, from Bialas & Karwan 1982 (Floudas 9.2.7, MacMPEC ex9.1.6)."""
    return _bilevel(
        {"x": NN},
        {"y": NN},
        upper=lambda m: -m.x - 3 * m.y,
        lower_c=lambda m: [1],
        lower_sense="min",
        rows=lambda m: [
            ([-2], -10 + m.x),
            ([-2], 6 - m.x),
            ([-1], 21 - 2 * m.x),
            ([2], 38 - m.x),
            ([2], 18 + m.x),
        ],
        start={"x": 15.0, "y": 10.0},
    )


def bard83() -> Instance:
    """Bard 1983 (Floudas 9.2.10, MacMPEC ex9.1.9)."""
    return _bilevel(
        {"x": NN},
        {"y": NN},
        upper=lambda m: m.x + m.y,
        lower_c=lambda m: [1],
        lower_sense="max",
        rows=lambda m: [
            ([-0.5], -2 + m.x),
            ([1], 2 + 0.25 * m.x),
            ([0.5], 8 - m.x),
            ([-2], 2 - m.x),
        ],
    )


def clark_westerberg88() -> Instance:
    """Clark & Westerberg 1988 (Floudas 9.2.5, MacMPEC ex9.1.4)."""
    return _bilevel(
        {"x": NN},
        {"y": NN},
        upper=lambda m: m.x - 4 * m.y,
        lower_c=lambda m: [1],
        lower_sense="min",
        rows=lambda m: [([1], 2 * m.x), ([5], 108 - 2 * m.x), ([-3], -4 - 2 * m.x)],
    )


def infeasible_bilevel() -> Instance:
    """The follower minimises y >= x with x <= 1, so y <= 1; the leader demands y >= 2.

    Feasible for the relaxation that drops lower-level optimality (y = 2), infeasible as a
    bilevel program: the MPEC must come back ``infeasible``.
    """
    return _bilevel(
        {"x": {"bounds": (0, 1)}},
        {"y": NN},
        upper=lambda m: m.x,
        upper_cons=lambda m: [m.y >= 2],
        lower_c=lambda m: [1],
        lower_sense="min",
        rows=lambda m: [([-1], -m.x)],
    )


_FL = "Floudas et al., Handbook of Test Problems in Local and Global Optimization (1999), ch. 9"
BILEVELS: list[Problem] = [
    Problem("yezza96", yezza96, 1.5, {"x": 0.25, "y": 0}, f"{_FL}, 9.3.9"),
    Problem("bard91", bard91, 2.0, {"x": 2, "y1": 6, "y2": 0}, f"{_FL}, 9.3.10"),
    Problem("liu_hart94", liu_hart94, -16.0, {"x": 4, "y": 4}, "Liu & Hart 1994; Floudas 9.2.3"),
    Problem("bard98", bard98, -12.0, {"x": 4, "y": 4}, "Bard 1998, Practical Bilevel Optimization"),
    Problem("mersha_dempe06", mersha_dempe06, -20.0, {"x": 8, "y": 6}, "Mersha & Dempe 2006"),
    Problem(
        "bard_falk82",
        bard_falk82,
        -29.2,
        {"x1": 0, "x2": 0.9, "y1": 0, "y2": 0.6, "y3": 0.4},
        f"Bard & Falk 1982; {_FL}, 9.2.4",
    ),
    Problem(
        "clark_westerberg90",
        clark_westerberg90,
        -13.0,
        {"x": 5, "y1": 4, "y2": 2},
        f"Clark & Westerberg 1990; {_FL}, 9.2.2",
    ),
    Problem(
        "anandalingam_white90",
        anandalingam_white90,
        -49.0,
        {"x": 16, "y": 11},
        f"Anandalingam & White 1990; {_FL}, 9.2.7",
    ),
    Problem("bard83", bard83, 28 / 9, {"x": 8 / 9, "y": 20 / 9}, f"Bard 1983; {_FL}, 9.2.10"),
    Problem(
        "clark_westerberg88", clark_westerberg88, -37.0, {"x": 19, "y": 14}, f"Clark & Westerberg 1988; {_FL}, 9.2.5"
    ),
]
INFEASIBLE_BILEVEL = Problem("infeasible_bilevel", infeasible_bilevel, None, {}, "constructed", feasible=False)


# --------------------------------------------------------------------------- scalable contact MPEC
def contact_mpec(n: int = 60, horizon: float = 3.0) -> pe.ConcreteModel:
    """Push box B with box A into a wall: a contact-implicit trajectory MPEC with 8 pairs per knot.

    Two boxes on a line (mass 1, friction mu = 0.3, g = 9.81); a force u_k acts on A only. Per knot:
    Stewart-Trinkle Coulomb friction for each box (3 pairs each: beta+/-, sliding speed gamma),
    A-B contact (gap >= 0 _|_ push force) and B-wall contact (gap >= 0 _|_ wall force).
    Implicit Euler over a fixed horizon (dt = horizon / n); minimise effort plus a terminal cost
    for B at the wall and both boxes at rest.
    """
    dt = horizon / n
    mu_n, L, wall, goal = 0.3 * 9.81, 0.2, 1.0, 0.8
    m = pe.ConcreteModel()
    m.K = pe.RangeSet(0, n)
    m.S = pe.RangeSet(1, n)
    m.boxes = pe.Set(initialize=["A", "B"])
    m.p = pe.Var(m.boxes, m.K, initialize=lambda m, b, k: 0.0 if b == "A" else 0.3)
    m.v = pe.Var(m.boxes, m.K, initialize=0.0)
    m.u = pe.Var(m.S, bounds=(-20, 20), initialize=0.0)
    nn = {"within": pe.NonNegativeReals, "initialize": 0.0}
    m.bp = pe.Var(m.boxes, m.S, **nn)  # friction along +x
    m.bm = pe.Var(m.boxes, m.S, **nn)  # friction along -x
    m.gam = pe.Var(m.boxes, m.S, **nn)  # sliding speed
    m.fab = pe.Var(m.S, **nn)  # A pushes B
    m.fw = pe.Var(m.S, **nn)  # wall pushes B back
    for b, p0 in (("A", 0.0), ("B", 0.3)):
        m.p[b, 0].fix(p0)
        m.v[b, 0].fix(0.0)

    def force(m, b, k):
        fric = m.bp[b, k] - m.bm[b, k]
        return fric + (m.u[k] - m.fab[k] if b == "A" else m.fab[k] - m.fw[k])

    m.dyn_v = pe.Constraint(m.boxes, m.S, rule=lambda m, b, k: m.v[b, k] == m.v[b, k - 1] + dt * force(m, b, k))
    m.dyn_p = pe.Constraint(m.boxes, m.S, rule=lambda m, b, k: m.p[b, k] == m.p[b, k - 1] + dt * m.v[b, k])
    m.c_bp = Complementarity(
        m.boxes, m.S, rule=lambda m, b, k: complements(m.bp[b, k] >= 0, m.gam[b, k] + m.v[b, k] >= 0)
    )
    m.c_bm = Complementarity(
        m.boxes, m.S, rule=lambda m, b, k: complements(m.bm[b, k] >= 0, m.gam[b, k] - m.v[b, k] >= 0)
    )
    m.c_gam = Complementarity(
        m.boxes, m.S, rule=lambda m, b, k: complements(m.gam[b, k] >= 0, mu_n - m.bp[b, k] - m.bm[b, k] >= 0)
    )
    m.c_ab = Complementarity(m.S, rule=lambda m, k: complements(m.fab[k] >= 0, m.p["B", k] - m.p["A", k] - L >= 0))
    m.c_w = Complementarity(m.S, rule=lambda m, k: complements(m.fw[k] >= 0, wall - L - m.p["B", k] >= 0))
    m.obj = pe.Objective(
        expr=dt * sum(m.u[k] ** 2 for k in m.S)
        + 1e4 * ((m.p["B", n] - goal) ** 2 + m.v["B", n] ** 2 + m.v["A", n] ** 2)
    )
    return m
