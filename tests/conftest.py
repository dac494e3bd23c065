import os
from pathlib import Path

# numba's cache lives in the project (the Makefile exports the same folder)
os.environ.setdefault("NUMBA_CACHE_DIR", str(Path(__file__).resolve().parents[1] / ".numba_cache"))

import numpy as np
import pytest

from pullin import Params


@pytest.fixture
def paper():
    """Section 4's parameters at omega = 1.3, c = 0."""
    return Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3, c=0.0)


@pytest.fixture
def small_grid():
    """A 30 x 30 grid over Fig. 3's domain (-0.4, 0.55) x (-0.4, 0.4)."""
    return np.meshgrid(np.linspace(-0.4, 0.55, 30), np.linspace(-0.4, 0.4, 30))
