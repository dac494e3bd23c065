"""pullin.chaos: weighted Birkhoff digits against closed forms, the indicators on the standard
map's known circles, and on our map: REGULAR starts that stay bounded, CHAOTIC ones with a
positive Lyapunov exponent, trajectories bit-identical to scan's, the early-terminating scan's
fates and amplitudes against the full scan's, and the errors of bad input."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from pullin import Fate, Params, central_orbit, map_jacobian, scan, section_orbits, trajectory
from pullin.chaos import (
    GOLDEN,
    Chaos,
    circle_start,
    classify,
    compare_early_termination,
    ladder,
    megno_from_growth,
    resonance_q,
    scan_until_regular,
    standard_indicators,
    weighted_birkhoff_digits,
)
from pullin.chaos.birkhoff import max_gap
from pullin.chaos.early import stop_ladder


@pytest.fixture(scope="module")
def p13():
    return Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3, c=0.0)


@pytest.fixture(scope="module")
def grid16():
    return np.meshgrid(np.linspace(-0.4, 0.55, 16), np.linspace(-0.4, 0.4, 16))


@pytest.fixture(scope="module")
def labelled(p13, grid16):
    """classify on a 16 x 16 grid of Fig. 3's domain over 2000 periods."""
    return classify(p13, *grid16, 2000, progress=False)


# ---- weighted Birkhoff averages ---------------------------------------------------------------
@pytest.mark.parametrize("rho", [GOLDEN, math.sqrt(2) - 1])
def test_wb_of_a_quasi_periodic_sequence_converges_to_its_closed_form(rho):
    """cos(2 pi rho k + 0.3) + 0.25 averages to 0.25 (irrational rho): the WB average does so
    to ~1e-14 with 2 x 2000 values, where the plain average is off by ~1e-4."""
    k = np.arange(4000)
    values = np.cos(2 * np.pi * rho * k + 0.3) + 0.25
    wb = weighted_birkhoff_digits(values)
    assert abs(wb.average - 0.25) < 1e-13 and wb.digits > 13
    assert abs(values.mean() - 0.25) > 1e-6
    # the definition: each half weighted by exp(-1/(t(1-t))), t = j/M
    t = np.arange(1, 2000) / 2000
    w = np.concatenate([[0.0], np.exp(-1 / (t * (1 - t)))])
    first, second = (w @ values[:2000]) / w.sum(), (w @ values[2000:]) / w.sum()
    assert_allclose([wb.first, wb.second], [first, second], atol=1e-15)
    assert wb.digits == min(17.0, -math.log10(abs(wb.first - wb.second)))


def test_wb_digits_stay_low_on_noise_and_ignore_an_odd_last_value():
    noise = np.random.default_rng(3).standard_normal(4001)
    assert weighted_birkhoff_digits(noise).digits < 3
    assert weighted_birkhoff_digits(noise) == weighted_birkhoff_digits(noise[:4000])
    assert weighted_birkhoff_digits(np.ones(10)).digits == 17.0


@pytest.mark.parametrize(
    ("values", "message"),
    [(np.ones((4, 4)), "1-d"), (np.ones(3), "at least 4"), ([1.0, np.nan, 1.0, 1.0], "finite")],
)
def test_wb_digits_refuse_bad_values(values, message):
    with pytest.raises(ValueError, match=message):
        weighted_birkhoff_digits(values)


def test_max_gap_is_the_three_distance_theorem():
    rng = np.random.default_rng(1)
    for _ in range(200):
        a, n = rng.random(), int(rng.integers(2, 2000))
        pts = np.sort((np.arange(n) * a) % 1.0)
        assert max_gap(a, n) == pytest.approx(np.diff(np.append(pts, pts[0] + 1)).max(), abs=1e-12)


def test_ladder_resonances_and_megno_helpers():
    assert ladder(5000).tolist() == [
        200,
        250,
        300,
        400,
        500,
        700,
        1000,
        1400,
        2000,
        2800,
        4000,
        5000,
    ]
    assert ladder(1000)[-1] == 1000 and ladder(101).tolist() == [100] and ladder(3000)[-2] == 2000
    assert resonance_q(np.array([2 / 3, 13 / 22 + 1e-4, GOLDEN]), 8.0).tolist() == [3, 0, 0]
    assert resonance_q(13 / 22 + 1e-7, 6.0) == 22
    megno, _, ftle = megno_from_growth(np.full(1000, 0.1))
    assert megno[-1] == pytest.approx(0.1 * 1000 / 2, rel=1e-2) and ftle[-1] == pytest.approx(0.1)


