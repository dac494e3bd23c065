"""Fates: every trajectory is BOUNDED, PULL_IN or ESCAPED, and each label is proved.

A trajectory is labelled as soon as its state (x, v) enters a region from which its fate
follows from the equation alone (Attractors.jl's early termination, with proofs):

* **PULL_IN**, ``x >= pull_in_x`` and ``v >= 0`` and ``v^2 >= 2 (a + c v)(1 - x)``.
  Two proofs, chosen per parameter set (``FateRule.proof``):

  - ``"trap"`` (V_m = min |V| > 0): above the largest root x_u of h(x)(1 - x)^2 = V_m^2 in
    [0, 1) (Theorem 2.1's upper solution) the force -h(x) + V(t)^2/(1 - x)^2 is positive for
    every t, so {x >= x_p, v >= 0} with x_p = x_u + (1 - x_u)/100 is forward invariant and x
    reaches 1 in finite time (v' >= -c v + g(x), g > 0 growing like (1 - x)^-2). Here a = 0: the
    velocity condition is v >= 0. No periodic solution reaches x_u, so none is cut off. The
    roots are those of a polynomial, found and proved complete by ``_equilibria``; where two of
    them lie closer than ``ROOT_SEPARATION`` (a near-double root, which float64 cannot split)
    the trap is refused and the velocity certificate labels PULL_IN instead.
  - ``"velocity"`` (V vanishes somewhere, as in section 4 where Vd = 0.01, f = 0.3): for x in
    [x_p, 1) the electrostatic force is >= 0, so x'' >= -a - c x' with a = max h on [x_p, 1].
    The comparison solution y'' = -a - c y' from the same state decelerates by at most a + c v,
    so it travels at least v^2 / (2 (a + c v)) before it stops; if that exceeds 1 - x, y reaches
    the plate, and x >= y reaches it no later. The label is a proof for any x_p; x_p = 0.95
    (``VELOCITY_PULL_IN_X``) keeps the check to the plate's neighbourhood.

* **ESCAPED**, ``x <= escape_x`` and ``v <= 0``: with g(x) = h(x)(1 - x)^2 - V_M^2 > 0 for all
  x <= escape_x the acceleration is negative at v = 0, so {x <= escape_x, v <= 0} is forward
  invariant and x decreases without bound in it. escape_x is 1e-3 (relative) left of g's
  leftmost root (``_equilibria``; g has one root in x < 0, a simple one, since h(x)(1 - x)^2
  decreases where h > 0 there); -inf where g has no such region (alpha = 0, or a hardening
  cubic).

* **BOUNDED**: neither happened within the horizon (a statement about the horizon only).

The rules hold for the differential equation; the integrator applies them at its step ends,
so a label is as right as the integration (checked against DOP853 in tests/test_fates.py).
``fate_code`` is the one implementation, used by the numba kernels, by ``initial_fates`` at
t = 0 and by the reference baselines.
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass
from enum import IntEnum
from fractions import Fraction

import numpy as np
from numba import njit

from .model import Params, force_and_derivative, restoring_force

VELOCITY_PULL_IN_X = 0.95  # where the velocity certificate is checked (it holds for any x_p)
# Roots of h(x)(1 - x)^2 = V^2 closer than this (times max(1, |x|)) count as one near-double
# root, which is not split. Near a double root, P ~ A (x - r)^2 - eps, a rounding error e of P
# moves the pair by ~ sqrt(e / A): float64 (e ~ 1e-16 sum |a_i|) resolves pairs only down to
# ~ 1e-8 (measured: pairs 2e-8 apart come out of np.roots 1.0-1.7e-8 apart at alpha = 0, 0.5,
# 2; below that they may become complex). 1e-6 keeps a factor 100 above that; a refused trap
# costs only that the velocity certificate labels PULL_IN instead. Each root is proved in a
# bracket of half-width ROOT_SEPARATION / 4, in exact arithmetic (``_equilibria``).
ROOT_SEPARATION = 1e-6


class Fate(IntEnum):
    """Outcome of a trajectory. BOUNDED: no pull-in or escape within the horizon."""

    BOUNDED = 0
    PULL_IN = 1
    ESCAPED = 2


@dataclass(frozen=True)
class FateRule:
    """The labelling rule for one parameter set (see the module docstring for the proofs).

    PULL_IN once x >= ``pull_in_x``, v >= 0 and v^2 >= 2 (``restoring_max`` + ``damping`` v)
    (1 - x); ESCAPED once x <= ``escape_x`` and v <= 0. ``proof`` is ``"trap"`` (V_m > 0,
    restoring_max = damping = 0) or ``"velocity"`` (V vanishes; restoring_max = max h on
    [pull_in_x, 1])."""

    pull_in_x: float
    restoring_max: float
    damping: float
    escape_x: float
    proof: str

    def packed(self) -> tuple[float, float, float, float]:
        """(x_p, 2 a, 2 c, x_e): the tuple the kernels take."""
        return (self.pull_in_x, 2.0 * self.restoring_max, 2.0 * self.damping, self.escape_x)

    def describe(self) -> str:
        """One line: which rule labels PULL_IN here, and why it is a proof."""
        if self.proof == "trap":
            return f"PULL_IN once x >= {self.pull_in_x:.6g} with v >= 0 (a trap: V never vanishes)"
        return (
            f"PULL_IN once x >= {self.pull_in_x:.6g}, v >= 0 and v^2 >= 2 ({self.restoring_max:.4g}"
            f" + {self.damping:.4g} v)(1 - x) (the velocity certificate: V vanishes)"
        )


def _max_restoring_force(params: Params, lo: float) -> float:
    """max of h(x) = x - alpha x^2 + cubic x^3 on [lo, 1] (0 < lo < 1): endpoints and the
    roots of h'(x) = 1 - 2 alpha x + 3 cubic x^2 inside, plus a relative margin of 1e-12."""
    alpha, k = params.alpha, params.cubic
    candidates = [lo, 1.0]
    roots = np.roots([3 * k, -2 * alpha, 1.0]) if k != 0 else ([1 / (2 * alpha)] if alpha else [])
    candidates += [float(r.real) for r in np.atleast_1d(roots) if abs(np.imag(r)) < 1e-14]
    values = [float(restoring_force(np.float64(x), alpha, k)) for x in candidates if lo <= x <= 1.0]
    return max(0.0, max(values)) * (1 + 1e-12) + 1e-15


