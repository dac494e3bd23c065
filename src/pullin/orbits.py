"""Periodic orbits of the stroboscopic map P (section 4): an nT-periodic solution of eq. (4.1)
is a fixed point of P^n. Newton's method on P^n(z) - z uses the Jacobian DP^n of the same
splitting (``integrate.map_jacobian``), and the Floquet multipliers are the eigenvalues of
DP^n, whose product is exp(-c n T) (Liouville)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from .integrate import DEFAULT_STEPS_PER_PERIOD, _check_int, map_jacobian
from .model import Params

# |P^d(z) - z| below this (relative to 1 + |z|) at a proper divisor d of n: not minimal
MINIMAL_PERIOD_TOL = 1e-7
# |tr DP^n| within this of the parabolic value 1 + det: no classification (a fold is near)
PARABOLIC_TOL = 1e-9


class OrbitNotFound(RuntimeError):
    """Newton's method did not converge to a periodic orbit of the requested minimal period."""


class OrbitKind(Enum):
    """Linear stability from the multipliers mu_1, mu_2 of DP^n (mu_1 mu_2 = exp(-c n T))."""

    ELLIPTIC = "elliptic (c = 0, |mu| = 1, complex pair)"
    HYPERBOLIC = "hyperbolic (c = 0, real mu, |mu_1| > 1 > |mu_2|)"
    PARABOLIC = "parabolic (a multiplier at +-1: a fold or a period doubling)"
    STABLE_FOCUS = "stable focus (c > 0, complex pair inside the unit circle)"
    STABLE_NODE = "stable node (c > 0, real multipliers inside the unit circle)"
    SADDLE = "saddle (c > 0, |mu_1| > 1 > |mu_2|)"
    UNSTABLE = "unstable (both multipliers outside the unit circle)"


@dataclass(frozen=True)
class PeriodicOrbit:
    """An nT-periodic orbit: ``points`` (n, 2) are its section states z, P z, ..., P^{n-1} z,
    ``monodromy`` is DP^n at points[0], ``multipliers`` its eigenvalues (largest modulus
    first), ``residual`` = |P^n(z) - z| at convergence, after ``iterations`` Newton steps."""

    params: Params
    period: int
    points: np.ndarray
    monodromy: np.ndarray
    multipliers: np.ndarray
    residual: float
    iterations: int
    steps_per_period: int

    @property
    def kind(self) -> OrbitKind:
        return classify(self.monodromy)

    @property
    def stable(self) -> bool:
        """Linearly stable: elliptic at c = 0, an attracting node or focus at c > 0."""
        return self.kind in (OrbitKind.ELLIPTIC, OrbitKind.STABLE_FOCUS, OrbitKind.STABLE_NODE)


def classify(monodromy: np.ndarray) -> OrbitKind:
    """Kind of a fixed point of a planar map with Jacobian ``monodromy`` (det > 0): the
    multipliers solve mu^2 - tr mu + det = 0; |tr| < 1 + det keeps both on one side of +-1."""
    tr = float(np.trace(monodromy))
    det = float(np.linalg.det(monodromy))
    gap = abs(tr) - (1.0 + det)
    if abs(gap) <= PARABOLIC_TOL * (1.0 + det):
        return OrbitKind.PARABOLIC
    if gap > 0:
        return OrbitKind.HYPERBOLIC if abs(det - 1.0) < 1e-12 else OrbitKind.SADDLE
    if det < 1.0 - 1e-12:
        return OrbitKind.STABLE_FOCUS if tr * tr < 4.0 * det else OrbitKind.STABLE_NODE
    if det > 1.0 + 1e-12:
        return OrbitKind.UNSTABLE
    return OrbitKind.ELLIPTIC


