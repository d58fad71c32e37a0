"""``solve_mpec``: the public entry point of the MPEC engine.

model --MPECReformulation--> relaxed clone --backend--> CasADi/AMPL IPOPT engine
      --stages (homotopy | direct)--> point --load back--> model --certify--> MPECResult
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pyomo.core as pe
from pyomo.common.collections import ComponentMap

from .backends import build_engine
from .certify import Certificate, CompiledValues, PyomoValues, certify
from .engines import Outcome, StageRecord
from .homotopy import run_stages
from .profiles import SolverProfile, load_profile
from .reformulation import MPECError, MPECReformulation


@dataclass
class MPECResult:
    """What a solve returned, and whether the point is certified.

    ``status`` is ``optimal`` only when IPOPT's last stage succeeded *and* the point meets the
    profile's certification tolerances on the original model; ``infeasible`` when IPOPT proved
    (local) infeasibility; ``time_limit``; otherwise ``failed`` (``message`` says why).
    ``duals`` maps the model's own constraints to shadow prices d(objective)/d(bound), in the
    objective's own sense (so a max problem's binding ``<=`` row has a positive price).

    ``final_relaxation`` is the eps of the stage whose point was returned (0.0: the polish
    stage), None when no stage's point is certified. When a later stage fails or ends at a point
    that does not certify, the point of the last successful stage that does certify is returned,
    ``optimal`` (it meets the same tolerances), with a larger ``final_relaxation`` and a message
    saying which stage failed and which one was kept.
    """

    status: str
    message: str
    objective: float | None
    backend: str
    history: list[StageRecord]
    iterations: int
    compile_time: float
    solve_time: float
    residuals: Certificate
    profile: SolverProfile
    duals: ComponentMap = field(default_factory=ComponentMap, repr=False)
    final_relaxation: float | None = None

    @property
    def ok(self) -> bool:
        return self.status == "optimal"


def _decide(outcome: Outcome, history: list[StageRecord], cert: Certificate) -> tuple[str, str]:
    """(status, message) from the last stage's outcome and the certificate."""
    kept = [h for h in history if not h.return_status.endswith("(polish dropped)")]
    last = kept[-1] if kept else None
    said = f"IPOPT: {last.return_status} at eps={last.eps:g}" if last else "no stage ran"
    if outcome == "infeasible":
        return "infeasible", f"{said} (relaxed problem locally infeasible)"
    if outcome == "time_limit":
        return "time_limit", f"time limit reached; {said}"
    if outcome != "success":
        extra = f"; certificate: {'; '.join(cert.failures)}" if cert.failures else ""
        return "failed", f"{said}{extra}"
    if not cert.ok:
        return "failed", f"{said}, but certification failed: {'; '.join(cert.failures)}"
    return "optimal", f"{said}; certified"


def solve_mpec(
    model: pe.Block, profile: str | Path | SolverProfile = "default", *, in_place: bool = False, **overrides: Any
) -> MPECResult:
    """Solve an MPEC (a Pyomo model with ``pyomo.mpec`` Complementarity components).

    ``profile`` is a profile name in ``solvers/``, a YAML path or a ``SolverProfile``;
    ``overrides`` replace its fields (nested dicts merge, e.g. ``schedule={"eps_end": 1e-2}``).
    The model is not transformed: a clone is, unless ``in_place`` (for a model built only to be
    solved: it saves the deep copy; certification still checks only the model's own rows). The final point is
    loaded into the model's own variables (presolve-eliminated ones included) whatever the status, and by default
    the variables' current values are the start point (``warm_start=False`` starts from 0).
    """
    return PreparedMPEC(model, profile, in_place=in_place, **overrides).solve()


