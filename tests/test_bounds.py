import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import minimize_scalar

from pullin.bounds import (
    Verdict,
    a_alpha,
    pull_in_sufficient_lambda,
    sknw19_lambda_squared,
    theorem_2_1,
)
from pullin.model import restoring_force

ALPHAS = [1e-8, 1e-3, 0.1, 0.5, 0.99, 1.0, 1.01, 2.0, 5.0, 20.0]


def _printed_a_alpha(a):
    """Eq. (3.3) exactly as printed."""
    mu = np.sqrt(4 * a * a - 4 * a + 9)
    return (2 * a + 3 - mu) * (5 - 2 * a + mu) * (6 * a - 3 + mu) ** 2 / (4096 * a**3)


def _printed_sknw19(a):
    m = np.sqrt(4 * a * a - 6 * a + 9)
    return (2 * a + 3 - m) * (-4 * a * a + 24 * a - 9 + 2 * a * m + 3 * m) / (648 * a * a)


@pytest.mark.parametrize("alpha", ALPHAS)
def test_a_alpha_is_the_maximum_of_the_graphene_product(alpha):
    beta = min(1.0, 1.0 / alpha)
    best = minimize_scalar(
        lambda x: -(x - alpha * x * abs(x)) * (1 - x) ** 2,
        bounds=(0, beta),
        method="bounded",
        options=dict(xatol=1e-12),
    )
    assert_allclose(a_alpha(alpha), -best.fun, rtol=1e-10)
    if alpha >= 1e-3:
        assert_allclose(a_alpha(alpha), _printed_a_alpha(alpha), rtol=1e-10)


def test_a_alpha_limit_is_4_over_27():
    assert a_alpha(0.0) == pytest.approx(4 / 27, rel=1e-15)


@pytest.mark.parametrize("alpha", [a for a in ALPHAS if a >= 1e-3])
def test_sknw19_matches_the_printed_formula(alpha):
    assert_allclose(sknw19_lambda_squared(alpha), _printed_sknw19(alpha), rtol=1e-9)


def test_sknw19_linear_limit_is_one_eighth():
    assert sknw19_lambda_squared(0.0) == pytest.approx(1 / 8, rel=1e-15)


def test_theorem_2_1_verdicts():
    def graphene(x):
        return restoring_force(np.asarray(x, dtype=float), 0.5, 0.0)

    small = theorem_2_1(graphene, 0.0, 0.3)  # V_M^2 = 0.09 < A_0.5
    assert small.verdict is Verdict.EXISTS
    assert np.all((small.upper_roots >= 0) & (small.upper_roots < 1))
    assert_allclose(graphene(small.upper_roots) * (1 - small.upper_roots) ** 2, 0.09, atol=1e-12)
    # linear spring, V_m^2 above the static pull-in 4/27: no periodic solution
    assert theorem_2_1(lambda x: x, 0.4, 0.5).verdict is Verdict.NONE
    # graphene: h(x)(1-x)^2 -> +inf as x -> -inf, so a lower root always exists
    assert theorem_2_1(graphene, 0.6, 0.7).verdict is Verdict.INCONCLUSIVE


def test_pull_in_lemma_needs_small_delta():
    assert pull_in_sufficient_lambda(0.5, 0.2) == pytest.approx(np.sqrt(1.5) / 0.8)
    with pytest.raises(ValueError, match=r"delta = 30\.0 is out of range"):
        pull_in_sufficient_lambda(0.5, 30.0)