def _integer_coefficients(coeffs: list[Fraction]) -> list[int]:
    """The polynomial ``coeffs`` (exact rationals, highest first) times the least common
    multiple of their denominators: integers, with the same roots and the same signs."""
    scale = math.lcm(*(c.denominator for c in coeffs))
    return [int(c * scale) for c in coeffs]


def _primitive(coeffs: list[int]) -> list[int]:
    """``coeffs`` divided by the gcd of their magnitudes (a positive number: signs kept)."""
    g = math.gcd(*coeffs)
    return [c // g for c in coeffs] if g > 1 else coeffs


def _sign_at(coeffs: list[int], x: float) -> int:
    """The sign (-1, 0 or 1) of the integer polynomial ``coeffs`` (highest first) at x, exactly:
    with x = n / q (q > 0, ``float.as_integer_ratio``), q^d P(x) = sum c_i n^(d-i) q^i has the
    sign of P(x); at x = -inf, the sign of the leading term."""
    if x == -math.inf:
        value = coeffs[0] * (-1) ** (len(coeffs) - 1)
    else:
        n, q = float(x).as_integer_ratio()
        value, power = 0, 1
        for c in coeffs:
            value = value * n + c * power
            power *= q
    return (value > 0) - (value < 0)


def _sturm_count(coeffs: list[int], lo: float, hi: float) -> int:
    """Distinct real roots of the integer polynomial in (lo, hi] by Sturm's theorem, exactly;
    lo may be -inf; neither end may be a root. The sequence stays in integers: each remainder
    is formed times a power of |leading coefficient| and divided by the gcd of its
    coefficients, both positive, so every member has the sign of the rational one at every x
    and the count is the same (8x cheaper than in Fractions: 0.036 against 0.29 ms on 500 of
    ``_equilibria``'s polynomials, the same counts). A repeated root ends the
    sequence at the gcd, which leaves the count of distinct roots unchanged."""
    degree = len(coeffs) - 1
    seq = [coeffs, _primitive([c * (degree - i) for i, c in enumerate(coeffs[:-1])])]
    while len(seq[-1]) > 1:
        u, v = seq[-2], seq[-1]
        lead, sign = abs(v[0]), (1 if v[0] > 0 else -1)
        while len(u) >= len(v):  # u mod v, times lead^k
            q = sign * u[0]
            pad = v[1:] + [0] * (len(u) - len(v))
            u = [lead * a - q * b for a, b in zip(u[1:], pad, strict=True)]
        while u and u[0] == 0:
            u = u[1:]
        if not u:
            break
        seq.append(_primitive([-c for c in u]))

    def changes(x):
        signs = [s for s in (_sign_at(q, x) for q in seq) if s != 0]
        return sum(a != b for a, b in itertools.pairwise(signs))

    return changes(lo) - changes(hi)


@functools.lru_cache(maxsize=4096)
def _equilibria(alpha: float, cubic: float, V2: float, side: int) -> tuple[float, ...] | None:
    """The roots of h(x)(1 - x)^2 = V2 in (0, 1) (side = 1; V2 > 0) or in (-inf, 0) (side =
    -1), sorted, or None where two roots (or a complex pair) lie closer than
    ``ROOT_SEPARATION`` max(1, |x|).

    On each side the equation is a polynomial P, with h(x) = x - side alpha x^2 + cubic x^3:
    of degree 5 (cubic != 0), 4 (alpha != 0) or 3, its coefficients exact rationals of the float
    parameters. np.roots gives every root; those with |Im| < ROOT_SEPARATION/2 max(1, |x|) and
    real part on the side are the candidates (a complex one is half of a pair closer than the
    threshold). A few Newton steps in float64 on the engine's force -h(x) + V2/(1 - x)^2 (same
    roots, well conditioned up to the plate) polish each. Each is then proved in rational
    arithmetic: P changes sign across [r - d, r + d] (d = ROOT_SEPARATION/4 max(1, |r|); the
    brackets are disjoint), and Sturm's theorem counts as many distinct roots on the side as
    there are brackets, so each bracket holds one root and there are no others.

    The proof runs on P times the lcm of its denominators (``_integer_coefficients``: integer
    arithmetic, 0.3 ms a call where Fractions took 0.8-2 ms; 3400 inputs gave the same
    answers both ways). Cached: the roots depend on these four numbers only, not on omega or
    c (a continuation in omega asked for the same roots at every point)."""
    a, k = Fraction(side * alpha), Fraction(cubic)
    coeffs = [k, -2 * k - a, k + 2 * a + 1, -a - 2, Fraction(1), -Fraction(V2)]
    while coeffs[0] == 0:
        coeffs.pop(0)
    if V2 == 0:  # the root x = 0 of h lies on neither side: divide it out
        coeffs.pop()
    exact = _integer_coefficients(coeffs)
    lo, hi = (0.0, 1.0) if side == 1 else (-math.inf, 0.0)
    z = np.roots([float(c) for c in coeffs])
    scale = np.maximum(1.0, np.abs(z))
    z = np.sort_complex(
        z[(np.abs(z.imag) < ROOT_SEPARATION / 2 * scale) & (lo < z.real) & (z.real < hi)]
    )
    if np.any(np.abs(np.diff(z)) < ROOT_SEPARATION * np.maximum(1.0, np.abs(z[1:]))):
        return None
    roots = []
    for x in z.real:
        for _ in range(8):
            value, slope = force_and_derivative(x, V2, alpha, cubic)
            if slope == 0:
                break
            step = value / slope
            x -= step
            if abs(step) <= 4 * np.finfo(float).eps * abs(x):
                break
        d = ROOT_SEPARATION / 4 * max(1.0, abs(x))
        if not lo < x < hi or (roots and x - roots[-1] <= ROOT_SEPARATION * max(1.0, abs(x))):
            return None
        if _sign_at(exact, max(lo, x - d)) * _sign_at(exact, min(hi, x + d)) >= 0:
            return None
        roots.append(float(x))
    if _sturm_count(exact, lo, hi) != len(roots):
        return None
    return tuple(roots)


@functools.lru_cache(maxsize=1024)
def _automatic_rule(params: Params) -> FateRule:
    alpha, cubic = params.alpha, params.cubic
    vm2, vM2 = params.V_min**2, params.V_max**2
    escape_x = -math.inf
    # g -> +inf as x -> -inf iff the leading term of h is positive there: alpha x^2 (cubic = 0)
    if (cubic == 0 and alpha > 0) or cubic < 0:
        roots = _equilibria(alpha, cubic, vM2, -1)
        if roots:
            r = roots[0]  # the margin clears the bracket that proves r
            escape_x = r - max(1e-3 * abs(r), ROOT_SEPARATION / 2 * max(1.0, abs(r)))
    if vm2 > 0:
        roots = _equilibria(alpha, cubic, vm2, 1)
        x_u = roots[-1] if roots else 0.0
        # any threshold above x_u is a trap; 1 % of the gap keeps it below the plate, and above
        # the bracket that proves x_u
        if roots is not None and 0.01 * (1.0 - x_u) > ROOT_SEPARATION / 4:
            return FateRule(x_u + 0.01 * (1.0 - x_u), 0.0, 0.0, escape_x, "trap")
    x_p = VELOCITY_PULL_IN_X
    return FateRule(x_p, _max_restoring_force(params, x_p), params.c, escape_x, "velocity")


def fate_rule(
    params: Params, pull_in_x: float | None = None, escape_x: float | None = None
) -> FateRule:
    """The labelling rule of ``params`` (cached per Params). ``pull_in_x`` moves the pull-in
    check (it stays a proof: the velocity certificate then applies, with a = max h on
    [pull_in_x, 1], unless the trap of V_m > 0 lies below it); ``escape_x`` (< 0) moves the
    escape check, which must stay inside the proved trap.

    Parameters
    ----------
    params : Params
        The model.
    pull_in_x : float, optional
        Where the pull-in check starts, 0 < pull_in_x < 1.
    escape_x : float, optional
        Where the escape check starts, at most the automatic (proved) value.

    Returns
    -------
    FateRule
        The rule and the proof it rests on.
    """
    if not isinstance(params, Params):
        raise TypeError(f"params must be a pullin.Params, got {type(params).__name__}")
    rule = _automatic_rule(params)
    if pull_in_x is not None:
        pull_in_x = float(pull_in_x)
        if not 0 < pull_in_x < 1:
            raise ValueError(f"pull_in_x = {pull_in_x} is out of range: 0 < pull_in_x < 1")
        if rule.proof == "trap" and pull_in_x >= rule.pull_in_x:
            rule = FateRule(pull_in_x, 0.0, 0.0, rule.escape_x, "trap")
        else:
            a = _max_restoring_force(params, pull_in_x)
            rule = FateRule(pull_in_x, a, params.c, rule.escape_x, "velocity")
    if escape_x is not None:
        escape_x = float(escape_x)
        if not escape_x < 0:
            raise ValueError(f"escape_x = {escape_x} is out of range: escape_x < 0 (or -inf)")
        if escape_x > _automatic_rule(params).escape_x:
            raise ValueError(
                f"escape_x = {escape_x} is out of range: the escape trap is proved only for "
                f"escape_x <= {_automatic_rule(params).escape_x:.6g}"
            )
        rule = FateRule(rule.pull_in_x, rule.restoring_max, rule.damping, escape_x, rule.proof)
    return rule


def fate_thresholds(params: Params) -> tuple[float, float]:
    """(pull_in_x, escape_x) of ``fate_rule(params)``: where the checks start."""
    rule = fate_rule(params)
    return rule.pull_in_x, rule.escape_x


@njit(cache=True, inline="always")
def fate_code(x, v, rule):
    """1.0 (PULL_IN), 2.0 (ESCAPED) or 0.0 at the state (x, v); ``rule`` = FateRule.packed().
    Branch-free, so that the kernels' lane loops vectorise."""
    x_p, a2, c2, x_e = rule
    pull = (x >= x_p) & (v >= 0.0) & (v * v >= (a2 + c2 * v) * (1.0 - x))
    escape = (x <= x_e) & (v <= 0.0)
    return 1.0 if pull else (2.0 if escape else 0.0)


@njit(cache=True)
def _fate_codes(x, v, rule):
    out = np.empty(x.size, dtype=np.int8)
    for i in range(x.size):
        out[i] = np.int8(fate_code(x[i], v[i], rule))
    return out


def initial_fates(x: np.ndarray, v: np.ndarray, rule: FateRule) -> np.ndarray:
    """``Fate`` codes (int8) of the states (x, v) at t = 0: the same rule as at every step, so a
    start past the pull-in threshold moving away from the plate is integrated, not labelled."""
    x = np.ascontiguousarray(x, dtype=float).ravel()
    v = np.ascontiguousarray(v, dtype=float).ravel()
    return _fate_codes(x, v, rule.packed())
