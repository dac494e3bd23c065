"""Fates: every label is a proof, checked by continuing labelled trajectories with DOP853 to
the plate (or to -1e3), over the whole range where the labels are used; labels are stable in
the step; the amplitude of a pull-in is capped at the plate."""

import math
from decimal import Decimal, localcontext
from fractions import Fraction

import numpy as np
import pytest
from scipy.optimize import brentq

from pullin import Fate, Params, fate_rule, scan

# _equilibria (private) is tested directly: the trap's proof rests on its roots
from pullin.fates import (
    ROOT_SEPARATION,
    VELOCITY_PULL_IN_X,
    _equilibria,
    _integer_coefficients,
    _sign_at,
    _sturm_count,
    initial_fates,
)
from pullin.model import restoring_force
from pullin.reference import dop853_fate

PLATE = 1 - 1e-3  # DOP853 must carry a PULL_IN trajectory past x = 0.999


def _continue_with_dop853(p, res, fate, target, periods=3, picks=8):
    """Continue up to ``picks`` trajectories of this fate from their last section state with
    DOP853 (rtol 1e-12) and check that they reach ``target`` (pull_in_x, escape_x events)
    within ``periods`` periods."""
    idx = np.flatnonzero(res.fate.ravel() == fate)
    assert idx.size > 0
    chosen = idx[np.linspace(0, idx.size - 1, min(picks, idx.size)).astype(int)]
    for i in chosen:
        x, v = res.x.ravel()[i], res.v.ravel()[i]
        got, _, _ = dop853_fate(p, x, v, periods, *target, rtol=1e-12, atol=1e-14)
        assert got == fate, (p, x, v)


@pytest.mark.parametrize("c", [0.0, 1e-3])
@pytest.mark.parametrize("omega", [1.1, 1.275, 1.45])
@pytest.mark.parametrize("f", [0.05, 0.25, 0.45])
def test_pull_in_labels_reach_the_plate_over_the_atlas_range(omega, f, c):
    """Over the safety atlas' (omega, f) range at c = 0 and c = 1e-3 (section 4's alpha, Vd:
    V vanishes, so the velocity certificate labels PULL_IN), every sampled PULL_IN trajectory,
    continued by DOP853 from its last section state, reaches x = 0.999."""
    p = Params(alpha=0.5, Vd=0.01, f=f, omega=omega, c=c)
    assert fate_rule(p).proof == "velocity"
    # the atlas' grid (-0.41, 0.55) x (-0.41, 0.41), widened to x0 = 0.9 so that every (omega,
    # f) has pull-ins to check (at f = 0.05 nothing on the atlas' own grid pulls in)
    X, V = np.meshgrid(np.linspace(-0.41, 0.9, 16), np.linspace(-0.41, 0.41, 16))
    res = scan(p, X, V, 100)
    _continue_with_dop853(p, res, Fate.PULL_IN, (PLATE, -math.inf), picks=5)


def test_the_velocity_certificate_is_a_proof_in_the_worst_case():
    """The certificate assumes no electrostatic help (V = 0) and the largest restoring force
    on [x_p, 1]: states that satisfy it reach the plate under DOP853 even with V = 0 and the
    damping at its value; states just below it (with the restoring force at its largest, a
    linear spring where h(1) is the max) turn back."""
    for c in (0.0, 0.05):
        p = Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3, c=c)
        rule = fate_rule(p)
        a = rule.restoring_max
        assert a == pytest.approx(0.5, rel=1e-9)  # h(x) = x - x^2/2 is largest at x = 1
        off = Params(alpha=0.5, Vd=0.0, f=0.0, omega=1.3, c=c)  # V = 0: the worst case
        for x in (0.95, 0.97, 0.99):
            v = (c * (1 - x) + math.sqrt((c * (1 - x)) ** 2 + 2 * a * (1 - x))) * 1.001
            assert initial_fates(np.array([x]), np.array([v]), rule)[0] == Fate.PULL_IN
            got, _, _ = dop853_fate(off, x, v, 2, PLATE, -math.inf, rtol=1e-12, atol=1e-14)
            assert got == Fate.PULL_IN
            assert initial_fates(np.array([x]), np.array([0.5 * v]), rule)[0] == Fate.BOUNDED


