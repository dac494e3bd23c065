"""The engine against independent methods: DOP853 (rtol 1e-12), step-size convergence,
Liouville, time reversal and energy conservation."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from pullin import Fate, Params, map_jacobian, scan, section_orbits, stroboscopic_map
from pullin.integrate import SCHEME_ORDER
from pullin.reference import dop853_sections

ICS = [(0.1, 0.0), (0.3, 0.1), (-0.2, 0.2)]


@pytest.mark.parametrize("c", [0.0, 1e-3])
@pytest.mark.parametrize("ic", ICS)
def test_agrees_with_dop853_within_the_predicted_error(paper, ic, c):
    """Over 50 periods the error is bounded by the step-doubling estimate |z_N - z_2N|,
    plus the reference's own error (DOP853 at rtol 1e-12 across the kink of x|x|: ~1e-9)."""
    p = paper.replace(c=c)
    ref = dop853_sections(p, *ic, 50)[-1]
    z = {}
    for n in (128, 256):
        xn, vn, fate = stroboscopic_map(p, ic[0], ic[1], 50, steps_per_period=n)
        assert fate == Fate.BOUNDED
        z[n] = np.array([xn, vn])
    predicted = np.abs(z[128] - z[256]).max()
    assert np.abs(z[128] - ref).max() <= 3 * predicted + 1e-8
    assert np.abs(z[128] - ref).max() < 2e-6


@pytest.mark.parametrize("scheme", ["bm4", "verlet"])
def test_convergence_order_matches_the_scheme(paper, scheme):
    """With a smooth force (alpha = 0) the observed order is the scheme's (4 or 2)."""
    p = paper.replace(alpha=0.0)
    ref = dop853_sections(p, 0.1, 0.0, 20)[-1]
    steps = [32, 64, 128]
    err = []
    for n in steps:
        xn, vn, _ = stroboscopic_map(p, 0.1, 0.0, 20, steps_per_period=n, scheme=scheme)
        err.append(np.abs(np.array([xn, vn]) - ref).max())
    orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    assert_allclose(orders, SCHEME_ORDER[scheme], atol=0.15)


def test_order_is_reduced_at_the_kink_of_x_abs_x(paper):
    """h(x) = x - alpha x|x| is only C^1 at x = 0; orbits crossing it converge at order ~3
    with an erratic constant, but the error still falls by > 50x from N = 32 to N = 256."""
    ref = dop853_sections(paper, -0.2, 0.2, 50)[-1]
    err = []
    for n in (32, 256):
        xn, vn, _ = stroboscopic_map(paper, -0.2, 0.2, 50, steps_per_period=n)
        err.append(np.abs(np.array([xn, vn]) - ref).max())
    assert err[0] / err[1] > 50


@pytest.mark.parametrize(("c", "n"), [(0.0, 3), (1e-3, 7), (0.05, 10), (0.3, 2)])
def test_liouville_det_of_jacobian(paper, c, n):
    p = paper.replace(c=c)
    _, J = map_jacobian(p, 0.12, -0.05, n)
    assert_allclose(np.linalg.det(J), np.exp(-c * n * p.period), rtol=1e-12)


def test_jacobian_against_variational_dop853_and_finite_differences(paper):
    p = paper.replace(c=0.01)
    z, J = map_jacobian(p, 0.12, -0.05, 5, steps_per_period=256)
    sections, J_ref = dop853_sections(p, 0.12, -0.05, 5, jacobian=True)
    assert_allclose(z, sections[-1], atol=1e-8)
    # DOP853's variational solution is itself only ~1e-6 accurate across the kink of x|x|
    assert_allclose(J, J_ref, rtol=2e-5, atol=1e-6)
    eps = 1e-6
    for k in range(2):
        dz = np.zeros(2)
        dz[k] = eps
        zp, _ = map_jacobian(p, 0.12 + dz[0], -0.05 + dz[1], 5, steps_per_period=256)
        zm, _ = map_jacobian(p, 0.12 - dz[0], -0.05 - dz[1], 5, steps_per_period=256)
        assert_allclose((zp - zm) / (2 * eps), J[:, k], rtol=1e-6, atol=1e-8)


def test_map_jacobian_refuses_a_pulled_in_trajectory(paper):
    with pytest.raises(ValueError, match="PULL_IN"):
        map_jacobian(paper, 0.5, 0.4, 5)


def test_time_reversal_symmetry_at_zero_damping(paper):
    """V(t) is even in t, so P^-1 = R P R with R(x, v) = (x, -v): P^n(R P^n z) = R z."""
    x0 = np.array([0.1, -0.15, 0.25])
    v0 = np.array([0.05, 0.1, -0.1])
    x1, v1, f1 = stroboscopic_map(paper, x0, v0, 20)
    x2, v2, f2 = stroboscopic_map(paper, x1, -v1, 20)
    assert np.all(f1 == Fate.BOUNDED) and np.all(f2 == Fate.BOUNDED)
    assert_allclose(x2, x0, atol=1e-10)
    assert_allclose(v2, -v0, atol=1e-10)


