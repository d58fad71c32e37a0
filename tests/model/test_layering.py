"""Lazy, layered imports and an installed (not editable) package (issue 8, items 5 and 7)."""

from __future__ import annotations

import ast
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
    done = subprocess.run(
        [sys.executable, "-X", "importtime", *args], check=False, capture_output=True, text=True, cwd=cwd, timeout=300
    )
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
    modules = imported_modules(
        ["-m", "pivotspec", "compile-solve", "specs/peg2-benchmark.yaml", "--no-check", "--out", str(tmp_path)]
    )
    top = top_level(modules)
    assert "cvxpy" not in top and {"pyomo", "casadi"} <= top
    # pyomo.core and the one MPEC plugin used, not pyomo.environ, which loads every Pyomo package (issue 15)
    assert "pyomo.mpec.plugins.mpec1" in modules
    assert not {"pyomo.environ", "pyomo.dae", "pyomo.contrib.appsi", "pyomo.contrib.solver"} & modules


def test_compile_solve_with_check_imports_no_scipy_stats(tmp_path):
    # Pyomo's post-import hook on SciPy would load scipy.stats, .spatial and .integrate with CVXPY's
    # SciPy: 170 modules the check never uses (issue 15)
    modules = imported_modules(
        ["-m", "pivotspec", "compile-solve", "specs/peg2-benchmark.yaml", "--no-figures", "--out", str(tmp_path)]
    )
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
    "print(json.dumps([[t.name, t.true_mass, [run_key(s, s.solver) for s in t.specs]] for t in "
    "default_targets(FULL)]))\n"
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
    install = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(python),
            "install",
            "-q",
            "--no-deps",
            "--force-reinstall",
            str(wheel),
        ],
        check=False,
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert install.returncode == 0, install.stderr[-2000:]
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    where = subprocess.run(
        [str(python), "-c", "import pivotspec, pivotspec.paths as p; print(pivotspec.__file__); print(p.PROFILE_DIR)"],
        check=False,
        capture_output=True,
        text=True,
        cwd=elsewhere,
        env=env,
        timeout=60,
    )
    assert where.returncode == 0, where.stderr[-2000:]
    package_file, profile_dir = where.stdout.split()
    assert str(site) in package_file and Path(profile_dir, "pivoting.yaml").is_file()
    # the study's default sweeps and the bases they extend ship too, and expand to the repository's specs
    study = subprocess.run(
        [str(python), "-c", DEFAULT_STUDY],
        check=False,
        capture_output=True,
        text=True,
        cwd=elsewhere,
        env=env,
        timeout=120,
    )
    assert study.returncode == 0, study.stderr[-2000:]
    sweep_dir, installed = study.stdout.split("\n", 1)
    assert str(site) in sweep_dir
    assert json.loads(installed) == json.loads(_run(["-c", DEFAULT_STUDY]).split("\n", 1)[1])
    run = subprocess.run(
        [str(python), "-m", "pivotspec", "compile-solve", str(ROOT / "specs/peg2-bilevel-mass.yaml"), "--out", "runs"],
        check=False,
        capture_output=True,
        text=True,
        cwd=elsewhere,
        env=env,
        timeout=600,
    )
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "check: certified" in run.stdout
    assert len(list((elsewhere / "runs").glob("peg2-bilevel-mass-*/plan.json"))) == 1


# ---- the direction of pivotspec's own imports, against the table of docs/architecture.md ----

PACKAGE = ROOT / "pivotspec"
ARCHITECTURE = ROOT / "docs" / "architecture.md"
EVERYTHING_ABOVE = "everything above"


def _unit(name: str) -> str:
    """The row a file or a dotted module of pivotspec belongs to: its top folder (`spec/`) or its
    top-level module (`api.py`); `pivotspec` itself, or a name defined in it, is `__init__.py`."""
    top = name.split(".")[1] if "." in name else ""
    if (PACKAGE / top).is_dir():
        return f"{top}/"
    if (PACKAGE / f"{top}.py").is_file():
        return f"{top}.py"
    return "__init__.py"


def documented_order(text: str) -> dict[str, set[str]]:
    """Row -> the rows it may import, from the table whose header has "imports of pivotspec", in
    the table's order; raises if a row may import a row that is not above it."""
    rows: dict[str, set[str]] = {}
    lines = iter(text.splitlines())
    for line in lines:
        if line.startswith("|") and "imports of pivotspec" in line:
            header = [c.strip() for c in line.strip("|").split("|")]
            column = header.index("imports of pivotspec")
            next(lines)  # the |---| line
            break
    else:
        raise AssertionError("docs/architecture.md has no table with an 'imports of pivotspec' column")
    for line in lines:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        (name,) = re.findall(r"`([\w.]+/?)`", cells[0])
        listed = re.sub(r"\([^)]*\)", "", cells[column])  # a note in parentheses says why, and names no row
        allowed = set(rows) if listed.strip().startswith(EVERYTHING_ABOVE) else set(re.findall(r"`([\w.]+/?)`", listed))
        below = allowed - set(rows)
        assert not below, f"the row {name} may import {sorted(below)}, which is not above it"
        rows[name] = allowed
    return rows