@pytest.mark.parametrize("v0", [0.3, 0.7])
def test_the_dop853_oracle_sees_an_excursion_between_its_steps(v0):
    """V = 0, c = 0: H = v^2/2 + x^2/2 - alpha |x|^3/3 is conserved, so from (0, v0) the largest
    x solves x^2/2 - alpha x^3/3 = v0^2/2. A threshold 1e-7 below it is crossed for about 1e-3
    time units per swing, shorter than DOP853's steps (a terminal event sees no sign change
    unless a step ends there): the oracle reports the crossing, on the first swing; 1e-7 above
    it, none. The potential is even, so a threshold 1e-7 above the smallest x = -max is an
    escape, half an oscillation later (at 3x the time of the first: quarter periods), and one
    1e-7 below it is not."""
    p = Params(alpha=0.5, Vd=0.0, f=0.0, omega=1.3, c=0.0)
    top = brentq(lambda x: x**2 / 2 - p.alpha * x**3 / 3 - v0**2 / 2, 0.0, 1.0)
    tol = dict(rtol=1e-12, atol=1e-14)
    fate, t_top, _ = dop853_fate(p, 0.0, v0, 5, top - 1e-7, -math.inf, **tol)
    assert fate == Fate.PULL_IN and 0 < t_top < math.pi
    assert dop853_fate(p, 0.0, v0, 5, top + 1e-7, -math.inf, **tol)[0] == Fate.BOUNDED
    fate, t, _ = dop853_fate(p, 0.0, v0, 5, PLATE, -top + 1e-7, **tol)
    assert fate == Fate.ESCAPED and t == pytest.approx(3 * t_top, abs=5e-3)
    assert dop853_fate(p, 0.0, v0, 5, PLATE, -top - 1e-7, **tol)[0] == Fate.BOUNDED


def test_the_trap_when_the_voltage_never_vanishes():
    """V_m > 0: above x_u, the largest root of h(x)(1 - x)^2 = V_m^2, the force is positive at
    every t, so {x >= x_p, v >= 0} is a trap and v >= 0 is all the rule asks."""
    p = Params.from_lambda_delta(alpha=0.5, lam=0.35, delta=0.2, omega=1.3)
    rule = fate_rule(p)
    assert rule.proof == "trap" and rule.restoring_max == 0.0 and rule.pull_in_x < 0.95
    xs = np.linspace(rule.pull_in_x, 1 - 1e-9, 5000)
    assert np.all(restoring_force(xs, p.alpha, 0.0) * (1 - xs) ** 2 < p.V_min**2)
    res = scan(p, np.linspace(rule.pull_in_x - 0.05, 0.9, 12), 0.0, 20)
    _continue_with_dop853(p, res, Fate.PULL_IN, (PLATE, -math.inf))


def test_a_start_past_the_threshold_moving_away_is_integrated(paper):
    """At t = 0 the same rule as at every step: x0 >= x_p with v0 < 0 is not labelled but
    integrated, and its fate is DOP853's; with v0 > 0 it is labelled at once."""
    x0 = 0.96
    res = scan(paper, [x0, x0, x0], [0.5, -0.3, -1.5], 20)
    assert res.fate[0] == Fate.PULL_IN and res.exit_period[0] == 0
    for i, v0 in ((1, -0.3), (2, -1.5)):
        assert res.exit_period[i] != 0
        got, _, _ = dop853_fate(paper, x0, v0, 20, PLATE, -1e3, rtol=1e-12, atol=1e-14)
        assert got == res.fate[i], v0


def test_escape_labels_run_away(paper):
    xg, vg = np.meshgrid(np.linspace(-2.6, -1.0, 25), np.linspace(-1.0, 0.6, 25))
    res = scan(paper, xg, vg, 20)
    _continue_with_dop853(paper, res, Fate.ESCAPED, (0.999, -1e3), periods=4)


def test_the_pull_in_amplitude_is_capped_at_the_plate(paper, small_grid):
    """A step may overshoot x = 1 before the label; the amplitude counts x clipped at the plate,
    and a pull-in reaches the plate: max(1, its largest negative swing)."""
    res = scan(paper, *small_grid, 60)
    pulled = res.fate == Fate.PULL_IN
    assert pulled.sum() > 50
    assert np.all(res.amplitude[pulled] >= 1.0)
    assert np.all(res.amplitude[pulled] <= max(1.0, abs(small_grid[0].min()) + 1.0))
    bounded = res.fate == Fate.BOUNDED
    assert np.all(res.amplitude[bounded] < 1.0)


