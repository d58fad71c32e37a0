"""Solver profiles: declarative YAML files in ``solvers/`` validated by a pydantic schema.

A profile says *how* an MPEC is solved (backend, IPOPT options, strategy, relaxation schedule,
time limit) and *when a point counts as a solution* (certification tolerances).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import re
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from pivotspec.paths import shipped_profile, unknown_profile

#: Profiles shipped with the repository (``<repo>/solvers``), found relative to the package.


#: homotopy stages a schedule may have: the shipped profiles have 10 (0.1 down to 1e-10 by 0.1);
#: 1000 step down those 9 decades by a factor of 0.979, and at 0.3 s a stage take the default
#: time_limit (300 s) already. An eps_factor of 0.999999999999 had 2e13 stages: a hang eating GBs.
MAX_STAGES = 1000


class Schedule(BaseModel):
    """Relaxation schedule: products ``a*b <= eps``, eps_start, eps_start*eps_factor, ... down to eps_end."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)  # eps_start: .inf failed only at the solve

    eps_start: float = Field(1e-1, gt=0)
    eps_factor: float = Field(0.1, gt=0, lt=1)
    eps_end: float = Field(1e-10, gt=0)
    #: After eps_end, one more stage with the products <= 0 from the relaxed solution; it turns
    #: the sqrt(eps) of degenerate pairs into ~0 and is dropped (previous point kept) if it fails.
    #: pivotspec's bilevel stage skips it whatever this says (CompiledMPEC.solver_overrides).
    polish: bool = True
    #: IPOPT iterations allowed to each stage before eps_end's (None: IPOPT's max_iter). A stage
    #: that uses them up ends as failed and the next, tighter stage starts from its iterate, as
    #: after any failed stage; eps_end's stage always gets the full max_iter.
    #: It cuts jammed stages (tiny steps at mu ~ 1e-11 until max_iter), but also slow converging
    #: ones, which changes the homotopy's path: no shipped profile sets it (docs/reformulations.md).
    stage_iter_limit: int | None = Field(None, gt=0)
    #: IPOPT iterations allowed to the polish (None: max_iter). It starts from a solved point and
    #: only has to close the degenerate pairs; one that uses them up is dropped, as a failed one is.
    polish_iter_limit: int | None = Field(None, gt=0)

    @model_validator(mode="after")
    def _ordered(self) -> Schedule:
        if self.eps_end > self.eps_start:
            raise ValueError(f"eps_end ({self.eps_end}) must not exceed eps_start ({self.eps_start})")
        count = self.stage_count()
        if count > MAX_STAGES:
            raise ValueError(
                f"eps_factor {self.eps_factor} takes {count} stages from eps_start {self.eps_start} to eps_end "
                f"{self.eps_end}; at most {MAX_STAGES} (a smaller eps_factor, or a nearer eps_end)"
            )
        return self

    def stage_count(self) -> int:
        """How many eps `values` has (one more where they underflow), without listing them: a factor
        near 1 makes billions."""
        # the log of eps_end / eps_start, with the slack of `values` (the ratio itself may underflow)
        span = math.log(self.eps_end) + math.log1p(1e-9) - math.log(self.eps_start)
        return 1 if span >= 0 else math.ceil(span / math.log(self.eps_factor)) + 1

    def values(self) -> list[float]:
        """The eps of every stage, eps_end included exactly once."""
        out, k = [], 0
        # The 1e-9 relative slack keeps eps_end itself from appearing twice.
        while self.eps_start * self.eps_factor**k > self.eps_end * (1 + 1e-9):
            out.append(self.eps_start * self.eps_factor**k)
            k += 1
        return out + [self.eps_end]


class Tolerances(BaseModel):
    """Certification tolerances, checked on the unscaled original model after the last stage.

    * ``constraint_violation`` 1e-7 (absolute): IPOPT stops at a scaled error of ``tol`` = 1e-8 and
      relaxes inequality bounds by ``bound_relax_factor`` = 1e-8 * max(1, |bound|), so rows with
      O(1-10) data legitimately end a few 1e-8 outside; 1e-7 keeps a margin without hiding errors.
    * ``complementarity`` 1e-5 on min(a, b): the relaxation ``a*b <= eps`` only guarantees about
      sqrt(eps) on each factor of a degenerate pair (both factors want to be positive); with the
      default eps_end = 1e-10 that is 1e-5. Non-degenerate pairs end near eps itself.
    * ``bound_violation`` 1e-8: IPOPT projects the final point back into the original bounds
      (``honor_original_bounds``); anything larger means a mapping error.
    """

    model_config = ConfigDict(extra="forbid")

    constraint_violation: float = Field(1e-7, gt=0)
    complementarity: float = Field(1e-5, gt=0)
    bound_violation: float = Field(1e-8, gt=0)


