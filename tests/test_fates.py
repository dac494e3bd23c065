"""Fates: every label is a proof, checked by continuing labelled trajectories with DOP853 to
the plate (or to -1e3), over the whole range where the labels are used; labels are stable in
the step; the amplitude of a pull-in is capped at the plate."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from pullin import Fate, Params, fate_rule, scan
from pullin.fates import VELOCITY_PULL_IN_X, initial_fates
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