def test_labels_do_not_depend_on_where_the_check_starts(paper, small_grid):
    """The certificate is a proof for any x_p: checking from 0.9 or from 0.99 instead of 0.95
    relabels nothing (it moves only when a pull-in is detected)."""
    a = scan(paper, *small_grid, 60)
    for x_p in (0.9, 0.99):
        b = scan(paper, *small_grid, 60, pull_in_x=x_p)
        assert np.array_equal(a.fate, b.fate)
        assert np.all(np.abs(a.exit_period - b.exit_period) <= 1)


def test_fates_stable_under_halving_the_step_with_damping(paper):
    xg, vg = np.meshgrid(np.linspace(-0.4, 0.55, 40), np.linspace(-0.4, 0.4, 40))
    p = paper.replace(c=1e-3)
    a = scan(p, xg, vg, 200, steps_per_period=64)
    b = scan(p, xg, vg, 200, steps_per_period=128)
    assert np.mean(a.fate != b.fate) <= 0.005


def test_fates_stable_under_halving_the_step_at_zero_damping(paper):
    """At c = 0 about 1 % of the grid lies in the chaotic layer, where the fate at a finite
    horizon flips under any perturbation (a 1e-10 shift of x0 flips 0.8 %, N = 256 -> 512 flips
    1.1 %): that is the dynamics, not the step. Labels that survive a shift of the initial
    condition as large as the step error (1e-6) change under halving the step for at most
    0.5 % of the grid, and the bounded fraction moves by less than 0.5 %."""
    xg, vg = np.meshgrid(np.linspace(-0.4, 0.55, 40), np.linspace(-0.4, 0.4, 40))
    a = scan(paper, xg, vg, 200, steps_per_period=64)
    b = scan(paper, xg, vg, 200, steps_per_period=128)
    robust = np.ones(xg.shape, dtype=bool)
    for dx, dv in [(1e-6, 0), (-1e-6, 0), (0, 1e-6), (0, -1e-6)]:
        robust &= scan(paper, xg + dx, vg + dv, 200, steps_per_period=128).fate == b.fate
    assert np.mean(robust) > 0.95
    assert np.mean((a.fate != b.fate) & robust) <= 0.005
    assert abs(a.bounded_fraction - b.bounded_fraction) <= 0.005


def test_fates_agree_with_dop853_on_a_sample(paper, small_grid):
    """DOP853 with events at the plate (0.999) and far out (-1e3), independent of our rule."""
    res = scan(paper, *small_grid, 30)
    rng = np.random.default_rng(3)
    for i in rng.choice(res.fate.size, size=12, replace=False):
        x0, v0 = small_grid[0].flat[i], small_grid[1].flat[i]
        got, _, _ = dop853_fate(paper, x0, v0, 31, PLATE, -1e3)
        if res.fate.flat[i] == Fate.BOUNDED:
            # bounded for 30 periods: DOP853's dense x(t) stays below the plate that long
            assert dop853_fate(paper, x0, v0, 30, PLATE, -1e3)[0] == Fate.BOUNDED
        else:
            assert got == res.fate.flat[i]


def test_linear_spring_never_escapes():
    p = Params(alpha=0.0, Vd=0.01, f=0.3, omega=1.3)
    xg, vg = np.meshgrid(np.linspace(-3, 0.5, 20), np.linspace(-1, 1, 20))
    res = scan(p, xg, vg, 20)
    assert not np.any(res.fate == Fate.ESCAPED) and np.any(res.fate == Fate.PULL_IN)


def test_singularity_gives_labels_not_nan(paper):
    """Starting past the threshold towards the plate, or crossing x = 1 within one step at high
    speed, gives PULL_IN with finite outputs: the force is evaluated at x clipped below the
    plate."""
    res = scan(paper, [0.97, 0.9, 0.999999, -0.3], [0.5, 50.0, 1e3, -40.0], 5)
    assert list(res.fate) == [Fate.PULL_IN, Fate.PULL_IN, Fate.PULL_IN, Fate.ESCAPED]
    assert list(res.exit_period) == [0, 1, 0, 1]
    for name in ("x", "v", "amplitude"):
        assert np.isfinite(getattr(res, name)).all()