# ---- the standard map ------------------------------------------------------------------------
def test_standard_map_circles_at_k_0_5_converge_to_more_than_10_digits():
    """Rotational invariant circles (q = 0, p between the 0/1 and 1/2 resonances), 2 x 10^4
    iterates: more than 10 digits, MEGNO ~ 2."""
    for p0 in np.linspace(1.6, 2.6, 5):
        r = standard_indicators(0.0, p0, 0.5, 10_000)
        assert r.digits > 10 and 1.5 < r.megno < 2.5, (p0, r)


@pytest.mark.parametrize("start", [(1e-3, 0.0), (0.05, 0.1), (2.0, 1.0), (1.0, 6.0), (1.5, 4.5)])
def test_standard_map_chaos_at_k_1_5_stays_below_5_digits(start):
    r = standard_indicators(*start, 1.5, 10_000)
    assert r.digits < 5 and r.megno > 100 and r.ftle > 0.1, r


def test_the_golden_mean_circle_is_regular_at_0_9_and_gone_at_1_05():
    """Greene's k_c = 0.971635: the start whose WB rotation number is the golden mean lies on a
    circle at k = 0.9 (rotation number to 1e-12, > 10 digits, MEGNO 2, p stays in a band); at
    k = 1.05 no circle has that rotation number and the bisection lands in the chaotic layer."""
    p0 = circle_start(0.9)
    r = standard_indicators(0.0, p0, 0.9, 10_000)
    assert abs(r.rotation - GOLDEN) < 1e-12 and r.digits > 10 and r.megno < 2.5
    assert 3.0 < r.p_range[0] and r.p_range[1] < 4.5
    gone = standard_indicators(0.0, circle_start(1.05), 1.05, 10_000)
    assert abs(gone.rotation - GOLDEN) > 1e-3 and gone.megno > 5


# ---- our map ------------------------------------------------------------------------------
def test_classify_trajectories_are_scans_bit_for_bit(p13, grid16, labelled):
    s = scan(p13, *grid16, 2000, progress=False)
    for name in ("fate", "exit_period", "amplitude", "x", "v"):
        assert_array_equal(getattr(labelled, name), getattr(s, name), err_msg=name)
    assert labelled.label.shape == grid16[0].shape
    assert labelled.checkpoint_labels.shape == (*grid16[0].shape, labelled.horizons.size)
    counts = labelled.counts()
    assert counts["REGULAR"] > 50 and counts["PULL_IN"] > 30 and sum(counts.values()) == 256
    bounded = labelled.fate == Fate.BOUNDED
    assert_array_equal(labelled.label[~bounded], Chaos.PULL_IN)  # no escape on this domain
    b = labelled.bracket()
    assert (b["regular"] <= b["bounded"]).all() and b["bounded"][-1] == bounded.mean()


def test_classify_indicators_match_the_array_versions(p13):
    """The streamed WB digits equal ``weighted_birkhoff_digits`` of the section points (x, and
    the rotation increments wrapped to [0, 1)), and MEGNO the one built from ``map_jacobian``."""
    z = central_orbit(p13).points[0]
    x0, v0 = np.array([0.1, 0.25, -0.2]), np.array([0.0, 0.05, 0.1])
    res = classify(p13, x0, v0, 400, horizons=[200, 400], progress=False)
    for i, orbit in enumerate(section_orbits(p13, x0, v0, 400)):
        pts = orbit.points
        th = np.arctan2(z[1] - pts[:, 1], pts[:, 0] - z[0])
        inc = np.mod(np.diff(th) / (2 * np.pi), 1.0)
        for j, h in enumerate((200, 400)):
            dx = weighted_birkhoff_digits(pts[:h, 0]).digits
            wr = weighted_birkhoff_digits(inc[:h])
            assert res.checkpoint_dig_x[i, j] == pytest.approx(dx, abs=1e-6)
            assert res.checkpoint_dig_rot[i, j] == pytest.approx(wr.digits, abs=1e-6)
            assert res.checkpoint_rotation[i, j] == pytest.approx(wr.average, abs=1e-13)
    u = np.array([1.0, 0.3]) / np.hypot(1.0, 0.3)
    zk, logd = np.array([x0[0], v0[0]]), []
    for _ in range(200):
        mj = map_jacobian(p13, *zk)
        zk, u = mj.image, mj.jacobian @ u
        logd.append(math.log(np.linalg.norm(u)))
        u /= np.linalg.norm(u)
    megno, _, ftle = megno_from_growth(logd)
    assert res.checkpoint_megno[0, 0] == pytest.approx(megno[-1], rel=1e-9)
    assert res.checkpoint_ftle[0, 0] == pytest.approx(ftle[-1], rel=1e-9)


