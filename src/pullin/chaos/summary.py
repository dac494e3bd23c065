"""Tables from ``classify`` results: the bracket of several maps in one table, the island
chains' rotation numbers against the plateaus of a rotation profile, the standard-map
validation."""

from __future__ import annotations

import numpy as np

from ..model import Params
from .classify import Chaos, ChaosResult, classify
from .standard import GOLDEN, circle_start, standard_indicators

FRACTION_COLUMNS = ("omega", "horizon", "regular", "chaotic", "pull_in", "escaped", "bounded")
LOCKED = 1e-7  # a REGULAR start is on an m/n plateau when its rotation is this close to m/n


def fractions_table(results: dict[tuple[float, int], ChaosResult]) -> dict[str, np.ndarray]:
    """One row per map and checkpoint: FRACTION_COLUMNS (``bounded`` the finite-horizon bounded
    fraction), then ``undecided`` and the map's ``grid``; ``results`` maps (omega, grid) to
    the map's ``ChaosResult``."""
    rows: dict[str, list] = {k: [] for k in (*FRACTION_COLUMNS, "undecided", "grid")}
    for (omega, grid), res in results.items():
        bracket = res.bracket()
        size = res.horizons.size
        for key in rows:
            values = {"omega": [omega] * size, "grid": [grid] * size}.get(key, bracket.get(key))
            rows[key].extend(np.asarray(values, dtype=float).tolist())
    return {k: np.asarray(v) for k, v in rows.items()}


def _off(rotation, target: float) -> np.ndarray:
    """|rotation - target| on the circle R/Z (exact where the two are close: nothing is
    added to the difference but a whole number)."""
    d = np.asarray(rotation) - target
    return np.abs(d - np.rint(d))


def chain_check(params: Params, orbits, line_x, line: ChaosResult, steps_per_period: int):
    """For each (elliptic) periodic orbit of ``orbits``: its rotation number about the T point
    (``classify`` of its own points over 200 n periods: m/n, to ~1e-14 for a true nT orbit) and the
    REGULAR starts of the profile (``line`` from the starts ``line_x``) locked to m/n, with the
    x-range they span. Returns the table's columns and {n: (m/n, [orbits])}.

    Both rotation numbers are ``classify``'s, modulo 1, and so is the match: m is taken mod n
    (m/n in [0, 1)) and a start is locked when its rotation lies within LOCKED of m/n on the
    circle. A chain whose orbit turns k + m/n times per period (k whole turns,
    ``rotation_lift``) is reported as m/n."""
    keys = ("period", "x", "v", "rotation", "rotation_error", "line_starts_locked")
    rows: dict[str, list] = {k: [] for k in (*keys, "plateau_x_min", "plateau_x_max")}
    chains: dict[int, tuple[float, list]] = {}
    for o in orbits:
        n = o.period
        rho = classify(
            params, *o.points.T, 200 * n, horizons=[200 * n], steps_per_period=steps_per_period,
            center=line.center, progress=False,
        ).rotation  # fmt: skip
        m = round(float(np.mean(rho)) * n) % n
        locked = (line.label == Chaos.REGULAR) & (_off(line.rotation, m / n) < LOCKED)
        span = (line_x[locked].min(), line_x[locked].max()) if locked.any() else (np.nan, np.nan)
        error = float(np.max(_off(rho, m / n)))
        for key, value in zip(
            rows, (n, *o.on_axis(), m / n, error, locked.sum(), *span), strict=True
        ):
            rows[key].append(float(value))
        chains.setdefault(n, (m / n, []))[1].append(o)
    return {k: np.asarray(v) for k, v in rows.items()}, chains


def standard_checks(grid: int, half: int, ks=(0.5, 0.8, 0.9, 0.95, 0.97, 1.0, 1.05, 1.2)):
    """The standard-map validation: the digits of a ``grid`` x ``grid`` grid of the torus at
    k = 0.5 and 1.5 ({k: (q, p, digits)}), and the indicators of the start on q = 0 whose WB
    rotation number is the golden mean (bisection), against k (columns k, digits, megno,
    rotation, rotation_error)."""
    g = (np.arange(grid) + 0.5) / grid * 2 * np.pi
    Q, P = (a.ravel() for a in np.meshgrid(g, g))
    grids = {}
    for k in (0.5, 1.5):
        digits = [standard_indicators(a, b, k, half).digits for a, b in zip(Q, P, strict=True)]
        grids[k] = (Q, P, np.array(digits))
    golden = [standard_indicators(0.0, circle_start(k, half=half), k, half) for k in ks]
    table = {
        "k": np.asarray(ks, dtype=float),
        "digits": np.array([r.digits for r in golden]),
        "megno": np.array([r.megno for r in golden]),
        "rotation": np.array([r.rotation for r in golden]),
        "rotation_error": np.array([abs(r.rotation - GOLDEN) for r in golden]),
    }
    return grids, table


def binomial_interval(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Clopper-Pearson (exact, two-sided) interval of a rate seen k times in n trials: the
    beta quantiles B(a/2; k, n - k + 1) and B(1 - a/2; k + 1, n - k), a = 1 - confidence,
    with 0 and 1 at k = 0 and k = n. For the false-REGULAR rate: k REGULAR starts of n that
    pulled in within the check's horizon."""
    from scipy.stats import beta

    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"n = {n!r} must be an integer >= 1")
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or not 0 <= k <= n:
        raise ValueError(f"k = {k!r} must be an integer in [0, n = {n}]")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence = {confidence!r} must lie in (0, 1)")
    tail = 0.5 * (1.0 - confidence)
    low = 0.0 if k == 0 else float(beta.ppf(tail, k, n - k + 1))
    high = 1.0 if k == n else float(beta.ppf(1.0 - tail, k + 1, n - k))
    return low, high
