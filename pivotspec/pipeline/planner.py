"""`Planner`: a problem compiled once and re-solved from new data (docs/mpc.md).

A fresh `compile-solve` builds a Pyomo model with every number in it, writes an NL file and builds
a CasADi function: 0.86 s per solve in a warm process. A Planner compiles its spec's stages once
with the data as variables (`pivotspec.compile.data`) and then changes only bounds between solves:

- the physical data (mass, the three frictions, the finite caps), and the eq. (13) bounds they set
  (f_u, f_P_max, omega_max): a sweep's variant or an estimator's update. The margins' scale that
  follows from them (|m g| for mass, `margin_unit`) is the NLP's scale factors: the compiled
  function takes them as a parameter (`CasadiEngine.rescale`), so the NLP IPOPT sees is the fresh
  compile's at these data;
- the start state (theta, p_y) at a start knot j: the MPC's measured state. The knots before j hold
  the part where it is and leave the margin set K (`_set_state`), so the plan over knots j..N is the
  plan of the remaining motion with the end knot N still at the goal: a shrinking horizon
  (docs/mpc.md).

`solve(state)` with knot 0 and the spec's own data is the spec's fresh compile-solve, stage for
stage (a sweep start, the homotopy, the selection from the sweep): tests/pipeline check the plans
agree per knot to 1e-6. A warm solve starts from the previous solve's point and multipliers at the
final relaxation only.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np
import pyomo.core as pyo

from pivotspec.compile import CompiledMPEC
from pivotspec.compile.data import DataView, data_values, numbers, structure
from pivotspec.compile.initial import set_trajectory, trajectory_from_plan
from pivotspec.compile.model import start_lower_levels
from pivotspec.model import Plan, Problem, plan_task, problem_from_spec, uncertainty_set
from pivotspec.model import constraints as eq13
from pivotspec.solve import SolverProfile, load_profile
from pivotspec.solve.mpec import MPECResult, PreparedMPEC
from pivotspec.spec import Spec, with_defaults

from .stages import Benchmark, Bilevel, Chain, Select, Stage, StageResult, chain_plan, initial_start


@dataclass(frozen=True)
class PlanState:
    """Where a re-plan starts: the part's angle `theta` [rad] and the finger's position `p_y` [m] on
    the far face (from its bottom edge, as plan.knots.p_y), at knot `knot` of the horizon."""

    theta: float
    p_y: float
    knot: int = 0  # 0..N-2


@dataclass
class Replan:
    """One Planner solve. `plan` is a full Plan (knots 0..N at t = k dt; those before `state.knot`
    are free values, not a motion) when `ok`, else None; `t_plus`, `t_minus` the worst margins over
    the knots from `state.knot` on (the kind's SI unit; None for the benchmark or a failed solve);
    `solve_time` [s] the whole call's wall time, Python included."""

    status: str
    message: str
    state: PlanState
    plan: Plan | None
    solve_time: float
    iterations: int
    t_plus: float | None = None
    t_minus: float | None = None
    points: dict = field(default_factory=dict, repr=False)  # stage name -> engine snapshot (warm starts)

    @property
    def ok(self) -> bool:
        return self.status == "optimal"


class _Compiled:
    """One stage's compiled model and prepared engine, with where its data sit in the NLP."""

    def __init__(self, compiled: CompiledMPEC, prepared: PreparedMPEC, unit: float | None):
        self.compiled, self.prepared = compiled, prepared
        self.unit = unit  # the margins' scale the NLP is in (margin_unit; None: the benchmark's)
        nlp = prepared.engine.nlp
        self.nlp = nlp
        self.column = {id(v): i for i, v in enumerate(nlp.variables)}
        self.row = {id(c): i for i, c in enumerate(nlp.constraints)}
        # as compiled: the rows a start knot frees come back from here
        self.lbg, self.ubg = nlp.lbg.copy(), nlp.ubg.copy()
        # every variable's value as compiled: a cold solve starts where a fresh compile starts
        self.initial = [(v, v.value) for v in compiled.model.component_data_objects(pyo.Var, descend_into=True)]

    @property
    def model(self) -> pyo.ConcreteModel:
        return self.compiled.model

    def pin(self, var, lo: float, hi: float | None = None, used: bool = True) -> None:
        """Bounds of one model variable in the NLP (hi None: held at lo), in the engine's scaled space.
        A variable the NL presolve eliminated keeps the bounds it was compiled with (the writer moved
        them onto the variables it is expressed by), and one no row uses is not in the NLP (unless
        `used`): both are skipped, but a new bound on an eliminated variable is an error."""
        hi = lo if hi is None else hi
        i = self.column.get(id(var))
        if i is None:
            compiled = (-math.inf if var.lb is None else var.lb, math.inf if var.ub is None else var.ub)
            if not used or compiled == (lo, hi):
                return
            raise RuntimeError(
                f"{var.name}: the NL presolve eliminated it, so its bounds {compiled} cannot become {(lo, hi)}"
            )
        s = self.nlp.var_scale[i]
        self.nlp.lbx[i], self.nlp.ubx[i] = lo * s, hi * s
        # the certificate checks the model's own bounds
        var.setlb(None if lo == -math.inf else lo)
        var.setub(None if hi == math.inf else hi)

    def rescale(self, unit: float | None) -> None:
        """Put the NLP in the margins' scale `unit` (margin_unit) as a fresh compile at these data
        scales it (compile.robust, compile.selection: every entry of the model's scaling suffix is
        in the margins' unit): the mass-robust margins are scaled by |m g|, a datum."""
        if unit == self.unit:
            return
        suffix = self.model.component("scaling_factor")
        if suffix is None:  # nothing is scaled (the benchmark)
            self.unit = unit
            return
        assert unit is not None and self.unit is not None  # a scaled model is a robust one: its margins have a unit
        if any(not math.isclose(factor * self.unit, 1.0, rel_tol=1e-12) for factor in suffix.values()):
            raise RuntimeError("the model's scaling suffix holds factors besides the margins' unit: cannot rescale it")
        step = self.unit / unit
        nlp = self.nlp
        var_step = np.array([step if v in suffix else 1.0 for v in nlp.variables])
        row_step = np.array([step if c in suffix else 1.0 for c in nlp.constraints])
        objective = next(self.model.component_data_objects(pyo.Objective, active=True))
        self.prepared.engine.rescale(var_step, row_step, step if objective in suffix else 1.0)
        self.lbg, self.ubg = self.lbg * row_step, self.ubg * row_step
        for item in list(suffix):  # the suffix says what the NLP is scaled by, as a fresh compile's does
            suffix[item] = 1.0 / unit
        self.unit = unit

    def free_rows(self, rows, free: bool) -> None:
        """Free rows of the NLP (and of the certificate) or put them back as compiled; a row the NL
        presolve eliminated cannot be freed (an error), and stays as it is when put back."""
        for con in rows:
            i = self.row.get(id(con))
            if i is None and free:
                raise RuntimeError(f"{con.name}: the NL presolve eliminated it, so it cannot be freed")
            if i is not None:
                self.nlp.lbg[i], self.nlp.ubg[i] = (-math.inf, math.inf) if free else (self.lbg[i], self.ubg[i])
                con.deactivate() if free else con.activate()


class Planner:
    """A spec's stages compiled once, re-solved from new data and start states (module docstring)."""

    def __init__(self, spec: Spec, profile: str | SolverProfile | None = None, *, selection: bool = True):
        self.spec = spec
        self.problem = problem_from_spec(spec)
        self.profile = load_profile(profile or spec.solver)
        self.selection = selection and self.problem.uncertainty != "none" and self.problem.selection != "none"
        self.structure = (structure(self.problem), self.profile.model_dump_json(), self.selection)
        if self.problem.uncertainty != "none" and uncertainty_set(self.problem.uncertainty).lower_level != "lp":
            raise ValueError(
                f"the Planner re-solves LP uncertainty kinds and the benchmark; {self.problem.uncertainty!r} is a "
                "joint box"
            )
        if self.problem.objective == "lexicographic":
            raise ValueError(
                "the Planner re-solves the weighted objective (17); a lexicographic spec changes its model between "
                "stages"
            )
        if self.profile.start.kind != "sweep" or len(self.profile.starts) > 1:
            raise ValueError(
                f"the Planner solves from one sweep start; profile {self.profile.name!r} starts from "
                f"{'several starts' if len(self.profile.starts) > 1 else 'the benchmark plan'}"
            )
        self.builds = 0
        self._stages: dict[str, _Compiled] = {}
        primary = Bilevel() if self.problem.uncertainty != "none" else Benchmark()
        self._chain: list[Stage] = [primary, Select()] if self.selection else [primary]

    @classmethod
    def from_plan(cls, plan: Plan, profile: str | SolverProfile | None = None, *, selection: bool = True) -> Planner:
        """The Planner of a plan's own spec (and, by default, its own solver profile)."""
        spec, _ = plan_task(plan)
        return cls(spec, profile or plan.solver.get("profile") or spec.solver, selection=selection)

    @classmethod
    def for_mpc(cls, plan: Plan) -> Planner:
        """The MPC's Planner of a plan (docs/mpc.md): the plan's own problem (its formulation and
        uncertainty set) in the `aligned` reformulation, with the `mpc` profile and no selection
        stage. Aligned has the kkt form's optimal worst case (docs/reformulations.md) and no
        lower-level complementarity to re-converge from a warm start: on gear1-bilevel-mass its warm
        re-plans took 31 IPOPT iterations (median) where kkt took 88 and failed 24 of 58."""
        spec, _ = plan_task(plan)
        if spec.robustness.uncertainty != "none":
            spec = spec.model_copy(
                update={"robustness": spec.robustness.model_copy(update={"reformulation": "aligned"})}
            )
        return cls(spec, "mpc", selection=False)

    def solve(self, state: PlanState | None = None, *, warm: Replan | Plan | None = None, spec: Spec | None = None,
              time_limit: float | None = None) -> Replan:  # fmt: skip
        """Solve from `state` (None: the spec's own start at knot 0) with the data of `spec` (None: the
        last); `warm` a previous Replan of this Planner or a Plan to start from at the final relaxation
        (None: the sweep and the whole homotopy, as a fresh compile-solve); `time_limit` [s] for all stages."""
        begin = time.perf_counter()
        if spec is not None:
            self._set_spec(spec)
        prob = self.problem
        state = _clipped(state or PlanState(prob.theta_start, prob.p_y_start, 0), prob)
        # every cold stage's start (a benchmark's build clears chain.start); a re-solve warm in every
        # stage needs none, and the sweep cost a sixth of a gear-1 MPC re-plan
        warm_all = isinstance(warm, Replan) and all(stage.name in warm.points for stage in self._chain)
        start = {} if warm_all else self._start(state, warm)
        chain = Chain(prob, self.profile, start, None if time_limit is None else begin + time_limit)
        for stage in self._chain:
            if stage.applies(chain):
                compiled = self._compiled(stage, chain)
                held = stage.held(chain)
                extra = stage.data(chain) if isinstance(stage, Select) else None
                result = self._run(compiled, state, start, chain, warm, stage.name, extra)
                chain.results.append(StageResult(stage.name, compiled.compiled, result, held))
        return self._replan(state, chain, begin)

    def compile_certificates(self) -> None:
        """Compile every built stage's certificate function now (`PreparedMPEC.compile_certificate`):
        call it after the first solve when the next solves are timed (an MPC's re-plans)."""
        for stage in self._stages.values():
            stage.prepared.compile_certificate()

    def _set_spec(self, spec: Spec) -> None:
        prob = problem_from_spec(spec)
        if (structure(prob), self.structure[1], self.structure[2]) != self.structure:
            raise ValueError(
                f"spec {spec.name!r} differs from the compiled one beyond its data (mass, frictions, caps, start state)"
            )
        self.spec, self.problem = spec, prob

    def _compiled(self, stage: Stage, chain: Chain) -> _Compiled:
        """The stage's compiled model and engine, built once (of a DataView: its data are variables)."""
        if stage.name not in self._stages:
            compiled = stage.build(DataView(chain.problem), chain)
            prepared = PreparedMPEC(
                compiled.model, self.profile, in_place=True, rescalable=True, **stage.options(chain, compiled)
            )
            self._stages[stage.name] = _Compiled(compiled, prepared, margin_unit(chain.problem))
            self.builds += 1
        return self._stages[stage.name]

    def _start(self, state: PlanState, warm) -> dict[str, np.ndarray]:
        """Trajectory arrays to start from: a Plan's, else the profile's quasi-static sweep of the
        remaining motion from the state (at knots state.knot..N; the knots before it repeat the state),
        at knot 0 the start of a fresh solve (`stages.initial_start`)."""
        if isinstance(warm, Plan):
            return trajectory_from_plan(warm)
        prob = self.problem
        j = state.knot
        rest = initial_start(
            dataclasses.replace(prob, N=prob.N - j, theta_start=state.theta, p_y_start=state.p_y), self.profile.start
        )
        assert rest is not None  # a Planner's profile starts from a sweep (__init__)
        return {
            name: np.concatenate([np.repeat(v[:1], j), v])
            if len(v) == prob.N - j + 1
            else np.concatenate([np.zeros(j), v])
            for name, v in rest.items()
        }

    def _set_data(self, stage: _Compiled, extra: dict[str, float] | None = None) -> None:
        """The problem's data, eq. (13) bounds and a stage's own data into the stage's NLP bounds,
        in the data's margin scale."""
        m, prob = stage.model, self.problem
        stage.rescale(margin_unit(prob))
        for name, value in {**data_values(prob), **(extra or {})}.items():
            if name in m.data:
                stage.pin(m.data[name], value, used=False)
        for b in eq13.bounds(prob):
            for var in m.component(b.var).values():
                if not var.fixed:
                    stage.pin(var, b.lo, b.hi)
        if extra and hasattr(m, "margin"):  # the selection's margins are at least t_held (a bound)
            for (side, _), var in m.margin.items():
                stage.pin(var, extra[f"held_{side}"], math.inf)

    def _set_state(self, stage: _Compiled, state: PlanState) -> None:
        """Hold the state at its knot j and before it: knots 0..j at (theta, p_y), so the kinematics
        hold as compiled (the intervals before j at rest) and knots 0..j-1 are the part held where it
        is (their forces stay free, in equilibrium). Their rows that would still bind the rest
        are freed: the epigraph and held-margin rows of the knots that leave K (K shifts with j) and
        the rotation-rate limits (E5) before j, so the re-plan may go on at any rate."""
        m, prob, j = stage.model, self.problem, state.knot
        for k in range(j + 1):
            stage.pin(m.theta[k], state.theta)
            stage.pin(m.p_y[k], state.p_y)
        first = min(prob.margin_knots)
        out = {k for k in prob.margin_knots if k < j + first}
        for name in ("epigraph_plus", "epigraph_minus", "held_margins", "omega_rate"):
            comp = m.component(name)
            if comp is not None:
                stage.free_rows(comp.values(), False)
                stage.free_rows(
                    [
                        c
                        for idx, c in comp.items()
                        if (_index_knot(idx) < j if name == "omega_rate" else _index_knot(idx) in out)
                    ],
                    True,
                )

    def _run(self, stage: _Compiled, state: PlanState, start: dict[str, np.ndarray], chain: Chain, warm, name: str,
             extra: dict[str, float] | None) -> MPECResult:  # fmt: skip
        """Solve one stage with the current data (and the stage's own `extra`) from `state`: from
        `warm`'s point at the final relaxation, else from `start` (trajectory arrays) through the homotopy."""
        self._set_data(stage, extra)
        self._set_state(stage, state)
        engine, nlp = stage.prepared.engine, stage.nlp
        if isinstance(warm, Replan) and name in warm.points:
            engine.restore(warm.points[name])
        else:
            for var, value in stage.initial:
                var.set_value(value, skip_validation=True)
            set_trajectory(stage.compiled.trajectory, start)
            if stage.compiled.robust is not None:
                start_lower_levels(stage.compiled)
            if extra and hasattr(stage.model, "margin"):  # as build_selection starts them: at t_held
                for (side, _), var in stage.model.margin.items():
                    var.set_value(extra[f"held_{side}"])
            engine.restore((nlp.start_point(True), np.zeros(len(nlp.lbx)), np.zeros(len(nlp.lbg))))
        stages = stage.prepared.stages[-1:] if warm is not None else None
        return stage.prepared.solve(stages, chain.ipopt_limit().get("time_limit"))

    def _replan(self, state: PlanState, chain: Chain, begin: float) -> Replan:
        """The Replan of a solved chain: its plan with the current data (a failed selection leaves the
        primary plan, as a fresh solve does), the primary's worst margins and the engines' points."""
        results = chain.results
        points = {r.name: self._stages[r.name].prepared.engine.snapshot() for r in results if r.result.ok}
        iterations = sum(r.result.iterations for r in results)
        if not results[0].result.ok:
            first = results[0].result
            return Replan(
                first.status, first.message, state, None, time.perf_counter() - begin, iterations, points=points
            )
        plan = chain_plan(chain, with_defaults(self.spec).model_dump(mode="json"), self.problem)
        robust = results[0].compiled.robust
        t_plus, t_minus = (
            (float(robust.t["plus"].value), float(robust.t["minus"].value)) if robust is not None else (None, None)
        )
        return Replan(
            plan.status, plan.message, state, plan, time.perf_counter() - begin, iterations, t_plus, t_minus, points
        )


def _clipped(state: PlanState, prob: Problem) -> PlanState:
    """The state within the plan's own bounds (a measured finger may sit past the face's usable
    part, a part may overshoot); ValueError for a start knot outside 0..N-2: the angle of knot N-1
    is set by the goal (theta_N fixed, the NL presolve eliminates theta_N-1), so the last interval
    has nothing left to re-plan."""
    if not 0 <= state.knot <= prob.N - 2:
        raise ValueError(f"start knot {state.knot}: expected 0..{prob.N - 2} (the last interval is the goal's)")
    bounds = {b.var: (b.lo, b.hi) for b in eq13.bounds(prob)}
    theta = min(max(state.theta, bounds["theta"][0]), min(bounds["theta"][1], prob.theta_goal))
    return PlanState(theta, min(max(state.p_y, bounds["p_y"][0]), bounds["p_y"][1]), state.knot)


def _index_knot(index) -> int:
    """The knot (or interval) of a row's index: k (epigraph), (side, k, j) (held margins), (k, i) (limits)."""
    if isinstance(index, int):
        return index
    return index[1] if isinstance(index[0], str) else index[0]


def margin_unit(prob: Problem) -> float | None:
    """The scale the compiler puts the margins in (`UncertaintySet.scale`: |m g| N for mass, w_wall m
    for CoM; compile.robust); None for the benchmark."""
    return None if prob.uncertainty == "none" else uncertainty_set(prob.uncertainty).scale(numbers(prob))
