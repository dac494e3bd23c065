"""Splitting schemes and their tables for one forcing period.

The vector field of eq. (4.1) is split into A: x' = v, v' = -c v, t' = 1 (a damped drift,
solved exactly: x += v (1 - e^{-c tau})/c, v *= e^{-c tau}) and B: v' = -h(x) + V(t)^2/(1 - x)^2
at frozen t (a kick). Both are exact flows and [B,[B,[B,A]]] = 0 (B is a velocity kick that
depends on (x, t) only, A is linear in v), so the Runge-Kutta-Nystrom splittings apply with
their smaller error constants. A symmetric scheme is a palindrome of kicks b_0 .. b_s around
drifts a_1 .. a_s; consecutive steps merge their last and first kicks, so a step costs s force
evaluations.

A fixed step h = T/N (N = ``steps_per_period``) lands exactly on the section t = kT, and the
kick times of a period are the same for every trajectory and every period, so V(t)^2 is
tabulated once (``tables``). The composition of kicks (det 1) and damped drifts (det
e^{-c tau}) is conformally symplectic: the numerical map contracts area by exactly e^{-cT} per
period, as the flow does (Liouville), and at c = 0 it is area preserving and, with V even in t,
exactly time reversible; RK4 would instead add an O(h^4) numerical damping that competes with
the c* ~ 1e-5 at which the paper's long orbits die.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import Params

MIN_STEPS_PER_PERIOD = 8  # the forcing cos(omega t) sampled at least 8 times per period
# The step must resolve the natural period 2 pi of the dimensionless spring (section 3.1 makes
# the linear spring's frequency 1): at least this many steps per 2 pi. A necessary condition
# only; accuracy is set by N (tests/test_integrate.py measures the error against DOP853).
MIN_STEPS_PER_NATURAL_PERIOD = 16
MAX_STEP = 2 * math.pi / MIN_STEPS_PER_NATURAL_PERIOD


def _symmetric(kicks, drifts, *, middle: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """A palindromic scheme (starting and ending with a kick) from the first half of its kicks
    and drifts as published; the middle coefficient (``middle`` = "kick" or "drift") is
    derived so that kicks and drifts each sum to 1, and the other half is mirrored."""
    kicks, drifts = tuple(kicks), tuple(drifts)
    if middle == "kick":  # an odd number of kicks: b_1 .. b_k, 1 - 2 sum, b_k .. b_1
        b = (*kicks, 1.0 - 2.0 * sum(kicks), *kicks[::-1])
        half = 0.5 - sum(drifts)
        a = (*drifts, half, half, *drifts[::-1])
    else:  # an odd number of drifts: a_1 .. a_k, 1 - 2 sum, a_k .. a_1
        half = 0.5 - sum(kicks)
        b = (*kicks, half, half, *kicks[::-1])
        a = (*drifts, 1.0 - 2.0 * sum(drifts), *drifts[::-1])
    return b, a


# S. Blanes and P.C. Moan, J. Comput. Appl. Math. 142 (2002) 313-330, as transcribed in
# mockingbirdnest/Principia, integrators/methods.hpp (BlanesMoan2002S6, ...SRKN6B, ...SRKN11B).
#
# S_6 (their Table 2): 6 stages, order 4 for any splitting A + B (its a_i are our kicks).
# SRKN_6^b and SRKN_11^b (Table 3): 6 stages order 4 and 11 stages order 6, for RKN problems
# ([B,[B,[B,A]]] = 0, B the kick), kick first.
#
# Measured at equal cost (force evaluations per period F = stages x N) against DOP853
# restarted at every crossing of x = 0 (rtol 2.5e-14), max error of (x, v) after 50 periods,
# geometric mean over 12 section-4 orbits (alpha 0.5, Vd 0.01, f 0.3, omega 1.21 and 1.3,
# c = 0 and 1e-3) that cross x = 0 64-78 times, and over 12 orbits whose force is smooth along
# them (they never cross 0, or alpha = 0):
#
#                  crossing x = 0                   smooth along the orbit
#   F            384       768       1536          384       768       1536
#   S_6        1.5e-7    3.2e-8    4.0e-9        1.7e-9    1.1e-10   6.8e-12
#   SRKN_6^b   3.0e-7    3.6e-8    3.9e-9        1.7e-9    1.0e-10   6.5e-12
#   SRKN_11^b  3.6e-7    4.1e-8    4.7e-9        1.7e-12   5.8e-14   1.9e-14
#
# Where orbits cross the kink of h(x) = x - alpha x|x| (h'' jumps at 0: section 4 does so
# constantly), every method converges at about order 3 and none is consistently better per
# force evaluation; S_6 is the most accurate there at F = 384 (N = 64) and stays the default.
# SRKN_11^b is 100-1000x more accurate where the force is smooth (alpha = 0, or orbits that
# stay on one side of x = 0): choose it there, at N scaled by 6/11 for the same cost. The
# worst one-period error of S_6 over 200 section-4 orbit points is 8.9e-8 (omega 1.3) and
# 1.1e-7 (omega 1.21) at N = 64, 1.1e-8 and 1.2e-8 at N = 128.
SCHEMES: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {
    "s6": _symmetric(
        (0.0792036964311957, 0.353172906049774, -0.0420650803577195),
        (0.209515106613362, -0.143851773179818),
        middle="kick",
    ),
    "srkn6b": _symmetric(
        (0.0829844064174052, 0.396309801498368, -0.0390563049223486),
        (0.245298957184271, 0.604872665711080),
        middle="kick",
    ),
    "srkn11b": _symmetric(
        (
            0.0414649985182624,
            0.198128671918067,
            -0.0400061921041533,
            0.0752539843015807,
            -0.0115113874206879,
        ),
        (
            0.123229775946271,
            0.290553797799558,
            -0.127049212625417,
            -0.246331761062075,
            0.357208872795928,
        ),
        middle="drift",
    ),
    "verlet": ((0.5, 0.5), (1.0,)),  # Stormer-Verlet, order 2: a check of the order test
}
SCHEME_ORDER = {"s6": 4, "srkn6b": 4, "srkn11b": 6, "verlet": 2}
DEFAULT_SCHEME = "s6"
DEFAULT_STEPS_PER_PERIOD = 128


def check_int(name: str, value, minimum: int) -> int:
    """``value`` as an int >= minimum, or a TypeError / ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} = {value} is out of range: it must be >= {minimum}")
    return int(value)