class PreparedMPEC:
    """An MPEC compiled once for its engine: `solve` runs the profile's homotopy on it, as often as
    wanted (a `pivotspec.pipeline.Planner` changes the engine's bounds between solves: its data).

    `reform` is the relaxed clone (the model itself when ``in_place``), `engine` the compiled IPOPT
    engine, `compile_time` [s] what compiling took.
    """

    def __init__(self, model: pe.Block, profile: str | Path | SolverProfile = "default", *, in_place: bool = False,
                 rescalable: bool = False, **overrides: Any):  # fmt: skip
        self.model, self.profile = model, load_profile(profile, **overrides)
        start = time.perf_counter()
        self.reform = MPECReformulation(model, in_place=in_place)
        # Without pairs the eps does nothing: one stage is the whole solve.
        self.stages = self.profile.stages() if self.reform.product_rows else self.profile.stages()[-1:]
        self.reform.set_eps(self.stages[0])
        self.built = build_engine(self.reform, self.profile, self.stages[0], rescalable)
        self.compile_time = time.perf_counter() - start
        self._solves = 0
        self.values = PyomoValues
        self._certificate_compiled = False

    @property
    def engine(self):
        return self.built.engine

    def compile_certificate(self) -> None:
        """Compile the certificate's rows and pairs into one CasADi function now (once; the second
        solve does it otherwise), so that no timed re-solve pays for it (about 0.4 s on gear 1)."""
        if not self._certificate_compiled:
            self.values, self._certificate_compiled = _compiled_values(self.reform), True

    def solve(self, stages: list[float] | None = None, time_limit: float | None = None) -> MPECResult:
        """Run `stages` (eps values; default the profile's homotopy) from the engine's current point,
        load the result into the model and certify it. `time_limit` [s] bounds the stages together
        (IPOPT's own limit is the profile's, fixed when the engine was built)."""
        prof, built, reform, model = self.profile, self.built, self.reform, self.model
        stages = self.stages if stages is None else stages
        self._solves += 1
        if self._solves == 2:  # a re-solve: worth compiling the certificate's rows once (CompiledValues)
            self.compile_certificate()
        start = time.perf_counter()
        polish = prof.strategy == "homotopy" and prof.schedule.polish and len(stages) > 1
        history, outcome, kept = run_stages(
            built.engine,
            stages,
            prof.time_limit if time_limit is None else time_limit,
            polish=polish,
            stage_iter_limit=prof.schedule.stage_iter_limit,
            polish_iter_limit=prof.schedule.polish_iter_limit,
        )
        solve_time = time.perf_counter() - start

        cert = _load_and_certify(built.engine, reform, model, prof, self.values)
        status, message = _decide(outcome, history, cert)
        final_relaxation = kept[-1][0].eps if status == "optimal" else None
        if outcome in ("success", "failed", "infeasible") and status != "optimal":
            fallback = _last_certified(
                built.engine, reform, model, prof, kept[:-1] if outcome == "success" else kept, self.values
            )
            if fallback is not None:
                record, cert = fallback
                status, final_relaxation = "optimal", record.eps
                message = f"{message}; kept the certified point of the stage at eps={record.eps:g}"
        if built.note:
            message = f"{message} [{built.note}]"
        return MPECResult(
            status=status,
            message=message,
            objective=_objective_value(model),
            backend=built.backend,
            history=history,
            iterations=sum(h.iterations for h in history),
            compile_time=self.compile_time if self._solves == 1 else 0.0,  # a re-solve compiled nothing
            solve_time=solve_time,
            residuals=cert,
            profile=prof,
            duals=_original_duals(reform, built.engine.shadow_prices()),
            final_relaxation=final_relaxation,
        )


def _load_and_certify(
    engine, reform: MPECReformulation, model: pe.Block, prof: SolverProfile, values=PyomoValues
) -> Certificate:
    """The engine's current point -> the model's variables, and its certificate on the original model."""
    engine.load()
    reform.load_back()
    return certify(model, reform.pairs, prof.tolerances, reform.user_rows, reform.user_vars, values)


def _last_certified(engine, reform, model, prof, kept, values=PyomoValues) -> tuple[StageRecord, Certificate] | None:
    """The newest successful stage whose point certifies, loaded into the model; else None, with
    the engine's final point loaded back as it was."""
    final = engine.snapshot()
    for record, state in reversed(kept):
        engine.restore(state)
        cert = _load_and_certify(engine, reform, model, prof, values)
        if cert.ok:
            return record, cert
    engine.restore(final)
    _load_and_certify(engine, reform, model, prof, values)
    return None


def _compiled_values(reform: MPECReformulation):
    """The certificate's rows and pairs as one CasADi function, or Pyomo's evaluation where the SX
    translator has no rule for an expression."""
    try:
        return CompiledValues(reform.user_rows, reform.pairs)
    except MPECError:
        return PyomoValues


def _objective_value(model: pe.Block) -> float | None:
    objectives = list(model.component_data_objects(pe.Objective, active=True, descend_into=True))
    if not objectives:
        return None
    val = pe.value(objectives[0], exception=False)
    return None if val is None else float(val)


def _original_duals(reform: MPECReformulation, prices: dict[int, tuple[Any, float]]) -> ComponentMap:
    """Shadow prices keyed by the user's constraints (rows the transformation added are left out)."""
    duals = ComponentMap()
    for clone_con, price in prices.values():
        orig = reform.original_constraint(clone_con)
        if orig is not None:
            duals[orig] = price
    return duals
