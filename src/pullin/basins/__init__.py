"""Basins of attraction (section 4, Fig. 7): for every initial condition, the attractor it
settles on, or PULL_IN, ESCAPED or UNSETTLED, each told apart. ``capture``: the capture regions
of an attractor (sampled, not proved), behind early termination, and the check that two
attractors' regions are disjoint. ``mapper``: the basin mapper."""

from .capture import Attractor, attractor, check_disjoint
from .mapper import (
    OUTCOMES,
    AttractorMapper,
    BasinResult,
    discover,
    find_attractors,
)

__all__ = [
    "OUTCOMES",
    "Attractor",
    "AttractorMapper",
    "BasinResult",
    "attractor",
    "check_disjoint",
    "discover",
    "find_attractors",
]
