"""Fates: labelled trajectories truly pull in or escape, and labels are stable in the step."""

import math

import numpy as np

from pullin import Fate, Params, scan
from pullin.reference import dop853_fate


def _continue_with_dop853(p, res, fate, target, periods=3):
    """Continue up to 8 trajectories of this fate from their last section state with DOP853
    and check that they reach ``target`` within ``periods`` periods."""
    idx = np.flatnonzero(res.fate.ravel() == fate)
    assert idx.size > 0
    picks = idx[np.linspace(0, idx.size - 1, min(8, idx.size)).astype(int)]
    for i in picks:
        x, v = res.x.ravel()[i], res.v.ravel()[i]
        got, _, _ = dop853_fate(p, x, v, periods, *target, rtol=1e-12, atol=1e-14)
        assert got == fate, (x, v)


def test_pull_in_labels_reach_the_plate(paper, small_grid):
    """From the last section state of a PULL_IN trajectory, DOP853 reaches x = 1 - 1e-6."""
    res = scan(paper, *small_grid, 60)
    _continue_with_dop853(paper, res, Fate.PULL_IN, (1 - 1e-6, -math.inf))


def test_escape_labels_run_away(paper):
    xg, vg = np.meshgrid(np.linspace(-2.6, -1.0, 25), np.linspace(-1.0, 0.6, 25))
    res = scan(paper, xg, vg, 20)
    _continue_with_dop853(paper, res, Fate.ESCAPED, (0.999, -1e3), periods=4)


def test_pull_in_threshold_does_not_change_labels(paper, small_grid):
    """0.95 is not a guess: raising the threshold to 0.99 relabels no trajectory."""
    a = scan(paper, *small_grid, 60)
    b = scan(paper, *small_grid, 60, pull_in_x=0.99)
    assert np.array_equal(a.fate, b.fate)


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
    res = scan(paper, *small_grid, 30)
    rng = np.random.default_rng(3)
    for i in rng.choice(res.fate.size, size=12, replace=False):
        got, _, _ = dop853_fate(
            paper, small_grid[0].flat[i], small_grid[1].flat[i], 30, res.pull_in_x, res.escape_x
        )
        assert got == res.fate.flat[i]


def test_linear_spring_never_escapes():
    p = Params(alpha=0.0, Vd=0.01, f=0.3, omega=1.3)
    xg, vg = np.meshgrid(np.linspace(-3, 0.5, 20), np.linspace(-1, 1, 20))
    res = scan(p, xg, vg, 20)
    assert not np.any(res.fate == Fate.ESCAPED) and np.any(res.fate == Fate.PULL_IN)


def test_singularity_gives_labels_not_nan(paper):
    """Starting past the threshold, or crossing x = 1 within one step at high speed, gives
    PULL_IN with finite outputs: the force is evaluated at x clipped below the plate."""
    res = scan(paper, [0.97, 0.9, 0.999999, -0.3], [0.0, 50.0, 1e3, -40.0], 5)
    assert list(res.fate) == [Fate.PULL_IN, Fate.PULL_IN, Fate.PULL_IN, Fate.ESCAPED]
    assert list(res.exit_period) == [0, 1, 0, 1]
    for name in ("x", "v", "amplitude"):
        assert np.isfinite(getattr(res, name)).all()
