"""Backend ``nl``: Pyomo's NL writer -> ``casadi.NlpBuilder.import_nl`` (no AMPL executable).

The writer's presolve and scaling are kept (they make the NLP smaller and better conditioned);
its ``info`` object says where every variable and row went, so nothing is mapped by declaration
order.
"""

from __future__ import annotations

import io
import os
import tempfile

import casadi as ca
import numpy as np
import pyomo.core as pe
from pyomo.repn.plugins.nl_writer import NLWriter

from .nlp import CasadiNLP
from .reformulation import MPECReformulation, refuse_untransformed


def write_nl(model: pe.Block):
    """The model as NL text plus the writer's info (variables, rows, eliminations, scaling)."""
    refuse_untransformed(model)
    stream = io.StringIO()
    info = NLWriter().write(model, stream, symbolic_solver_labels=False, linear_presolve=True, scale_model=True)
    return stream.getvalue(), info


def strip_nl(text: str) -> str:
    """Drop ``#`` comments and suffix (``S``) segments, which ``import_nl`` rejects."""
    out: list[str] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i].split("#", 1)[0].rstrip()
        if line.startswith("S"):
            # "S<kind> <count> <name>" is followed by <count> "index value" lines.
            i += 1 + int(line.split()[1])
            continue
        out.append(line)
        i += 1
    return "\n".join(out) + "\n"


def import_nl(text: str) -> ca.NlpBuilder:
    """Parse NL text with CasADi (it reads files only, so go through a temporary one)."""
    fd, path = tempfile.mkstemp(suffix=".nl", prefix="pivotspec-")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        builder = ca.NlpBuilder()
        builder.import_nl(path, {})
        return builder
    finally:
        os.unlink(path)


def compile_nl(reform: MPECReformulation, eps_written: float) -> CasadiNLP:
    """The clone of ``reform`` (product rows at ``eps_written``) as a CasADi NLP via NL."""
    text, info = write_nl(reform.clone)
    builder = import_nl(strip_nl(text))
    if len(builder.x) != len(info.variables) or len(builder.g) != len(info.constraints):
        raise RuntimeError(
            f"import_nl read {len(builder.x)} variables / {len(builder.g)} rows, the writer "
            f"wrote {len(info.variables)} / {len(info.constraints)}"
        )
    scaling = info.scaling
    sense = 1
    if info.objectives and info.objectives[0].sense == pe.maximize:
        sense = -1  # import_nl hands back -f for a maximisation
    nlp = CasadiNLP(
        backend="nl",
        x=ca.vertcat(*builder.x) if builder.x else ca.SX(0, 1),
        f=builder.f if info.objectives else ca.SX(0),
        g=ca.vertcat(*builder.g) if builder.g else ca.SX(0, 1),
        lbx=np.array(builder.x_lb, float),
        ubx=np.array(builder.x_ub, float),
        lbg=np.array(builder.g_lb, float),
        ubg=np.array(builder.g_ub, float),
        variables=list(info.variables),
        constraints=list(info.constraints),
        sense=sense,
        obj_scale=float(scaling.objectives[0]) if scaling and scaling.objectives else 1.0,
        var_scale=np.array(scaling.variables, float) if scaling else None,
        con_scale=np.array(scaling.constraints, float) if scaling else None,
        eliminated=list(info.eliminated_vars),
    )
    nlp.locate_product_rows(reform.product_rows, eps_written)
    return nlp
