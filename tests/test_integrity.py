import numpy as np
import pytest

from pullin.integrity import distance_to_unsafe, gim, integrity_factor, lim

XS = np.linspace(-1, 1, 401)
VS = np.linspace(-1, 1, 401)
X, V = np.meshgrid(XS, VS)
H = XS[1] - XS[0]


def test_disc():
    mask = np.hypot(X - 0.1, V + 0.2) <= 0.5
    assert gim(mask, XS, VS) == pytest.approx(np.pi * 0.25 / 4.0, rel=0.01)
    # the largest disc inside is the disc itself (up to one cell)
    assert integrity_factor(mask, XS, VS) == pytest.approx(0.5, abs=H)
    assert integrity_factor(mask, XS, VS, reference_radius=0.5) == pytest.approx(1.0, abs=2 * H)
    assert lim(mask, XS, VS, (0.1, -0.2)) == pytest.approx(0.5, abs=H)
    assert lim(mask, XS, VS, (0.5, -0.2)) == pytest.approx(0.1, abs=H)  # off-centre
    assert lim(mask, XS, VS, (0.9, 0.9)) == 0.0  # outside the basin


def test_annulus():
    r = np.hypot(X, V)
    mask = (r >= 0.3) & (r <= 0.7)
    assert integrity_factor(mask, XS, VS) == pytest.approx(0.2, abs=H)
    assert gim(mask, XS, VS) == pytest.approx(np.pi * (0.49 - 0.09) / 4.0, rel=0.01)
    assert lim(mask, XS, VS, (0.0, 0.0)) == 0.0


def test_half_plane_is_bounded_by_the_domain():
    mask = X < 0
    # the largest disc in [-1, 0) x [-1, 1] touches the unsafe half and the domain's edge
    assert integrity_factor(mask, XS, VS) == pytest.approx(0.5, abs=H)
    assert gim(mask, XS, VS) == pytest.approx(0.5, abs=1 / 401)


def test_empty_and_full_masks():
    empty = np.zeros_like(X, dtype=bool)
    full = np.ones_like(X, dtype=bool)
    assert gim(empty, XS, VS) == 0.0 and integrity_factor(empty, XS, VS) == 0.0
    assert gim(full, XS, VS) == 1.0
    # half the side, plus the one cell between the last centre and the padding outside
    assert integrity_factor(full, XS, VS) == pytest.approx(1.0 + H, abs=1e-12)
    assert np.all(distance_to_unsafe(empty, XS, VS) == 0)


def test_anisotropic_grid_uses_the_spacings():
    xs, vs = np.linspace(-1, 1, 201), np.linspace(-0.5, 0.5, 401)
    Xa, Va = np.meshgrid(xs, vs)
    mask = np.hypot(Xa, Va) <= 0.4
    assert integrity_factor(mask, xs, vs) == pytest.approx(0.4, abs=xs[1] - xs[0])


def test_bad_input():
    with pytest.raises(TypeError, match="boolean"):
        gim(np.zeros((401, 401)), XS, VS)
    with pytest.raises(ValueError, match="shape"):
        gim(np.zeros((3, 3), dtype=bool), XS, VS)
    with pytest.raises(ValueError, match="equally spaced"):
        gim(np.zeros((3, 3), dtype=bool), [0, 1, 3], [0, 1, 2])
    with pytest.raises(ValueError, match="outside the grid"):
        lim(np.ones((401, 401), dtype=bool), XS, VS, (2.0, 0.0))