def _sorted_multipliers(monodromy: np.ndarray) -> np.ndarray:
    mu = np.linalg.eigvals(monodromy)
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def find_orbit(
    params: Params,
    period: int,
    guess,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    tol: float = 1e-11,
    max_iter: int = 50,
) -> PeriodicOrbit:
    """The nT-periodic orbit (n = ``period``) through a fixed point of P^n near ``guess``.

    Damped Newton on F(z) = P^n(z) - z with F' = DP^n - I: a step is halved (up to 30 times)
    until |F| decreases and the trajectory stays defined (no pull-in or escape before nT).
    Converged when |F| <= tol (1 + |z|). Raises ``OrbitNotFound`` when Newton fails, when
    DP^n - I is singular (a fold: the orbit is not isolated), or when the orbit's minimal
    period is a proper divisor of n. ``points`` start at the point nearest ``guess``."""
    n = _check_int("period", period, 1)
    z = np.asarray(guess, dtype=float).reshape(-1)
    if z.shape != (2,) or not np.isfinite(z).all():
        raise ValueError(f"guess = {guess!r} must be a finite point (x, v)")
    if not 0 < tol < 1e-3:
        raise ValueError(f"tol = {tol} is out of range: 0 < tol < 1e-3")
    max_iter = _check_int("max_iter", max_iter, 1)

    def residual(point):
        image, jac = map_jacobian(params, point[0], point[1], n, steps_per_period=steps_per_period)
        return image - point, jac

    try:
        F, jac = residual(z)
    except ValueError as err:
        raise OrbitNotFound(f"no {n}T orbit near {tuple(z)}: {err}") from None
    norm = float(np.hypot(*F))
    iterations = 0
    while norm > tol * (1.0 + float(np.hypot(*z))):
        if iterations == max_iter:
            raise OrbitNotFound(
                f"Newton for a {n}T orbit did not converge in {max_iter} iterations from "
                f"{tuple(np.ravel(guess))}: |P^n(z) - z| = {norm:.3g} at {tuple(z)}"
            )
        iterations += 1
        try:
            step = np.linalg.solve(jac - np.eye(2), -F)
        except np.linalg.LinAlgError:
            raise OrbitNotFound(
                f"DP^{n} - I is singular at {tuple(z)}: a fold, the {n}T orbit is not isolated"
            ) from None
        scale = 1.0
        for _ in range(30):
            trial = z + scale * step
            try:
                F_trial, jac_trial = residual(trial)
            except ValueError:
                F_trial = None
            if F_trial is not None and np.hypot(*F_trial) < norm:
                break
            scale *= 0.5
        else:
            raise OrbitNotFound(
                f"Newton for a {n}T orbit stalled at {tuple(z)} (|P^n(z) - z| = {norm:.3g}) "
                f"after {iterations} iterations from guess {tuple(np.ravel(guess))}"
            )
        z, F, jac, norm = trial, F_trial, jac_trial, float(np.hypot(*F_trial))

    points = np.empty((n, 2))
    points[0] = z
    for k in range(1, n):
        points[k], _ = map_jacobian(
            params, points[k - 1][0], points[k - 1][1], 1, steps_per_period=steps_per_period
        )
    scale = 1.0 + float(np.abs(points).max())
    for d in range(1, n):
        if n % d == 0 and np.hypot(*(points[d % n] - points[0])) < MINIMAL_PERIOD_TOL * scale:
            raise OrbitNotFound(
                f"Newton from {tuple(np.ravel(guess))} converged to a {d}T orbit at "
                f"{tuple(points[0])}, whose minimal period is {d}T, not {n}T"
            )
    start = int(np.argmin(np.hypot(*(points - np.ravel(guess)).T)))
    points = np.roll(points, -start, axis=0)
    if start:
        _, jac = map_jacobian(
            params, points[0][0], points[0][1], n, steps_per_period=steps_per_period
        )
    return PeriodicOrbit(
        params,
        n,
        points,
        jac,
        _sorted_multipliers(jac),
        norm,
        iterations,
        steps_per_period,
    )
