"""The MPEC engine's own guarantees: signs, presolve mapping, certification, refusal, profiles."""

from pathlib import Path

import numpy as np
import pydantic
import pyomo.environ as pe
import pytest
from mpec_support import AMPL
from pyomo.mpec import Complementarity, complements
from scipy.optimize import linprog

from pivotspec.compile.lowerlevel import LowerLevelLP
from pivotspec.solve import MPECError, load_profile, solve_mpec
from pivotspec.solve.nl_backend import compile_nl, write_nl
from pivotspec.solve.reformulation import MPECReformulation
from pivotspec.solve.translator import compile_translator

ROOT = Path(__file__).resolve().parents[2]
# max 3x + 2y  s.t.  x + y <= 4,  x + 3y <= 7,  x <= 3,  x, y >= 0   (optimum x = 3, y = 1)
C, A, B = np.array([3.0, 2.0]), np.array([[1.0, 1.0], [1.0, 3.0], [1.0, 0.0]]), np.array([4.0, 7.0, 3.0])


def lp_model(sense):
    m = pe.ConcreteModel()
    m.x = pe.Var(within=pe.NonNegativeReals)
    m.y = pe.Var(within=pe.NonNegativeReals)
    f = 3 * m.x + 2 * m.y
    m.obj = pe.Objective(expr=f if sense == pe.maximize else -f, sense=sense)
    m.rows = pe.Constraint([0, 1, 2], rule=lambda m, j: A[j, 0] * m.x + A[j, 1] * m.y <= B[j])
    return m


@pytest.mark.parametrize("backend", ["nl", "translator"])
@pytest.mark.parametrize("sense", [pe.maximize, pe.minimize], ids=["max", "min"])
def test_duals_are_shadow_prices(sense, backend):
    """Duals against HiGHS marginals (d min-value / d b): a max's price is minus the marginal of -f."""
    m = lp_model(sense)
    result = solve_mpec(m, "default", backend=backend)
    assert result.status == "optimal", result.message
    assert result.objective == pytest.approx(11.0 if sense == pe.maximize else -11.0, abs=1e-7)
    res = linprog(-C, A_ub=A, b_ub=B, method="highs")
    expected = -res.ineqlin.marginals if sense == pe.maximize else res.ineqlin.marginals
    got = [result.duals[m.rows[j]] for j in range(3)]
    assert got == pytest.approx(list(expected), abs=1e-6)


def test_lower_level_kkt_multipliers_signs():
    """max c.y s.t. A y <= b as a LowerLevelLP: c = A^T w with w = LP duals of the max (HiGHS)."""
    m = pe.ConcreteModel()
    m.y = pe.Var([0, 1], within=pe.NonNegativeReals)
    m.obj = pe.Objective(expr=0.0)
    ll = LowerLevelLP(m, "lp", m.y, list(C), sense="max", rows=[(list(A[j]), B[j]) for j in range(3)])
    result = solve_mpec(m, "default")
    assert result.status == "optimal", result.message
    assert [m.y[0].value, m.y[1].value] == pytest.approx([3.0, 1.0], abs=1e-7)
    res = linprog(-C, A_ub=A, b_ub=B, method="highs")
    assert ll.multipliers[:3] == pytest.approx(list(-res.ineqlin.marginals), abs=1e-6)
    assert ll.multipliers[3:] == pytest.approx([0.0, 0.0], abs=1e-6)  # y >= 0 rows inactive


def presolve_model():
    """x = 2 y (eliminated), z fixed by equal bounds, x _|_ w with a degenerate-free optimum."""
    m = pe.ConcreteModel()
    m.x = pe.Var(bounds=(0, 10), initialize=1.0)
    m.y = pe.Var(initialize=0.5)
    m.z = pe.Var(bounds=(1.5, 1.5))
    m.w = pe.Var(within=pe.NonNegativeReals)
    m.link = pe.Constraint(expr=m.x == 2 * m.y)
    m.obj = pe.Objective(expr=(m.y - 1.0) ** 2 + (m.w - m.z) ** 2 + m.x * m.z)
    m.compl = Complementarity(expr=complements(m.x >= 0, m.w >= 0))
    return m


def test_presolve_back_substitution():
    m = presolve_model()
    reform = MPECReformulation(m)
    _, info = write_nl(reform.clone)
    eliminated = {v.name for v, _ in info.eliminated_vars}
    assert eliminated & {"x", "y"}, eliminated  # the writer really did eliminate one of them
    result = solve_mpec(m, "default", backend="nl")
    assert result.status == "optimal", result.message
    # Optimum: x = 0 (else x*z costs), so y = 0 and w = z = 1.5.
    assert m.x.value == pytest.approx(0.0, abs=1e-7)
    assert m.y.value == pytest.approx(0.0, abs=1e-7)
    assert m.w.value == pytest.approx(1.5, abs=1e-7)
    assert m.z.value == pytest.approx(1.5, abs=1e-12)
    assert m.x.value == pytest.approx(2 * m.y.value, abs=1e-12)


