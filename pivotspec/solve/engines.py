"""Stage runners: one IPOPT solve of the relaxed NLP at a given eps, warm-started from the last.

An engine is compiled once per ``solve_mpec`` call; a stage changes only the eps. Every engine
keeps its own warm-start state and reports each stage as a ``StageRecord``.
"""

from __future__ import annotations

import logging
import re
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import casadi as ca
import numpy as np
import pyomo.core as pe
from pyomo.opt import SolverFactory, TerminationCondition

from pivotspec import interrupt

from .nlp import CasadiNLP
from .reformulation import MPECReformulation

log = logging.getLogger(__name__)

Outcome = Literal["success", "infeasible", "time_limit", "failed"]

_IPOPT_SUCCESS = {"Solve_Succeeded", "Solved_To_Acceptable_Level"}
_IPOPT_INFEASIBLE = {"Infeasible_Problem_Detected"}
_IPOPT_TIME = {"Maximum_WallTime_Exceeded", "Maximum_CpuTime_Exceeded"}


@dataclass
class StageRecord:
    """One relaxation stage: its eps, IPOPT's effort and verdict."""

    eps: float
    iterations: int
    time: float
    return_status: str
    outcome: Outcome


def classify_ipopt(status: str) -> Outcome:
    """Map an IPOPT ApplicationReturnStatus name onto the four outcomes."""
    if status in _IPOPT_SUCCESS:
        return "success"
    if status in _IPOPT_INFEASIBLE:
        return "infeasible"
    if status in _IPOPT_TIME:
        return "time_limit"
    return "failed"


class _StopCallback(ca.Callback):
    """IPOPT's intermediate callback: ends the solve (User_Requested_Stop) once SIGINT/SIGTERM came,
    or once the stage used the iterations it was `arm`ed with (`Schedule.stage_iter_limit`).

    Python signal handlers run while IPOPT is inside native code only when control comes back to
    Python; this callback brings it back every iteration, and `interrupt.deferred()` around the
    solve turns the stopped solve into `Interrupted` instead of a failed stage. Its inputs are
    declared empty, so CasADi copies no iterate into Python: with the dense x, lam_x, g, lam_g the
    callback took about 2 ms per iteration, a third of IPOPT's time on gear1-bilevel-mass.
    """

    def __init__(self):
        ca.Callback.__init__(self)
        self.construct("pivotspec_stop", {})
        self.limit: int | None = None  # iterations this stage may take (None: IPOPT's max_iter)
        self.calls = 0

    def arm(self, limit: int | None) -> None:
        """Start a stage that may take `limit` iterations."""
        self.limit, self.calls = limit, 0

    @property
    def exhausted(self) -> bool:
        """Whether this stage was stopped by its iteration limit."""
        return self.limit is not None and self.calls > self.limit

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        return "stop"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity(0, 0)

    def eval(self, arg) -> list[int]:
        self.calls += 1  # IPOPT calls back at iterations 0, 1, ...: call limit + 1 ends iteration `limit`
        return [1 if interrupt.stop_requested() or self.exhausted else 0]


