import numpy as np
import pytest
from numpy.testing import assert_allclose

from pullin import Params
from pullin.integrate import map_jacobian, stroboscopic_map
from pullin.orbits import (
    OrbitKind,
    OrbitNotFound,
    continue_orbit,
    critical_damping,
    find_orbit,
    locate_fold,
    procedure_damping,
    symmetric_orbits,
)


@pytest.fixture(scope="module")
def omega13():
    return Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3)


@pytest.fixture(scope="module")
def fold3(omega13):
    return critical_damping(omega13, 3, (-0.23, 0.0))


def test_symmetric_search_finds_the_3T_pair(omega13):
    orbits = symmetric_orbits(omega13, 3, (-0.45, 0.6), samples=200)
    kinds = sorted(o.kind.name for o in orbits)
    assert kinds == ["ELLIPTIC", "HYPERBOLIC"]
    for o in orbits:
        assert np.abs(o.points[:, 1]).min() < 1e-9  # a point on the symmetry line v = 0
        again = find_orbit(omega13, 3, o.points[0])
        assert_allclose(again.points, o.points, atol=1e-10)
    with pytest.raises(ValueError, match="need c = 0"):
        symmetric_orbits(omega13.replace(c=1e-3), 3)


def test_fold_is_a_double_multiplier_one(fold3):
    assert 5e-3 < fold3.value < 1e-2 and fold3.residual < 1e-10
    image, jac = map_jacobian(fold3.params, *fold3.point, 3)
    assert_allclose(image, fold3.point, atol=1e-10)
    mu = np.sort(np.linalg.eigvals(jac).real)
    assert_allclose(mu[1], 1.0, atol=1e-7)
    assert_allclose(np.prod(mu), np.exp(-3 * fold3.value * fold3.params.period), rtol=1e-9)


def test_fold_is_stable_under_a_finer_step(omega13, fold3):
    fine = locate_fold(omega13, 3, "c", fold3.point, fold3.value, steps_per_period=256)
    assert abs(fine.value / fold3.value - 1) < 1e-5
    assert_allclose(fine.point, fold3.point, atol=1e-5)


def test_direct_simulation_below_and_above_the_fold(omega13, fold3):
    below = omega13.replace(c=0.98 * fold3.value)
    stable = find_orbit(below, 3, fold3.point)
    assert stable.stable or stable.kind is OrbitKind.SADDLE
    node = [o for o in (stable, find_orbit(below, 3, stable.points[0] + [0.002, 0])) if o.stable]
    assert node, "no attracting 3T orbit just below c*"
    start = node[0].points[0] + [1e-4, 0.0]
    x, v, _ = stroboscopic_map(below, start[0], start[1], 3 * 400)
    assert np.hypot(x - node[0].points[0][0], v - node[0].points[0][1]) < 1e-4
    above = omega13.replace(c=1.02 * fold3.value)
    with pytest.raises(OrbitNotFound):
        find_orbit(above, 3, fold3.point)
    x, v, _ = stroboscopic_map(above, *fold3.point, 3 * 400)
    assert np.hypot(x - fold3.point[0], v - fold3.point[1]) > 0.01  # it leaves


def test_continuation_through_the_fold_returns_on_the_saddle_branch(omega13, fold3):
    elliptic = find_orbit(omega13, 3, (-0.23, 0.0))
    branch = continue_orbit(elliptic, "c", 1.0)
    assert len(branch.folds) == 1 and branch.end == "parameter range"
    assert branch.folds[0].value == pytest.approx(fold3.value, rel=1e-8)
    assert branch.values.max() <= fold3.value * (1 + 1e-6)
    kinds = [k.name for k in branch.kinds]
    assert kinds[0] == "ELLIPTIC" and kinds[-1] == "HYPERBOLIC" and branch.values[-1] == 0
    turn = kinds.index("SADDLE")
    assert set(kinds[1:turn]) <= {"STABLE_FOCUS", "STABLE_NODE"}
    assert set(kinds[turn:-1]) == {"SADDLE"}
    # back at c = 0 on the hyperbolic 3T orbit of the conservative map
    hyperbolic = find_orbit(omega13, 3, (0.3, 0.0))
    assert np.hypot(*(hyperbolic.points - branch.points[-1]).T).min() < 1e-9


def test_bad_continuation_input(omega13):
    orbit = find_orbit(omega13, 1, (0.0, 0.0))
    with pytest.raises(ValueError, match="parameter = 'alpha' is unknown"):
        continue_orbit(orbit, "alpha", 1.0)
    with pytest.raises(OrbitNotFound, match="no fold of the 1T orbit"):
        critical_damping(omega13, 1, (0.0, 0.0), c_max=0.05)


def test_procedure_stops_before_the_fold(omega13, fold3):
    """The paper's procedure (raise c, start at the c = 0 point): it stops settling below
    c_fold, and every damping before the threshold did settle."""
    orbit = find_orbit(omega13, 3, (-0.23, 0.0))
    partner = find_orbit(omega13, 3, (0.3, 0.0))
    c_values = fold3.value * np.geomspace(0.5, 1.2, 8)
    proc = procedure_damping(orbit, partner, c_values)
    assert proc.settled[:-1].all() and not proc.settled[-1]
    assert c_values[0] < proc.threshold <= fold3.value
    with pytest.raises(ValueError, match="positive and increasing"):
        procedure_damping(orbit, partner, [1e-3, 1e-4])
