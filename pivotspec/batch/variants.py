"""The variants of a batch: spec files and folders expanded into concrete specs, all validated first.

Nothing runs until every file has been read: a batch with one bad spec stops with every problem
of every file listed (exit 2), not after the good ones have been solved.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from pivotspec.outputfiles import folder_problem
from pivotspec.paths import shipped_profile, unknown_profile
from pivotspec.rundir import run_key
from pivotspec.spec import Spec, SpecError, build_spec, parse_path, sweep_variants
from pivotspec.spec.extends import resolve_extends

SPEC_SUFFIXES = (".yaml", ".yml")


class BatchInputError(Exception):
    """Input a batch cannot run: `problems` holds one line per problem (spec errors as file:line:col: ...)."""

    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__("\n".join(problems))


@dataclass(frozen=True)
class Variant:
    """One concrete spec of a batch and where its run directory goes.

    `swept` maps each sweep field path, as the sweep wrote it, to this variant's resolved value
    (SI); it is empty for a spec without a sweep. `key` is `rundir.run_key`: the same resolved
    spec and profile always give the same run directory `out/key`.
    """

    spec: Spec
    source: Path
    profile: str
    key: str
    swept: dict[str, object] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.spec.name

    def cost(self) -> int:
        """A rough relative cost, only for ordering (longest first): knots, doubled for a bilevel solve."""
        return self.spec.task.horizon * (1 if self.spec.robustness.uncertainty == "none" else 2)


def spec_files(paths: list[Path]) -> tuple[list[Path], list[str]]:
    """The spec files `paths` stand for (a folder: its *.yaml/*.yml files, not its subfolders), and problems."""
    files, problems = [], []
    for path in paths:
        try:
            path.stat()
        except OSError as exc:  # missing, or a name no file system takes (too long, a link loop)
            problems.append(
                f"{path}: {'no such file or folder' if isinstance(exc, FileNotFoundError) else exc.strerror or exc}"
            )
            continue
        except ValueError:  # a NUL byte
            problems.append(f"{path}: not a file name (it holds a NUL byte)")
            continue
        if path.is_dir():
            found = sorted(p for p in path.iterdir() if p.suffix in SPEC_SUFFIXES and p.is_file())
            if not found:
                problems.append(
                    f"{path}: no spec files (*.yaml) in this folder (subfolders, such as bases, are not searched)"
                )
            files.extend(found)
        elif path.is_file():
            files.append(path)
        else:  # it exists (stat above): a FIFO, a device, a socket
            problems.append(f"{path}: neither a spec file nor a folder")
    return list(dict.fromkeys(p.resolve() for p in files)), problems


def _value_at(data, path: tuple):
    for part in path:
        data = data[part]
    return data


def _file_variants(path: Path) -> list[tuple[Spec, dict[str, object]]]:
    """Every concrete spec of one file with its swept values; raises SpecError listing all issues."""
    doc = resolve_extends(path)
    spec = build_spec(doc)
    if not spec.sweep:
        return [(spec, {})]
    variants = sweep_variants(doc)
    return [(v, {key: _value_at(v.model_dump(mode="json"), parse_path(key)) for key in spec.sweep}) for v in variants]


def _profile_problem(source: Path, name: str) -> str | None:
    """A spec's `solver` that names no profile in solvers/ (read by the workers, checked here first)."""
    if shipped_profile(name) is not None:
        return None
    return f"{source}: solver: {unknown_profile(name)}"


def load_variants(paths: list[Path]) -> tuple[list[Variant], list[str]]:
    """All variants of `paths`, in the order given, and notes (a variant given twice runs once).

    Raises `BatchInputError` with every problem of every file (spec errors, unknown profiles,
    missing files, folders without specs) before anything runs.
    """
    files, problems = spec_files(paths)
    variants: dict[str, Variant] = {}
    notes = []
    for path in files:
        try:
            found = _file_variants(path)
        except SpecError as exc:
            problems.extend(str(issue) for issue in exc.issues)
            continue
        for spec, swept in found:
            bad = _profile_problem(path, spec.solver)
            if bad:
                problems.append(bad)
                continue
            variant = Variant(spec, path, spec.solver, run_key(spec, spec.solver), swept)
            if variant.key in variants:
                notes.append(f"{path}: {spec.name} is the same run as in {variants[variant.key].source}; it runs once")
                continue
            variants[variant.key] = variant
    if problems:
        raise BatchInputError(list(dict.fromkeys(problems)))
    return list(variants.values()), notes


def check_writable(out: Path) -> None:
    """Refuse a batch folder that cannot be created or written, without creating anything."""
    problem = folder_problem(out)
    if problem:
        raise BatchInputError([f"--out {out}: {problem}"])
