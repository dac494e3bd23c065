"""Flows, stroboscopic maps and ensembles of the model (paper eq. 4.1).

``schemes``: the splitting schemes and their one-period tables (why a conformally symplectic
splitting, and not RK4). ``_kernels`` (private): the numba
kernels; ``_cuda`` (private): the same arithmetic on a GPU. ``ensemble``: ``scan``,
``section_orbits`` and their driver ``run_ensemble`` with its per-chunk hook. ``flow``: one
trajectory at a time, ``map_jacobian`` and ``trajectory``.
"""

from ..errors import CudaUnavailable
from .ensemble import (
    ChunkHook,
    EnsembleState,
    Orbit,
    ScanResult,
    run_ensemble,
    scan,
    section_orbits,
    stroboscopic_map,
)
from .flow import MapJacobian, Trajectory, map_jacobian, trajectory
from .schemes import (
    DEFAULT_SCHEME,
    DEFAULT_STEPS_PER_PERIOD,
    SCHEME_ORDER,
    SCHEMES,
    Tables,
    tables,
)

__all__ = [
    "DEFAULT_SCHEME",
    "DEFAULT_STEPS_PER_PERIOD",
    "SCHEMES",
    "SCHEME_ORDER",
    "ChunkHook",
    "CudaUnavailable",
    "EnsembleState",
    "MapJacobian",
    "Orbit",
    "ScanResult",
    "Tables",
    "Trajectory",
    "map_jacobian",
    "run_ensemble",
    "scan",
    "section_orbits",
    "stroboscopic_map",
    "tables",
    "trajectory",
]
