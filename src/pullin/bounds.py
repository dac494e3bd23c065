"""Analytic results of sections 2-3: Theorem 2.1's verdict, A_alpha (Theorem 3.1), the
constant-voltage dynamic pull-in bound of SKNW19 and the pull-in lemma's sufficient voltage."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

import numpy as np

from .model import real_roots

# grid on (-inf, 1): geometric towards -inf, fine on [0, 1), stopping short of the plate
_LEFT = -np.geomspace(1e6, 1e-9, 4000)
_RIGHT = np.linspace(0.0, 1.0 - 1e-9, 8001)


class Verdict(Enum):
    """Theorem 2.1's conclusion about T-periodic solutions."""

    EXISTS = "a T-periodic solution exists"
    NONE = "no periodic solution exists"
    INCONCLUSIVE = "Theorem 2.1 decides nothing"


@dataclass(frozen=True)
class Theorem21:
    """Theorem 2.1 applied: the verdict and the roots it rests on.

    upper_roots: roots of h(x) = V_M^2/(1 - x)^2 in [0, 1) (lower solutions x_l);
    lower_roots: roots of h(x) = V_m^2/(1 - x)^2 in (-inf, 1); h_roots: roots of h in (-inf, 1).
    """

    verdict: Verdict
    upper_roots: np.ndarray
    lower_roots: np.ndarray
    h_roots: np.ndarray


def theorem_2_1(h: Callable[[np.ndarray], np.ndarray], V_m: float, V_M: float) -> Theorem21:
    """Theorem 2.1 for x'' + C x' + h(x) = V(t)^2/(1 - x)^2 with V_m = min|V|, V_M = max|V|:
    a periodic solution exists if h(x) = V_M^2/(1-x)^2 has a root in [0, 1); none exists if
    h(x) = V_m^2/(1-x)^2 has no root in (-inf, 1) while h has one there."""
    if not 0 <= V_m <= V_M or not math.isfinite(V_M):
        raise ValueError(f"V_m = {V_m}, V_M = {V_M} are out of range: 0 <= V_m <= V_M < inf")
    everywhere = np.concatenate([_LEFT, _RIGHT])
    upper = real_roots(lambda x: h(x) * (1 - x) ** 2 - V_M**2, _RIGHT)
    lower = real_roots(lambda x: h(x) * (1 - x) ** 2 - V_m**2, everywhere)
    h_roots = real_roots(h, everywhere)
    if upper.size:
        verdict = Verdict.EXISTS
    elif lower.size == 0 and h_roots.size:
        verdict = Verdict.NONE
    else:
        verdict = Verdict.INCONCLUSIVE
    return Theorem21(verdict, upper, lower, h_roots)


def a_alpha(alpha: float) -> float:
    """A_alpha of Theorem 3.1 (eq. 3.3): the maximum of (x - alpha x|x|)(1 - x)^2 on
    [0, min(1, 1/alpha)], attained at x_1 = (3 + 2 alpha - mu)/(8 alpha), mu^2 = 4a^2 - 4a + 9.

    Evaluated as 4 (1 - a)^2 (5 - 2a + mu) / ((2a + 3 + mu)(mu + 3 - 6a)^2) for a < 1 (the same
    expression with the cancellations of eq. 3.3 removed), so that a -> 0 gives 4/27."""
    if not alpha >= 0 or not math.isfinite(alpha):
        raise ValueError(f"alpha = {alpha} is out of range: 0 <= alpha < inf")
    mu = math.sqrt(4 * alpha**2 - 4 * alpha + 9)
    if alpha < 1:
        return (
            4
            * (1 - alpha) ** 2
            * (5 - 2 * alpha + mu)
            / ((2 * alpha + 3 + mu) * (mu + 3 - 6 * alpha) ** 2)
        )
    return (
        (2 * alpha + 3 - mu) * (5 - 2 * alpha + mu) * (6 * alpha - 3 + mu) ** 2 / (4096 * alpha**3)
    )


def sknw19_lambda_squared(alpha: float) -> float:
    """The constant-voltage (delta = 0), undamped bound of SKNW19 quoted in section 3.2: from
    x(0) = x'(0) = 0 the motion is periodic iff lambda^2 < this value.

    Computed from its derivation: the energy x^2/2 - alpha x^3/3 = lambda^2 x/(1 - x) has a
    turning point iff lambda^2 <= max q, q(x) = (x/2 - alpha x^2/3)(1 - x), the maximum being at
    x* = 1/(b + sqrt(b^2 - 2 alpha)), b = 1 + 2 alpha/3. The paper's printed closed form equals
    it (tests); a -> 0 gives 1/8."""
    if not alpha >= 0 or not math.isfinite(alpha):
        raise ValueError(f"alpha = {alpha} is out of range: 0 <= alpha < inf")
    b = 1 + 2 * alpha / 3
    x = 1 / (b + math.sqrt(b * b - 2 * alpha))
    return (x / 2 - alpha * x * x / 3) * (1 - x)


def pull_in_sufficient_lambda(alpha: float, delta: float) -> float:
    """The pull-in lemma (section 3.2): lambda > sqrt(1 + alpha)/(1 - delta) forces pull-in
    from x(0) >= 0, x'(0) >= 0. It needs |delta| < 1."""
    if not abs(delta) < 1:
        raise ValueError(f"delta = {delta} is out of range: the pull-in lemma needs |delta| < 1")
    if not alpha >= 0:
        raise ValueError(f"alpha = {alpha} is out of range: alpha >= 0")
    return math.sqrt(1 + alpha) / (1 - delta)
