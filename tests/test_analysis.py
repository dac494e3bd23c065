"""The analysis functions the notebooks call, each on a small case with a known answer: the
checks of sections 2-3 (pullin.theorems, pullin.graphene), the pull-in voltage and fates from
rest (pullin.pull_in), c* against the period (pullin.orbits.damping) and the erosion profiles
(pullin.integrity)."""

import math

import numpy as np
import pytest

from pullin import Fate, Params, fates_from_rest, sknw19_lambda_squared
from pullin.bounds import Verdict, a_alpha
from pullin.graphene import a_alpha_check, lemma_check, operational_diagram, sknw19_check
from pullin.integrity import EROSION_COLUMNS, erosion_profile
from pullin.orbits import damping_vs_period
from pullin.theorems import check_theorem_2_1, free_period_check, pull_in_lemma_check


def test_theorem_2_1_exists_finds_an_orbit_in_the_proof_interval():
    """Linear spring, lambda = 0.2, delta = 0.3: EXISTS, and the hyperbolic T orbit near the
    hilltop lies in [x_l, x_u] (the stable centre lies below x_l)."""
    check = check_theorem_2_1(Params.from_lambda_delta(0.0, 0.2, 0.3, 1.3), guesses=8, grid=5)
    assert check.verdict is Verdict.EXISTS and check.x_lower < check.x_upper
    assert check.inside is not None and check.inside.kind == "HYPERBOLIC"
    assert check.x_lower - 1e-9 <= check.inside.min_x <= check.inside.max_x <= check.x_upper + 1e-9
    assert any(o.kind == "ELLIPTIC" and o.max_x < check.x_lower for o in check.orbits)


def test_theorem_2_1_none_means_every_start_pulls_in():
    check = check_theorem_2_1(Params.from_lambda_delta(0.0, 0.7, 0.3, 1.3), guesses=5, grid=5)
    assert check.verdict is Verdict.NONE and check.orbits == () and check.pull_in_fraction == 1.0


def test_free_period_check_returns_to_rest():
    check = free_period_check([0.5], 3)
    assert check.period.min() >= 2 * math.pi - 1e-9 and check.return_error.max() < 1e-6
    assert np.all(np.diff(check.period) > 0)  # the period grows with the voltage


def test_pull_in_lemma_check_holds():
    check = pull_in_lemma_check(0.5, [0.0, 0.5], 1.3, c_small=0.01, periods=50, grid=5)
    assert np.all(check.pull_in_fraction_above == 1.0)
    assert np.all(check.lam_pull_in_c0 < check.lam_sufficient)
    assert check.lam_existence[0] == pytest.approx(math.sqrt(a_alpha(0.5)))


def test_a_alpha_and_sknw19_checks():
    A = a_alpha_check([0.0, 0.5, 2.0])
    assert A.relative_difference.max() < 1e-9 and math.isnan(A.printed[0])
    assert A.printed[1] == pytest.approx(0.125, rel=1e-12)
    S = sknw19_check([0.0, 0.5], 1.3)
    assert S.relative_difference.max() < 1e-8 and np.all(S.sknw19 < S.static)
    assert S.sknw19[1] == pytest.approx(sknw19_lambda_squared(0.5))


def test_lemma_check_on_a_tiny_sweep():
    """Lemma 3.2 holds on every solution; the printed Lemma 3.3 fails at alpha = 0.2, the
    derived one holds."""
    check = lemma_check([0.2], [0.5], 2, c=0.05, omega=1.3)
    cols = check.columns
    assert np.all(cols["max_x"] <= cols["upper_bound"] + 1e-12)
    near = check.near
    assert np.all(cols["swing"][near] <= cols["range_bound"][near])
    assert check.printed_fails.any()
    assert set(cols["branch"]) == {"near", "far"}


def test_operational_diagram_on_a_tiny_grid():
    """At delta = 0 the first pull-in voltage from rest is SKNW19's (bisection to 1e-6)."""
    lams = np.array([0.2, 0.5, 1.0])
    d = operational_diagram(
        [(0.5, 0.0), (0.5, 0.3)], lams, 1.3, periods=50, c_small=0.01, search_grid=40, lam_top=1.6
    )
    assert d.fates.shape == (3, 2)
    assert d.pull_in_c0[0] == pytest.approx(math.sqrt(sknw19_lambda_squared(0.5)), rel=2e-6)
    assert math.isnan(d.sknw19[1]) and np.all(d.existence < d.lemma)
    assert d.fates[0, 0] == Fate.BOUNDED and d.fates[-1, 0] == Fate.PULL_IN


def test_fates_from_rest():
    params = [Params.from_lambda_delta(0.5, lam, 0.0, 1.3) for lam in (0.2, 0.5)]
    rest = fates_from_rest(params, 20)
    assert rest.fate.tolist() == [Fate.BOUNDED, Fate.PULL_IN]
    assert rest.exit_period[0] == -1 and rest.exit_period[1] >= 1


def test_damping_vs_period_small():
    study = damping_vs_period(Params(0.5, 0.01, 0.3, 1.21), 4)
    assert set(study.periods) == {3, 4}
    assert study.c_fold[study.periods == 3][0] == pytest.approx(1.548047213e-2, rel=1e-6)
    assert study.c_fold[study.periods == 4][0] == pytest.approx(1.041907377e-4, rel=1e-5)


def test_erosion_profile_tiny():
    """A small forcing leaves the whole grid safe; a large one erodes it; at c = 1e-3 the
    mapper finds the T and 3T basins at f = 0.3."""
    profile = erosion_profile(
        0.5,
        0.01,
        [1.3],
        [0.05, 0.3],
        grid=12,
        x_range=(-0.41, 0.55),
        v_range=(-0.41, 0.41),
        bounded_periods=50,
        basin_c=1e-3,
        basin_periods=4000,
    )
    cols = profile.columns
    assert tuple(cols) == EROSION_COLUMNS
    assert cols["gim_bounded"][0] == 1.0 and cols["gim_bounded"][1] < 0.9
    assert cols["gim_3T"][1] > 0 and cols["gim_T"][1] > 0
