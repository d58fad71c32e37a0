"""`Planner`: a problem compiled once and re-solved from new data (docs/mpc.md).

A fresh `compile-solve` builds a Pyomo model with every number in it, writes an NL file and builds
a CasADi function: 0.86 s per solve in a warm process. A Planner compiles its spec's stages once
with the data as variables (`pivotspec.compile.data`) and then changes only bounds between solves:

- the physical data (mass, the three frictions, the finite caps), and the eq. (13) bounds they set
  (f_u, f_P_max, omega_max): a sweep's variant or an estimator's update;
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

from pivotspec.compile import CompiledMPEC, compile_problem, plan_from_model
from pivotspec.compile.data import DataView, data_values, structure
from pivotspec.compile.initial import quasi_static_sweep, set_trajectory, trajectory_from_plan, trajectory_values, trajectory_vars
from pivotspec.compile.model import start_lower_levels
from pivotspec.compile.selection import SLACK, build_selection, held_margins, selection_claims, selection_data
from pivotspec.model import Plan, Problem, Selection, constraints as eq13, problem_from_spec, uncertainty_set
from pivotspec.solve import SolverProfile, load_profile
from pivotspec.solve.mpec import MPECResult, PreparedMPEC
from pivotspec.spec import Spec, with_defaults

from .records import plan_solver_record, versions


@dataclass(frozen=True)
class PlanState:
    """Where a re-plan starts: the part's angle `theta` [rad] and the finger's position `p_y` [m] on
    the far face (from its bottom edge, as plan.knots.p_y), at knot `knot` of the horizon."""

    theta: float
    p_y: float
    knot: int = 0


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

    def __init__(self, compiled: CompiledMPEC, prepared: PreparedMPEC):
        self.compiled, self.prepared = compiled, prepared
        nlp = prepared.engine.nlp
        self.nlp = nlp
        self.column = {id(v): i for i, v in enumerate(nlp.variables)}
        self.row = {id(c): i for i, c in enumerate(nlp.constraints)}
        self.lbg, self.ubg = nlp.lbg.copy(), nlp.ubg.copy()  # as compiled: the rows a start knot frees come back from here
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
            raise RuntimeError(f"{var.name}: the NL presolve eliminated it, so its bounds {compiled} cannot become {(lo, hi)}")
        s = self.nlp.var_scale[i]
        self.nlp.lbx[i], self.nlp.ubx[i] = lo * s, hi * s
        var.setlb(None if lo == -math.inf else lo), var.setub(None if hi == math.inf else hi)  # the certificate checks the model's own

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

    def __init__(self, spec: Spec, profile: "str | SolverProfile | None" = None, *, selection: bool = True):
        self.spec = spec
        self.problem = problem_from_spec(spec)
        self.profile = load_profile(profile or spec.solver)
        self.selection = selection and self.problem.uncertainty != "none" and self.problem.selection != "none"
        self.structure = (structure(self.problem), self.profile.model_dump_json(), self.selection)
        if self.problem.uncertainty != "none" and uncertainty_set(self.problem.uncertainty).lower_level != "lp":
            raise ValueError(f"the Planner re-solves LP uncertainty kinds and the benchmark; {self.problem.uncertainty!r} is a joint box")
        if self.profile.start.kind != "sweep" or len(self.profile.starts) > 1:
            raise ValueError(f"the Planner solves from one sweep start; profile {self.profile.name!r} starts from "
                             f"{'several starts' if len(self.profile.starts) > 1 else 'the benchmark plan'}")  # fmt: skip
        self.builds = 0
        self._stages: dict[str, _Compiled] = {}

    @classmethod
    def from_plan(cls, plan: Plan, profile: "str | SolverProfile | None" = None, *, selection: bool = True) -> "Planner":
        """The Planner of a plan's own spec (and, by default, its own solver profile)."""
        spec = Spec.model_validate(plan.spec)
        return cls(spec, profile or plan.solver.get("profile") or spec.solver, selection=selection)

    @classmethod
    def for_mpc(cls, plan: Plan) -> "Planner":
        """The MPC's Planner of a plan (docs/mpc.md): the plan's own problem (its formulation and
        uncertainty set) in the `aligned` reformulation, with the `mpc` profile and no selection
        stage. Aligned has the kkt form's optimal worst case (docs/reformulations.md) and no
        lower-level complementarity to re-converge from a warm start: on gear1-bilevel-mass its warm
        re-plans took 31 IPOPT iterations (median) where kkt took 88 and failed 24 of 58."""
        spec = Spec.model_validate(plan.spec)
        if spec.robustness.uncertainty != "none":
            spec = spec.model_copy(update={"robustness": spec.robustness.model_copy(update={"reformulation": "aligned"})})
        return cls(spec, "mpc", selection=False)

    def solve(self, state: PlanState | None = None, *, warm: "Replan | Plan | None" = None, spec: Spec | None = None,
              time_limit: float | None = None) -> Replan:  # fmt: skip
        """Solve from `state` (None: the spec's own start at knot 0) with the data of `spec` (None: the
        last); `warm` a previous Replan of this Planner or a Plan to start from at the final relaxation
        (None: the sweep and the whole homotopy, as a fresh compile-solve); `time_limit` [s] for all stages."""
        begin = time.perf_counter()
        if spec is not None:
            self._set_spec(spec)
        prob = self.problem
        state = _clipped(state or PlanState(prob.theta_start, prob.p_y_start, 0), prob)
        start = self._start(state, warm)
        primary = self._stage("primary", lambda: compile_problem(DataView(prob), start=start))
        results = [("bilevel" if prob.uncertainty != "none" else "benchmark", primary, self._run(primary, state, start, warm, "primary", time_limit, begin))]
        held = record = None
        if self.selection and results[0][2].ok:
            t = primary.compiled.robust.t
            held = held_margins(float(t["plus"].value), float(t["minus"].value))
            selected = self._stage("selection", lambda: self._compile_selection(prob, start, held))
            result = self._run(selected, state, start, warm, "selection", time_limit, begin, selection_data(prob, held))
            results.append(("selection", selected, result))
            record = Selection(rule=prob.selection, slack=SLACK, primary={s: float(t[s].value) for s in ("plus", "minus")}, held=held,
                               status=result.status, message=result.message, value=result.objective if result.ok else None)  # fmt: skip
        return self._replan(state, results, held, record, begin)

    def _set_spec(self, spec: Spec) -> None:
        prob = problem_from_spec(spec)
        if (structure(prob), self.structure[1], self.structure[2]) != self.structure:
            raise ValueError(f"spec {spec.name!r} differs from the compiled one beyond its data (mass, frictions, caps, start state)")
        self.spec, self.problem = spec, prob

    def _stage(self, name: str, build) -> _Compiled:
        """The compiled stage `name`, built (once) by `build()`."""
        if name not in self._stages:
            compiled = build()
            overrides = compiled.solver_overrides if name == "primary" else self._selection_overrides()
            self._stages[name] = _Compiled(compiled, PreparedMPEC(compiled.model, self.profile, in_place=True, **overrides))
            self.builds += 1
        return self._stages[name]

    def _selection_overrides(self) -> dict:
        """The selection stage's homotopy and stopping test, as api's selection stage (docs/selection.md)."""
        prof = self.profile
        eps_start = min(max(prof.selection.eps_start, prof.schedule.eps_end), prof.schedule.eps_start)
        return {"schedule": {"eps_start": eps_start, "polish": False}, "ipopt": {"tol": prof.selection.tol}}

    def _compile_selection(self, prob: Problem, start: dict, held: dict) -> CompiledMPEC:
        model = build_selection(DataView(prob), start, held)
        return CompiledMPEC(model, prob, trajectory_vars(model), None)

    def _start(self, state: PlanState, warm) -> dict[str, np.ndarray]:
        """Trajectory arrays to start from: a Plan's, else the quasi-static sweep of the remaining
        motion from the state (at knots state.knot..N; the knots before it repeat the state)."""
        if isinstance(warm, Plan):
            return trajectory_from_plan(warm)
        prob = self.problem
        j = state.knot
        rest = quasi_static_sweep(dataclasses.replace(prob, N=prob.N - j, theta_start=state.theta, p_y_start=state.p_y))
        return {name: np.concatenate([np.repeat(v[:1], j), v]) if len(v) == prob.N - j + 1 else np.concatenate([np.zeros(j), v])
                for name, v in rest.items()}  # fmt: skip

    def _set_data(self, stage: _Compiled, extra: dict[str, float] | None = None) -> None:
        """The problem's data, eq. (13) bounds and a stage's own data into the stage's NLP bounds."""
        m, prob = stage.model, self.problem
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
                stage.free_rows([c for idx, c in comp.items() if (_index_knot(idx) < j if name == "omega_rate" else _index_knot(idx) in out)], True)

    def _run(self, stage: _Compiled, state: PlanState, start: dict, warm, name: str, time_limit, begin,
             extra: dict[str, float] | None = None) -> MPECResult:  # fmt: skip
        """Solve one stage with the current data (and the stage's own `extra`) from `state`."""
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
        left = None if time_limit is None else max(time_limit - (time.perf_counter() - begin), 1e-3)
        return stage.prepared.solve(stages, left)

    def _replan(self, state: PlanState, results: list, held, record, begin: float) -> Replan:
        """The Replan of the stages' results: the last certified stage's plan (a failed selection leaves the primary)."""
        ok = [r for r in results if r[2].ok]
        final = results[0][2] if not ok else (results[-1] if results[-1][2].ok else ok[-1])[2]
        status = results[-1][2].status if not ok or (record is not None and not record.status == "optimal") else final.status
        points = {("primary" if i == 0 else "selection"): stage.prepared.engine.snapshot() for i, (_, stage, r) in enumerate(results) if r.ok}
        iterations = sum(r.iterations for _, _, r in results)
        if not ok:
            return Replan(status, final.message, state, None, time.perf_counter() - begin, iterations, points=points)
        name, stage, result = next(r for r in reversed(results) if r[2].ok)
        solver = plan_solver_record([(n, r) for n, _, r in results], result)
        # the compiled model's numbers are those of its first solve: the plan's margins are the current data's
        plan = plan_from_model(dataclasses.replace(stage.compiled, problem=self.problem), status=result.status, message=result.message, spec=with_defaults(self.spec).model_dump(mode="json"),
                               solver=solver, versions=versions())  # fmt: skip
        if record is not None and record.status == "optimal":
            plan = plan.model_copy(update={"mpec": {**plan.mpec, **selection_claims(self.problem, held)}, "selection": record})
        elif record is not None:
            plan = plan.model_copy(update={"selection": record})
        t = results[0][1].compiled.robust.t if results[0][1].compiled.robust is not None else None
        t_plus, t_minus = (float(t["plus"].value), float(t["minus"].value)) if t is not None else (None, None)
        return Replan(plan.status, plan.message, state, plan, time.perf_counter() - begin, iterations, t_plus, t_minus, points)


def _clipped(state: PlanState, prob: Problem) -> PlanState:
    """The state within the plan's own bounds (a measured finger may sit past the face's usable
    part, a part may overshoot); ValueError for a start knot outside 0..N-1."""
    if not 0 <= state.knot < prob.N:
        raise ValueError(f"start knot {state.knot}: expected 0..{prob.N - 1}")
    bounds = {b.var: (b.lo, b.hi) for b in eq13.bounds(prob)}
    theta = min(max(state.theta, bounds["theta"][0]), min(bounds["theta"][1], prob.theta_goal))
    return PlanState(theta, min(max(state.p_y, bounds["p_y"][0]), bounds["p_y"][1]), state.knot)


def _index_knot(index) -> int:
    """The knot (or interval) of a row's index: k (epigraph), (side, k, j) (held margins), (k, i) (limits)."""
    if isinstance(index, int):
        return index
    return index[1] if isinstance(index[0], str) else index[0]
