import numpy as np
import pytest

from pullin import Params, find_orbit, stroboscopic_map
from pullin.basins import attractor, basins, discover


@pytest.fixture(scope="module")
def fig7():
    p = Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3, c=1e-3)
    T = attractor("T", find_orbit(p, 1, (0.03, 0.0)))
    three = attractor("3T", find_orbit(p, 3, (-0.23, 0.0)))
    return p, T, three


def test_capture_ellipses_are_mapped_into_themselves(fig7):
    """Random points of each ellipse (not the ones the radius was checked on) land, after n
    periods, strictly inside the same ellipse shrunk by the contraction factor."""
    p, *atts = fig7
    rng = np.random.default_rng(1)
    for a in atts:
        assert 0 < a.radius <= 0.05 and a.contraction < 1
        for centre, inv in zip(a.centres, a.inverse, strict=True):
            w = rng.uniform(-1, 1, (200, 2))
            w = w[np.hypot(*w.T) <= 1] * a.radius
            z = centre + w @ np.linalg.inv(inv).T
            xs, vs, fate = stroboscopic_map(p, z[:, 0], z[:, 1], a.orbit.period)
            image = (np.column_stack([xs, vs]) - centre) @ inv.T
            assert np.all(fate == 0)
            assert np.all(np.hypot(*image.T) <= a.contraction * np.hypot(*w.T) + 1e-12)


def test_labels_agree_with_long_plain_integration(fig7):
    p, T, three = fig7
    X, V = np.meshgrid(np.linspace(-0.41, 0.55, 14), np.linspace(-0.41, 0.41, 14))
    res = basins(p, X, V, [T, three], 4000)
    full = basins(p, X, V, [T, three], 4000, early=False)
    np.testing.assert_array_equal(res.label, full.label)
    assert res.work_periods < full.work_periods
    names = res.names
    xs, vs, fate = stroboscopic_map(p, X, V, 9000)
    for i in np.ndindex(X.shape):
        name = names[res.label[i]]
        if name == "PULL_IN":
            assert fate[i] == 1
        elif name in ("T", "3T"):
            a = T if name == "T" else three
            assert fate[i] == 0
            assert np.hypot(*(a.centres - [xs[i], vs[i]]).T).min() < 1e-3
    fractions = res.fractions()
    assert sum(fractions.values()) == pytest.approx(1.0)
    assert fractions["T"] > 0.3 and fractions["3T"] > 0.1 and fractions["ESCAPED"] == 0


def test_unknown_attractor_is_discovered_by_recurrence(fig7):
    p, T, three = fig7
    X, V = np.meshgrid(np.linspace(-0.3, 0.3, 8), np.linspace(-0.3, 0.3, 8))
    without_3T = basins(p, X, V, [T], 3000)
    found = discover(p, without_3T, [T])
    assert [a.name for a in found] == ["3T"]
    assert np.hypot(*(found[0].centres - three.centres[0]).T).min() < 1e-8


def test_an_unstable_orbit_has_no_basin(fig7):
    p, _, _ = fig7
    saddle = find_orbit(p, 3, (0.3, 0.0))
    with pytest.raises(ValueError, match="attracting orbit"):
        attractor("3T saddle", saddle)
