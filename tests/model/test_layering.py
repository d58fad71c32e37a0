"""Lazy, layered imports and an installed (not editable) package (issue 8, items 5 and 7)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("pyomo", "casadi", "cvxpy")


def imported_modules(args: list[str], cwd: Path = ROOT) -> set[str]:
    """Modules (dotted names) a fresh interpreter imports to run `python -X importtime ARGS`."""
    done = subprocess.run([sys.executable, "-X", "importtime", *args], check=False, capture_output=True, text=True, cwd=cwd, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    return {m.group(1) for m in re.finditer(r"\|\s+([\w.]+)\s*$", done.stderr, re.MULTILINE)}


def top_level(modules: set[str]) -> set[str]:
    """The top-level packages of dotted module names."""
    return {name.split(".")[0] for name in modules}


def imported(args: list[str], cwd: Path = ROOT) -> set[str]:
    """Top-level modules a fresh interpreter imports to run `python -X importtime ARGS`."""
    return top_level(imported_modules(args, cwd))


def test_the_model_imports_no_solver():
    assert not imported(["-c", "import pivotspec.model"]) & set(HEAVY)


def test_the_checker_imports_no_compiler():
    assert not imported(["-c", "import pivotspec.check"]) & {"pyomo", "casadi"}


@pytest.mark.parametrize("command", [["--help"], ["validate", "specs/gear1-bilevel-mass.yaml"],
                                     ["show", "specs/gear1-bilevel-mass.yaml"], ["schema"]])  # fmt: skip
def test_spec_commands_import_no_solver(command):
    assert not imported(["-m", "pivotspec", *command]) & set(HEAVY)


def test_compile_solve_without_check_imports_no_cvxpy(tmp_path):
    modules = imported_modules(["-m", "pivotspec", "compile-solve", "specs/peg2-benchmark.yaml", "--no-check", "--out", str(tmp_path)])
    top = top_level(modules)
    assert "cvxpy" not in top and {"pyomo", "casadi"} <= top
    # pyomo.core and the one MPEC plugin used, not pyomo.environ, which loads every Pyomo package (issue 15)
    assert "pyomo.mpec.plugins.mpec1" in modules
    assert not {"pyomo.environ", "pyomo.dae", "pyomo.contrib.appsi", "pyomo.contrib.solver"} & modules


def test_compile_solve_with_check_imports_no_scipy_stats(tmp_path):
    # Pyomo's post-import hook on SciPy would load scipy.stats, .spatial and .integrate with CVXPY's
    # SciPy: 170 modules the check never uses (issue 15)
    modules = imported_modules(["-m", "pivotspec", "compile-solve", "specs/peg2-benchmark.yaml", "--no-figures", "--out", str(tmp_path)])
    assert {"cvxpy", "pyomo"} <= top_level(modules)
    assert not {"scipy.stats", "scipy.spatial", "scipy.integrate"} & modules


def test_pyomo_still_gets_scipy_stats_when_it_asks_after_the_check():
    code = (
        "import sys, pyomo.core, pivotspec.check\n"
        "assert 'scipy.stats' not in sys.modules\n"
        "from pyomo.common.dependencies import scipy, scipy_available\n"
        "assert scipy_available and scipy.stats.norm.cdf(0.0) == 0.5\n"
    )
    done = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]


#: prints where the default study's sweeps are and, as JSON, every target with the run keys of its specs
DEFAULT_STUDY = (
    "import json\n"
    "from pivotspec.rundir import run_key\n"
    "from pivotspec.study import FULL, SWEEP_DIR, default_targets\n"
    "print(SWEEP_DIR)\n"
    "print(json.dumps([[t.name, t.true_mass, [run_key(s, s.solver) for s in t.specs]] for t in default_targets(FULL)]))\n"
)


def _run(args: list[str]) -> str:
    """stdout of this venv's python running ARGS in the repository."""
    done = subprocess.run([sys.executable, *args], check=False, capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def test_a_non_editable_install_runs_compile_solve_from_another_folder(tmp_path):
    """Build the wheel, install it (no deps: they come from this venv) into a scratch venv whose
    path sees this venv's packages but not its editable pivotspec, and solve a shipped spec from
    a folder that is not the repository: the solver profiles must ship inside the package, and so
    must the study's default sweeps, expanding to the same specs as the repository's."""
    wheels = tmp_path / "wheels"
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(wheels), str(ROOT)],
                           check=False, capture_output=True, text=True, timeout=600)  # fmt: skip
    assert build.returncode == 0, build.stderr[-2000:]
    (wheel,) = wheels.glob("pivotspec-*.whl")
    scratch = tmp_path / "venv"
    venv.create(scratch, with_pip=False)
    site = next(scratch.glob("lib/python*/site-packages"))
    ours = next(Path(sys.prefix).glob("lib/python*/site-packages"))
    (site / "deps.pth").write_text(f"{ours}\n")  # a plain path line: the editable install's own .pth is not run
    python = scratch / "bin" / "python"
    env = {**os.environ, "PYTHONPATH": ""}  # nothing but the scratch venv and its deps.pth
    # --force-reinstall: through deps.pth pip also sees this venv's editable pivotspec of the same version
    install = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps",
                              "--force-reinstall", str(wheel)], check=False, capture_output=True, text=True, env=env, timeout=600)  # fmt: skip
    assert install.returncode == 0, install.stderr[-2000:]
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    where = subprocess.run([str(python), "-c", "import pivotspec, pivotspec.paths as p; print(pivotspec.__file__); print(p.PROFILE_DIR)"],
                           check=False, capture_output=True, text=True, cwd=elsewhere, env=env, timeout=60)  # fmt: skip
    assert where.returncode == 0, where.stderr[-2000:]
    package_file, profile_dir = where.stdout.split()
    assert str(site) in package_file and Path(profile_dir, "pivoting.yaml").is_file()
    # the study's default sweeps and the bases they extend ship too, and expand to the repository's specs
    study = subprocess.run([str(python), "-c", DEFAULT_STUDY], check=False, capture_output=True, text=True, cwd=elsewhere, env=env, timeout=120)
    assert study.returncode == 0, study.stderr[-2000:]
    sweep_dir, installed = study.stdout.split("\n", 1)
    assert str(site) in sweep_dir
    assert json.loads(installed) == json.loads(_run(["-c", DEFAULT_STUDY]).split("\n", 1)[1])
    run = subprocess.run([str(python), "-m", "pivotspec", "compile-solve", str(ROOT / "specs/peg2-bilevel-mass.yaml"), "--out", "runs"],
                         check=False, capture_output=True, text=True, cwd=elsewhere, env=env, timeout=600)  # fmt: skip
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "check: certified" in run.stdout
    assert len(list((elsewhere / "runs").glob("peg2-bilevel-mass-*/plan.json"))) == 1


