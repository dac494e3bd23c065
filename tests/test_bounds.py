import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from pullin import Fate, Params, bounds, scan
from pullin.bounds import (
    Verdict,
    a_alpha,
    a_alpha_printed,
    free_period,
    pull_in_sufficient_lambda,
    range_bound,
    sknw19_lambda_squared,
    sknw19_printed,
    theorem_2_1,
    upper_amplitude_bound,
)
from pullin.integrate import trajectory
from pullin.model import restoring_force
from pullin.orbits import find_orbit
from pullin.pull_in import pull_in_voltage
from pullin.reference import max_graphene_product, rhs

ALPHAS = [1e-8, 1e-3, 0.1, 0.5, 0.99, 1.0, 1.01, 2.0, 5.0, 20.0]


@pytest.mark.parametrize("alpha", ALPHAS)
def test_a_alpha_is_the_maximum_of_the_graphene_product(alpha):
    assert_allclose(a_alpha(alpha), max_graphene_product(alpha), rtol=1e-10)
    if alpha >= 1e-3:
        assert_allclose(a_alpha(alpha), a_alpha_printed(alpha), rtol=1e-10)


def test_a_alpha_limit_is_4_over_27():
    assert a_alpha(0.0) == pytest.approx(4 / 27, rel=1e-15)


@pytest.mark.parametrize("alpha", [a for a in ALPHAS if a >= 1e-3])
def test_sknw19_matches_the_printed_formula(alpha):
    assert_allclose(sknw19_lambda_squared(alpha), sknw19_printed(alpha), rtol=1e-9)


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


@pytest.mark.parametrize("alpha", [0.0, 0.5, 2.0])
def test_step_voltage_pull_in_by_simulation_equals_sknw19(alpha):
    """delta = c = 0 from rest: bisection on the engine's fates reproduces SKNW19's bound."""
    lam = pull_in_voltage(alpha, 0.0, 1.3, periods=20, lam_max=0.5, grid=25, rtol=1e-10)
    assert_allclose(lam**2, sknw19_lambda_squared(alpha), rtol=1e-8)


def test_pull_in_voltage_with_ac_lies_between_the_bounds():
    lam = pull_in_voltage(0.5, 0.3, 1.3, periods=50, lam_max=1.0, grid=50, rtol=1e-6)
    # Theorem 3.1 guarantees a periodic solution below, the pull-in lemma forces pull-in above
    assert np.sqrt(a_alpha(0.5)) / 1.3 < lam < pull_in_sufficient_lambda(0.5, 0.3)
    assert pull_in_voltage(0.5, 0.3, 1.3, periods=5, lam_max=0.05, grid=5) == np.inf


@pytest.mark.parametrize("alpha", [0.0, 0.5, 3.0])
@pytest.mark.parametrize("fraction", [1e-4, 0.5, 0.99])
def test_free_period_against_dop853_events(alpha, fraction):
    lam = np.sqrt(fraction * sknw19_lambda_squared(alpha))
    period = free_period(alpha, lam)
    p = Params(alpha=alpha, Vd=lam, f=0.0, omega=1.0)

    def upward(t, y):
        return y[1]

    upward.direction = 1
    # an event is a sign change of v between steps' ends: steps of at most 1 (half a period is
    # >= pi) hold at most one turning point each, whatever steps the solver picks
    tol = dict(rtol=1e-12, atol=1e-14, max_step=1.0)
    sol = solve_ivp(rhs(p), (0, 30), [0, 0], "DOP853", events=upward, **tol)
    t_events = sol.t_events[0]
    assert_allclose(t_events[1] - t_events[0], period, rtol=1e-9)
    assert period >= 2 * np.pi > np.pi  # the lemma's T >= pi holds with a factor 2 to spare
    assert_allclose(free_period(alpha, lam, nodes=200), period, rtol=1e-13)


def test_free_period_refuses_pull_in_voltages():
    with pytest.raises(ValueError, match=r"lam = 0\.4 is out of range"):
        free_period(0.0, 0.4)


