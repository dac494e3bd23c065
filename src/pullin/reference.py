"""Independent references: SciPy's DOP853, a plain per-trajectory numba RK4 loop, and a
numerical maximisation for Theorem 3.1.

Used by the tests and by ``make bench``. Neither shares code with the engine: the right-hand
side is written out again here, with V(t) = Vd + f cos(omega t) evaluated at each call.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from scipy.integrate import DOP853, solve_ivp
from scipy.optimize import brentq, minimize_scalar

from .fates import Fate, fate_code
from .model import Params


def rhs(params: Params):
    """The first-order form of eq. (4.1), and with it the variational equations, for SciPy."""
    a, k3, c, vd, f, w = params.alpha, params.cubic, params.c, params.Vd, params.f, params.omega

    def field(t, y):
        x, v = y[0], y[1]
        V2 = (vd + f * math.cos(w * t)) ** 2
        acc = -c * v - (x - a * x * abs(x) + k3 * x**3) + V2 / (1 - x) ** 2
        if y.size == 2:
            return np.array([v, acc])
        dfdx = -(1 - 2 * a * abs(x) + 3 * k3 * x**2) + 2 * V2 / (1 - x) ** 3
        J = y[2:].reshape(2, 2)
        A = np.array([[0.0, 1.0], [dfdx, -c]])
        return np.concatenate([[v, acc], (A @ J).ravel()])

    return field


def dop853_sections(
    params: Params, x0: float, v0: float, periods: int, *, rtol=1e-12, atol=1e-14, jacobian=False
):
    """Section states at t = 0, T, ..., periods T by DOP853 (and DP^n if ``jacobian``)."""
    y0 = np.array([x0, v0] + ([1.0, 0.0, 0.0, 1.0] if jacobian else []))
    T = params.period
    sol = solve_ivp(
        rhs(params),
        (0.0, periods * T),
        y0,
        method="DOP853",
        rtol=rtol,
        atol=atol,
        t_eval=np.arange(periods + 1) * T,
    )
    if sol.status != 0:
        raise RuntimeError(f"DOP853 failed: {sol.message}")
    if jacobian:
        return sol.y[:2].T, sol.y[2:, -1].reshape(2, 2)
    return sol.y[:2].T


# DOP853's dense output on a step is a polynomial of degree 7 in s = (t - t_old) / h: its
# values at 8 Chebyshev nodes of [0, 1] give its power coefficients, and those its Bernstein
# coefficients, whose range bounds the polynomial's on the step
_NODES = 0.5 - 0.5 * np.cos((2 * np.arange(8) + 1) * np.pi / 16)
_TO_POWER = np.linalg.inv(np.vander(_NODES, 8, increasing=True))
_TO_BERNSTEIN = (
    np.array(
        [[math.comb(k, i) / math.comb(7, i) if i <= k else 0.0 for i in range(8)] for k in range(8)]
    )
    @ _TO_POWER
)


def _first_reach(coef: np.ndarray, level: float, sign: float) -> float | None:
    """The first s in [0, 1] with sign (p(s) - level) >= 0 for the polynomial p (power
    coefficients ``coef``), or None: p is monotone between its critical points, so the first
    of those (with the ends) past the level brackets the crossing."""
    P = np.polynomial.polynomial
    crit = P.polyroots(P.polytrim(P.polyder(coef)))
    inner = sorted(r.real for r in crit if abs(r.imag) < 1e-12 and 0.0 < r.real < 1.0)
    points = [0.0, *inner, 1.0]
    g = [sign * (P.polyval(s, coef) - level) for s in points]
    for j, value in enumerate(g):
        if value >= 0.0:
            if j == 0:
                return 0.0
            return brentq(
                lambda s: sign * (P.polyval(s, coef) - level),
                points[j - 1],
                points[j],
                xtol=1e-15,
            )
    return None


def dop853_fate(
    params: Params,
    x0: float,
    v0: float,
    periods: int,
    pull_in_x: float,
    escape_x: float,
    *,
    rtol=1e-10,
    atol=1e-12,
):
    """Fate of one trajectory by DOP853 at the thresholds of scan: PULL_IN once x(t) >=
    pull_in_x, ESCAPED once x(t) <= escape_x (-inf: never), BOUNDED if neither by periods T.

    x(t) between the steps counts: a step whose end is past a threshold, or in which v changes
    sign (a turning point of x; two in one step would take a step over half an oscillation,
    which the error control refuses), is checked on its dense output, whose range on the step
    is bounded by its Bernstein coefficients and found at its critical points. An excursion
    past a threshold and back within one step is seen, so the fate does not depend on where
    the steps fall (a terminal event needs a sign change at the steps' ends).

    Returns (fate, time of the event or periods T, number of right-hand-side calls)."""
    t_end = periods * params.period
    solver = DOP853(rhs(params), 0.0, np.array([x0, v0], dtype=float), t_end, rtol=rtol, atol=atol)
    checks = [(Fate.PULL_IN, pull_in_x, 1.0), (Fate.ESCAPED, escape_x, -1.0)]
    checks = [(fate, level, sign) for fate, level, sign in checks if math.isfinite(level)]
    for fate, level, sign in checks:
        if sign * (x0 - level) >= 0:
            return fate, 0.0, solver.nfev
    while solver.status == "running":
        v_old = solver.y[1]
        message = solver.step()
        if solver.status == "failed":
            raise RuntimeError(f"DOP853 failed at t = {solver.t}: {message}")
        x, v = solver.y
        if v_old * v > 0 and all(sign * (x - level) < 0 for _, level, sign in checks):
            continue  # no turning point of x, and the step ends short of the thresholds
        dense = solver.dense_output()
        values = dense(dense.t_old + _NODES * (dense.t - dense.t_old))[0]
        bern = _TO_BERNSTEIN @ values
        hits = []
        for fate, level, sign in checks:
            if np.max(sign * (bern - level)) >= 0:
                s = _first_reach(_TO_POWER @ values, level, sign)
                if s is not None:
                    hits.append((dense.t_old + s * (dense.t - dense.t_old), fate))
        if hits:
            t, fate = min(hits)
            return fate, float(t), solver.nfev
    return Fate.BOUNDED, float(solver.t), solver.nfev


@njit(cache=True)
def _rk4_field(t, x, v, alpha, cubic, c, vd, f, w):
    V = vd + f * math.cos(w * t)
    return v, -c * v - (x - alpha * x * abs(x) + cubic * x * x * x) + V * V / ((1 - x) * (1 - x))


@njit(cache=True)
def _rk4_one(x, v, periods, steps, T, alpha, cubic, c, vd, f, w, rule):
    h = T / steps
    for k in range(periods * steps):
        t = k * h
        k1x, k1v = _rk4_field(t, x, v, alpha, cubic, c, vd, f, w)
        k2x, k2v = _rk4_field(
            t + h / 2, x + h / 2 * k1x, v + h / 2 * k1v, alpha, cubic, c, vd, f, w
        )
        k3x, k3v = _rk4_field(
            t + h / 2, x + h / 2 * k2x, v + h / 2 * k2v, alpha, cubic, c, vd, f, w
        )
        k4x, k4v = _rk4_field(t + h, x + h * k3x, v + h * k3v, alpha, cubic, c, vd, f, w)
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        code = fate_code(x, v, rule)
        if code != 0.0:
            return int(code), k + 1
    return 0, periods * steps


@njit(cache=True, parallel=True)
def rk4_fates(x0, v0, periods, steps, T, alpha, cubic, c, vd, f, w, rule):
    """The plain baseline: classical RK4, one trajectory at a time (parallel over
    trajectories, as the engine is), cos() in the right-hand side, stopping by the same fate
    rule as scan (``FateRule.packed()``). Returns (fates, steps taken)."""
    n = x0.size
    fates = np.zeros(n, dtype=np.int8)
    taken = np.zeros(n, dtype=np.int64)
    for i in prange(n):
        fate, steps_taken = _rk4_one(
            x0[i], v0[i], periods, steps, T, alpha, cubic, c, vd, f, w, rule
        )
        fates[i] = fate
        taken[i] = steps_taken
    return fates, taken


def max_graphene_product(alpha: float) -> float:
    """max of (x - alpha x|x|)(1 - x)^2 on [0, min(1, 1/alpha)] by bounded scalar minimisation
    (xatol 1e-12), started from the best of 2001 grid points: the independent check of
    Theorem 3.1's closed form A_alpha."""
    beta = 1.0 if alpha <= 1 else 1.0 / alpha
    xs = np.linspace(0.0, beta, 2001)
    ys = (xs - alpha * xs * np.abs(xs)) * (1 - xs) ** 2
    k = int(np.argmax(ys))
    lo, hi = xs[max(k - 1, 0)], xs[min(k + 1, xs.size - 1)]
    best = minimize_scalar(
        lambda x: -(x - alpha * x * abs(x)) * (1 - x) ** 2,
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-12},
    )
    return float(max(-best.fun, ys[k]))