def own_imports(path: Path) -> list[tuple[str, int]]:
    """(row, line) of every import of pivotspec's own in a module, at any depth of its code:
    module level, inside functions, under `if TYPE_CHECKING:`, and `import_module("pivotspec...")`."""
    package = path.relative_to(ROOT).parts[:-1]  # e.g. ("pivotspec", "solve")
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else ()
            module = ".".join([*base, node.module] if node.module else base)
            # `from pivotspec import api` imports the package's module `api`
            names = [f"{module}.{a.name}" for a in node.names] if module == "pivotspec" else [module]
        elif (
            isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", None)) == "import_module"
        ):
            names = [a.value for a in node.args[:1] if isinstance(a, ast.Constant) and isinstance(a.value, str)]
        else:
            continue
        found += [(_unit(n), node.lineno) for n in names if n == "pivotspec" or n.startswith("pivotspec.")]
    return found


def upward_edges(order: dict[str, set[str]]) -> list[str]:
    """Every import of a module of pivotspec that its row does not allow, as `file:line -> row`."""
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        source = _unit("pivotspec." + ".".join(path.relative_to(PACKAGE).with_suffix("").parts))
        for target, line in own_imports(path):
            if target != source and target not in order.get(source, set()):
                bad.append(f"{path.relative_to(ROOT)}:{line} ({source}) -> {target}")
    return bad


def test_every_module_of_the_package_has_a_row_in_the_documented_order():
    rows = documented_order(ARCHITECTURE.read_text())
    units = {
        _unit("pivotspec." + ".".join(p.relative_to(PACKAGE).with_suffix("").parts)) for p in PACKAGE.rglob("*.py")
    }
    assert units <= set(rows), f"no row in docs/architecture.md for {sorted(units - set(rows))}"
    assert set(rows) <= units, f"rows for no module of pivotspec: {sorted(set(rows) - units)}"


def test_pivotspec_imports_only_what_the_documented_order_allows():
    assert upward_edges(documented_order(ARCHITECTURE.read_text())) == []


def test_the_walk_sees_deferred_and_type_checking_imports(tmp_path, monkeypatch):
    """The walker is the test's eyes: an import inside a function, under TYPE_CHECKING, relative
    or through import_module is an edge, and one the order forbids is reported with its line."""
    module = tmp_path / "pivotspec" / "spec" / "probe.py"
    module.parent.mkdir(parents=True)
    module.write_text("from typing import TYPE_CHECKING\n"
                      "from . import models\n"
                      "if TYPE_CHECKING:\n    from ..model import Problem\n"
                      "def f():\n    from pivotspec.compile import joint\n"
                      "    import_module('pivotspec.check')\n")  # fmt: skip
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    assert sorted(own_imports(module), key=lambda edge: edge[1]) == [
        ("spec/", 2),
        ("model/", 4),
        ("compile/", 6),
        ("check/", 7),
    ]


def test_an_edge_the_order_does_not_list_is_reported():
    order = documented_order(ARCHITECTURE.read_text())
    order["solve/"] = order["solve/"] - {"spec/"}  # as if the profiles' YAML reader were not documented
    bad = upward_edges(order)
    assert bad and all(e.startswith("pivotspec/solve/profiles.py:") and e.endswith("(solve/) -> spec/") for e in bad), (
        bad
    )


def test_an_order_that_lists_a_row_below_is_refused():
    table = ("| folder or module | owns | imports of pivotspec |\n| --- | --- | --- |\n"
             "| `mechanics/` | physics | nothing |\n| `spec/` | the language | `mechanics/`, `model/` (a loop) |\n"
             "| `model/` | the problem | `spec/`, `mechanics/` |\n")  # fmt: skip
    with pytest.raises(AssertionError, match=r"spec/ may import \['model/'\]"):
        documented_order(table)


def test_import_pivotspec_and_its_api_names_load_no_heavy_package():
    """`import pivotspec as ps` and looking up its API's names (not calling them) load no solver,
    simulator or plotting library: they come with the call that needs them (PEP 562, pivotspec/__init__.py)."""
    heavy = {*HEAVY, "pybullet", "matplotlib"}
    assert not imported(["-c", "import pivotspec"]) & heavy
    assert (
        not imported(
            [
                "-c",
                (
                    "import pivotspec as ps; ps.load_spec, ps.solve, ps.check, ps.replay, ps.batch, ps.report, "
                    "ps.Run, ps.Plan"
                ),
            ]
        )
        & heavy
    )