@pytest.mark.parametrize("compile_fn", [compile_nl, compile_translator], ids=["nl", "translator"])
def test_compiled_nlp_matches_pyomo(compile_fn):
    """f and g of the compiled NLP equal the Pyomo objective/rows at the start point (order, sign)."""
    from mpec_problems import bard3

    m = bard3().model
    for v in m.component_data_objects(pe.Var):
        v.set_value(0.3 + 0.1 * len(v.name))
    reform = MPECReformulation(m)
    reform.set_eps(0.01)
    nlp = compile_fn(reform, 0.01)
    x0 = nlp.start_point(True)
    nlp.load(x0)  # also back-substitutes presolved variables
    import casadi as ca

    fg = ca.Function("fg", [nlp.x], [nlp.f, nlp.g])
    f, g = (np.array(v).ravel() for v in fg(x0))
    assert f[0] == pytest.approx(nlp.sense * nlp.obj_scale * pe.value(reform.objective), rel=1e-12)
    # The NL writer moves constant terms into the bounds, so compare distances to a bound.
    for i, con in enumerate(nlp.constraints):
        body = pe.value(con.body)
        if con.has_lb():
            expected, got = pe.value(con.lower) - body, nlp.lbg[i] - g[i]
        else:
            expected, got = pe.value(con.upper) - body, nlp.ubg[i] - g[i]
        assert got == pytest.approx(expected * nlp.con_scale[i], rel=1e-10, abs=1e-12), con.name


def test_certification_rejects_relaxed_point():
    """Stopping the homotopy at eps = 1e-2 leaves ralph2 at x = y = 0.1: not a solution."""
    from mpec_problems import ralph2

    m = ralph2().model
    result = solve_mpec(m, "default", schedule={"eps_end": 1e-2, "polish": False}, tolerances={"complementarity": 1e-6})
    assert result.history[-1].return_status == "Solve_Succeeded"
    assert result.status == "failed"
    assert result.residuals.worst_pair == "compl" and "pair compl" in result.message
    assert result.residuals.max_complementarity == pytest.approx(0.1, rel=1e-3)


def test_refuses_untransformed_complementarity():
    m = presolve_model()
    with pytest.raises(MPECError, match="untransformed Complementarity"):
        write_nl(m)


def test_fallback_to_translator_for_asinh():
    m = pe.ConcreteModel()
    m.x = pe.Var(within=pe.NonNegativeReals, initialize=1.0)
    m.y = pe.Var(within=pe.NonNegativeReals, initialize=1.0)
    m.obj = pe.Objective(expr=(pe.asinh(m.x) - 1) ** 2 + (m.y - 2) ** 2)
    m.compl = Complementarity(expr=complements(m.x >= 0, m.y >= 0))
    result = solve_mpec(m, "default")
    assert result.backend == "translator" and "nl route failed" in result.message
    assert result.status == "optimal", result.message
    # Either x = sinh(1), y = 0 (objective 4) or x = 0, y = 2 (objective 1): the latter is optimal.
    assert result.objective == pytest.approx(1.0, abs=1e-7)
    assert m.y.value == pytest.approx(2.0, abs=1e-6)


def test_original_model_untouched_and_cold_start():
    from mpec_problems import MPECS

    m = next(p for p in MPECS if p.name == "kth3").build().model
    result = solve_mpec(m, "default", warm_start=False)
    assert result.status == "optimal"
    assert not hasattr(m, "mpec_bound")  # only the clone was transformed
    assert list(m.component_data_objects(Complementarity, active=True))


def test_direct_strategy_single_stage():
    from mpec_problems import jr2

    result = solve_mpec(jr2().model, "direct")
    assert [h.eps for h in result.history] == [0.0]
    assert result.status == "optimal" and result.objective == pytest.approx(0.5, abs=1e-6)


def test_profiles_load_and_validate(tmp_path):
    for name in ("default", "direct", "translator"):
        assert load_profile(name).name == name
    assert load_profile("translator").backend == "translator"
    merged = load_profile("default", schedule={"eps_end": 1e-4}, ipopt={"max_iter": 5})
    assert merged.schedule.eps_start == 0.1 and merged.stages()[-2:] == [1e-4, 0.0]
    assert merged.ipopt["print_level"] == 0 and merged.ipopt["max_iter"] == 5
    bad = tmp_path / "bad.yaml"
    bad.write_text("backend: nl\nstratgy: direct\n")
    with pytest.raises(pydantic.ValidationError, match="stratgy"):
        load_profile(bad)
    with pytest.raises(FileNotFoundError):
        load_profile("no-such-profile")