def _pivotspec_imports(path: Path) -> set[str]:
    """The pivotspec packages a module imports (at any depth of its code), by their top folder."""
    import ast

    tree = ast.parse(path.read_text())
    package = path.relative_to(ROOT).parts[:-1]  # e.g. ("pivotspec", "solve")
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else ()
            module = ".".join([*base, node.module] if node.module else base)
            # `from pivotspec import api` imports the package's module `api`
            names = [f"{module}.{a.name}" for a in node.names] if module == "pivotspec" else [module]
        else:
            continue
        found |= {n.split(".")[1] if n.count(".") else "" for n in names if n.startswith("pivotspec")} - {""}
    return found


#: what each lower layer may never import: nothing below calls up into the pipeline or api (issue 27)
NEVER = {"compile": {"solve", "pipeline", "api", "check", "replay", "batch", "study", "cli"},
         "solve": {"pipeline", "api", "check", "replay", "batch", "study", "cli"},
         "pipeline": {"api", "check", "replay", "batch", "study", "cli", "report"}}  # fmt: skip


@pytest.mark.parametrize("layer", sorted(NEVER))
def test_no_lower_layer_imports_up(layer):
    bad = {str(p.relative_to(ROOT)): sorted(_pivotspec_imports(p) & NEVER[layer]) for p in sorted((ROOT / "pivotspec" / layer).glob("*.py"))}
    assert not {k: v for k, v in bad.items() if v}