#: the quasi-static sweep's angle schedules (`pivotspec.compile.initial.SCHEDULES`, same keys)
ScheduleName = Literal["linear", "smooth", "early", "late"]


class Start(BaseModel):
    """One start of a multi-start solve (`pivotspec.pipeline.multistart`; docs/mpec-engine.md).

    ``benchmark``: the pipeline of one start, the bilevel problem warm-started from the benchmark
    plan (13). ``sweep``: the problem solved directly from a quasi-static sweep whose finger goes
    to ``p_y`` (fraction of the finger face w_F from its bottom edge; None: stays at the start's
    position) from knot 1 on, turning theta along ``schedule``. In YAML a bare ``benchmark`` or
    ``sweep`` is accepted for the start with the other fields at their defaults.
    """

    model_config = ConfigDict(extra="forbid")

    kind: Literal["benchmark", "sweep"] = "sweep"
    p_y: float | None = Field(None, ge=0, le=1)
    schedule: ScheduleName = "linear"

    @model_validator(mode="before")
    @classmethod
    def _bare_kind(cls, data: Any) -> Any:
        return {"kind": data} if isinstance(data, str) else data

    @model_validator(mode="after")
    def _benchmark_alone(self) -> Start:
        if self.kind == "benchmark" and (self.p_y is not None or self.schedule != "linear"):
            raise ValueError("a benchmark start takes no p_y or schedule (it starts from the benchmark plan)")
        return self

    @property
    def name(self) -> str:
        """A stable label: ``benchmark``, ``sweep``, ``sweep(p_y=0.75,smooth)``."""
        if self.kind == "benchmark":
            return "benchmark"
        parts = ([f"p_y={self.p_y:g}"] if self.p_y is not None else []) + (
            [self.schedule] if self.schedule != "linear" else []
        )
        return f"sweep({','.join(parts)})" if parts else "sweep"


class SelectionSolve(BaseModel):
    """The selection stage's schedule and stopping test (docs/selection.md).

    ``eps_start``: its first eps; the finger's complementarity is re-relaxed that far from the start,
    so the criterion's best member of the optimal set is reached across the finger's stick/slide changes;
    the schedule then goes on by ``schedule.eps_factor`` down to ``schedule.eps_end``, without polish.
    ``tol``: IPOPT's ``tol`` for the stage. Its criterion is flat along some directions of the held
    set: at 1e-8 peg1-bilevel-com's plan moved 0.67 of the 1e-6 a 1e-9 change of the mass may move
    it, at 1e-11 0.018, for 0-30 % more iterations on the shipped specs.
    """

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    eps_start: float = Field(1e-4, gt=0)
    tol: float = Field(1e-11, gt=0)


class SolverProfile(BaseModel):
    """How to solve an MPEC and when to trust the answer."""

    model_config = ConfigDict(extra="forbid")

    name: str = "custom"
    description: str = ""
    backend: Literal["auto", "nl", "translator", "ampl"] = "auto"
    #: With backend ``auto``: use an AMPL ``ipopt`` executable when one is found.
    prefer_ampl: bool = False
    strategy: Literal["homotopy", "direct"] = "homotopy"
    schedule: Schedule = Field(default_factory=Schedule)
    ipopt: dict[str, Any] = Field(default_factory=lambda: {"print_level": 0, "sb": "yes"})
    #: Wall-clock limit for all stages together (seconds).
    time_limit: float = Field(300.0, gt=0)
    tolerances: Tolerances = Field(default_factory=Tolerances)
    #: Start from the current values of the model's variables (otherwise from the backend's
    #: default, the projection of 0 onto the bounds).
    warm_start: bool = True
    #: How the selection stage is solved (docs/selection.md).
    selection: SelectionSolve = Field(default_factory=SelectionSolve)
    #: The start of a single-start solve (pivotspec specs only): ``sweep`` solves the problem from
    #: the quasi-static sweep, ``benchmark`` first solves the benchmark (13) and starts from its plan
    #: (the paper's two stages, profile ``paper``). Both reach the same canonical plan on every
    #: shipped spec (docs/selection.md); the sweep skips a stage.
    start: Start = Field(default_factory=lambda: Start(kind="benchmark"))
    #: Multi-start (pivotspec specs only): solve from each start, keep the best plan the solver
    #: certifies; with fewer than two starts the solve is the one start ``start``.
    starts: list[Start] = Field(default_factory=list)
    #: Processes for the starts; None: one per start up to the cores this process may use
    #: (``PIVOTSPEC_START_WORKERS`` overrides both: a batch worker sets it to 1).
    start_workers: int | None = Field(None, ge=1)

    @field_validator("ipopt")
    @classmethod
    def _ipopt_accepts(cls, options: dict[str, Any]) -> dict[str, Any]:
        refused = ipopt_refusals(options)
        if refused:
            raise ValueError("IPOPT refuses " + "; ".join(refused))
        return options

    @model_validator(mode="after")
    def _distinct_starts(self) -> SolverProfile:
        names = [s.name for s in self.starts]
        if len(set(names)) != len(names):
            raise ValueError(f"starts must be distinct, got {names}")
        return self

    def stages(self) -> list[float]:
        """The eps of every stage: the schedule for a homotopy, one stage at 0 for a direct solve.

        A polish stage is the trailing 0.0 of a homotopy (see ``Schedule.polish``).
        """
        if self.strategy == "direct":
            return [0.0]
        return self.schedule.values() + ([0.0] if self.schedule.polish else [])


