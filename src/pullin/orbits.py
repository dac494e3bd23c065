"""Periodic orbits of the stroboscopic map P (section 4): an nT-periodic solution of eq. (4.1)
is a fixed point of P^n. Newton's method (multiple shooting) uses the Jacobians of the same
splitting (``integrate.segment_jacobian``), and the Floquet multipliers are the eigenvalues of
DP^n, whose product is exp(-c n T) (Liouville)."""

from __future__ import annotations

import math

from dataclasses import dataclass
from enum import Enum

import numpy as np

from .integrate import DEFAULT_STEPS_PER_PERIOD, _check_int, segment_jacobian, tables
from .model import Params, real_roots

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
    ``monodromy`` is DP^n at points[0] and ``multipliers`` its eigenvalues (largest modulus
    first, from tr DP^n and the exact det DP^n = exp(-c n T), so that a multiplier ~1e-10 of a
    strong saddle is not lost to round-off). ``shooting_states`` (n q, 2) are the start states
    of the q segments per period from points[0]; ``residual`` is the shooting residual at
    convergence, after ``iterations`` Newton steps."""

    params: Params
    period: int
    points: np.ndarray
    monodromy: np.ndarray
    multipliers: np.ndarray
    residual: float
    iterations: int
    steps_per_period: int
    shooting_states: np.ndarray

    @property
    def det(self) -> float:
        """det DP^n = exp(-c n T) (Liouville; the splitting preserves it exactly)."""
        return math.exp(-self.params.c * self.period * self.params.period)

    @property
    def kind(self) -> OrbitKind:
        return classify(float(np.trace(self.monodromy)), self.det)

    @property
    def stable(self) -> bool:
        """Linearly stable: elliptic at c = 0, an attracting node or focus at c > 0."""
        return self.kind in (OrbitKind.ELLIPTIC, OrbitKind.STABLE_FOCUS, OrbitKind.STABLE_NODE)

    def path(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(t, x(t), v(t)) over the whole orbit, t in [0, nT], at every step end, each segment
        integrated from its own shooting state: accurate even where one shot from points[0]
        would be ruined by the orbit's instability."""
        q = self.shooting_states.shape[0] // self.period
        pieces = _segments(self.params, self.steps_per_period, q)
        xs, vs = [self.shooting_states[:1, 0]], [self.shooting_states[:1, 1]]
        for j, z in enumerate(self.shooting_states):
            _, _, path = segment_jacobian(self.params, pieces[j % q], z[0], z[1], path=True)
            xs.append(path[1:, 0])
            vs.append(path[1:, 1])
        x, v = np.concatenate(xs), np.concatenate(vs)
        t = np.arange(x.size) * (self.params.period / self.steps_per_period)
        return t, x, v


def classify(trace: float, det: float) -> OrbitKind:
    """Kind of a fixed point of a planar map whose Jacobian has this trace and determinant
    (det > 0): the multipliers solve mu^2 - trace mu + det = 0, and |trace| < 1 + det keeps
    both on one side of the unit circle. det == 1 (c = 0): elliptic or hyperbolic."""
    gap = abs(trace) - (1.0 + det)
    if abs(gap) <= PARABOLIC_TOL * (1.0 + det):
        return OrbitKind.PARABOLIC
    if det == 1.0:
        return OrbitKind.HYPERBOLIC if gap > 0 else OrbitKind.ELLIPTIC
    if gap > 0:
        return OrbitKind.SADDLE
    if det < 1.0:
        return OrbitKind.STABLE_FOCUS if trace * trace < 4.0 * det else OrbitKind.STABLE_NODE
    return OrbitKind.UNSTABLE


def multipliers(trace: float, det: float) -> np.ndarray:
    """Roots of mu^2 - trace mu + det, largest modulus first; the small real root as
    det / mu_1 (no cancellation)."""
    disc = trace * trace - 4.0 * det
    if disc >= 0:
        big = 0.5 * (trace + math.copysign(math.sqrt(disc), trace))
        return np.array([big, det / big], dtype=complex)
    half = 0.5 * math.sqrt(-disc)
    return np.array([complex(0.5 * trace, half), complex(0.5 * trace, -half)])