@pytest.mark.parametrize(("alpha", "bound"), [(0.0, 1e-10), (0.5, 1e-8)])
@pytest.mark.parametrize("Vd", [0.0, 0.2])
def test_energy_is_conserved_without_forcing_or_damping(Vd, alpha, bound):
    """f = 0, c = 0: H = v^2/2 + x^2/2 - alpha |x|^3/3 - Vd^2/(1 - x) is conserved. The
    symplectic scheme keeps its error bounded with no secular drift over 4000 periods
    (measured: 2.6e-11 at alpha = 0, where it scales as h^4; 2.7e-9 across the kink of x|x|)."""
    p = Params(alpha=alpha, Vd=Vd, f=0.0, omega=1.3, c=0.0)
    (orbit,) = section_orbits(p, [0.3], [0.05], 4000)
    x, v = orbit.points.T
    H = v**2 / 2 + x**2 / 2 - p.alpha * np.abs(x) ** 3 / 3 - Vd**2 / (1 - x)
    err = np.abs(H - H[0])
    assert err.max() < bound
    assert err[2000:].max() <= 1.1 * err[1:2001].max()


def test_section_orbits_stop_at_the_fate(paper):
    orbits = section_orbits(paper, [0.1, 0.5], [0.0, 0.4], 30)
    assert orbits[0].fate == Fate.BOUNDED and orbits[0].points.shape == (31, 2)
    assert orbits[1].fate == Fate.PULL_IN
    assert orbits[1].points.shape == (orbits[1].exit_period, 2)
    assert np.isfinite(orbits[1].points).all()
    assert_array_equal(orbits[0].points[0], [0.1, 0.0])


def test_scan_is_deterministic_and_shape_preserving(paper, small_grid):
    xg, vg = small_grid
    a = scan(paper, xg, vg, 40)
    b = scan(paper, xg, vg, 40)
    for name in ("fate", "exit_period", "amplitude", "x", "v"):
        assert getattr(a, name).shape == xg.shape
        assert_array_equal(getattr(a, name), getattr(b, name))
    bounded = a.fate == Fate.BOUNDED
    assert np.all(a.exit_period[bounded] == -1) and np.all(a.exit_period[~bounded] >= 1)
    assert np.isfinite(a.x).all() and np.isfinite(a.v).all() and np.isfinite(a.amplitude).all()
    assert np.all(a.amplitude >= np.abs(xg))


def test_scan_matches_section_orbits_and_amplitude_definition(paper):
    """The amplitude is max |x| over the step times: it bounds every section point."""
    res = scan(paper, [0.2], [0.1], 25)
    (orbit,) = section_orbits(paper, [0.2], [0.1], 25)
    assert_array_equal([res.x[0], res.v[0]], orbit.points[-1])
    assert res.amplitude[0] >= np.abs(orbit.points[:, 0]).max()


def test_progress_bar_can_be_shown(paper, capsys):
    scan(paper, [0.1, 0.2], [0.0, 0.0], 3, progress=True)
    assert "period" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("kwargs", "error", "words"),
    [
        (dict(x0=[0.1, np.nan], v0=0.0), ValueError, "x0 holds 1 non-finite"),
        (dict(x0=0.1, v0=[np.inf]), ValueError, "v0 holds 1 non-finite"),
        (dict(x0=[0.2, 1.0], v0=0.0), ValueError, "x0 .* out of range: x0 < 1"),
        (dict(x0=[], v0=[]), ValueError, "empty"),
        (dict(x0=[0.1, 0.2], v0=[0.0, 0.1, 0.2]), ValueError, "broadcastable"),
        (dict(periods=0), ValueError, "periods = 0 is out of range"),
        (dict(periods=2.5), TypeError, "periods must be an integer"),
        (dict(steps_per_period=4), ValueError, "steps_per_period = 4 is out of range"),
        (dict(scheme="rk4"), ValueError, "scheme = 'rk4' is unknown"),
        (dict(pull_in_x=1.2), ValueError, "pull_in_x = 1.2 is out of range"),
        (dict(escape_x=0.5), ValueError, "escape_x = 0.5 is out of range"),
    ],
)
def test_scan_rejects_bad_input(paper, kwargs, error, words):
    args = dict(x0=0.1, v0=0.0, periods=3) | kwargs
    with pytest.raises(error, match=words):
        scan(paper, args.pop("x0"), args.pop("v0"), args.pop("periods"), **args)


def test_scan_rejects_negative_damping_through_params():
    with pytest.raises(ValueError, match=r"Params\.c = -0.1 is out of range"):
        scan(Params(0.5, 0.01, 0.3, 1.3, c=-0.1), 0.1, 0.0, 3)