def test_the_section_wrap_is_the_exact_lift(p13):
    """The angle of z(t) - z*(t), followed at every step along the T orbit's path, advances by
    0.4-0.75 turns per period: its [0, 1) wrap at the section is exact."""
    path = central_orbit(p13).path()
    for x0, v0 in ((0.1, 0.0), (0.3, 0.1), (-0.3, 0.2), (0.5, -0.1)):
        tr = trajectory(p13, x0, v0, 30)
        n = path.x.size - 1
        xs = np.tile(path.x[:-1], 30)
        vs = np.tile(path.v[:-1], 30)
        th = np.unwrap(np.arctan2(vs - tr.v[:-1], tr.x[:-1] - xs))
        per_period = np.diff(th[::n]) / (2 * np.pi)
        assert (per_period > 0.4).all() and (per_period < 0.75).all(), (x0, v0)


def test_regular_starts_stay_bounded_and_chaotic_ones_have_positive_ftle(p13, grid16, labelled):
    lab = labelled.label.ravel()
    regular = np.flatnonzero(lab == Chaos.REGULAR)
    pick = np.random.default_rng(0).choice(regular, 5, replace=False)
    X, V = grid16[0].ravel()[pick], grid16[1].ravel()[pick]
    assert (scan(p13, X, V, 100_000, progress=False).fate == Fate.BOUNDED).all()
    # a converged positive exponent on the CHAOTIC starts still in the grid at 2000 periods; on
    # REGULAR ones the FTLE decays like ln(N)/N (linear growth of the deviation)
    chaotic = (lab == Chaos.CHAOTIC) & (labelled.fate.ravel() == Fate.BOUNDED)
    assert chaotic.sum() >= 3
    ftle = labelled.ftle.ravel()
    ratio = ftle / labelled.checkpoint_ftle[..., labelled.index(1000)].ravel()
    assert (ftle[chaotic] > 5e-3).all() and (ratio[chaotic] > 0.7).all()
    assert np.median(ratio[lab == Chaos.REGULAR]) < 0.65


def test_early_termination_keeps_the_full_scan_picture(p13):
    X, V = np.meshgrid(np.linspace(-0.4, 0.55, 24), np.linspace(-0.4, 0.4, 24))
    full = scan(p13, X, V, 2000, progress=False)
    early = scan_until_regular(p13, X, V, 2000, progress=False)
    st = early.stopped
    assert st.sum() > 100 and early.result.work_periods < full.work_periods / 1.5
    assert_array_equal(early.result.fate, full.fate)
    assert np.abs(early.result.amplitude - full.amplitude)[st].max() < 1e-3
    for name in ("exit_period", "amplitude", "x", "v"):
        assert_array_equal(getattr(early.result, name)[~st], getattr(full, name)[~st])
    assert (early.stop_period[st] >= 200).all() and (early.digits[st] > 5).all()
    never = scan_until_regular(p13, X[:4], V[:4], 600, digits=99.0, chunk=37, progress=False)
    assert not never.stopped.any()
    ref = scan(p13, X[:4], V[:4], 600, progress=False)
    for name in ("fate", "exit_period", "amplitude", "x", "v"):
        assert_array_equal(getattr(never.result, name), getattr(ref, name), err_msg=name)


