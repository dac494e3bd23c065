"""Basins of attraction (section 4, Fig. 7): for every initial condition, the attractor it
settles on, or PULL_IN, ESCAPED or UNSETTLED, each told apart.

Attractors are stable periodic orbits of P (``orbits.find_orbit``). Around each point z_k of a
stable nT orbit a *capture ellipse* E_k = {z : |B_k^-1 (z - z_k)| <= r} is built in the
coordinates B_k in which DP^n(z_k) is a scaled rotation (focus) or diagonal (node), so that the
linear part contracts by |mu| < 1 in that norm; r is the largest radius (halving from
``CAPTURE_START``) for which P^n maps sampled points of the ellipse, on its boundary and inside,
into the ellipse shrunk by (1 + |mu|)/2. A trajectory that enters E_k at a section time stays in
it under P^n and converges to the orbit: its fate is then known and it stops (Attractors.jl's
early termination). Trajectories still undecided at the horizon are UNSETTLED; the fallback
``discover`` looks for an unknown attractor among them by the recurrence of their section
points and adds it."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .integrate import (
    DEFAULT_STEPS_PER_PERIOD,
    Fate,
    _check_int,
    _run,
    map_jacobian,
    section_orbits,
    stroboscopic_map,
)
from .model import Params
from .orbits import OrbitNotFound, PeriodicOrbit, find_orbit, recurrence_period

CAPTURE_START = 0.05  # first capture radius tried (in the ellipse's own coordinates)
CHECK_EVERY = 5  # periods between capture checks
UNSETTLED = -1  # label of a trajectory still undecided at the horizon
FIRST_ATTRACTOR = 3  # labels 0 .. are attractors; pull-in and escape keep their Fate codes


@dataclass(frozen=True)
class Attractor:
    """A stable nT orbit with a capture ellipse around each of its points: ``centres`` (n, 2),
    ``inverse`` (n, 2, 2) maps z - centre to the ellipse's coordinates, ``radius`` r."""

    name: str
    orbit: PeriodicOrbit
    centres: np.ndarray
    inverse: np.ndarray
    radius: float
    contraction: float


def _adapted_basis(jac: np.ndarray) -> np.ndarray:
    """Columns B with B^-1 J B a scaled rotation (complex multipliers) or diagonal (real)."""
    mu, vec = np.linalg.eig(jac)
    if abs(mu[0].imag) > 1e-14:
        return np.column_stack([vec[:, 0].real, vec[:, 0].imag])
    return vec.real


def attractor(name: str, orbit: PeriodicOrbit, *, samples: int = 32) -> Attractor:
    """Build the capture ellipses of a stable orbit (raises ValueError if it is not stable or
    no radius down to 1e-7 passes the contraction check)."""
    if not orbit.stable or orbit.params.c <= 0:
        raise ValueError(f"{name}: a capture region needs an attracting orbit (c > 0, |mu| < 1)")
    n, params, N = orbit.period, orbit.params, orbit.steps_per_period
    mu_abs = float(np.abs(orbit.multipliers).max())
    q = 0.5 * (1.0 + mu_abs)
    # DP^n at every point of the orbit: cyclic shifts of the same product
    centres = orbit.points.copy()
    bases = []
    for k in range(n):
        _, jac = map_jacobian(params, centres[k][0], centres[k][1], n, steps_per_period=N)
        bases.append(_adapted_basis(jac))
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
                xs, vs, fate = stroboscopic_map(params, z[:, 0], z[:, 1], n, steps_per_period=N)
                if np.any(fate != Fate.BOUNDED):
                    ok = False
                    break
                image = (np.column_stack([xs, vs]) - centres[k]) @ inverse[k].T
                if np.any(np.hypot(*image.T) > q * r * scale):
                    ok = False
                    break
            if not ok:
                break
        if ok:
            return Attractor(name, orbit, centres, inverse, r, q)
        r *= 0.5
    raise ValueError(f"{name}: no capture radius down to 1e-7 passes the contraction check")


@dataclass(frozen=True)
class BasinResult:
    """Per initial condition: ``label`` (index into ``names``: an attractor, 'PULL_IN',
    'ESCAPED' or 'UNSETTLED'), ``settle_period`` (when the fate became certain, -1 if never),
    and the final section state. ``fractions()`` gives each label's share."""

    names: tuple
    label: np.ndarray
    settle_period: np.ndarray
    x: np.ndarray
    v: np.ndarray
    periods: int
    work_periods: int

    def fractions(self, mask: np.ndarray | None = None) -> dict[str, float]:
        lab = self.label if mask is None else self.label[mask]
        return {name: float(np.mean(lab == i)) for i, name in enumerate(self.names)}