def test_rule_descriptions_and_overrides(paper):
    rule = fate_rule(paper)
    assert rule.pull_in_x == VELOCITY_PULL_IN_X and "velocity certificate" in rule.describe()
    assert fate_rule(paper, pull_in_x=0.99).restoring_max == pytest.approx(0.5, rel=1e-6)
    with pytest.raises(TypeError, match=r"pullin\.Params"):
        fate_rule((0.5, 0.01))


def _decimal_g(alpha, cubic, V2):
    """h(x)(1 - x)^2 - V2 in 50-digit decimal arithmetic, in the factored form, from the exact
    values of the float parameters: independent of np.roots, of Newton and of the rational
    arithmetic in pullin.fates."""
    a, k, w = Decimal(alpha), Decimal(cubic), Decimal(V2)
    return lambda x: (x - a * x * abs(x) + k * x**3) * (1 - x) ** 2 - w


def _bisect(g, lo, hi):
    """The root of g in the sign-change bracket [lo, hi] to 2^-200 of its width (50 digits)."""
    with localcontext(prec=50):
        lo, hi = Decimal(lo), Decimal(hi)
        g_lo = g(lo)
        assert g_lo * g(hi) < 0
        for _ in range(200):
            mid = (lo + hi) / 2
            if (g(mid) < 0) == (g_lo < 0):
                lo = mid
            else:
                hi = mid
        return (lo + hi) / 2


def _root_tolerance(alpha, cubic, V2, r):
    """How well float64 can place a root r of the force F = -h(x) + V2/(1 - x)^2 (the function
    _equilibria's Newton steps use): the rounding of F's terms, 8 u (|x| + alpha x^2 + |cubic|
    |x|^3 + V2/(1 - x)^2) (a few operations each, 8 generous), over the slope |F'(r)| (in 50
    digits), plus one rounding of r itself."""
    u = np.finfo(float).eps / 2
    with localcontext(prec=50):
        a, k, w = Decimal(alpha), Decimal(cubic), Decimal(V2)
        slope = -(1 - 2 * a * abs(r) + 3 * k * r * r) + 2 * w / (1 - r) ** 3
        terms = abs(r) + a * r * r + abs(k * r**3) + w / (1 - r) ** 2
        return float(8 * Decimal(u) * terms / abs(slope)) + 2 * u * abs(float(r))


def _double_root(alpha):
    """x_1 and A = h(x_1)(1 - x_1)^2 for h = x - alpha x^2: d/dx h(1 - x)^2 = (1 - x)(4 alpha
    x^2 - (3 + 2 alpha) x + 1) on [0, 1], so h(1 - x)^2 rises from 0 to A at x_1, the smaller
    root of the quadratic (1/3 at alpha = 0), and falls to 0 at b = min(1, 1/alpha), the other
    root lying at or beyond b (asserted); h < 0 on (b, 1). Returns (x_1, A, b)."""
    if alpha == 0:
        x1, x2, b = 1 / 3, math.inf, 1.0
    else:
        mu = math.sqrt(4 * alpha**2 - 4 * alpha + 9)
        x1, x2 = (3 + 2 * alpha - mu) / (8 * alpha), (3 + 2 * alpha + mu) / (8 * alpha)
        b = min(1.0, 1 / alpha)
    assert x2 >= b
    return x1, x1 * (1 - alpha * x1) * (1 - x1) ** 2, b


