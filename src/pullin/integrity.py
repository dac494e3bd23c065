"""Dynamical integrity of a safe basin (Lenci, Rega, Ruzziconi, Younis and co-workers): how
much of phase space is safe, and how far a disturbance can push the state before it leaves.

On a boolean mask over a regular (x, v) grid (axes ``xs`` and ``vs``, rows indexed by v):

* ``gim``: the global integrity measure, the safe area divided by a reference area;
* ``integrity_factor``: the radius of the largest disc inside the safe basin (the largest
  Euclidean distance transform value), divided by a reference radius (``raw`` with none);
* ``lim``: the local integrity measure, the radius of the largest disc centred on a given
  attractor inside its basin.

Distances are exact on the grid: a cell belongs to the basin or not, and the distance of a
safe cell to the complement is the distance to the nearest unsafe cell centre, computed by
SciPy's exact Euclidean distance transform with the grid spacings; the region outside the
grid counts as unsafe (the grid is padded with unsafe cells), so a full mask has a finite
factor set by the domain."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import distance_transform_edt


def _check(mask, xs, vs) -> tuple[np.ndarray, float, float]:
    mask = np.asarray(mask)
    if mask.dtype != bool:
        raise TypeError(f"mask must be boolean, got {mask.dtype}")
    xs, vs = np.asarray(xs, dtype=float), np.asarray(vs, dtype=float)
    if mask.ndim != 2 or mask.shape != (vs.size, xs.size):
        raise ValueError(
            f"mask shape {mask.shape} must be (len(vs), len(xs)) = ({vs.size}, {xs.size})"
        )
    if xs.size < 2 or vs.size < 2:
        raise ValueError("the grid needs at least 2 points per axis")
    dx, dv = np.diff(xs), np.diff(vs)
    if not (
        np.all(dx > 0)
        and np.all(dv > 0)
        and np.allclose(dx, dx[0], rtol=1e-9)
        and np.allclose(dv, dv[0], rtol=1e-9)
    ):
        raise ValueError("xs and vs must be increasing and equally spaced")
    return mask, float(dx[0]), float(dv[0])


def distance_to_unsafe(mask, xs, vs) -> np.ndarray:
    """For each safe cell, the distance from its centre to the nearest unsafe cell centre (the
    outside of the grid is unsafe); 0 on unsafe cells."""
    mask, dx, dv = _check(mask, xs, vs)
    padded = np.pad(mask, 1, constant_values=False)
    return distance_transform_edt(padded, sampling=(dv, dx))[1:-1, 1:-1]


def gim(mask, xs, vs, reference_area: float | None = None) -> float:
    """Safe area (cells x cell area) over ``reference_area`` (default: the grid's area)."""
    mask, dx, dv = _check(mask, xs, vs)
    area = float(mask.sum()) * dx * dv
    ref = mask.size * dx * dv if reference_area is None else float(reference_area)
    if not ref > 0:
        raise ValueError(f"reference_area = {reference_area} must be positive")
    return area / ref


def integrity_factor(mask, xs, vs, reference_radius: float | None = None) -> float:
    """Radius of the largest disc inside the safe basin over ``reference_radius`` (none: the
    raw radius in phase-space units): the largest distance of a safe cell centre to an unsafe
    one, exact on the grid and within one cell spacing of the continuum value."""
    dist = distance_to_unsafe(mask, xs, vs)
    radius = float(dist.max()) if dist.size else 0.0
    if reference_radius is None:
        return radius
    if not reference_radius > 0:
        raise ValueError(f"reference_radius = {reference_radius} must be positive")
    return radius / float(reference_radius)


def lim(mask, xs, vs, attractor, reference_radius: float | None = None) -> float:
    """Radius of the largest disc centred on ``attractor`` (x, v) inside the basin ``mask``
    (the distance from the attractor's cell to the nearest cell outside the basin); 0 if the
    attractor's cell is not in the basin."""
    mask, _, _ = _check(mask, xs, vs)
    xs, vs = np.asarray(xs, dtype=float), np.asarray(vs, dtype=float)
    x, v = attractor
    if not (xs[0] <= x <= xs[-1] and vs[0] <= v <= vs[-1]):
        raise ValueError(f"attractor ({x}, {v}) lies outside the grid")
    i = int(np.argmin(np.abs(vs - v)))
    j = int(np.argmin(np.abs(xs - x)))
    radius = float(distance_to_unsafe(mask, xs, vs)[i, j])
    return radius if reference_radius is None else radius / float(reference_radius)
