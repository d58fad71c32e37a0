"""pivotspec.mechanics: geometry, kinematics, statics and stability margins of planar pivoting.

A leaf package (imports nothing of pivotspec).  Physics from Shirai et al., "Robust Pivoting"
(ICRA 2022) as specified in model.md; conventions: world x from the wall, y up, signed g = -9.81
(mg < 0), positions relative to B, finger force [f_x; f_y] = R(theta)[-f_nP; f_tP],
D = mu_A A_x - A_y < 0.  SI units throughout.

Formulas evaluate on floats, numpy arrays and Pyomo expressions, except where a docstring says
"float/numpy" (closed forms) or "floats only" (equilibrium-set interval).
"""

from .geometry import (
    ALIGNMENTS,
    COM_WEIGHTINGS,
    Geometry,
    box_geometry,
    finger_height,
    peg_geometry,
    peg_is_valid,
    peg_offsets,
)
from .kinematics import (
    D,
    Positions,
    WorldPositions,
    body_to_world,
    finger_force,
    finger_force_cs,
    finger_moment,
    fk,
    fk_cs,
    fk_world,
    rotate,
    world_positions,
)
from .margins import (
    UNCERTAINTY_KINDS,
    MarginLP,
    Row,
    binding_row,
    cap_active,
    com_margins,
    com_R,
    com_rows,
    finger_margin,
    friction_b,
    friction_margins,
    friction_rows,
    lp1d_max,
    margin_rows,
    mass_b,
    mass_margins,
    mass_rows,
    slacks,
    stationarity,
)
from .statics import (
    EquilibriumResiduals,
    ExplicitEquilibriumResiduals,
    equilibrium_residuals,
    equilibrium_residuals_explicit,
    equilibrium_residuals_pos,
    h_min,
    newton_euler_residuals,
    slip_residuals,
    static_force_family,
    static_force_interval,
    static_forces_at,
)

G = -9.81  # signed gravitational acceleration (m/s^2), model.md 1.2

__all__ = [
    "ALIGNMENTS", "COM_WEIGHTINGS", "G", "Geometry", "box_geometry", "finger_height", "peg_geometry",
    "peg_is_valid", "peg_offsets",
    "D", "Positions", "WorldPositions", "body_to_world", "finger_force", "finger_force_cs", "finger_moment", "fk", "fk_cs",
    "fk_world", "rotate", "world_positions",
    "UNCERTAINTY_KINDS", "MarginLP", "Row", "binding_row", "cap_active", "com_margins", "com_R",
    "com_rows", "finger_margin", "friction_b", "friction_margins", "friction_rows", "lp1d_max", "margin_rows",
    "mass_b", "mass_margins", "mass_rows", "slacks", "stationarity",
    "EquilibriumResiduals", "ExplicitEquilibriumResiduals", "equilibrium_residuals",
    "equilibrium_residuals_explicit", "equilibrium_residuals_pos", "h_min",
    "newton_euler_residuals", "slip_residuals", "static_force_family", "static_force_interval",
    "static_forces_at",
]