@pytest.mark.parametrize("eps", [1e-6, 1e-10, 1e-12, 1e-14, -1e-10, -1e-6])
@pytest.mark.parametrize("alpha", [0.0, 0.5, 2.0])
def test_near_double_roots_never_label_an_equilibrium(alpha, eps):
    """V constant with V^2 = A -+ eps, A the double-root value of h(x)(1 - x)^2 = V^2 (a fold
    of the equilibria): for eps > 0 the stable equilibrium x_e and the saddle x_s lie 2
    sqrt(eps / A_2) apart (A_2 = |P''|/2 at x_1: 1 at alpha = 0 and 0.5, 1.69 at alpha = 2),
    for eps < 0 there is none in [0, 1). Both, found by 50-digit bisection on the brackets of
    ``_double_root``, are never labelled at t = 0; a trap sits above the largest root, with
    the equation's force positive there (checked in 50 digits at x_p and, by the root count,
    above it); pairs farther apart than 2 ROOT_SEPARATION get the trap, pairs closer than
    ROOT_SEPARATION / 2 are refused (the velocity certificate). _equilibria's roots (private:
    the roots are no part of the API) match the bisection within ``_root_tolerance``; the
    escape root (alpha > 0, one root left of -1/alpha, where h(x)(1 - x)^2 decreases from +inf
    to 0) too, and its saddle is not labelled ESCAPED."""
    x1, A, b = _double_root(alpha)
    p = Params(alpha=alpha, Vd=math.sqrt(A - eps), f=0.0, omega=1.0, c=0.1)
    V2 = p.V_min**2
    g = _decimal_g(alpha, 0.0, V2)
    assert g(Decimal(0)) < 0 and g(Decimal(b)) < 0
    if eps > 0:
        assert g(Decimal(x1)) > 0
        exact = [_bisect(g, 0.0, x1), _bisect(g, x1, b)]
    else:
        assert g(Decimal(x1)) < 0  # the maximum on [0, b) is negative: no root in [0, 1)
        exact = []
    got = _equilibria(alpha, 0.0, V2, 1)
    rule = fate_rule(p)
    if got is not None:
        assert len(got) == len(exact)
        for r, e in zip(got, exact, strict=True):
            assert abs(Decimal(r) - e) <= _root_tolerance(alpha, 0.0, V2, e)
    if exact:
        x_e, x_s = (float(e) for e in exact)
        fates = initial_fates(np.array([x_e, x_s]), np.zeros(2), rule)
        assert list(fates) == [Fate.BOUNDED, Fate.BOUNDED]
        separation = x_s - x_e
        if separation > 2 * ROOT_SEPARATION:
            assert rule.proof == "trap"
        if separation < ROOT_SEPARATION / 2:
            assert got is None and rule.proof == "velocity"
    if rule.proof == "trap":
        assert rule.pull_in_x > max(exact, default=Decimal(0))
        assert g(Decimal(rule.pull_in_x)) < 0
    if alpha > 0:
        ge = _decimal_g(alpha, 0.0, p.V_max**2)
        far = -1 / alpha - 1.0
        while ge(Decimal(far)) <= 0:
            far *= 2
        root = _bisect(ge, far, -1 / alpha)
        (r,) = _equilibria(alpha, 0.0, p.V_max**2, -1)
        assert abs(Decimal(r) - root) <= _root_tolerance(alpha, 0.0, p.V_max**2, root)
        assert rule.escape_x < root
        assert initial_fates(np.array([float(root)]), np.zeros(1), rule)[0] == Fate.BOUNDED


def test_the_equilibrium_of_issue_24_is_not_labelled_pull_in():
    """Params(0, sqrt(4/27 - 1e-10), 0, 1, 0.1): x(1 - x)^2 = V^2 has the closed-form roots
    x_k = 2/3 + 2/3 cos(theta/3 - 2 pi k/3), cos theta = 27 V^2/2 - 1 (Cardano, trigonometric
    form); x_e = x_2 ~ 1/3 - 1e-5 is stable (c > 0). The grid search had put the trap at 0.01 and
    labelled x_e PULL_IN at t = 0; now the trap lies above the saddle x_1, x_e is not labelled
    and stays bounded over 20 periods."""
    p = Params(alpha=0.0, Vd=math.sqrt(4 / 27 - 1e-10), f=0.0, omega=1.0, c=0.1)
    theta = math.acos(27 * p.V_min**2 / 2 - 1)
    x_s, x_e = (2 / 3 + 2 / 3 * math.cos(theta / 3 - 2 * math.pi * k / 3) for k in (1, 2))
    assert x_e == pytest.approx(1 / 3 - 1e-5, abs=1e-9)  # g ~ 1e-10 - (x - 1/3)^2 near 1/3
    rule = fate_rule(p)
    assert rule.pull_in_x > x_s
    assert initial_fates(np.array([x_e]), np.array([0.0]), rule)[0] == Fate.BOUNDED
    res = scan(p, x_e, 0.0, 20)
    assert res.fate == Fate.BOUNDED and abs(res.x - x_e) < 1e-7


