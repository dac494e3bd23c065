import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from pullin import Params
from pullin.bounds import theorem_2_1
from pullin.fates import fate_rule
from pullin.integrate import map_jacobian, trajectory
from pullin.integrate.flow import segment_flow, segment_flows, stack_segments
from pullin.integrate.schemes import DEFAULT_SCHEME, tables
from pullin.orbits import (
    OrbitKind,
    OrbitNotFound,
    central_orbit,
    classify,
    equilibrium_guesses,
    find_orbit,
    find_orbits,
    multipliers,
    recurrence_period,
)
from pullin.orbits.shooting import shooting_pieces
from pullin.reference import rhs


def test_trajectory_matches_dop853_and_the_map(paper):
    path = trajectory(paper, 0.1, 0.05, 2)
    t, x, v = path.t, path.x, path.v
    xn, vn = map_jacobian(paper, 0.1, 0.05, 2).image
    assert t.size == 2 * 128 + 1 and (x[-1], v[-1]) == (xn, vn)
    ref = solve_ivp(rhs(paper), (0, t[-1]), [0.1, 0.05], "DOP853", t_eval=t, rtol=1e-12, atol=1e-14)
    # the kink of x|x| at 0 limits both methods to ~1e-9 here (tests/test_integrate.py)
    assert_allclose(x, ref.y[0], atol=1e-8)
    assert_allclose(v, ref.y[1], atol=1e-8)


def test_trajectory_stops_at_pull_in(paper):
    path = trajectory(paper, 0.5, 0.4, 20)
    assert path.x[-1] >= 0.95 and path.t.size < 20 * 128 + 1 and path.fate.name == "PULL_IN"


@pytest.mark.parametrize("c", [0.0, 1e-3])
def test_central_T_orbit_is_periodic_under_dop853(paper, c):
    p = paper.replace(c=c)
    orbit = find_orbit(p, 1, (0.0, 0.0))
    z = orbit.points[0]
    assert orbit.residual < 1e-11 * 2
    ref = solve_ivp(rhs(p), (0, p.period), z, "DOP853", rtol=1e-12, atol=1e-14)
    assert_allclose(ref.y[:, -1], z, atol=1e-9)
    assert orbit.kind is (OrbitKind.ELLIPTIC if c == 0 else OrbitKind.STABLE_FOCUS)


@pytest.mark.parametrize("c", [0.0, 1e-3])
def test_3T_orbits_multipliers_and_liouville(paper, c):
    p = paper.replace(c=c)
    for guess, stable in [((-0.23, 0.0), True), ((0.3, 0.0), False)]:
        orbit = find_orbit(p, 3, guess)
        assert orbit.points.shape == (3, 2) and orbit.stable is stable
        assert np.hypot(*(orbit.points[0] - guess)) < 0.02
        # Liouville on the computed monodromy (the multipliers use the exact det)
        assert_allclose(np.linalg.det(orbit.monodromy), np.exp(-c * 3 * p.period), rtol=1e-11)
        # multipliers against a central finite-difference Jacobian of P^3
        eps = 1e-6
        fd = np.empty((2, 2))
        for k in range(2):
            dz = np.zeros(2)
            dz[k] = eps
            plus = map_jacobian(p, *(orbit.points[0] + dz), 3).image
            minus = map_jacobian(p, *(orbit.points[0] - dz), 3).image
            fd[:, k] = (plus - minus) / (2 * eps)
        mu_fd = np.linalg.eigvals(fd)
        assert_allclose(np.sort_complex(mu_fd), np.sort_complex(orbit.multipliers), atol=1e-5)
        # every point of the orbit is a fixed point of P^3, consecutive points map by P
        for a, b in zip(orbit.points, np.roll(orbit.points, -1, axis=0), strict=True):
            assert_allclose(map_jacobian(p, *a, 1).image, b, atol=1e-10)


def test_minimal_period_is_checked(paper):
    with pytest.raises(OrbitNotFound, match=r"minimal period is 1T, not 2T"):
        find_orbit(paper, 2, (0.0, 0.0))


