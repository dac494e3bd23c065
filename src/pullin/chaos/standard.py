"""The Chirikov standard map p' = p + k sin q, q' = q + p' (both mod 2 pi), with its tangent:
the textbook case on which the indicators of ``pullin.chaos`` are validated.

Its rotational invariant circles are known: at k = 0.5 most of the phase space is filled with
them; the last one, the golden-mean circle (rotation number (sqrt 5 - 1)/2), breaks at Greene's
k_c = 0.971635 (J. M. Greene, J. Math. Phys. 20 (1979) 1183); at k = 1.5 most of the phase space
is chaotic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .birkhoff import _wb_halves, digits_of, megno_from_growth

TWO_PI = 2.0 * math.pi
GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0  # the golden mean, the rotation number of Greene's circle
GREENE_K = 0.971635  # Greene's critical k of the golden-mean circle


@njit(cache=True)
def standard_orbit(q0, p0, k, n, u0, u1):
    """n iterates of the standard map from (q0, p0), q and p kept in [0, 2 pi) (an unreduced q
    would cost digits: q ~ 1e6 after 4e5 iterates), and a deviation vector (u0, u1) through
    the tangent map dp' = dp + k cos q dq, dq' = dq + dp', renormalised every iterate.

    Returns q (n + 1), p (n + 1), the rotation increments P_{j+1} / 2 pi (n) and the log growth
    factors ln d_j (n). P is the lift of p continued from p0 in [0, 2 pi): p plus 2 pi times the
    whole turns that the reduction removed, so P_{j+1} = q_{j+1} - q_j for the lifted q, and
    the increments are continuous along the orbit. (p / 2 pi itself jumps by 1 where an orbit
    crosses p = 0 mod 2 pi, in the 0/1 libration islands and the chaotic sea, and its digits
    measured the jump: 36 of the 144 starts of a 12 x 12 torus grid at k = 0.9 failed the
    rotation-digits test alone.) On an orbit that stays in 0 <= p < 2 pi the two agree bit
    for bit."""
    q = np.empty(n + 1)
    p = np.empty(n + 1)
    rot = np.empty(n)
    logd = np.empty(n)
    q[0] = q0 % TWO_PI
    p[0] = p0 % TWO_PI
    norm = math.hypot(u0, u1)
    a = u0 / norm
    b = u1 / norm
    turns = 0  # P = p + 2 pi turns
    for j in range(n):
        c = k * math.cos(q[j])
        s = p[j] + k * math.sin(q[j])
        pn = s % TWO_PI
        turns += round((s - pn) / TWO_PI)  # s - pn: a whole multiple of 2 pi
        q[j + 1] = (q[j] + pn) % TWO_PI
        p[j + 1] = pn
        rot[j] = pn / TWO_PI + turns
        b2 = b + c * a
        a2 = a + b2
        norm = math.hypot(a2, b2)
        logd[j] = math.log(norm)
        a = a2 / norm
        b = b2 / norm
    return q, p, rot, logd


@dataclass(frozen=True)
class StandardIndicators:
    """The indicators of one standard-map orbit of 2 ``half`` iterates: the digits of the WB
    averages of cos q and of the rotation increments (``standard_orbit``'s, continuous along
    the orbit), the rotation number (turns of the lifted q per iterate; mod 1 it is the map's),
    MEGNO <Y> and the finite-time Lyapunov exponent (per iterate), and the range of p visited
    (p reduced to [0, 2 pi))."""

    k: float
    half: int
    dig_cos: float
    dig_rot: float
    rotation: float
    megno: float
    ftle: float
    p_range: tuple[float, float]

    @property
    def digits(self) -> float:
        """min(dig_cos, dig_rot): the orbit's converged digits."""
        return min(self.dig_cos, self.dig_rot)


def standard_indicators(q0: float, p0: float, k: float, half: int, u=(1.0, 0.3)):
    """``StandardIndicators`` of the orbit from (q0, p0) over 2 ``half`` iterates of the
    standard map with parameter ``k`` (deviation vector ``u`` at the start)."""
    if half < 2:
        raise ValueError(f"half = {half} is too short: at least 2 iterates per half")
    q, p, rot, logd = standard_orbit(float(q0), float(p0), float(k), 2 * half, u[0], u[1])
    c1, c2 = _wb_halves(np.cos(q[: 2 * half]), half)
    r1, r2 = _wb_halves(rot, half)
    megno, _, ftle = megno_from_growth(logd)
    return StandardIndicators(
        float(k),
        int(half),
        float(digits_of(c1 - c2)),
        float(digits_of(r1 - r2)),
        0.5 * (r1 + r2),
        float(megno[-1]),
        float(ftle[-1]),
        (float(p.min()), float(p.max())),
    )


def circle_start(
    k: float,
    rotation: float = GOLDEN,
    lo: float = 4.0,
    hi: float = 4.3,
    half: int = 10_000,
    iterations: int = 45,
) -> float:
    """The p0 on the symmetry line q = 0 whose orbit has the WB rotation number ``rotation``,
    by bisection (the twist makes the rotation number increase with p along the line). Where
    the circle exists (k < GREENE_K for the golden mean) the start lies on it; past its break
    the bisection still converges, to a point of the chaotic layer that replaced it."""
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if standard_indicators(0.0, mid, k, half).rotation < rotation:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