@pytest.mark.parametrize("cubic", [-0.3, 1.0])
@pytest.mark.parametrize("alpha", [0.0, 0.5, 3.0])
def test_equilibria_with_a_cubic_term_match_a_decimal_scan(alpha, cubic):
    """Degree 5 (cubic != 0): _equilibria's roots (private: no part of the API) on both sides
    against the sign changes of the 50-digit factored g on a 4000-point grid of [0, 1) and of
    [-50, 0) (every root has |x| < 1 + max|a_i / a_5| <= 50, Cauchy's bound on the expanded
    coefficients a_i of h(x)(1 - x)^2 - V^2, asserted), each refined by 50-digit bisection, for
    V^2 over (0, 0.3]. A pair of roots inside one grid cell would make the counts differ: the
    test would fail, never pass by it."""
    for V2 in (1e-4, 0.01, 0.05, 0.1, 0.3):
        for s in (1, -1):
            a = [cubic, -2 * cubic - s * alpha, cubic + 2 * s * alpha + 1, -s * alpha - 2, 1, -V2]
            assert 1 + max(abs(c / cubic) for c in a[1:]) <= 50
        g = _decimal_g(alpha, cubic, V2)
        for side, grid in ((1, np.linspace(0, 1, 4001)[:-1]), (-1, np.linspace(-50, 0, 4001)[:-1])):
            values = [g(Decimal(x)) for x in grid]
            exact = [
                _bisect(g, grid[i], grid[i + 1])
                for i in range(len(grid) - 1)
                if values[i] * values[i + 1] < 0
            ]
            got = _equilibria(alpha, cubic, V2, side)
            assert got is not None and len(got) == len(exact), (V2, side)
            for r, e in zip(got, exact, strict=True):
                assert abs(Decimal(r) - e) <= _root_tolerance(alpha, cubic, V2, e)


def _from_roots(real_roots, complex_pairs, lead):
    """lead * prod (x - r) * prod (x^2 - 2 a x + a^2 + b^2), in Fractions (highest first)."""
    coeffs = [Fraction(lead)]
    factors = [[Fraction(1), -Fraction(r)] for r in real_roots]
    factors += [
        [Fraction(1), -2 * Fraction(a), Fraction(a) ** 2 + Fraction(b) ** 2]
        for a, b in complex_pairs
    ]
    for f in factors:
        out = [Fraction(0)] * (len(coeffs) + len(f) - 1)
        for i, c in enumerate(coeffs):
            for j, d in enumerate(f):
                out[i + j] += c * d
        coeffs = out
    return coeffs


@pytest.mark.parametrize("seed", range(6))
def test_integer_sturm_count_counts_known_roots(seed):
    """The integer Sturm sequence (private; _equilibria's proof) against polynomials built from
    their roots: float real roots (exact dyadic rationals, one of them double), complex pairs
    with |Im| >= 1e-3, a leading coefficient of either sign, degree 3-7. The number of
    distinct roots in (lo, hi] is known exactly; so is the sign at any x (the factored form,
    in Fractions)."""
    rng = np.random.default_rng(seed)
    for _ in range(40):
        real = [float(r) for r in rng.uniform(-2, 1, rng.integers(1, 4))]
        real += [real[0]] if rng.random() < 0.3 else []
        pairs = [
            (float(rng.uniform(-2, 1)), float(rng.uniform(1e-3, 1)))
            for _ in range(rng.integers(0, 2))
        ]
        lead = float(rng.choice([-1, 1]) * rng.uniform(0.1, 10))
        exact = _integer_coefficients(_from_roots(real, pairs, lead))
        for lo, hi in ((-math.inf, 0.0), (0.0, 1.0), (-0.7, 0.3), (-math.inf, 5.0)):
            if lo in real or hi in real:
                continue
            expected = len({r for r in real if lo < r <= hi})
            assert _sturm_count(exact, lo, hi) == expected, (real, pairs, lead, lo, hi)
        for x in (*rng.uniform(-3, 2, 5), real[0]):
            value = Fraction(lead)
            for r in real:
                value *= Fraction(float(x)) - Fraction(r)
            for a, b in pairs:
                value *= (Fraction(float(x)) - Fraction(a)) ** 2 + Fraction(b) ** 2
            assert _sign_at(exact, float(x)) == (value > 0) - (value < 0)
