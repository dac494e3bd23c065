"""Section 3's graphene bounds checked against independent methods and the engine (notebook
02): A_alpha (Theorem 3.1) against a numerical maximisation, SKNW19 against bisection on
simulated fates from rest, Lemmas 3.2 and 3.3 along computed T-periodic solutions, and the
operational diagrams (fate maps from rest under the analytic curves)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .bounds import (
    a_alpha,
    a_alpha_printed,
    pull_in_sufficient_lambda,
    range_bound,
    sknw19_lambda_squared,
    upper_amplitude_bound,
)
from .errors import OrbitNotFound
from .model import Params
from .orbits.shooting import equilibrium_guesses, find_orbit
from .pull_in import fates_from_rest, pull_in_voltage
from .reference import max_graphene_product


@dataclass(frozen=True)
class AAlphaCheck:
    """A_alpha in closed form (``bounds.a_alpha``), by maximisation
    (``reference.max_graphene_product``), their relative difference, and eq. (3.3) as printed
    (nan at alpha = 0, where it divides by zero)."""

    alpha: np.ndarray
    closed_form: np.ndarray
    maximisation: np.ndarray
    relative_difference: np.ndarray
    printed: np.ndarray


def a_alpha_check(alphas) -> AAlphaCheck:
    alphas = np.asarray(alphas, dtype=float)
    closed = np.array([a_alpha(a) for a in alphas])
    numeric = np.array([max_graphene_product(a) for a in alphas])
    printed = np.array([a_alpha_printed(a) if a > 0 else math.nan for a in alphas])
    return AAlphaCheck(alphas, closed, numeric, np.abs(closed / numeric - 1), printed)


@dataclass(frozen=True)
class SKNW19Check:
    """SKNW19's lambda^2 (delta = 0) against the squared pull-in voltage from rest found by
    bisection on simulations, and Theorem 3.1's static A_alpha, per alpha."""

    alpha: np.ndarray
    sknw19: np.ndarray
    simulated: np.ndarray
    static: np.ndarray

    @property
    def relative_difference(self) -> np.ndarray:
        return np.abs(self.simulated / self.sknw19 - 1)


def sknw19_check(
    alphas, omega: float, *, periods: int = 20, lam_max: float = 0.6, grid: int = 60
) -> SKNW19Check:
    """SKNW19 for each alpha: the closed form and ``pull_in_voltage`` (delta = 0, c = 0, to
    rtol 1e-11) squared."""
    alphas = np.asarray(alphas, dtype=float)
    sim = [
        pull_in_voltage(a, 0.0, omega, periods=periods, lam_max=lam_max, grid=grid, rtol=1e-11) ** 2
        for a in alphas
    ]
    return SKNW19Check(
        alphas,
        np.array([sknw19_lambda_squared(a) for a in alphas]),
        np.array(sim),
        np.array([a_alpha(a) for a in alphas]),
    )


LEMMA_COLUMNS = (
    "alpha",
    "lam",
    "delta",
    "branch",
    "kind",
    "max_x",
    "min_x",
    "upper_bound",
    "swing",
    "e7_bound",
    "range_bound",
    "range_bound_printed",
)


@dataclass(frozen=True)
class LemmaCheck:
    """Lemmas 3.2 and 3.3 along every T-periodic solution found: per solution (columns
    ``LEMMA_COLUMNS``), its branch ('near': max x >= 0, eq. ine:2; 'far': max x <= -1/alpha,
    eq. ine:1), kind, extrema, Lemma 3.2's bound, the swing max x - min x, the bound of eq.
    (e7) on it, and Lemma 3.3's bound as derived and as printed (``bounds.range_bound``)."""

    columns: dict

    @property
    def near(self) -> np.ndarray:
        return self.columns["branch"] == "near"

    @property
    def printed_fails(self) -> np.ndarray:
        """Solutions on the near branch that violate the printed Lemma 3.3."""
        return self.near & (self.columns["swing"] > self.columns["range_bound_printed"])


