"""pullin: periodic orbits, pull-in and basins of a forced graphene MEMS actuator.

A reproduction of Kadyrov, Kashkynbayev, Skrzypacz, Kaloudis and Bountis, "Periodic solutions
and the avoidance of pull-in instability in non-autonomous micro-electro-mechanical systems".
"""

from .integrate import (
    Fate,
    Orbit,
    ScanResult,
    map_jacobian,
    scan,
    section_orbits,
    stroboscopic_map,
    trajectory,
)
from .model import DimensionalParams, GeneralModel, Params, fate_thresholds
from .orbits import OrbitNotFound, PeriodicOrbit, critical_damping, find_orbit

__all__ = [
    "DimensionalParams",
    "Fate",
    "GeneralModel",
    "Orbit",
    "OrbitNotFound",
    "Params",
    "PeriodicOrbit",
    "ScanResult",
    "critical_damping",
    "fate_thresholds",
    "find_orbit",
    "map_jacobian",
    "scan",
    "section_orbits",
    "stroboscopic_map",
    "trajectory",
]
__version__ = "0.1.0"
