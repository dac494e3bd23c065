"""Independent references: SciPy's DOP853, a plain per-trajectory numba RK4 loop, and a
numerical maximisation for Theorem 3.1.

Used by the tests and by ``make bench``. Neither shares code with the engine: the right-hand
side is written out again here, with V(t) = Vd + f cos(omega t) evaluated at each call.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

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
    """Fate of one trajectory by DOP853 with terminal events at the same thresholds as scan.

    Returns (fate, time of the event or periods T, number of right-hand-side calls)."""

    def pull(t, y):
        return y[0] - pull_in_x

    def escape(t, y):
        return y[0] - escape_x if math.isfinite(escape_x) else -1.0

    pull.terminal = True
    escape.terminal = True
    escape.direction = -1
    sol = solve_ivp(
        rhs(params),
        (0.0, periods * params.period),
        [x0, v0],
        method="DOP853",
        rtol=rtol,
        atol=atol,
        events=[pull, escape],
    )
    if sol.t_events[0].size:
        return Fate.PULL_IN, float(sol.t_events[0][0]), sol.nfev
    if sol.t_events[1].size:
        return Fate.ESCAPED, float(sol.t_events[1][0]), sol.nfev
    return Fate.BOUNDED, float(sol.t[-1]), sol.nfev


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