class CasadiEngine:
    """IPOPT in process through ``casadi.nlpsol``, built once for all stages.

    Stages differ only in the product rows' bounds (``CasadiNLP.row_bounds``); primal point *and*
    multipliers (``lam_x0``, ``lam_g0``) carry over, with IPOPT's ``warm_start_init_point`` so
    it actually uses them.
    """

    def __init__(
        self, nlp: CasadiNLP, ipopt_options: dict[str, Any], time_limit: float, x0: np.ndarray, rescalable: bool = False
    ):
        self.nlp = nlp
        opts = {f"ipopt.{k}": v for k, v in ipopt_options.items()}
        opts.setdefault("ipopt.warm_start_init_point", "yes")
        opts["ipopt.max_wall_time"] = float(time_limit)
        # import_nl builds MX graphs; expanding to SX makes every function and Hessian evaluation
        # several times faster (measured: docs/mpec-engine.md)
        opts.update(print_time=False, error_on_fail=False, expand=True)
        self._stop = _StopCallback()  # kept: CasADi holds only a reference
        opts["iteration_callback"] = self._stop
        self.solver = ca.nlpsol("pivotspec_mpec", "ipopt", self._problem(rescalable), opts)
        self.x = x0
        self.lam_x = np.zeros(len(x0))
        self.lam_g = np.zeros(nlp.g.shape[0])
        # IPOPT widens every inequality bound b by min(constr_viol_tol, bound_relax_factor *
        # max(1, |b|)) before it starts; the product rows are pre-tightened by that amount so the
        # relaxation really is a*b <= eps (otherwise eps < 1e-8 would be meaningless).
        self._relax = (
            float(ipopt_options.get("bound_relax_factor", 1e-8)),
            float(ipopt_options.get("constr_viol_tol", 1e-4)),
        )

    def _problem(self, rescalable: bool) -> dict:
        """The NLP as nlpsol takes it. Rescalable: in the space of scale factors `p` times the
        compiled ones (variables, rows, objective; `rescale`), x_compiled = x / p_x and
        f, g = p_f f(x / p_x), p_g g(x / p_x): at p = 1 the same numbers as the compiled NLP."""
        nlp = self.nlp
        if not rescalable:
            self.p = None
            return {"x": nlp.x, "f": nlp.f, "g": nlp.g}
        n, m = nlp.x.shape[0], nlp.g.shape[0]
        p = type(nlp.x).sym("p", n + m + 1)
        x = type(nlp.x).sym("x", n)
        f, g = ca.substitute([nlp.f, nlp.g], [nlp.x], [x / p[:n]])
        self.p = np.ones(n + m + 1)
        return {"x": x, "p": p, "f": p[n + m] * f, "g": p[n : n + m] * g}

    def rescale(self, var_step: np.ndarray, row_step: np.ndarray, obj_step: float) -> None:
        """Multiply the scale factors of the variables, rows and objective by these steps (a
        rescalable engine): the NLP's bounds and scales and the current point and multipliers follow."""
        if self.p is None:
            raise RuntimeError("this engine was built without rescaling (CasadiEngine(rescalable=True))")
        n, m = len(var_step), len(row_step)
        self.p[:n] *= var_step
        self.p[n : n + m] *= row_step
        self.p[n + m] *= obj_step
        self.nlp.rescale(var_step, row_step, obj_step)
        self.x, self.lam_x, self.lam_g = _rescaled(self.x, self.lam_x, self.lam_g, var_step, row_step, obj_step)

    @property
    def backend(self) -> str:
        return self.nlp.backend

    def run_stage(self, eps: float, iter_limit: int | None = None) -> StageRecord:
        """Solve at ``eps`` from the last iterate and multipliers, in at most ``iter_limit``
        iterations if given (IPOPT's own max_iter is fixed when the solver is built)."""
        lbg, ubg = self._compensated(*self.nlp.row_bounds(eps))
        self._stop.arm(iter_limit)
        start = time.perf_counter()
        try:
            with interrupt.deferred():  # a signal ends IPOPT through _StopCallback, then raises here
                sol = self.solver(
                    x0=self.x,
                    lam_x0=self.lam_x,
                    lam_g0=self.lam_g,
                    lbx=self.nlp.lbx,
                    ubx=self.nlp.ubx,
                    lbg=lbg,
                    ubg=ubg,
                    **({} if self.p is None else {"p": self.p}),
                )
        except (interrupt.Interrupted, KeyboardInterrupt):
            stats = self.solver.stats()
            log.info(
                "IPOPT stopped by the signal: %s after %s iterations",
                stats.get("return_status"),
                stats.get("iter_count"),
            )
            raise
        elapsed = time.perf_counter() - start
        stats = self.solver.stats()
        self.x = np.array(sol["x"]).ravel()
        self.lam_x = np.array(sol["lam_x"]).ravel()
        self.lam_g = np.array(sol["lam_g"]).ravel()
        status = stats.get("return_status", "unknown")
        if status == "User_Requested_Stop" and self._stop.exhausted:  # a signal would have raised above
            status = f"Stage_Iteration_Limit ({iter_limit})"
        return StageRecord(eps, int(stats.get("iter_count", 0)), elapsed, status, classify_ipopt(status))

    def _compensated(self, lbg: np.ndarray, ubg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Product-row bounds pre-tightened by IPOPT's own bound relaxation."""
        factor, cap = self._relax
        rows = self.nlp.product_rows
        up = np.isfinite(ubg[rows])
        ubg[rows[up]] -= np.minimum(cap, factor * np.maximum(1.0, np.abs(ubg[rows[up]])))
        lo = ~up & np.isfinite(lbg[rows])
        lbg[rows[lo]] += np.minimum(cap, factor * np.maximum(1.0, np.abs(lbg[rows[lo]])))
        return lbg, ubg

    def snapshot(self) -> tuple:
        """(x, lam_x, lam_g, the scale factors p they are in: None unless rescalable)."""
        return self.x.copy(), self.lam_x.copy(), self.lam_g.copy(), None if self.p is None else self.p.copy()

    def restore(self, state: tuple) -> None:
        """Back to a snapshot, carried into the current scale factors; a bare (x, lam_x, lam_g) is
        in the current ones."""
        x, lam_x, lam_g, *scale = state
        p = scale[0] if scale else None
        if p is not None and self.p is not None and not np.array_equal(p, self.p):
            n = len(x)
            step = self.p / p
            x, lam_x, lam_g = _rescaled(x, lam_x, lam_g, step[:n], step[n:-1], step[-1])
        self.x, self.lam_x, self.lam_g = (np.array(a, float) for a in (x, lam_x, lam_g))

    def load(self) -> None:
        """Last iterate -> the clone's variables (unscaled, eliminated ones back-substituted)."""
        self.nlp.load(self.x)

    def shadow_prices(self) -> dict[int, tuple[Any, float]]:
        """{id(clone row): (clone row, shadow price)} of the last iterate."""
        prices = self.nlp.shadow_prices(self.lam_g)
        return {id(c): (c, float(p)) for c, p in zip(self.nlp.constraints, prices)}


def _rescaled(x, lam_x, lam_g, var_step, row_step, obj_step):
    """A primal-dual point after its NLP's variables, rows and objective were scaled by these steps:
    x by the variables'; the multipliers keep grad f + J' lam_g + lam_x = 0 (lam_g by obj / row step,
    lam_x by obj / variable step)."""
    return x * var_step, lam_x * obj_step / var_step, lam_g * obj_step / row_step


class AmplEngine:
    """A real AMPL ``ipopt`` executable through ``SolverFactory('ipopt', executable=...)``.

    Each stage re-writes the NL file (the executable reads nothing else) with the new eps and
    passes the last iterate and its bound/row multipliers through the ``ipopt_zL_in``,
    ``ipopt_zU_in`` and ``dual`` suffixes with ``warm_start_init_point``.
    """

    backend = "ampl"

    def __init__(self, reform: MPECReformulation, executable: str, ipopt_options: dict[str, Any], time_limit: float):
        self.reform = reform
        import pyomo.environ  # noqa: F401  the plugins behind SolverFactory("ipopt") and its NL/SOL files

        self.solver = SolverFactory("ipopt", executable=executable)
        self.options = {**ipopt_options, "max_wall_time": float(time_limit)}
        self.options.pop("sb", None)  # a command-line flag of the executable, not an option
        model = reform.clone
        for name in ("ipopt_zL_out", "ipopt_zU_out"):
            model.add_component(name, pe.Suffix(direction=pe.Suffix.IMPORT))
        for name in ("ipopt_zL_in", "ipopt_zU_in"):
            model.add_component(name, pe.Suffix(direction=pe.Suffix.EXPORT))
        model.add_component("dual", pe.Suffix(direction=pe.Suffix.IMPORT_EXPORT))
        self._warm = False

    def run_stage(self, eps: float, iter_limit: int | None = None) -> StageRecord:
        """Solve at ``eps`` from the last solution and its multipliers, in at most ``iter_limit`` iterations if
        given."""
        model = self.reform.clone
        self.reform.set_eps(eps)
        options = dict(self.options)
        if iter_limit is not None:
            options["max_iter"] = min(iter_limit, int(options.get("max_iter", iter_limit)))
        if self._warm:
            model.ipopt_zL_in.update(model.ipopt_zL_out)
            model.ipopt_zU_in.update(model.ipopt_zU_out)
            options.update(warm_start_init_point="yes", warm_start_bound_push=1e-9, warm_start_mult_bound_push=1e-9)
        with tempfile.TemporaryDirectory(prefix="pivotspec-ampl-") as tmp:
            log = Path(tmp) / "ipopt.log"
            start = time.perf_counter()
            results = self.solver.solve(model, options=options, logfile=str(log), load_solutions=False)
            elapsed = time.perf_counter() - start
            text = log.read_text(errors="replace") if log.exists() else ""
        term = results.solver.termination_condition
        if term in (TerminationCondition.optimal, TerminationCondition.locallyOptimal):
            outcome: Outcome = "success"
        elif term in (TerminationCondition.infeasible, TerminationCondition.locallyInfeasible):
            outcome = "infeasible"
        elif term == TerminationCondition.maxTimeLimit:
            outcome = "time_limit"
        else:
            outcome = "failed"
        if len(results.solution) > 0:
            model.solutions.load_from(results)
            self._warm = True
        match = re.search(r"Number of Iterations\.*:\s*(\d+)", text)
        return StageRecord(eps, int(match.group(1)) if match else 0, elapsed, str(term), outcome)

    def snapshot(self) -> dict:
        return {id(v): (v, v.value) for v in self.reform.clone.component_data_objects(pe.Var)}

    def restore(self, state: dict) -> None:
        for var, val in state.values():
            var.set_value(val, skip_validation=True)

    def load(self) -> None:
        """Pyomo already loaded the executable's solution into the clone."""

    def shadow_prices(self) -> dict[int, tuple[Any, float]]:
        """{id(clone row): (row, shadow price)}; ASL duals are already d objective/d bound."""
        duals = self.reform.clone.dual
        return {id(c): (c, float(v)) for c, v in duals.items()}
