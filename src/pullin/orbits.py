"""Periodic orbits of the stroboscopic map P (section 4): an nT-periodic solution of eq. (4.1)
is a fixed point of P^n. Newton's method (multiple shooting) uses the Jacobians of the same
splitting (``integrate.segment_jacobian``), and the Floquet multipliers are the eigenvalues of
DP^n, whose product is exp(-c n T) (Liouville)."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from enum import Enum

import numpy as np
from scipy.optimize import brentq

from .integrate import (
    DEFAULT_STEPS_PER_PERIOD,
    Fate,
    _check_int,
    map_jacobian,
    section_orbits,
    segment_jacobian,
    tables,
)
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
    return [tab.segment(a, b) for a, b in itertools.pairwise(cuts)]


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


def recurrence_period(points, max_period: int = 20, tol: float = 1e-3) -> int | None:
    """The smallest p <= ``max_period`` with |z_k - z_(k-p)| < ``tol`` at the last section point
    z_k of ``points`` ((k + 1, 2), an orbit of P), or None: the period an orbit has settled on,
    a guess for ``find_orbit``. None also when the orbit is shorter than max_period + 1."""
    points = np.asarray(points, dtype=float)
    max_period = _check_int("max_period", max_period, 1)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"points has shape {points.shape}: an orbit of P is (k + 1, 2)")
    for p in range(1, min(max_period, points.shape[0] - 1) + 1):
        if np.hypot(*(points[-1] - points[-1 - p])) < tol:
            return p
    return None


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
        if not any(np.hypot(*(known.points - orbit.points[0]).T).min() < scale for known in found):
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


def symmetric_orbits(
    params: Params,
    period: int,
    x_range: tuple[float, float] = (-0.45, 0.6),
    *,
    samples: int = 400,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
) -> list[PeriodicOrbit]:
    """The symmetric nT orbits of the conservative map (c = 0) crossing v = 0 with x in
    ``x_range``, elliptic and hyperbolic.

    V(t) is even in t and in t - T/2, so the flow is reversible under (x, v, t) -> (x, -v, -t)
    and a symmetric orbit has v = 0 at t = 0 or at t = T/2 and again half its period later.
    Along each symmetry line v(t_0 + nT/2) is a function of x alone: its sign changes
    (``samples`` points, Brent to 1e-14), polished by ``find_orbit``, are the orbits. This finds
    every symmetric orbit crossing the lines in ``x_range``, without a 2-d search."""
    if params.c != 0:
        raise ValueError(f"params.c = {params.c}: symmetric orbits need c = 0 (reversibility)")
    n = _check_int("period", period, 1)
    samples = _check_int("samples", samples, 2)
    N = steps_per_period
    if N % 2:
        raise ValueError(f"steps_per_period = {N} must be even (half periods)")
    tab = tables(params, N)
    halves = (tab.segment(0, N // 2), tab.segment(N // 2, N))
    xs = np.linspace(*x_range, samples)
    candidates = []
    for start in (0, 1):  # t_0 = 0 or T/2
        sequence = [halves[(start + k) % 2] for k in range(n)]

        def v_end(x, sequence=sequence):
            z = np.array([x, 0.0])
            for piece in sequence:
                z, _ = segment_jacobian(params, piece, z[0], z[1])
            return z[1]

        values = np.full(samples, np.nan)
        for i, x in enumerate(xs):
            try:
                values[i] = v_end(x)
            except ValueError:
                pass
        ok = np.isfinite(values[:-1]) & np.isfinite(values[1:])
        for i in np.flatnonzero(ok & (values[:-1] * values[1:] < 0)):
            try:
                x0 = brentq(v_end, xs[i], xs[i + 1], xtol=1e-14)
            except ValueError:  # a pull-in between the samples
                continue
            z = np.array([x0, 0.0])
            if start == 1:  # carry the state at t = T/2 on to the section t = T
                z, _ = segment_jacobian(params, halves[1], z[0], z[1])
            candidates.append(z)
    return find_orbits(params, n, candidates, steps_per_period=steps_per_period)


CONTINUATION_PARAMETERS = ("c", "omega")


@dataclass(frozen=True)
class Fold:
    """A saddle-node (fold) of nT orbits: at ``value`` of ``parameter`` the stable and the
    unstable orbit meet at ``point``; ``residual`` = |(P^n(z) - z, det(DP^n - I))|."""

    parameter: str
    value: float
    point: np.ndarray
    period: int
    params: Params
    residual: float


@dataclass(frozen=True)
class Branch:
    """A branch of nT orbits against ``parameter``: per point its ``values``, first section
    point ``points`` (k, 2), ``traces`` of DP^n and ``kinds``; the ``folds`` passed on the way
    and ``end``, why the continuation stopped."""

    parameter: str
    period: int
    values: np.ndarray
    points: np.ndarray
    traces: np.ndarray
    kinds: tuple
    folds: tuple
    end: str


def _with(params: Params, parameter: str, value: float) -> Params:
    return params.replace(**{parameter: value})


def _lowest(parameter: str) -> float:
    return 0.0 if parameter == "c" else 1e-300


def _shoot(params, parameter, n, y, scale, N):
    """F(y) = P^n(z; p) - z and its 2x3 Jacobian in y = (x, v, p / scale), with the raw
    Jacobian DP^n; dP^n/dp by central differences (step 1e-5 scale; one-sided, second order,
    at the end of p's range, e.g. c = 0)."""
    p = y[2] * scale

    def image_at(value):
        q = _with(params, parameter, value)
        return map_jacobian(q, y[0], y[1], n, steps_per_period=N)

    image, jac = image_at(p)
    h = 1e-5 * scale
    if p - h >= _lowest(parameter):
        dp = (image_at(p + h)[0] - image_at(p - h)[0]) / (2 * h)
    else:
        dp = (-3 * image + 4 * image_at(p + h)[0] - image_at(p + 2 * h)[0]) / (2 * h)
    return image - y[:2], np.column_stack([jac - np.eye(2), dp * scale]), jac


def _tangent(J, previous):
    t = np.linalg.svd(J)[2][-1]
    return t if t @ previous >= 0 else -t


def locate_fold(
    params: Params,
    period: int,
    parameter: str,
    point,
    value: float,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    tol: float = 1e-10,
    max_iter: int = 30,
) -> Fold:
    """Refine a fold by Newton on the augmented system G(x, v, p) = (P^n(z) - z,
    det(DP^n(z) - I)) = 0, whose Jacobian (central differences) is regular at a generic fold,
    to |G| <= tol (the round-off floor of P^n is ~1e-13 n). Raises ``OrbitNotFound`` if it
    does not converge."""
    if parameter not in CONTINUATION_PARAMETERS:
        raise ValueError(f"parameter = {parameter!r} is unknown: one of {CONTINUATION_PARAMETERS}")
    n = _check_int("period", period, 1)
    N = steps_per_period
    y = np.array([*np.ravel(point)[:2], value], dtype=float)

    def G(y):
        image, jac = map_jacobian(_with(params, parameter, y[2]), y[0], y[1], n, steps_per_period=N)
        return np.array([*(image - y[:2]), np.linalg.det(jac - np.eye(2))])

    try:
        g = G(y)
    except ValueError as err:
        raise OrbitNotFound(
            f"no {n}T fold near {_pt(point)}, {parameter} = {value}: {err}"
        ) from None
    for _ in range(max_iter):
        if np.linalg.norm(g) < tol:
            break
        steps = np.array([1e-7, 1e-7, 1e-5 * max(abs(y[2]), 1e-9)])
        try:
            D = np.column_stack([(G(y + e) - G(y - e)) / (2 * e.sum()) for e in np.diag(steps)])
            dy = np.linalg.solve(D, -g)
        except (ValueError, np.linalg.LinAlgError):
            raise OrbitNotFound(
                f"the {n}T fold system cannot be solved at {_pt(y)}, {parameter} = {y[2]}"
            ) from None
        scale = 1.0
        while True:
            trial = y + scale * dy
            try:
                g_trial = G(trial)
                if np.linalg.norm(g_trial) < np.linalg.norm(g):
                    break
            except ValueError:
                pass
            scale *= 0.5
            if scale < 1e-6:
                raise OrbitNotFound(
                    f"the {n}T fold in {parameter} stalled at {_pt(y)}, {y[2]}: "
                    f"|G| = {np.linalg.norm(g):.2e}"
                )
        y, g = trial, g_trial
    else:
        raise OrbitNotFound(
            f"the {n}T fold in {parameter} did not converge from {_pt(point)}, {value}: "
            f"|G| = {np.linalg.norm(g):.2e}"
        )
    return Fold(
        parameter,
        float(y[2]),
        y[:2].copy(),
        n,
        _with(params, parameter, y[2]),
        float(np.linalg.norm(g)),
    )


def continue_orbit(
    orbit: PeriodicOrbit,
    parameter: str,
    stop: float,
    *,
    step: float = 0.02,
    max_step: float = 0.1,
    max_points: int = 400,
    stop_at_fold: bool = False,
    bounds: tuple[float, float] | None = None,
    tol: float = 1e-11,
) -> Branch:
    """Pseudo-arclength continuation of ``orbit`` in ``parameter`` ('c' or 'omega') from its
    value towards ``stop``, through folds.

    Unknowns y = (x, v, p / s) with s = 1/|dz/dp| at the start (so the first tangent is at 45
    degrees); predictor along the null vector of [DP^n - I, dP^n/dp], corrector Newton on
    {P^n(z) - z = 0, t . (y - y_pred) = 0}; the arclength step adapts between 1e-9 and
    ``max_step``. A fold is where the tangent's p-component changes sign; each is refined by
    ``locate_fold``. Stops at ``stop``, when p leaves its range (c < 0, omega <= 0) or
    ``bounds``, after ``max_points``, at the first fold if ``stop_at_fold``, or when the step
    collapses."""
    if parameter not in CONTINUATION_PARAMETERS:
        raise ValueError(f"parameter = {parameter!r} is unknown: one of {CONTINUATION_PARAMETERS}")
    params, n, N = orbit.params, orbit.period, orbit.steps_per_period
    p0 = float(getattr(params, parameter))
    direction = 1.0 if stop > p0 else -1.0
    y = np.array([*orbit.points[0], 1.0])
    # scale: dz/dp at the start, from the 2x2 system (DP^n - I) dz = -dP^n/dp
    F, J, jac = _shoot(params, parameter, n, np.array([*orbit.points[0], p0]), 1.0, N)
    dzdp = np.linalg.solve(J[:, :2], -J[:, 2])
    scale = float(np.clip(1.0 / max(np.linalg.norm(dzdp), 1e-12), 1e-9, 1.0))
    y[2] = p0 / scale
    F, J, jac = _shoot(params, parameter, n, y, scale, N)
    t = _tangent(J, np.array([0.0, 0.0, direction]))
    values, points, traces, kinds, folds = [p0], [y[:2].copy()], [np.trace(jac)], [orbit.kind], []
    h, end = step, "max_points"
    while len(values) < max_points:
        pred = y + h * t
        if pred[2] * scale < _lowest(parameter):
            # the branch leaves the parameter range: close it with the orbit at its end
            try:
                last = find_orbit(
                    _with(params, parameter, _lowest(parameter)), n, y[:2], steps_per_period=N
                )
            except OrbitNotFound:
                end = "parameter range"
                break
            values.append(_lowest(parameter))
            points.append(last.points[0])
            traces.append(float(np.trace(last.monodromy)))
            kinds.append(last.kind)
            end = "parameter range"
            break
        z = pred.copy()
        converged = False
        for _ in range(8):
            try:
                F, J, jac = _shoot(params, parameter, n, z, scale, N)
            except ValueError:
                break
            if np.linalg.norm(F) < tol * (1 + np.abs(z[:2]).max()):
                converged = True
                break
            A = np.vstack([J, t])
            rhs = -np.concatenate([F, [t @ (z - pred)]])
            z = z + np.linalg.solve(A, rhs)
        if not converged:
            h *= 0.5
            if h < 1e-9:
                end = "step collapsed"
                break
            continue
        t_new = _tangent(J, t)
        p_new = z[2] * scale
        det = math.exp(
            -_with(params, parameter, p_new).c * n * _with(params, parameter, p_new).period
        )
        fold_here = np.sign(t_new[2]) != np.sign(t[2])
        y, t = z, t_new
        values.append(p_new)
        points.append(y[:2].copy())
        traces.append(float(np.trace(jac)))
        kinds.append(classify(float(np.trace(jac)), det))
        if fold_here:
            try:
                folds.append(locate_fold(params, n, parameter, y[:2], p_new, steps_per_period=N))
            except OrbitNotFound:
                end = f"fold near {parameter} = {p_new:.6g} not refined"
                break
            if stop_at_fold:
                end = "fold"
                break
        if (p_new - stop) * direction >= 0:
            end = "stop"
            break
        if bounds is not None and not bounds[0] <= p_new <= bounds[1]:
            end = "left bounds"
            break
        h = min(h * 1.5, max_step)
    return Branch(
        parameter,
        n,
        np.array(values),
        np.array(points),
        np.array(traces),
        tuple(kinds),
        tuple(folds),
        end,
    )


def critical_damping(
    params: Params,
    period: int,
    guess,
    *,
    c_max: float = 1.0,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
) -> Fold:
    """The damping c* at which the nT orbit through ``guess`` (found at ``params``, usually
    c = 0) meets its unstable partner and both disappear (a fold of P^n in c): continuation in
    c from params.c up to ``c_max``, refined on the augmented fold system. Returns the Fold
    (``value`` is c*); raises ``OrbitNotFound`` when no fold lies below c_max."""
    orbit = find_orbit(params, period, guess, steps_per_period=steps_per_period)
    branch = continue_orbit(orbit, "c", c_max, stop_at_fold=True)
    if not branch.folds:
        raise OrbitNotFound(
            f"no fold of the {period}T orbit at {_pt(orbit.points[0])} for c up to {c_max} "
            f"(continuation ended: {branch.end})"
        )
    return branch.folds[0]


@dataclass(frozen=True)
class Procedure:
    """The paper's procedure for c* as we read it: at each damping of ``c_values`` (raised
    step by step) a trajectory starts at the c = 0 nT point and either ``settled`` on the
    stable nT orbit or not, after ``periods`` periods. ``threshold`` is the first c that did
    not settle (inf if all did)."""

    c_values: np.ndarray
    settled: np.ndarray
    periods: np.ndarray
    threshold: float


def procedure_damping(
    orbit: PeriodicOrbit,
    partner: PeriodicOrbit,
    c_values,
    *,
    capture: float = 0.1,
    contraction: float = 12.0,
    max_periods: int = 2_000_000,
    horizon: int | None = None,
    radius: float | None = None,
) -> Procedure:
    """Raise c through the increasing ``c_values`` and watch whether a trajectory started at
    the conservative elliptic orbit's point ``orbit.points[0]`` still settles on the nT
    attractor.

    At each c the stable nT orbit and its unstable ``partner`` (the c = 0 hyperbolic orbit it
    meets at the fold) are followed from the previous c by Newton; if either is gone the
    trajectory cannot settle. It settles when it enters the disc of radius ``capture`` times
    the node-saddle distance around a point of the stable orbit, deep inside the island where
    the orbit attracts (Floquet |mu| < 1); it is given up after contraction / (c T) periods
    (phase-space area shrinks by exp(-contraction) meanwhile; at most ``max_periods``), run in
    chunks that stop as soon as it is captured. With ``horizon`` it must be captured within
    that many periods instead: the reading of one finite simulation per damping. ``radius``
    replaces the capture disc by a fixed one (a stricter reading: converged to ``radius``)."""
    for o in (orbit, partner):
        if o.params.c != 0:
            raise ValueError(f"orbit.params.c = {o.params.c}: the procedure starts at c = 0")
    if partner.period != orbit.period:
        raise ValueError("orbit and partner must have the same period")
    c_values = np.asarray(c_values, dtype=float)
    if c_values.ndim != 1 or np.any(np.diff(c_values) <= 0) or c_values[0] <= 0:
        raise ValueError("c_values must be positive and increasing")
    n, start, N = orbit.period, orbit.points[0], orbit.steps_per_period
    guesses = [orbit.points[0], partner.points[0]]
    settled, used = [], []
    for c in c_values:
        params = orbit.params.replace(c=float(c))
        try:
            node, saddle = (find_orbit(params, n, g, steps_per_period=N) for g in guesses)
        except OrbitNotFound:
            settled.append(False)
            used.append(0)
            break
        if not node.stable or saddle.stable:
            settled.append(False)
            used.append(0)
            break
        guesses = [node.points[0], saddle.points[0]]
        gap = min(float(np.hypot(*(saddle.points - z).T).min()) for z in node.points)
        disc = capture * gap if radius is None else radius
        limit = horizon or int(min(max_periods, math.ceil(contraction / (c * params.period))))
        z, done, captured = start, 0, False
        while done < limit and not captured:
            chunk = min(20_000, limit - done)
            (trace,) = section_orbits(params, [z[0]], [z[1]], chunk, steps_per_period=N)
            pts = trace.points
            dist = np.min(
                np.hypot(
                    pts[:, None, 0] - node.points[None, :, 0],
                    pts[:, None, 1] - node.points[None, :, 1],
                ),
                axis=1,
            )
            hit = np.flatnonzero(dist < disc)
            if hit.size:
                captured = True
                done += int(hit[0])
            elif trace.fate != Fate.BOUNDED:
                done += pts.shape[0] - 1
                break
            else:
                done += chunk
                z = pts[-1]
        settled.append(captured)
        used.append(done)
        if not captured:
            break
    k = len(settled)
    threshold = float(c_values[k - 1]) if not settled[-1] else math.inf
    return Procedure(c_values[:k], np.array(settled), np.array(used), threshold)


def fold_curve(
    fold: Fold, stop: float, *, step: float = 0.005, min_step: float = 1e-5
) -> tuple[np.ndarray, list[Fold]]:
    """Follow a fold of nT orbits in c (``fold.parameter == 'c'``) through omega from
    fold.params.omega to ``stop``: Newton on the augmented system at each omega from the
    previous fold, the omega step halved on failure (down to ``min_step``) and regrown after
    success. Returns the omegas reached and their folds; it ends where the fold cannot be
    continued (the family dies, or c* reaches 0)."""
    if fold.parameter != "c":
        raise ValueError(f"fold.parameter = {fold.parameter!r}: fold_curve follows folds in c")
    direction = 1.0 if stop > fold.params.omega else -1.0
    omegas, folds = [fold.params.omega], [fold]
    h = step
    while (stop - omegas[-1]) * direction > 1e-12 and h >= min_step:
        omega = omegas[-1] + direction * min(h, abs(stop - omegas[-1]))
        try:
            nxt = locate_fold(
                folds[-1].params.replace(omega=omega),
                fold.period,
                "c",
                folds[-1].point,
                folds[-1].value,
                steps_per_period=DEFAULT_STEPS_PER_PERIOD,
            )
        except OrbitNotFound:
            h *= 0.5
            continue
        if nxt.value <= 0:
            break
        omegas.append(omega)
        folds.append(nxt)
        h = min(2 * h, step)
    return np.array(omegas), folds