def test_newton_failure_is_an_error_not_a_wrong_orbit(paper):
    # from (0.6, 0.35) Newton reaches the T saddle near the hilltop, not a 3T orbit
    with pytest.raises(OrbitNotFound, match=r"converged to a 1T orbit at \(0\.6459\d*, "):
        find_orbit(paper, 3, (0.6, 0.35))
    # deep in the pull-in region every start state dies
    with pytest.raises(OrbitNotFound, match=r"no 3T orbit near \(0\.9, 0\.9\)"):
        find_orbit(paper, 3, (0.9, 0.9))
    with pytest.raises(OrbitNotFound, match=r"did not converge in 1 iterations"):
        find_orbit(paper, 3, (-0.1, 0.1), max_iter=1)
    with pytest.raises(ValueError, match=r"guess"):
        find_orbit(paper, 3, (np.nan, 0.0))


def _kind(matrix, det=None):
    matrix = np.asarray(matrix, dtype=float)
    return classify(float(np.trace(matrix)), np.linalg.det(matrix) if det is None else det)


@pytest.mark.parametrize("steps, q", [(128, 32), (100, 7)])
def test_segment_flows_are_segment_flow_to_the_last_bit(paper, steps, q):
    """One kernel call for every shooting segment (unequal pieces when q does not divide N)
    gives each segment's image and Jacobian exactly as a call per segment does, from given
    start states and chained from Z[0]; chained over a whole period it is P and DP."""
    rule = fate_rule(paper)
    pieces = shooting_pieces(paper, steps, DEFAULT_SCHEME, q)
    stacked = stack_segments(pieces)
    Z = np.random.default_rng(3).uniform(-0.2, 0.2, (2 * q, 2))
    images, jacs, failed = segment_flows(paper, stacked, Z, rule)
    assert failed == -1
    for j, z in enumerate(Z):
        image, jac = segment_flow(paper, pieces[j % q], z[0], z[1], rule)
        assert np.array_equal(images[j], image) and np.array_equal(jacs[j], jac)
    images, jacs, failed = segment_flows(paper, stacked, Z, rule, chained=True)
    z = Z[0]
    for j in range(2 * q):
        z, jac = segment_flow(paper, pieces[j % q], z[0], z[1], rule)
        assert np.array_equal(images[j], z) and np.array_equal(jacs[j], jac)
    whole = map_jacobian(paper, *Z[0], 1, steps_per_period=steps)
    monodromy = np.linalg.multi_dot(jacs[q - 1 :: -1])
    assert_allclose(images[q - 1], whole.image, rtol=0, atol=1e-13)
    assert_allclose(monodromy, whole.jacobian, rtol=1e-12, atol=1e-13)


def test_segment_flows_report_the_first_segment_that_pulls_in(paper):
    tab, rule = tables(paper, 128), fate_rule(paper)
    stacked = stack_segments([tab.segment(0, 64), tab.segment(64, 128)])
    Z = np.array([[0.0, 0.0], [0.5, 0.4], [0.5, 0.4], [0.0, 0.0]])
    *_, failed = segment_flows(paper, stacked, Z, rule)
    assert failed == 1
    with pytest.raises(ValueError, match="PULL_IN"):
        segment_flow(paper, tab.segment(64, 128), 0.5, 0.4, rule)


def test_classification_of_model_matrices():
    rot = np.array([[np.cos(1.0), -np.sin(1.0)], [np.sin(1.0), np.cos(1.0)]])
    assert _kind(rot, 1.0) is OrbitKind.ELLIPTIC
    assert _kind(np.diag([2.0, 0.5]), 1.0) is OrbitKind.HYPERBOLIC
    assert _kind(0.9 * rot) is OrbitKind.STABLE_FOCUS
    assert _kind(np.diag([0.9, 0.5])) is OrbitKind.STABLE_NODE
    assert _kind(np.diag([1.5, 0.5])) is OrbitKind.SADDLE
    assert _kind(np.diag([1.5, 1.2])) is OrbitKind.UNSTABLE
    assert _kind([[1.0, 1.0], [0.0, 1.0]], 1.0) is OrbitKind.PARABOLIC


def test_multipliers_keep_the_small_root_of_a_strong_saddle():
    mu = multipliers(1e12 + 1e-12, 1.0)
    assert mu[0].real == 1e12 and mu[1].real == pytest.approx(1e-12, rel=1e-15)
    assert_allclose(multipliers(2 * np.cos(1.0), 1.0), [np.exp(1j), np.exp(-1j)])