@pytest.mark.parametrize("name", ["pivoting", "mpc", "no-such-profile", "x" * 300])
def test_the_spec_the_batch_and_the_solver_look_a_profile_name_up_alike(name):
    """One look-up (`paths.shipped_profile`): a name the spec accepts is one the batch accepts and
    the solver loads, and a name refused is refused by all three, naming the shipped profiles."""
    from pivotspec.batch.variants import _profile_problem
    from pivotspec.paths import known_profiles, shipped_profile
    from pivotspec.spec import load_spec
    from pivotspec.spec.physical import resolve

    shipped = shipped_profile(name) is not None
    assert shipped == (name in known_profiles().split(", "))
    _, issues = resolve(load_spec(ROOT / "specs" / "peg1-benchmark.yaml").model_copy(update={"solver": name}))
    assert any(path == ("solver",) for path, _, _ in issues) == (not shipped)
    batch = _profile_problem(Path("s.yaml"), name)
    if shipped:
        assert batch is None and load_profile(name).name == name
        return
    assert known_profiles() in batch
    with pytest.raises(FileNotFoundError, match=f"known: {known_profiles()}"):
        load_profile(name)


def test_stage_iteration_limit_caps_the_stages_before_eps_end():
    """`schedule.stage_iter_limit`: every stage before eps_end's stops at the limit as a failed
    stage and the next starts from its iterate; eps_end's stage and the polish get IPOPT's max_iter."""
    from mpec_problems import contact_mpec

    free = solve_mpec(contact_mpec(30), "default")
    capped = solve_mpec(contact_mpec(30), "default", schedule={"stage_iter_limit": 3})
    assert all(h.iterations > 3 for h in free.history)  # so that the limit binds at every stage
    *early, last, polish = capped.history
    assert [(h.iterations, h.return_status, h.outcome) for h in early] == [
        (3, "Stage_Iteration_Limit (3)", "failed")
    ] * 9
    assert last.eps == 1e-10 and last.iterations > 3 and polish.eps == 0.0 and polish.iterations > 3
    assert capped.status == "optimal", capped.message


def test_polish_iteration_limit_drops_a_long_polish():
    """`schedule.polish_iter_limit`: a polish that uses it up is dropped, and the eps_end point stands."""
    from mpec_problems import contact_mpec

    result = solve_mpec(contact_mpec(30), "default", schedule={"polish_iter_limit": 3})
    *_, last, polish = result.history
    assert (polish.eps, polish.iterations, polish.outcome) == (0.0, 3, "failed")
    assert polish.return_status == "Stage_Iteration_Limit (3) (polish dropped)"
    assert last.eps == 1e-10 and last.outcome == "success" and last.iterations > 3  # only the polish is capped
    assert result.status == "optimal" and result.final_relaxation == 1e-10, result.message


def test_a_failed_last_stage_keeps_the_last_certified_point():
    """No good plan is lost to a later stage (docs/mpec-engine.md): IPOPT's max_iter (80) cuts the
    eps_end stage (1e-11), and the plan is the point of the newest stage that certifies (1e-10,
    `optimal`), its eps the final relaxation and named in the message (max_iter 68 to 83 in steps
    of 3 all end so)."""
    from mpec_problems import contact_mpec

    result = solve_mpec(
        contact_mpec(30), "default", schedule={"polish": False, "eps_end": 1e-11}, ipopt={"max_iter": 80}
    )
    last = result.history[-1]
    assert (last.eps, last.iterations, last.outcome) == (1e-11, 80, "failed")
    assert result.status == "optimal" and result.final_relaxation == pytest.approx(1e-10), result.message
    assert result.message.endswith("kept the certified point of the stage at eps=1e-10"), result.message
    assert result.residuals.ok and result.residuals.max_complementarity <= 1e-5  # of the point kept


def test_time_limit_status():
    from mpec_problems import contact_mpec

    result = solve_mpec(contact_mpec(30), "default", time_limit=0.05)
    assert result.status == "time_limit", result.message


@pytest.mark.skipif(AMPL is None, reason="no AMPL ipopt executable (PIVOTSPEC_IPOPT or ASL ipopt on PATH)")
def test_ampl_backend_runs():
    from mpec_problems import MPECS

    problem = next(p for p in MPECS if p.name == "gauvin_max")
    result = solve_mpec(problem.build().model, "default", backend="ampl")
    assert result.backend == "ampl" and result.status == "optimal"