_REFUSALS: dict[str, list[str]] = {}  # IPOPT's verdict on an option set, by its JSON: profiles load often


def ipopt_refusals(options: dict[str, Any]) -> list[str]:
    """What IPOPT refuses of ``options`` (``name = value: reason`` each; empty if it takes them all).

    Asked of IPOPT itself, by building a one-variable solver with the options (nothing is solved):
    CasADi checks the names and types against IPOPT's registry, IPOPT the values. Without this a
    misspelt or mistyped option would surface as a CasADi traceback at the first solve.
    """
    key = json.dumps(options, sort_keys=True, default=repr)
    if key not in _REFUSALS:
        _REFUSALS[key] = _refusals(options)
    return _REFUSALS[key]


def _refusals(options: dict[str, Any]) -> list[str]:
    together = _ipopt_refuses(options)
    if together is None:
        return []
    # name each option IPOPT refuses on its own; if none is, it is the combination
    alone = {name: _ipopt_refuses({name: value}) for name, value in options.items()}
    named = [f"{name} = {options[name]!r}: {why}" for name, why in alone.items() if why]
    return named or [f"the options together: {together}"]


def _ipopt_refuses(options: dict[str, Any]) -> str | None:
    """IPOPT's reason for refusing ``options``, None if it takes them."""
    import casadi as ca  # only when a profile is validated: spec commands import no solver

    x = ca.SX.sym("x")
    said = io.StringIO()  # IPOPT explains a bad value on stdout; it belongs in the message
    try:
        with contextlib.redirect_stdout(said):
            ca.nlpsol(
                "pivotspec_options",
                "ipopt",
                {"x": x, "f": x**2},
                {"print_time": False, **{f"ipopt.{k}": v for k, v in options.items()}},
            )
    except RuntimeError as exc:
        # IPOPT's own first line when it said something, else CasADi's last one without its source path
        told = said.getvalue().strip().splitlines()
        reason = told[0] if told else str(exc).strip().splitlines()[-1]
        return re.sub(r"^.*?\.cpp:\d+: ", "", reason).strip()
    return None


def load_profile(profile: str | Path | SolverProfile = "default", **overrides: Any) -> SolverProfile:
    """Return a validated profile from a name in ``solvers/``, a YAML path or a profile object.

    ``overrides`` replace top-level fields; a dict for a nested field (``schedule``,
    ``tolerances``, ``ipopt``) is merged into the profile's value rather than replacing it.
    """
    if isinstance(profile, SolverProfile):
        data = profile.model_dump()
    else:
        data = _read_yaml(_profile_path(profile))
    for key, value in overrides.items():
        if isinstance(value, BaseModel):
            value = value.model_dump()
        if isinstance(value, dict) and isinstance(data.get(key), dict):
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    return SolverProfile.model_validate(data)


def positioned(profile: str | Path, exc: ValidationError) -> str:
    """The validation errors of a profile file with the line and field of each, as a spec's are reported."""
    from pivotspec.spec.loader import validation_issues
    from pivotspec.spec.yamlio import read_yaml

    return "\n".join(str(issue) for issue in validation_issues(read_yaml(_profile_path(profile)), exc, SolverProfile))


def _profile_path(profile: str | Path) -> Path:
    """A path as given, or the shipped profile of that name (FileNotFoundError if none)."""
    path = Path(profile)
    try:
        if path.suffix in (".yaml", ".yml") or path.exists():
            return path  # read_yaml reports a path it cannot read
    except (OSError, ValueError):  # a name no file system takes (too long, a NUL byte): no such path
        pass
    shipped = shipped_profile(str(profile))
    if shipped is None:
        raise FileNotFoundError(unknown_profile(str(profile)))
    return shipped


def _read_yaml(path: Path) -> dict[str, Any]:
    """A profile's settings, read as a spec is: bounded, and with aliases bounded (a YAML alias bomb
    in `ipopt:` held pydantic's validation for minutes, deaf to Ctrl-C); a problem is a ValueError
    with the file and line."""
    from pivotspec.spec import SpecError
    from pivotspec.spec.yamlio import read_yaml

    try:
        data = read_yaml(path, "solver profile", "a mapping of solver settings (schedule, ipopt, tolerances, ...)").data
    except SpecError as exc:
        raise ValueError(str(exc)) from None
    data.setdefault("name", path.stem)
    return data
