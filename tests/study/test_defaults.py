"""What the default study plans and replays (issue 26): gear 1 of Table IV and peg 1, both families
and formulations; the sweeps it reads are the repository's files (pivotspec/specs links specs/)."""

from __future__ import annotations

from pathlib import Path

from pivotspec.replay.fingers import fingers
from pivotspec.study import FULL, QUICK, SWEEP_DIR, StudyConfig, default_targets
from pivotspec.study.massmismatch import cell_plan, family

ROOT = Path(__file__).resolve().parents[2]


def test_the_package_s_sweeps_are_the_repository_s():
    assert SWEEP_DIR.resolve() == (ROOT / "specs" / "sweeps").resolve()


def test_gear1_and_peg1_at_four_planned_masses_both_families_and_formulations():
    gear, peg = default_targets(FULL)
    assert (gear.name, gear.true_mass, gear.trials, peg.name, peg.true_mass, peg.trials) == (
        "gear1",
        0.14,
        50,
        "peg1",
        0.045,
        20,
    )
    for target, masses in ((gear, (0.100, 0.110, 0.140, 0.170)), (peg, (0.032, 0.035, 0.045, 0.055))):
        got = sorted((family(s.model_dump(mode="json")), s.object.mass, s.robustness.uncertainty) for s in target.specs)
        assert got == sorted((f, m, u) for f in ("paper", "exec") for m in masses for u in ("none", "mass")), (
            target.name
        )


def test_the_friction_sweep_replays_only_the_plans_for_the_true_mass():
    cfg = StudyConfig(
        fingers=("floating",), profiles=("default",), friction_levels=FULL.friction_levels, friction_trials=3
    )
    (gear, _) = default_targets(QUICK)
    plans = [{"certificate": "certified", "for_true_mass": m == 0.14} for m in (0.10, 0.14)] + [
        {"certificate": "failed", "for_true_mass": True}
    ]
    cells = cell_plan(plans, [gear] * 3, cfg)
    assert cells == [
        (0, "floating", "default", 0.1, 2),
        (1, "floating", "default", 0.1, 2),
        (1, "floating", "default", 0.0, 3),
        (1, "floating", "default", 0.2, 3),
        (1, "floating", "default", 0.3, 3),
    ]


def test_the_help_states_the_full_study_s_defaults():
    import typer

    from pivotspec.cli import app

    command = typer.main.get_command(app).commands["study"].commands["mass-mismatch"]
    helps = {p.name: p.help for p in command.params}
    expected = {
        "trials": FULL.trials,
        "peg_trials": FULL.peg_trials,
        "friction_trials": FULL.friction_trials,
        "fingers": "all",
        "profiles": ",".join(FULL.profiles),
        "friction_levels": ",".join(f"{mu:g}" for mu in FULL.friction_levels),
    }
    for name, value in expected.items():
        assert helps[name].endswith(f"(default: {value})"), (name, helps[name])
    assert FULL.fingers == fingers()  # "all": every registered finger