def check_steps(params: Params, steps_per_period) -> int:
    """N = ``steps_per_period`` as an int, or a ValueError that names it and the smallest N that
    resolves both the forcing (>= MIN_STEPS_PER_PERIOD) and the spring's natural period (step
    T/N <= MAX_STEP)."""
    n = check_int("steps_per_period", steps_per_period, MIN_STEPS_PER_PERIOD)
    if params.period / n > MAX_STEP * (1 + 1e-12):
        needed = math.ceil(params.period / MAX_STEP)
        raise ValueError(
            f"steps_per_period = {n} is too coarse for omega = {params.omega:.6g}: the step "
            f"T/N = {params.period / n:.4g} must resolve the spring's natural period 2 pi with "
            f"at least {MIN_STEPS_PER_NATURAL_PERIOD} steps (T/N <= {MAX_STEP:.4g}); use "
            f"steps_per_period >= {needed}"
        )
    return n


def check_scheme(scheme: str) -> str:
    if scheme not in SCHEMES:
        raise ValueError(f"scheme = {scheme!r} is unknown: choose one of {sorted(SCHEMES)}")
    return scheme


@dataclass(frozen=True)
class Tables:
    """One period of a splitting scheme, tabulated.

    The period is K(kick0_w at t = 0), then pairs i = 0 .. N s - 1: drift (drift_g, drift_e)[i % s]
    followed by a kick of weight kick_w[i] with V^2 = kick_V2[i]. The last kick of each step
    is merged with the first kick of the next (both at t = k h); the period's last kick is not,
    so the state after it lies on the section t = T.
    """

    stages: int
    kick0_w: float
    kick0_V2: float
    kick_w: np.ndarray
    kick_V2: np.ndarray
    drift_g: np.ndarray
    drift_e: np.ndarray

    @property
    def steps(self) -> int:
        return self.kick_w.size // self.stages

    def packed(self) -> tuple:
        """The tables as the tuple the kernels take."""
        return (
            self.kick0_w,
            self.kick0_V2,
            self.kick_w,
            self.kick_V2,
            self.drift_g,
            self.drift_e,
            self.stages,
        )

    def segment(self, k0: int, k1: int) -> Tables:
        """Steps k0 .. k1 - 1 of the period as tables of their own: the flow map from t = k0 h
        to t = k1 h (0 <= k0 < k1 <= N), for multiple shooting."""
        s, n = self.stages, self.steps
        if not 0 <= k0 < k1 <= n:
            raise ValueError(f"segment ({k0}, {k1}) is out of range: 0 <= k0 < k1 <= {n}")
        kick_w = self.kick_w[k0 * s : k1 * s].copy()
        if k1 < n:  # undo the merge with the next step's first kick
            kick_w[-1] -= self.kick0_w
        start_V2 = self.kick0_V2 if k0 == 0 else float(self.kick_V2[k0 * s - 1])
        return Tables(
            s,
            self.kick0_w,
            start_V2,
            kick_w,
            self.kick_V2[k0 * s : k1 * s].copy(),
            self.drift_g,
            self.drift_e,
        )


def tables(
    params: Params, steps_per_period: int = DEFAULT_STEPS_PER_PERIOD, scheme: str = DEFAULT_SCHEME
) -> Tables:
    """Tabulate ``scheme`` for one period of ``params`` with N = ``steps_per_period`` steps
    (checked by ``check_steps``)."""
    b, a = (np.asarray(z, dtype=float) for z in SCHEMES[check_scheme(scheme)])
    n = check_steps(params, steps_per_period)
    s = a.size
    h = params.period / n
    tau = a * h
    drift_g = tau.copy() if params.c == 0 else -np.expm1(-params.c * tau) / params.c
    drift_e = np.exp(-params.c * tau)
    step = np.repeat(np.arange(n), s)
    stage = np.tile(np.arange(s), n)
    phase = (step + np.cumsum(a)[stage]) / n  # kick time / T
    w = b[stage + 1] * h
    merged = (stage == s - 1) & (step < n - 1)
    w[merged] += b[0] * h
    V2 = (params.Vd + params.f * np.cos(2.0 * np.pi * phase)) ** 2
    return Tables(s, b[0] * h, (params.Vd + params.f) ** 2, w, V2, drift_g, drift_e)
