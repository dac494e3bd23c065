"""Capture regions of an attractor, the sampled test behind early termination: around each
point z_k of a stable nT orbit a *capture ellipse* E_k = {z : |B_k^-1 (z - z_k)| <= r} in the
coordinates B_k in which DP^n(z_k) is a scaled rotation (focus) or diagonal (node), so that the
linear part contracts by |mu| < 1 in that norm; r is the largest radius (halving from
``CAPTURE_START``) for which P^n maps every sample of the ellipse (3 rings, at r, r/2 and r/10,
of ``samples`` = 32 points) into the ellipse shrunk by (1 + |mu|)/2. Second stage: the largest
outer radius R (halving from ``OUTER_START``) such that every sample of the outer ellipse (4
rings, at R, 3R/4, R/2 and R/4, of ``OUTER_SAMPLES`` = 48 points) reaches the core of an inner
one; a trajectory that enters the outer ellipse is labelled there, some 2000 periods earlier at
section 4's c = 1e-3. Both checks are sampled, not proved: there is no interval enclosure of P^n
between the samples and no bound on the nonlinear remainder inside the inner ellipse
(tests/test_basins.py maps other random points of both). The outer regions of different
attractors are checked to be disjoint (``check_disjoint``, exact for ellipses up to rounding), so
no start can be claimed by two attractors."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..fates import Fate
from ..integrate.ensemble import EnsembleState, run_ensemble, scan
from ..integrate.flow import map_jacobian
from ..orbits.shooting import (
    PeriodicOrbit,
)

CAPTURE_START = 0.05  # first capture radius tried (in the ellipse's own coordinates)
OUTER_START = 0.2  # first radius of the outer capture region tried
OUTER_SAMPLES = 48  # points per circle of the outer region's check (four circles)

FIRST_ATTRACTOR = 3  # hook codes 3 .. mark attractors; pull-in and escape keep their Fate codes


@dataclass(frozen=True)
class Attractor:
    """A stable nT orbit with a capture ellipse around each of its points: ``centres`` (n, 2),
    ``inverse`` (n, 2, 2) maps z - centre to the ellipse's coordinates, ``radius`` r,
    ``contraction`` the factor by which P^n shrinks the ellipse. ``outer_radius`` R >= r is
    the second stage: every sampled start of the ellipse of radius R (rings at R, 3R/4, R/2,
    R/4) reaches the inner ellipse's core (radius r/2) within ``entry_periods`` periods, so a
    trajectory is labelled as soon as it enters the outer ellipse. Both radii rest on samples
    (module docstring)."""

    name: str
    orbit: PeriodicOrbit
    centres: np.ndarray
    inverse: np.ndarray
    radius: float
    contraction: float
    outer_radius: float
    entry_periods: int


def _adapted_basis(jac: np.ndarray) -> np.ndarray:
    """Columns B with B^-1 J B a scaled rotation (complex multipliers) or diagonal (real)."""
    mu, vec = np.linalg.eig(jac)
    if abs(mu[0].imag) > 1e-14:
        return np.column_stack([vec[:, 0].real, vec[:, 0].imag])
    return vec.real


def attractor(name: str, orbit: PeriodicOrbit, *, samples: int = 32) -> Attractor:
    """Build the capture ellipses of a stable orbit (raises ValueError if it is not stable or
    no radius down to 1e-7 passes the sampled contraction check).

    Parameters
    ----------
    name : str
        The label it gives its basin.
    orbit : PeriodicOrbit
        A stable orbit at c > 0.
    samples : int
        Points per ring of the contraction check (three rings: at r, r/2, r/10).

    Returns
    -------
    Attractor
        The orbit with its capture ellipses.
    """
    if not orbit.stable or orbit.params.c <= 0:
        raise ValueError(f"{name}: a capture region needs an attracting orbit (c > 0, |mu| < 1)")
    n, params, N, scheme = orbit.period, orbit.params, orbit.steps_per_period, orbit.scheme
    mu_abs = float(np.abs(orbit.multipliers).max())
    q = 0.5 * (1.0 + mu_abs)
    centres = orbit.points.copy()
    bases = []
    for k in range(n):
        m = map_jacobian(params, centres[k][0], centres[k][1], n, steps_per_period=N, scheme=scheme)
        bases.append(_adapted_basis(m.jacobian))
    inverse = np.array([np.linalg.inv(b) for b in bases])
    angles = np.linspace(0.0, 2 * math.pi, samples, endpoint=False)
    unit = np.column_stack([np.cos(angles), np.sin(angles)])
    r = CAPTURE_START
    while r > 1e-7:
        ok = True
        for k in range(n):
            for scale in (1.0, 0.5, 0.1):
                w = r * scale * unit
                z = centres[k] + w @ bases[k].T
                img = scan(params, z[:, 0], z[:, 1], n, steps_per_period=N, scheme=scheme)
                if np.any(img.fate != Fate.BOUNDED):
                    ok = False
                    break
                image = (np.column_stack([img.x, img.v]) - centres[k]) @ inverse[k].T
                if np.any(np.hypot(*image.T) > q * r * scale):
                    ok = False
                    break
            if not ok:
                break
        if ok:
            R, entry = _outer_region(orbit, centres, bases, inverse, r)
            return Attractor(name, orbit, centres, inverse, r, q, R, entry)
        r *= 0.5
    raise ValueError(f"{name}: no capture radius down to 1e-7 passes the contraction check")


class _Left(Exception):
    """A sample of the outer region pulled in or escaped: the region is too large."""


def _outer_region(orbit: PeriodicOrbit, centres, bases, inverse, r: float) -> tuple[float, int]:
    """The largest R (halving from OUTER_START, at least r) such that every sampled start of
    the ellipses of radius R reaches the core (radius r/2) of one of the orbit's inner
    ellipses, staying bounded, within twice the periods the linear contraction |mu| needs for
    that (plus 100 n); and the periods that took. A sampled check, like the inner contraction
    check: OUTER_SAMPLES points on each ring. Entry is checked every 100 n periods: a sample in
    the core stays there (the inner ellipses map into themselves at radius r/2 too)."""
    params, N, scheme, n = orbit.params, orbit.steps_per_period, orbit.scheme, orbit.period
    mu = float(np.abs(orbit.multipliers).max())
    angles = np.linspace(0.0, 2 * math.pi, OUTER_SAMPLES, endpoint=False)
    unit = np.column_stack([np.cos(angles), np.sin(angles)])
    R = OUTER_START
    while R > r:
        rings = np.concatenate([R * s * unit for s in (1.0, 0.75, 0.5, 0.25)])
        starts = np.concatenate([c + rings @ b.T for c, b in zip(centres, bases, strict=True)])
        entered = np.full(starts.shape[0], -1)
        horizon = n * int(2 * math.log(2 * R / r) / -math.log(mu) + 100)

        def core(state: EnsembleState, entered=entered) -> None:
            if np.any((state.fate == Fate.PULL_IN) | (state.fate == Fate.ESCAPED)):
                raise _Left
            alive = np.flatnonzero((state.fate == 0) & (entered < 0))
            z = np.column_stack([state.x[alive], state.v[alive]])
            inside = np.zeros(alive.size, dtype=bool)
            for c, inv in zip(centres, inverse, strict=True):
                inside |= np.hypot(*((z - c) @ inv.T).T) <= 0.5 * r
            entered[alive[inside]] = state.done
            state.fate[alive[inside]] = FIRST_ATTRACTOR  # done with it

        try:
            res = run_ensemble(
                params,
                starts[:, 0],
                starts[:, 1],
                horizon,
                steps_per_period=N,
                scheme=scheme,
                chunk=100 * n,
                hook=core,
                progress=False,
            )
            if np.all(entered >= 0) and np.all(res.fate == FIRST_ATTRACTOR):
                return R, int(entered.max())
        except _Left:
            pass
        R *= 0.5
    return r, 0


def ellipse_gap(centre, inverse, radius, other_centre, other_inverse, other_radius) -> float:
    """min over z of the ellipse {|inverse (z - centre)| <= radius} of |other_inverse (z -
    other_centre)| / other_radius: the two ellipses meet iff it is <= 1. Exact up to rounding:
    in the first ellipse's unit disc u the objective is |d + M u|, a convex quadratic, whose
    minimum on the disc is at u = -M^-1 d if that lies inside, else on the circle, where
    (M^T M + lam I) u = -M^T d with lam > 0 the root of |u(lam)| = 1 (the trust-region secular
    equation; |u(lam)| falls strictly from |M^-1 d| > 1 at lam = 0 to below 1 at lam = |M^T d|)."""
    A1, A2 = np.asarray(inverse, dtype=float), np.asarray(other_inverse, dtype=float)
    M = (radius / other_radius) * A2 @ np.linalg.inv(A1)
    d = A2 @ (np.asarray(centre, dtype=float) - np.asarray(other_centre, dtype=float))
    d = d / other_radius
    if math.hypot(*np.linalg.solve(M, d)) <= 1.0:
        return 0.0  # the other ellipse's centre lies inside this one
    s, Q = np.linalg.eigh(M.T @ M)
    g = Q.T @ (M.T @ d)

    def excess(lam: float) -> float:
        return math.hypot(*(g / (s + lam))) - 1.0

    lam = brentq(excess, 0.0, math.hypot(*g), xtol=1e-15, rtol=4 * np.finfo(float).eps)
    u = -Q @ (g / (s + lam))
    return float(math.hypot(*(d + M @ u)))


def check_disjoint(attractors: list[Attractor]) -> None:
    """Raise ValueError if the outer capture regions of two different attractors meet (a
    start in both would go to whichever is checked first); ellipses that touch count as
    meeting (``ellipse_gap`` <= 1 + 1e-9)."""
    for i, a in enumerate(attractors):
        for b in attractors[i + 1 :]:
            for k, (ca, ia) in enumerate(zip(a.centres, a.inverse, strict=True)):
                for j, (cb, ib) in enumerate(zip(b.centres, b.inverse, strict=True)):
                    gap = ellipse_gap(ca, ia, a.outer_radius, cb, ib, b.outer_radius)
                    if gap <= 1.0 + 1e-9:
                        raise ValueError(
                            f"the capture regions of {a.name} (point {k}) and {b.name} (point "
                            f"{j}) overlap: a start in both would be labelled by whichever is "
                            "checked first; use smaller outer radii"
                        )
