"""The basin mapper: capture ellipses that map into themselves, labels against long plain
integration, disjoint capture regions, discovery of unknown attractors, and the discretisation
carried through."""

import dataclasses
import math

import numpy as np
import pytest

from pullin import AttractorMapper, Params, attractor, find_orbit, stroboscopic_map
from pullin.basins import check_disjoint, discover, find_attractors
from pullin.basins.capture import ellipse_gap
from pullin.basins.mapper import _free_name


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
            img = stroboscopic_map(p, z[:, 0], z[:, 1], a.orbit.period)
            image = (np.column_stack([img.x, img.v]) - centre) @ inv.T
            assert np.all(img.fate == 0)
            assert np.all(np.hypot(*image.T) <= a.contraction * np.hypot(*w.T) + 1e-12)


def test_outer_regions_lead_into_the_inner_ellipses(fig7):
    """The second stage: random points of each outer ellipse (not the sampled rings) reach the
    core of an inner ellipse within the attractor's entry periods (+ 10 %), staying bounded."""
    p, *atts = fig7
    rng = np.random.default_rng(2)
    for a in atts:
        assert a.radius < a.outer_radius <= 0.2 and a.entry_periods > 0
        for centre, inv in zip(a.centres, a.inverse, strict=True):
            w = rng.uniform(-1, 1, (80, 2))
            w = w[np.hypot(*w.T) <= 1] * a.outer_radius
            z = centre + w @ np.linalg.inv(inv).T
            n = a.orbit.period
            img = stroboscopic_map(p, z[:, 0], z[:, 1], n * -(-int(1.1 * a.entry_periods) // n))
            assert np.all(img.fate == 0)
            end = np.column_stack([img.x, img.v])
            inner = np.min(
                [
                    np.hypot(*((end - c) @ iv.T).T)
                    for c, iv in zip(a.centres, a.inverse, strict=True)
                ],
                axis=0,
            )
            assert np.all(inner <= 0.5 * a.radius)


def _sampled_gap(c1, A1, R1, c2, A2, R2, n=4000) -> float:
    """The same minimum as ``ellipse_gap``, by brute force: |A2 (z - c2)| / R2 over n points
    of the first ellipse's boundary, then n more around the best of them (+-2 spacings), or 0
    if the second ellipse's centre lies inside the first (the objective is convex, so its
    minimum over the disc is there or on the boundary)."""
    if math.hypot(*(A1 @ (c2 - c1))) <= R1:
        return 0.0

    def value(t):
        z = c1 + R1 * np.column_stack([np.cos(t), np.sin(t)]) @ np.linalg.inv(A1).T
        return np.hypot(*((z - c2) @ A2.T).T) / R2

    step = 2 * math.pi / n
    best = step * np.argmin(value(step * np.arange(n)))
    return float(np.min(value(best + np.linspace(-2 * step, 2 * step, n))))


def test_ellipse_gap_against_brute_force_and_circles():
    """The secular-equation minimum against dense boundary sampling on random ellipse pairs
    (axis ratios up to 25; after the refinement the sampled minimum exceeds the true one by at
    most (pi / n^2)^2 / 2 times the objective's second derivative along the boundary, at most
    |M| + |M|^2 / gap for the image ellipse's largest semi-axis |M|: below 1e-9 (1 + |M|)^2
    here), and exactly for circles, where the gap is (|c1 - c2| - R1) / R2."""
    rng = np.random.default_rng(3)

    def shape():
        rot = [np.linalg.qr(rng.normal(size=(2, 2)))[0] for _ in range(2)]
        return rot[0] @ np.diag(rng.uniform(0.2, 5.0, 2)) @ rot[1]

    met = 0
    for _ in range(300):
        A1, A2 = shape(), shape()
        c1, c2 = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
        R1, R2 = rng.uniform(0.05, 1.0, 2)
        got = ellipse_gap(c1, A1, R1, c2, A2, R2)
        ref = _sampled_gap(c1, A1, R1, c2, A2, R2)
        size = np.linalg.norm(A2 @ np.linalg.inv(A1), 2) * R1 / R2
        assert got <= ref + 1e-12 and ref - got <= 1e-9 * (1 + size) ** 2
        met += got <= 1.0
    assert 30 < met < 270  # both outcomes exercised
    for dist, R1, R2 in ((1.0, 0.3, 0.5), (1.0, 0.6, 0.5), (0.2, 0.3, 0.5), (2.0, 0.5, 1.5)):
        got = ellipse_gap([0.0, 0.0], np.eye(2), R1, [dist, 0.0], np.eye(2), R2)
        assert got == pytest.approx(max(0.0, (dist - R1) / R2), abs=1e-12)


def test_capture_regions_of_different_attractors_are_disjoint(fig7):
    """Fig. 7's T and 3T outer regions do not meet (a sampled check agrees); an outer region
    grown over the other attractor's points is refused before any labelling."""
    p, T, three = fig7
    check_disjoint([T, three])
    for a, b in ((T, three), (three, T)):
        for ca, ia in zip(a.centres, a.inverse, strict=True):
            for cb, ib in zip(b.centres, b.inverse, strict=True):
                assert _sampled_gap(ca, ia, a.outer_radius, cb, ib, b.outer_radius) > 1.0
    grown = dataclasses.replace(T, outer_radius=1.0)
    with pytest.raises(ValueError, match=r"capture regions of T \(point 0\) and 3T .* overlap"):
        check_disjoint([grown, three])
    X, V = np.meshgrid(np.linspace(-0.1, 0.1, 3), np.linspace(-0.1, 0.1, 3))
    with pytest.raises(ValueError, match="overlap"):
        AttractorMapper(p, 10, attractors=[grown, three], discover=0).basins_of_attraction(X, V)


def test_labels_agree_with_long_plain_integration(fig7):
    p, T, three = fig7
    X, V = np.meshgrid(np.linspace(-0.41, 0.55, 14), np.linspace(-0.41, 0.41, 14))
    early = AttractorMapper(p, 4000, attractors=[T, three], discover=0)
    full = AttractorMapper(p, 4000, attractors=[T, three], discover=0, early=False)
    res, ref = early.basins_of_attraction(X, V), full.basins_of_attraction(X, V)
    np.testing.assert_array_equal(res.label, ref.label)
    assert res.work_periods < ref.work_periods
    plain = stroboscopic_map(p, X, V, 9000)
    for i in np.ndindex(X.shape):
        name = res.names[res.label[i]]
        if name == "PULL_IN":
            assert plain.fate[i] == 1
        elif name in ("T", "3T"):
            a = T if name == "T" else three
            assert plain.fate[i] == 0
            assert np.hypot(*(a.centres - [plain.x[i], plain.v[i]]).T).min() < 1e-3
    fractions = res.fractions()
    assert sum(fractions.values()) == pytest.approx(1.0)
    assert fractions["T"] > 0.3 and fractions["3T"] > 0.1 and fractions["ESCAPED"] == 0
    assert res.mean_settle_period > 0


def test_the_mapper_finds_the_attractors_itself(fig7):
    """Built without attractors, the mapper finds the central T orbit and continues the c = 0
    elliptic 3T orbit to c = 1e-3: the same orbits as Newton from the known guesses."""
    p, T, three = fig7
    found = find_attractors(p)
    assert [a.name for a in found] == ["T", "3T"]
    assert np.hypot(*(found[0].centres - T.centres[0]).T).min() < 1e-10
    assert np.hypot(*(found[1].centres - three.centres[0]).T).min() < 1e-10
    assert find_attractors(p.replace(c=0.0)) == []  # area preserving: no attractor


def test_unknown_attractor_is_discovered_and_its_basin_labelled(fig7):
    """Without the 3T attractor the mapper leaves its basin unsettled, discovers it by
    recurrence and labels those starts again: the same labels as a mapper that knew it."""
    p, T, three = fig7
    X, V = np.meshgrid(np.linspace(-0.3, 0.3, 8), np.linspace(-0.3, 0.3, 8))
    mapper = AttractorMapper(p, 3000, attractors=[T], discover=20)
    res = mapper.basins_of_attraction(X, V)
    assert [a.name for a in mapper.discovered] == ["3T"]
    assert np.hypot(*(mapper.discovered[0].centres - three.centres[0]).T).min() < 1e-8
    knew = AttractorMapper(p, 3000, attractors=[T, three], discover=0).basins_of_attraction(X, V)
    assert res.names == knew.names
    np.testing.assert_array_equal(res.label, knew.label)


def test_discovered_names_follow_the_documented_scheme(fig7):
    _, T, three = fig7
    assert _free_name("3T", [T]) == "3T"
    assert _free_name("3T", [T, three]) == "3T-b"
    b = attractor("3T-b", three.orbit)
    assert _free_name("3T", [T, three, b]) == "3T-c"


def test_the_discretisation_must_match(fig7):
    """Attractors found at N = 128 cannot label a scan at N = 64 (their capture ellipses are
    the other discretisation's): an error, not a silent mismatch."""
    p, T, three = fig7
    with pytest.raises(ValueError, match=r"found with steps_per_period = 128.*integrates with 64"):
        AttractorMapper(p, 100, attractors=[T, three], steps_per_period=64)
    X, V = np.meshgrid(np.linspace(-0.3, 0.3, 4), np.linspace(-0.3, 0.3, 4))
    res = AttractorMapper(p, 50, attractors=[T], discover=0).basins_of_attraction(X, V)
    coarse = attractor("3T", find_orbit(p, 3, (-0.23, 0.0), steps_per_period=64))
    with pytest.raises(ValueError, match="found with steps_per_period = 64"):
        discover(p, res, [coarse])


def test_mapper_at_another_step_finds_and_discovers_its_own_attractors(fig7):
    """At N = 64 the mapper's attractors and the ones discovery adds are found at N = 64."""
    p, _, _ = fig7
    mapper = AttractorMapper(p, 200, steps_per_period=64, discover=0)
    assert [a.orbit.steps_per_period for a in mapper.attractors] == [64, 64]
    X, V = np.meshgrid(np.linspace(-0.1, 0.1, 3), np.linspace(-0.1, 0.1, 3))
    assert mapper.basins_of_attraction(X, V).steps_per_period == 64
    T64 = attractor("T", find_orbit(p, 1, (0.03, 0.0), steps_per_period=64))
    X, V = np.meshgrid(np.linspace(-0.3, 0.3, 8), np.linspace(-0.3, 0.3, 8))
    found = AttractorMapper(p, 3000, attractors=[T64], discover=20, steps_per_period=64)
    found.basins_of_attraction(X, V)
    assert [(a.name, a.orbit.steps_per_period) for a in found.discovered] == [("3T", 64)]


def test_an_unstable_orbit_has_no_basin(fig7):
    p, _, _ = fig7
    saddle = find_orbit(p, 3, (0.3, 0.0))
    with pytest.raises(ValueError, match="attracting orbit"):
        attractor("3T saddle", saddle)
