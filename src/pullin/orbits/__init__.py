"""Periodic orbits of the stroboscopic map P (section 4): an nT-periodic solution of eq. (4.1)
is a fixed point of P^n.

``floquet``: stability from tr DP^n and the exact det DP^n = exp(-c n T). ``shooting``:
``find_orbit`` (multiple-shooting Newton), ``central_orbit``, ``recurrence_period``.
``symmetric``: every symmetric orbit of the reversible c = 0 map by 1-d root finding.
``continuation``: branches in c or omega, their folds, ``critical_damping`` (c*),
``step_converged`` (a fold at N, 2N and 4N), ``fold_curve``, ``follow``. ``damping``: section
4's table of c*, the paper's procedure and the confirmation by simulation.
"""

from .continuation import (
    CONTINUATION_PARAMETERS,
    Branch,
    Fold,
    FoldCurve,
    SteppedFold,
    continue_orbit,
    critical_damping,
    fold_curve,
    follow,
    locate_fold,
    step_converged,
)
from .damping import (
    DampingThreshold,
    FoldCheck,
    PeriodStudy,
    Procedure,
    confirm_fold,
    damping_grid,
    damping_threshold,
    damping_vs_period,
    procedure_damping,
)
from .floquet import OrbitKind, classify, multipliers, rotation_number
from .shooting import (
    OrbitNotFound,
    PeriodicOrbit,
    central_orbit,
    equilibrium_guesses,
    find_orbit,
    find_orbits,
    recurrence_period,
    same_orbit,
)
from .symmetric import symmetric_orbits

__all__ = [
    "CONTINUATION_PARAMETERS",
    "Branch",
    "DampingThreshold",
    "Fold",
    "FoldCheck",
    "FoldCurve",
    "OrbitKind",
    "OrbitNotFound",
    "PeriodStudy",
    "PeriodicOrbit",
    "Procedure",
    "SteppedFold",
    "central_orbit",
    "classify",
    "confirm_fold",
    "continue_orbit",
    "critical_damping",
    "damping_grid",
    "damping_threshold",
    "damping_vs_period",
    "equilibrium_guesses",
    "find_orbit",
    "find_orbits",
    "fold_curve",
    "follow",
    "locate_fold",
    "multipliers",
    "procedure_damping",
    "recurrence_period",
    "rotation_number",
    "same_orbit",
    "step_converged",
    "symmetric_orbits",
]
