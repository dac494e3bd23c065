"""The package's exceptions, in the bottom layer so that any module can raise or catch them
without importing the layer that raises them."""

from __future__ import annotations


class OrbitNotFound(RuntimeError):
    """Newton's method did not converge to a periodic orbit of the requested minimal period
    (or the orbit asked for does not exist at these parameters)."""


class CudaUnavailable(RuntimeError):
    """backend='cuda' was asked for where numba-cuda or a GPU (or the simulator) is missing:
    the message says what is missing and how to get it."""
