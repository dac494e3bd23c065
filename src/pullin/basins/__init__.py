"""Basins of attraction (section 4, Fig. 7): for every initial condition, the attractor it
settles on, or PULL_IN, ESCAPED or UNSETTLED, each told apart. ``capture``: the capture regions
of an attractor, the certificate behind early termination. ``mapper``: the basin mapper."""

from .capture import Attractor, attractor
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
    "discover",
    "find_attractors",
]
