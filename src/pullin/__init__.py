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
)
from .model import DimensionalParams, GeneralModel, Params, fate_thresholds

__all__ = [
    "DimensionalParams",
    "Fate",
    "GeneralModel",
    "Orbit",
    "Params",
    "ScanResult",
    "fate_thresholds",
    "map_jacobian",
    "scan",
    "section_orbits",
    "stroboscopic_map",
]
__version__ = "0.1.0"