@pytest.mark.parametrize(
    ("alpha", "c", "omega", "printed_holds"),
    [(0.5, 0.05, 1.3, True), (3.0, 0.2, 1.3, True), (0.2, 0.2, 0.9, False), (0.1, 1.0, 1.3, False)],
)
def test_amplitude_lemmas_on_damped_T_periodic_solutions(alpha, c, omega, printed_holds):
    """Lemma 3.2 holds; Lemma 3.3 holds as derived (T/(2c)), but the printed eq. (ine:4)
    (sqrt(T)/(2c), with the alpha/(alpha - 1) term kept for alpha < 1) fails for small alpha."""
    p = Params.from_lambda_delta(alpha=alpha, lam=0.2, delta=0.5, omega=omega, c=c)
    orbit = find_orbit(p, 1, (0.05, 0.0))
    path = trajectory(p, *orbit.points[0], 1)
    x, v = path.x, path.v
    ref = solve_ivp(rhs(p), (0, p.period), orbit.points[0], "DOP853", rtol=1e-12, atol=1e-14)
    assert_allclose(ref.y[:, -1], orbit.points[0], atol=1e-9)  # a true T-periodic solution
    assert 0 <= x.max() <= upper_amplitude_bound(alpha, p.V_min)
    swing = x.max() - x.min()
    norm = np.sqrt(np.mean(v[:-1] ** 2) * p.period)  # periodic: the rectangle rule is spectral
    assert swing <= np.sqrt(p.period) / 2 * norm  # eq. (e7)
    args = (alpha, p.V_min, p.V_max, p.period, p.c)
    assert swing <= range_bound(*args)
    assert bool(swing <= range_bound(*args, printed=True)) is printed_holds
    if alpha > 1:
        assert_allclose(range_bound(*args), np.sqrt(p.period) * range_bound(*args, printed=True))


def _finding(found, name):
    (f,) = [f for f in found if f.result == name]
    return f


@pytest.mark.parametrize("alpha", [0.0, 0.5, 2.0])
@pytest.mark.parametrize("lam", [0.05, 0.2, 0.3, 0.6, 1.3, 2.5])
@pytest.mark.parametrize("delta", [0.0, 0.3, 0.8])
def test_findings_agree_with_the_theorems_and_the_simulation(alpha, lam, delta):
    """What ``findings`` says applies is consistent: Theorem 3.1 implies Theorem 2.1's EXISTS
    (A_alpha is the maximum of h (1-x)^2 on [0, 1)); an applying pull-in lemma means pull-in
    from rest in the simulation; SKNW19's verdict from rest is the simulated fate."""
    p = Params.from_lambda_delta(alpha, lam, delta, 1.3)
    found = bounds.findings(p)
    th = bounds.theorem_2_1(p.restoring_force, p.V_min, p.V_max)
    assert _finding(found, "Theorem 2.1").applies == (th.verdict is not bounds.Verdict.INCONCLUSIVE)
    if _finding(found, "Theorem 3.1").applies:
        assert th.verdict is bounds.Verdict.EXISTS
    assert _finding(found, "Theorem 3.1").applies == (p.V_max**2 <= bounds.a_alpha(alpha))
    fate = scan(p, 0.0, 0.0, 200).fate
    if _finding(found, "pull-in lemma").applies:
        assert fate == Fate.PULL_IN
    sknw = _finding(found, "SKNW19")
    assert sknw.applies == (delta == 0)
    if sknw.applies:
        periodic = "periodic" in sknw.conclusion
        assert periodic == (lam**2 < bounds.sknw19_lambda_squared(alpha))
        assert (fate == Fate.BOUNDED) == periodic
        assert _finding(found, "lemma T >= pi").applies == periodic
    assert _finding(found, "Lemma 3.2").applies
    assert not _finding(found, "Lemma 3.3 (corrected)").applies  # c = 0


def test_findings_lemma_3_3_and_the_initial_condition():
    p = Params.from_lambda_delta(0.5, 0.3, 0.3, 1.3, c=0.05)
    found = bounds.findings(p, x0=-0.1, v0=0.0)
    swing = bounds.range_bound(0.5, p.V_min, p.V_max, p.period, 0.05)
    lemma = _finding(found, "Lemma 3.3 (corrected)")
    assert lemma.applies and f"{swing:.4g}" in lemma.conclusion
    assert not _finding(found, "pull-in lemma").applies  # x0 < 0 is outside its hypotheses
    assert not _finding(found, "SKNW19").applies
