"""Fates: every trajectory is BOUNDED, PULL_IN or ESCAPED, and each label is proved.

A trajectory is labelled as soon as its state (x, v) enters a region from which its fate
follows from the equation alone (Attractors.jl's early termination, with proofs):

* **PULL_IN**, ``x >= pull_in_x`` and ``v >= 0`` and ``v^2 >= 2 (a + c v)(1 - x)``.
  Two proofs, chosen per parameter set (``FateRule.proof``):

  - ``"trap"`` (V_m = min |V| > 0): above the largest root x_u of h(x)(1 - x)^2 = V_m^2 in
    [0, 1) (Theorem 2.1's upper solution) the force -h(x) + V(t)^2/(1 - x)^2 is positive for
    every t, so {x >= x_p, v >= 0} with x_p = x_u + (1 - x_u)/100 is forward invariant and x
    reaches 1 in finite time (v' >= -c v + g(x), g > 0 growing like (1 - x)^-2). Here a = 0: the
    velocity condition is v >= 0. No periodic solution reaches x_u, so none is cut off.
  - ``"velocity"`` (V vanishes somewhere, as in section 4 where Vd = 0.01, f = 0.3): for x in
    [x_p, 1) the electrostatic force is >= 0, so x'' >= -a - c x' with a = max h on [x_p, 1].
    The comparison solution y'' = -a - c y' from the same state decelerates by at most a + c v,
    so it travels at least v^2 / (2 (a + c v)) before it stops; if that exceeds 1 - x, y reaches
    the plate, and x >= y reaches it no later. The label is a proof for any x_p; x_p = 0.95
    (``VELOCITY_PULL_IN_X``) keeps the check to the plate's neighbourhood.

* **ESCAPED**, ``x <= escape_x`` and ``v <= 0``: with g(x) = h(x)(1 - x)^2 - V_M^2 > 0 for all
  x <= escape_x the acceleration is negative at v = 0, so {x <= escape_x, v <= 0} is forward
  invariant and x decreases without bound in it. escape_x is 1e-3 (relative) left of g's
  leftmost root; -inf where g has no such region (alpha = 0, or a hardening cubic).

* **BOUNDED**: neither happened within the horizon (a statement about the horizon only).

The rules hold for the differential equation; the integrator applies them at its step ends,
so a label is as right as the integration (checked against DOP853 in tests/test_fates.py).
``fate_code`` is the one implementation, used by the numba kernels, by ``initial_fates`` at
t = 0 and by the reference baselines.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numba import njit

from .model import Params, real_roots, restoring_force

VELOCITY_PULL_IN_X = 0.95  # where the velocity certificate is checked (it holds for any x_p)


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


@functools.lru_cache(maxsize=1024)
def _automatic_rule(params: Params) -> FateRule:
    alpha, cubic = params.alpha, params.cubic
    vm2, vM2 = params.V_min**2, params.V_max**2

    def g_escape(x):
        return restoring_force(np.asarray(x, dtype=float), alpha, cubic) * (1 - x) ** 2 - vM2

    escape_x = -math.inf
    # g -> +inf as x -> -inf iff the leading term of h is positive there: alpha x^2 (cubic = 0)
    if (cubic == 0 and alpha > 0) or cubic < 0:
        roots = real_roots(g_escape, -np.geomspace(1e6, 1e-9, 20_000))
        if roots.size:
            escape_x = float(roots[0] - 1e-3 * abs(roots[0]))
    if vm2 > 0:

        def g_pull(x):
            return restoring_force(np.asarray(x, dtype=float), alpha, cubic) * (1 - x) ** 2 - vm2

        roots = real_roots(g_pull, np.linspace(0.0, 1.0, 20001)[:-1])
        x_u = float(roots[-1]) if roots.size else 0.0
        # any threshold above x_u is a trap; 1 % of the gap keeps it below the plate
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