def basins(
    params: Params,
    x0,
    v0,
    attractors: list[Attractor],
    periods: int,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    early: bool = True,
    progress: bool | None = None,
) -> BasinResult:
    """Label every initial condition by its fate within ``periods``. With ``early`` (default)
    a trajectory stops as soon as it pulls in, escapes or enters a capture ellipse; without,
    every bounded trajectory runs the whole horizon and is labelled by the ellipse it is in at
    the end (the reference the benchmark compares against)."""
    periods = _check_int("periods", periods, 1)
    for a in attractors:
        if a.orbit.params != params:
            raise ValueError(f"attractor {a.name} belongs to other parameters")
    settle = None

    def capture(done, x, v, fate):
        nonlocal settle
        if settle is None:
            settle = np.where(fate != 0, 0, -1).astype(np.int64)
        alive = np.flatnonzero(fate == 0)
        for j, a in enumerate(attractors):
            if alive.size == 0:
                break
            z = np.column_stack([x[alive], v[alive]])
            inside = np.zeros(alive.size, dtype=bool)
            for c, inv in zip(a.centres, a.inverse, strict=True):
                w = (z - c) @ inv.T
                inside |= np.hypot(w[:, 0], w[:, 1]) <= a.radius
            hit = alive[inside]
            fate[hit] = FIRST_ATTRACTOR + j
            settle[hit] = done
            alive = alive[~inside]

    res, _, _, work = _run(
        params,
        x0,
        v0,
        periods,
        steps_per_period,
        "bm4",
        None,
        None,
        progress,
        False,
        chunk=CHECK_EVERY if early else periods,
        after_chunk=capture if early else None,
        desc="basins",
    )
    shape = res.fate.shape
    fate = res.fate.ravel()
    x, v = res.x.ravel(), res.v.ravel()
    if not early:
        capture(periods, x, v, fate)
    died = (fate == Fate.PULL_IN) | (fate == Fate.ESCAPED)
    settle[died] = res.exit_period.ravel()[died]
    m = fate.size
    label = np.full(m, -1, dtype=np.int64)
    names = [a.name for a in attractors] + ["PULL_IN", "ESCAPED", "UNSETTLED"]
    for j in range(len(attractors)):
        label[fate == FIRST_ATTRACTOR + j] = j
    label[fate == Fate.PULL_IN] = len(attractors)
    label[fate == Fate.ESCAPED] = len(attractors) + 1
    label[fate == 0] = len(attractors) + 2
    return BasinResult(
        tuple(names),
        label.reshape(shape),
        settle.reshape(shape),
        x.reshape(shape),
        v.reshape(shape),
        periods,
        work,
    )


def discover(
    params: Params,
    result: BasinResult,
    known: list[Attractor],
    *,
    max_period: int = 20,
    samples: int = 20,
    look: int = 200,
    tol: float = 1e-6,
) -> list[Attractor]:
    """The fallback for unknown attractors: follow up to ``samples`` UNSETTLED trajectories
    from their final state for ``look`` periods and look for recurrence, the smallest p <=
    max_period with |z_{k+p} - z_k| < 1e-3 at the end; polish it with ``find_orbit`` and keep it
    if stable and new. Returns the new attractors (named '<p>T', '<p>T-b', ...)."""
    unsettled = np.flatnonzero(result.label.ravel() == result.names.index("UNSETTLED"))
    new: list[Attractor] = []
    taken = {a.name for a in known}
    rng = np.random.default_rng(0)
    for i in rng.permutation(unsettled)[:samples]:
        (trace,) = section_orbits(params, [result.x.flat[i]], [result.v.flat[i]], look)
        pts = trace.points
        p = recurrence_period(pts, max_period) if pts.shape[0] == look + 1 else None
        if p is None:
            continue
        try:
            orbit = find_orbit(params, p, pts[-1], tol=1e-11)
        except OrbitNotFound:
            continue
        if not orbit.stable:
            continue
        if any(
            a.orbit.period == orbit.period
            and np.hypot(*(a.centres - orbit.points[0]).T).min() < tol * 1e3
            for a in known + new
        ):
            continue
        name = f"{orbit.period}T"
        while name in taken:
            name += "'"
        taken.add(name)
        new.append(attractor(name, orbit))
    return new
