"""Weighted Birkhoff (WB) averages and their digits, the checkpoint ladder they are streamed
over, MEGNO from one deviation vector's growth factors, and the resonance test of a rotation
number.

The weight w(t) = exp(-1/(t(1 - t))) on (0, 1) (0 at the ends) makes the average of a smooth
observable along a quasi-periodic orbit converge faster than any power of the length, while on
a chaotic orbit it converges no faster than the plain average (Das, Saiki, Sander and Yorke,
Nonlinearity 30 (2017) 4111; Sander and Meiss, Physica D 411 (2020) 132569). The *digits* of an
orbit of length 2M compare the averages over its two halves: -log10 |WB_M(z_0) - WB_M(z_M)|.
On our map the circles are only finitely smooth (h'' jumps at x = 0), so the digits grow like
~2-2.5 log10 M instead of without bound: CALIBRATION.md's threshold of 6 digits reflects that.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .._memory import check_memory

DIG_CAP = 17.0  # the digits of two averages that agree to the last bit

# The horizons 2 M of the checkpoint ladder: steps of about sqrt(2) (CALIBRATION.md section 5 used
# 2 x {100, 125, 150, 200, 250, 350, 500, 700, 1000, 1400, 2000, 4000}), continued.
LADDER_HALVES = (
    10, 15, 20, 25, 35, 50, 70, 100, 125, 150, 200, 250, 350, 500, 700, 1000, 1400, 2000,
    2800, 4000, 5600, 8000, 11200, 16000, 22400, 32000, 44800, 64000, 89600, 128000,
)  # fmt: skip
FIRST_HALF = 100  # the ladder starts at 2 x 100 periods unless the horizon is shorter
MIN_LAST_RATIO = 1.2  # the last two horizons at least this far apart (else the one below goes)


@njit(cache=True)
def wb_weights(m):
    """The unnormalised weights w(k/m), k = 0 .. m-1 (w(0) = 0)."""
    w = np.zeros(m)
    for k in range(1, m):
        t = k / m
        w[k] = math.exp(-1.0 / (t * (1.0 - t)))
    return w


@njit(cache=True)
def _wb_halves(values, m):
    """(WB of values[:m], WB of values[m:2m]), each summed in index order (the kernels stream
    the same sums in the same order, so their digits agree with these to the last bit)."""
    w = wb_weights(m)
    total = 0.0
    for k in range(m):
        total += w[k]
    a = 0.0
    b = 0.0
    for k in range(m):
        a += w[k] * values[k]
        b += w[k] * values[m + k]
    return a / total, b / total


@njit(cache=True, inline="always")
def digits_of(difference):
    """-log10 |difference|, capped at DIG_CAP (also for a difference of 0)."""
    d = abs(difference)
    return DIG_CAP if d == 0.0 else min(DIG_CAP, -math.log10(d))


class WBDigits(NamedTuple):
    """The digits of a WB average and the averages they compare."""

    digits: float
    average: float
    first: float
    second: float


def weighted_birkhoff_digits(values) -> WBDigits:
    """Weighted Birkhoff average of an observable along an orbit, and how many digits of it
    are converged.

    The orbit's values f(z_0), ..., f(z_{2M-1}) are split into two halves of M; each half is
    averaged with the weight w(t) = exp(-1/(t(1 - t))) at t = k/M (Das, Saiki, Sander and
    Yorke 2017), and the digits are -log10 of the difference of the two averages, capped at
    17 (Sander and Meiss 2020 use the same two-halves test). On an orbit of a smooth invariant
    circle (or torus) the averages converge faster than any power of M and the digits grow
    with M; on a chaotic orbit they stall at a few. Works for any observable of any map: the
    values are all it needs.


    Parameters
    ----------
    values : array_like
        A 1-d array of finite observable values along one orbit, at least 4 of them; an odd
        last value is ignored (2M values are used).

    Returns
    -------
    WBDigits
        ``digits`` (float in [-inf, 17]: -log10 |first - second|), ``average`` (the mean of
        the two halves' averages: the WB estimate of the space average), ``first`` and
        ``second`` (the two halves' averages).

    References
    ----------
    S. Das, Y. Saiki, E. Sander and J. A. Yorke, "Quantitative quasiperiodicity",
    Nonlinearity 30 (2017) 4111-4140. E. Sander and J. D. Meiss, "Birkhoff averages and rotational
    invariant circles for area-preserving maps", Physica D 411 (2020) 132569.
    """
    arr = np.asarray(values, dtype=float)
    if arr.ndim != 1:
        raise ValueError(f"values must be a 1-d array, got shape {arr.shape}")
    if arr.size < 4:
        raise ValueError(f"values holds {arr.size} value(s): at least 4 are needed (2 halves)")
    if not np.isfinite(arr).all():
        raise ValueError("values must all be finite")
    a, b = _wb_halves(np.ascontiguousarray(arr), arr.size // 2)
    return WBDigits(float(digits_of(a - b)), 0.5 * (a + b), a, b)


def ladder(periods: int, first: int = FIRST_HALF) -> np.ndarray:
    """The checkpoint horizons (even numbers of periods) up to ``periods``: 2 M for M in
    LADDER_HALVES from ``first`` on, then ``periods`` itself (rounded down to even) as the last
    one, the one below dropped if it is closer than MIN_LAST_RATIO. A horizon under 2 x
    ``first`` gives a single checkpoint."""
    last = 2 * (int(periods) // 2)
    if last < 4:
        raise ValueError(f"periods = {periods} is too short: the digits need at least 4 periods")
    halves = [m for m in LADDER_HALVES if m >= first and 2 * m < last]
    while halves and last / (2 * halves[-1]) < MIN_LAST_RATIO:
        halves.pop()
    return np.array([2 * m for m in halves] + [last], dtype=np.int64)


def check_horizons(horizons) -> np.ndarray:
    """Horizons as a strictly increasing int64 array of even numbers >= 4, or a ValueError."""
    h = np.atleast_1d(np.asarray(horizons))
    if h.ndim != 1 or h.size == 0 or not np.issubdtype(h.dtype, np.integer):
        raise ValueError(f"horizons = {horizons!r} must be a non-empty 1-d list of integers")
    h = h.astype(np.int64)
    if (h < 4).any() or (h % 2).any() or (np.diff(h) <= 0).any():
        raise ValueError(f"horizons = {h.tolist()} must be even, >= 4 and strictly increasing")
    return h


def weight_table_bytes(horizons) -> int:
    """The bytes of ``weight_tables(horizons)``: H rows of max M weights and the H sums. It
    grows with the longest horizon (the kernels read each weight from the table)."""
    halves = np.asarray(horizons, dtype=np.int64) // 2
    return 8 * halves.size * (int(halves.max()) + 1)


def weight_tables(horizons: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The weights of every checkpoint, precomputed once: (H, max M) table w(k/M) (zero
    padded) and the (H,) sums W_M (in index order, as ``_wb_halves`` sums them). Refused up
    front (a ValueError) if the table would not fit in memory."""
    halves = np.asarray(horizons) // 2
    check_memory(
        weight_table_bytes(horizons),
        f"a horizon of {2 * int(halves.max())} periods",
        f"the weight tables of {halves.size} checkpoints",
        "use a shorter horizon",
    )
    table = np.zeros((halves.size, int(halves.max())))
    sums = np.zeros(halves.size)
    for j, m in enumerate(halves):
        w = wb_weights(int(m))
        table[j, : int(m)] = w
        total = 0.0
        for value in w:  # the same order as _wb_halves
            total += value
        sums[j] = total
    return table, sums


def megno_from_growth(logd) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(MEGNO <Y>(n), Y(n), FTLE(n)) for n = 1 .. N from the per-iterate log growth factors
    ln d_k of one renormalised deviation vector (Cincotta, Giordano and Simo, Physica D 182
    (2003) 151): Y(n) = (2/n) sum_{k<=n} k ln d_k, <Y>(n) = (1/n) sum_{m<=n} Y(m) -> 0 on a
    stable periodic orbit, -> 2 on a quasi-periodic one, ~ lambda n / 2 on a chaotic one with
    Lyapunov exponent lambda; FTLE(n) = (1/n) sum_{k<=n} ln d_k."""
    logd = np.asarray(logd, dtype=float)
    n = np.arange(1, logd.size + 1)
    y = 2.0 * np.cumsum(n * logd) / n
    return np.cumsum(y) / n, y, np.cumsum(logd) / n


@njit(cache=True, inline="always")
def locked_denominator(rot, dig_rot, qmax, fac, floor):
    """The smallest q <= qmax with |rot - p/q| < max(fac 10^-dig_rot, floor) for some p (0:
    none): the rotation number is locked to (its orbit sits in or next to) a p/q chain."""
    tol = max(fac * 10.0 ** (-dig_rot), floor)
    for q in range(1, qmax + 1):
        e = abs(rot * q - math.floor(rot * q + 0.5)) / q
        if e < tol:
            return q
    return 0


def resonance_q(rot, dig_rot, qmax: int = 60, fac: float = 3.0, floor: float = 1e-9):
    """``locked_denominator`` of arrays of rotation numbers and their digits (0 where NaN)."""
    rot, dig = np.broadcast_arrays(np.asarray(rot, float), np.asarray(dig_rot, float))
    out = np.zeros(rot.shape, dtype=np.int64)
    flat = out.reshape(-1)
    for i, (r, d) in enumerate(zip(rot.ravel(), dig.ravel(), strict=True)):
        if np.isfinite(r) and np.isfinite(d):
            flat[i] = locked_denominator(float(r), float(d), qmax, fac, floor)
    return out


@njit(cache=True)
def max_gap(alpha, n):
    """The largest gap between the n points {k alpha}, k = 0 .. n-1, of the circle of length 1,
    by the three-distance theorem (Sos 1958): with the continued-fraction denominators q_j of
    alpha and eta_j = ||q_j alpha||, choose j with q_j + q_{j-1} <= n < q_{j+1} + q_j and write
    n = m q_j + q_{j-1} + r (0 <= r < q_j); the gaps are eta_j, eta_{j-1} - m eta_j and
    eta_{j-1} - (m - 1) eta_j, the last the largest. An orbit of rotation number alpha on an
    invariant circle has visited its circle (in the conjugating angle) to within this gap."""
    a = alpha - math.floor(alpha)
    if n <= 1:
        return 1.0
    q_prev, q_cur = 0, 1
    e_prev, e_cur = 1.0, a
    while e_cur > 0.0:
        c = math.floor(e_prev / e_cur)
        q_next = c * q_cur + q_prev
        if q_next + q_cur > n:
            return e_prev - ((n - q_prev) // q_cur - 1) * e_cur
        q_prev, q_cur, e_prev, e_cur = q_cur, q_next, e_cur, e_prev - c * e_cur
    return 1.0 / q_cur  # alpha = p / q_cur exactly, n >= q_cur: q_cur points