def test_scan_stops_regular_starts_on_request_and_only_where_it_can(p13):
    """``scan(..., stop_regular=True)`` is ``scan_until_regular``'s picture; it refuses a GPU
    backend and damping (no invariant circles) with the reason."""
    X, V = np.meshgrid(np.linspace(-0.4, 0.55, 10), np.linspace(-0.4, 0.4, 10))
    fast = scan(p13, X, V, 600, stop_regular=True, progress=False)
    early = scan_until_regular(p13, X, V, 600, progress=False)
    for name in ("fate", "exit_period", "amplitude", "x", "v"):
        assert_array_equal(getattr(fast, name), getattr(early.result, name), err_msg=name)
    assert fast.work_periods == early.result.work_periods < scan(p13, X, V, 600).work_periods
    far = p13.replace(f=5.0)  # no central T orbit: nothing stops, the plain scan
    plain, asked = scan(far, X, V, 30), scan(far, X, V, 30, stop_regular=True)
    assert_array_equal(plain.fate, asked.fate)
    assert plain.work_periods == asked.work_periods
    with pytest.raises(ValueError, match="stop_regular runs on the CPU only"):
        scan(p13, X, V, 600, stop_regular=True, backend="cuda")
    with pytest.raises(ValueError, match="needs c = 0"):
        scan(p13.replace(c=1e-3), X, V, 600, stop_regular=True)


def test_compare_early_termination_reports_ratios_and_the_worst_difference(p13):
    check = compare_early_termination(p13, 12, 600)
    assert check.starts == 144 and check.wrong_fates == 0 and check.others_identical
    assert check.period_ratio > 1 and check.worst_amplitude < 1e-3 and check.over_tolerance == 0
    assert check.wall_ratio > 0 and check.cpu_ratio > 0 and "stopped" in check.summary()
    assert stop_ladder(600).tolist() == [200, 238, 282, 336, 400, 476, 566]


def test_results_do_not_depend_on_the_chunks(p13):
    x0, v0 = np.linspace(-0.3, 0.5, 40), np.linspace(0.2, -0.2, 40)
    a = classify(p13, x0, v0, 300, progress=False)
    b = classify(p13, x0, v0, 300, chunk=17, progress=False)
    assert_array_equal(a.checkpoint_labels, b.checkpoint_labels)
    assert_array_equal(a.checkpoint_megno, b.checkpoint_megno)


def test_bad_input_is_refused_with_a_reason(p13):
    damped = p13.replace(c=1e-3)
    for function in (classify, scan_until_regular):
        with pytest.raises(ValueError, match=r"needs c = 0, got c = 0\.001.*invariant circles"):
            function(damped, [0.1], [0.0], 100)
    with pytest.raises(ValueError, match="even, >= 4 and strictly increasing"):
        classify(p13, [0.1], [0.0], 100, horizons=[50, 40])
    with pytest.raises(ValueError, match="exceed periods"):
        classify(p13, [0.1], [0.0], 100, horizons=[50, 200])
    with pytest.raises(ValueError, match="x0 < 1"):
        classify(p13, [1.2], [0.0], 100)
    with pytest.raises(ValueError, match="finite point"):
        classify(p13, [0.1], [0.0], 100, center=(np.nan, 0.0))


def test_a_horizon_too_large_for_memory_is_refused_up_front(p13, monkeypatch):
    """The checkpoints' weight tables grow with the horizon (a row of M weights for a horizon
    of 2 M periods): ``scan(..., stop_regular=True)`` at 10^9 periods on a 100^2 grid would
    need 335 GiB. It, ``classify`` and ``weight_tables`` are refused before anything is
    allocated, in one line naming periods (or the horizon), the memory and the limit."""
    import pullin._memory as memory
    from pullin.chaos.birkhoff import weight_tables

    monkeypatch.setattr(memory, "memory_limit", lambda: 16 * 2**30)
    X, V = np.meshgrid(np.linspace(-0.4, 0.55, 100), np.linspace(-0.4, 0.4, 100))
    limit = r", over the limit of 16\.0 GiB \(this machine's memory\): use a shorter horizon"
    with pytest.raises(ValueError, match=r"^periods = 1000000000 needs 33\d\.\d GiB .*" + limit):
        scan(p13, X, V, 10**9, stop_regular=True)
    with pytest.raises(ValueError, match=r"^horizons up to 20000000000 needs 149\.0 GiB"):
        scan_until_regular(p13, X, V, 10**9, horizons=[200, 2 * 10**10])
    with pytest.raises(ValueError, match=r"^periods = 1000000000 needs \d+\.\d GiB .*" + limit):
        classify(p13, X, V, 10**9)
    with pytest.raises(ValueError, match=r"^a horizon of 2000000000 periods needs 22\.4 GiB"):
        weight_tables(np.array([200, 10**9, 2 * 10**9]))
    assert weight_tables(np.array([4, 8]))[0].shape == (2, 4)