def test_find_orbits_deduplicates(paper):
    guesses = [(-0.23, 0.0), (0.2, 0.2), (0.2, -0.2), (0.3, 0.0), (0.6, 0.35)]
    orbits = find_orbits(paper, 3, guesses)
    assert [o.kind for o in orbits] == [OrbitKind.ELLIPTIC, OrbitKind.HYPERBOLIC]


def test_strongly_unstable_T_orbit_by_multiple_shooting():
    """The T saddle near the hilltop of a linear spring: multipliers ~1e5, inside Theorem
    2.1's interval [x_l, x_u]; single shooting (one segment) cannot start from x0 = 0.78."""
    p = Params.from_lambda_delta(lam=0.2, delta=0.3, omega=1.3, alpha=0.0)
    orbit = find_orbit(p, 1, (0.78, 0.0))
    assert orbit.kind is OrbitKind.HYPERBOLIC and abs(orbit.multipliers[0]) > 1e5
    # det of entries ~1e5: Liouville holds to ~|mu_1|^2 eps
    assert_allclose(np.linalg.det(orbit.monodromy), 1.0, rtol=1e-5)
    assert_allclose(orbit.multipliers[0].real, max(np.linalg.eigvals(orbit.monodromy).real))
    path = orbit.path()
    t, x = path.t, path.x
    assert t.size == 129 and t[-1] == pytest.approx(p.period)
    th = theorem_2_1(p.restoring_force, p.V_min, p.V_max)
    assert th.upper_roots[-1] <= x.min() and x.max() <= th.lower_roots[-1]
    with pytest.raises(OrbitNotFound, match="pulls in"):
        find_orbit(p, 1, (0.78, 0.0), segments_per_period=1)


def test_orbit_is_stable_under_a_finer_step(paper):
    coarse = find_orbit(paper, 3, (-0.23, 0.0))
    fine = find_orbit(paper, 3, (-0.23, 0.0), steps_per_period=256)
    assert_allclose(fine.points, coarse.points, atol=1e-7)


def test_central_orbit_and_the_averaged_equilibria(paper):
    """The averaged field's equilibria solve h(x)(1 - x)^2 = Vd^2 + f^2/2: three for section 4
    (the centre, the hilltop saddle, the saddle beyond -1/alpha); the central T orbit continues
    the first one in [0, 1) and is the elliptic T orbit near rest."""
    eq = equilibrium_guesses(paper)
    h = paper.restoring_force(eq[:, 0]) * (1 - eq[:, 0]) ** 2
    assert_allclose(h, paper.Vd**2 + paper.f**2 / 2, rtol=1e-10)
    assert eq.shape == (3, 2) and eq[0, 0] < -1 / paper.alpha < 0 < eq[1, 0] < eq[2, 0] < 1
    T = central_orbit(paper)
    assert T.kind is OrbitKind.ELLIPTIC and abs(T.points[0][0] - eq[1, 0]) < 0.05
    assert_allclose(T.points[0], find_orbit(paper, 1, (0.03, 0.0)).points[0], atol=1e-12)


@pytest.mark.parametrize("f", [5.0, 10.0])
def test_no_central_orbit_when_every_start_pulls_in(paper, f):
    """f = 5 or 10 (inside Params' range): the averaged field has no equilibrium in [0, 1), so
    there is no central orbit, and the error says so with the parameters (a Newton from the
    old fixed guess (0.03, 0) found an orbit at x = -2.78 for f = 5)."""
    with pytest.raises(
        OrbitNotFound, match=rf"no central T orbit at Params\(.*f={f}.*no equilibrium in \[0, 1\)"
    ):
        central_orbit(paper.replace(f=f))


def test_an_orbit_far_from_its_guess_is_refused(paper):
    far = find_orbit(paper.replace(f=5.0), 1, (0.03, 0.0))  # the saddle near x = -2.78
    assert far.points[0][0] < -2
    with pytest.raises(OrbitNotFound, match=r"away: farther than max_distance = 0.25"):
        find_orbit(paper.replace(f=5.0), 1, (0.03, 0.0), max_distance=0.25)


def test_recurrence_period_of_a_settled_orbit():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]] * 10)
    assert recurrence_period(pts) == 3
    assert recurrence_period(pts[:3]) is None
    with pytest.raises(ValueError, match="points has shape"):
        recurrence_period(np.zeros(5))