def _segments(params: Params, steps_per_period: int, q: int) -> list:
    tab = tables(params, steps_per_period)
    cuts = [round(i * steps_per_period / q) for i in range(q + 1)]
    return [tab.segment(a, b) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]


def _pt(z) -> str:
    x, v = np.ravel(z)[:2]
    return f"({x:.10g}, {v:.10g})"


def _default_segments(period: int) -> int:
    """Shooting segments per period: at least 32 segments over the orbit."""
    return max(1, -(-32 // period))


def find_orbit(
    params: Params,
    period: int,
    guess,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    segments_per_period: int | None = None,
    tol: float = 1e-11,
    max_iter: int = 50,
) -> PeriodicOrbit:
    """The nT-periodic orbit (n = ``period``) through a fixed point of P^n near ``guess``.

    Multiple shooting: the orbit is cut into m = n q segments (q = ``segments_per_period``,
    default max(1, ceil(32/n))) of the same splitting, with unknown start states z_0..z_{m-1}
    and residuals Phi_j(z_j) - z_{j+1 mod m}; a damped Newton step (halved up to 30 times
    until the residual decreases and every segment stays defined) solves the block-cyclic
    linear system. Short segments keep Newton convergent for strongly unstable orbits (a T
    saddle near the potential's hilltop has multipliers ~1e4), where single shooting on
    P^n(z) - z has a tiny basin. Converged when the residual is <= tol (1 + |z|).

    Raises ``OrbitNotFound`` when Newton fails, when the linear system is singular (a fold:
    the orbit is not isolated), or when the orbit's minimal period is a proper divisor of n.
    ``points`` start at the section point nearest ``guess``; ``monodromy`` = DP^n there."""
    n = _check_int("period", period, 1)
    z0 = np.asarray(guess, dtype=float).reshape(-1)
    if z0.shape != (2,) or not np.isfinite(z0).all():
        raise ValueError(f"guess = {guess!r} must be a finite point (x, v)")
    if not 0 < tol < 1e-3:
        raise ValueError(f"tol = {tol} is out of range: 0 < tol < 1e-3")
    max_iter = _check_int("max_iter", max_iter, 1)
    q = _default_segments(n) if segments_per_period is None else segments_per_period
    q = _check_int("segments_per_period", q, 1)
    if q > steps_per_period:
        raise ValueError(
            f"segments_per_period = {q} is out of range: at most steps_per_period = "
            f"{steps_per_period}"
        )
    pieces = _segments(params, steps_per_period, q)
    m = n * q

    def flow(j, z):
        return segment_jacobian(params, pieces[j % q], z[0], z[1])

    def carried(z):
        """Start states: the guess carried forward (None where it dies on the way)."""
        Z = np.empty((m, 2))
        Z[0] = z
        for j in range(1, m):
            try:
                Z[j], _ = flow(j - 1, Z[j - 1])
            except ValueError:
                return None
        return Z

    def residual(Z):
        images, jacs = zip(*(flow(j, Z[j]) for j in range(m)), strict=True)
        return np.array(images) - np.roll(Z, -1, axis=0), jacs

    def system(jacs):
        A = np.zeros((2 * m, 2 * m))
        for j, jac in enumerate(jacs):
            A[2 * j : 2 * j + 2, 2 * j : 2 * j + 2] = jac
            k = (j + 1) % m
            A[2 * j : 2 * j + 2, 2 * k : 2 * k + 2] -= np.eye(2)
        return A

    # near an equilibrium of the averaged field (a T orbit near the hilltop) the constant
    # guess works where the carried one pulls in
    R = None
    for Z in (carried(z0), np.tile(z0, (m, 1))):
        try:
            R, jacs = residual(Z) if Z is not None else (None, None)
        except ValueError:
            continue
        if R is not None:
            break
    if R is None:
        raise OrbitNotFound(f"no {n}T orbit near {_pt(z0)}: the trajectory pulls in or escapes")
    norm = float(np.linalg.norm(R))
    iterations = 0
    while norm > tol * (1.0 + float(np.abs(Z).max())):
        if iterations == max_iter:
            raise OrbitNotFound(
                f"Newton for a {n}T orbit did not converge in {max_iter} iterations from "
                f"{_pt(z0)}: residual {norm:.3g} at {_pt(Z[0])}"
            )
        iterations += 1
        try:
            step = np.linalg.solve(system(jacs), -R.ravel()).reshape(m, 2)
        except np.linalg.LinAlgError:
            raise OrbitNotFound(
                f"the shooting system is singular at {_pt(Z[0])}: a fold, the {n}T orbit "
                "is not isolated"
            ) from None
        scale = 1.0
        for _ in range(30):
            trial = Z + scale * step
            try:
                R_trial, jacs_trial = residual(trial)
            except ValueError:
                R_trial = None
            if R_trial is not None and np.linalg.norm(R_trial) < norm:
                break
            scale *= 0.5
        else:
            raise OrbitNotFound(
                f"Newton for a {n}T orbit stalled at {_pt(Z[0])} (residual {norm:.3g}) "
                f"after {iterations} iterations from guess {_pt(z0)}"
            )
        Z, R, jacs, norm = trial, R_trial, jacs_trial, float(np.linalg.norm(R_trial))

    points = Z[::q].copy()
    scale = 1.0 + float(np.abs(points).max())
    for d in range(1, n):
        if n % d == 0 and np.hypot(*(points[d] - points[0])) < MINIMAL_PERIOD_TOL * scale:
            raise OrbitNotFound(
                f"Newton from {_pt(z0)} converged to a {d}T orbit at {_pt(points[0])}, "
                f"whose minimal period is {d}T, not {n}T"
            )
    start = int(np.argmin(np.hypot(*(points - z0).T)))
    points = np.roll(points, -start, axis=0)
    states = np.roll(Z, -start * q, axis=0)
    monodromy = np.eye(2)
    for j in range(m):
        monodromy = jacs[(start * q + j) % m] @ monodromy
    det = math.exp(-params.c * n * params.period)
    return PeriodicOrbit(
        params,
        n,
        points,
        monodromy,
        multipliers(float(np.trace(monodromy)), det),
        norm,
        iterations,
        steps_per_period,
        states,
    )


def find_orbits(params: Params, period: int, guesses, **options) -> list[PeriodicOrbit]:
    """The distinct nT orbits that Newton reaches from ``guesses`` (an (m, 2) array), in the
    order first found; guesses that fail or land on a known orbit are dropped. Two orbits are
    the same when a point of one lies within 1e-7 (relative) of a point of the other.
    ``options`` are those of ``find_orbit``."""
    found: list[PeriodicOrbit] = []
    for guess in np.asarray(guesses, dtype=float).reshape(-1, 2):
        try:
            orbit = find_orbit(params, period, guess, **options)
        except OrbitNotFound:
            continue
        scale = MINIMAL_PERIOD_TOL * (1.0 + float(np.abs(orbit.points).max()))
        if not any(
            np.hypot(*(known.points - orbit.points[0]).T).min() < scale for known in found
        ):
            found.append(orbit)
    return found


def equilibrium_guesses(params: Params) -> np.ndarray:
    """Starting points (x_e, 0) for T-periodic orbits: the equilibria of the averaged field,
    roots x_e < 1 of h(x)(1 - x)^2 = <V^2> = Vd^2 + f^2/2. For small forcing the T orbits
    continue from them (the centre, the saddle near the hilltop and, for alpha > 0, the saddle
    beyond x = -1/alpha)."""
    mean_V2 = params.Vd**2 + params.f**2 / 2

    def g(x):
        return params.restoring_force(np.asarray(x, dtype=float)) * (1 - x) ** 2 - mean_V2

    grid = np.concatenate([-np.geomspace(1e6, 1e-9, 4000), np.linspace(0.0, 1.0, 20001)[:-1]])
    roots = real_roots(g, grid)
    return np.column_stack([roots, np.zeros_like(roots)])