def lemma_check(alphas, deltas, voltages: int, *, c: float, omega: float) -> LemmaCheck:
    """The T-periodic solutions at damping ``c`` over ``voltages`` values of lambda up to
    Theorem 3.1's bound sqrt(A_alpha)/(1 + delta), for each (alpha, delta), found by multiple
    shooting from the averaged equilibria, and both lemmas evaluated along each (its path at
    every step: the rectangle rule for ||x'||_2 is spectral on a periodic solution)."""
    rows = []
    for a in alphas:
        for d in deltas:
            lam_top = math.sqrt(a_alpha(a)) / (1 + d)
            for lam in np.linspace(lam_top / voltages, lam_top, voltages):
                p = Params.from_lambda_delta(a, lam, d, omega, c=c)
                for guess in equilibrium_guesses(p):
                    try:
                        orbit = find_orbit(p, 1, guess)
                    except OrbitNotFound:
                        continue
                    path = orbit.path()
                    x, v = path.x, path.v
                    norm = math.sqrt(np.mean(v[:-1] ** 2) * p.period)
                    near = x.max() >= 0
                    rows.append(
                        (
                            a,
                            lam,
                            d,
                            "near" if near else "far",
                            orbit.kind.name,
                            x.max(),
                            x.min(),
                            upper_amplitude_bound(a, p.V_min) if near else -1 / a,
                            x.max() - x.min(),
                            math.sqrt(p.period) / 2 * norm,
                            range_bound(a, p.V_min, p.V_max, p.period, p.c),
                            range_bound(a, p.V_min, p.V_max, p.period, p.c, printed=True),
                        )
                    )
    columns = {k: np.array([r[i] for r in rows]) for i, k in enumerate(LEMMA_COLUMNS)}
    return LemmaCheck(columns)


@dataclass(frozen=True)
class OperationalDiagram:
    """A fate map from rest over (parameter point, lambda) and the analytic curves at each
    point (alpha, delta): ``fates`` (len(lams), len(points)), Theorem 3.1's existence bound
    sqrt(A_alpha)/(1 + delta), SKNW19's lambda (delta = 0 only; nan else), the pull-in lemma's
    sqrt(1 + alpha)/(1 - delta), and the first pull-in voltage from rest at c = 0 and
    c = ``c_small`` (inf where nothing pulls in up to ``lam_top``)."""

    omega: float
    points: np.ndarray
    lams: np.ndarray
    fates: np.ndarray
    existence: np.ndarray
    sknw19: np.ndarray
    lemma: np.ndarray
    pull_in_c0: np.ndarray
    pull_in_small_c: np.ndarray
    c_small: float
    lam_top: float


def operational_diagram(
    points,
    lams,
    omega: float,
    *,
    periods: int,
    c_small: float,
    search_grid: int,
    lam_top: float,
) -> OperationalDiagram:
    """The diagram over ``points`` ((k, 2) pairs (alpha, delta)) and voltages ``lams``: fates
    from rest over ``periods`` periods at c = 0, and the first pull-in voltage from rest
    (``pull_in_voltage``: a ``search_grid``-point grid up to ``lam_top``, then bisection to
    1e-6) at c = 0 and c_small."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    lams = np.asarray(lams, dtype=float)
    grid = [Params.from_lambda_delta(a, lam, d, omega) for lam in lams for a, d in points]
    fates = fates_from_rest(grid, periods).fate.reshape(lams.size, len(points))

    def boundary(a, d, c):
        return pull_in_voltage(
            a, d, omega, c, periods=periods, lam_max=lam_top, grid=search_grid, rtol=1e-6
        )

    existence, sknw, lemma, c0, small = [], [], [], [], []
    for a, d in points:
        existence.append(math.sqrt(a_alpha(a)) / (1 + d))
        sknw.append(math.sqrt(sknw19_lambda_squared(a)) if d == 0 else math.nan)
        lemma.append(pull_in_sufficient_lambda(a, d))
        c0.append(boundary(a, d, 0.0))
        small.append(boundary(a, d, c_small))
    return OperationalDiagram(
        omega,
        points,
        lams,
        fates,
        np.array(existence),
        np.array(sknw),
        np.array(lemma),
        np.array(c0),
        np.array(small),
        c_small,
        lam_top,
    )
