"""Section 2 and the lemmas of section 3.2 checked against the engine (notebook 01): Theorem
2.1's verdicts against periodic orbits found by shooting and pull-in fractions, the lemma
T >= pi against the engine's return to rest, and the pull-in lemma against simulation."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .bounds import (
    Verdict,
    a_alpha,
    free_period,
    pull_in_sufficient_lambda,
    sknw19_lambda_squared,
    theorem_2_1,
)
from .fates import Fate
from .integrate.ensemble import scan
from .model import Params
from .orbits.shooting import equilibrium_guesses, find_orbits
from .pull_in import pull_in_voltage


@dataclass(frozen=True)
class OrbitRange:
    """A T-periodic orbit's range of x(t), its kind and the steps per period it was found at."""

    min_x: float
    max_x: float
    kind: str
    steps_per_period: int


@dataclass(frozen=True)
class Theorem21Check:
    """Theorem 2.1 at one parameter set, and what the engine finds there: the ``verdict``, the
    proof's interval [``x_lower``, ``x_upper``] (smallest root of h(1 - x)^2 = V_M^2 in [0, 1),
    first root of h(1 - x)^2 = V_m^2 above it; nan where absent), the T-periodic ``orbits``
    found by Newton, the first one inside the interval (``inside``, None if none), and the
    ``pull_in_fraction`` of a grid of starts."""

    params: Params
    verdict: Verdict
    x_lower: float
    x_upper: float
    orbits: tuple[OrbitRange, ...]
    inside: OrbitRange | None
    pull_in_fraction: float


def orbit_guesses(
    params: Params, guesses: int = 25, guess_range: tuple[float, float] = (-0.5, 0.98)
) -> np.ndarray:
    """The starts of ``check_theorem_2_1``'s search for T-periodic orbits: the averaged
    equilibria, then ``guesses`` points (x, 0) equally spaced over ``guess_range``."""
    line = np.column_stack([np.linspace(*guess_range, guesses), np.zeros(guesses)])
    return np.vstack([equilibrium_guesses(params), line])


def check_theorem_2_1(
    params: Params,
    *,
    guesses: int = 25,
    grid: int = 21,
    periods: int = 200,
    x_range: tuple[float, float] = (-0.5, 0.9),
    v_range: tuple[float, float] = (-0.5, 0.5),
    guess_range: tuple[float, float] = (-0.5, 0.98),
    retry_steps: int = 1024,
) -> Theorem21Check:
    """Theorem 2.1's verdict for ``params`` (x'' + c x' + h(x) = V^2/(1 - x)^2) and the engine's
    check of it. T-periodic orbits are searched by multiple-shooting Newton from the averaged
    equilibria and from ``guesses`` points (x, 0) over ``guess_range``. Where the theorem says a
    solution exists but none found lies in [x_lower, x_upper], the search is repeated from the
    averaged equilibria at ``retry_steps`` steps (128 segments) per period: the hilltop saddle
    within ~3 % of the plate has multipliers 1e20-1e40. The pull-in fraction is over a ``grid``
    x ``grid`` grid of x_range x v_range after ``periods`` periods."""
    th = theorem_2_1(params.restoring_force, params.V_min, params.V_max)
    orbits = find_orbits(params, 1, orbit_guesses(params, guesses, guess_range))
    x_l = float(th.upper_roots[0]) if th.upper_roots.size else math.nan
    above = th.lower_roots[th.lower_roots >= x_l] if th.upper_roots.size else []
    x_u = float(above[0]) if len(above) else math.nan

    def ranges(found):
        out = []
        for o in found:
            path = o.path()
            out.append(OrbitRange(path.x.min(), path.x.max(), o.kind.name, o.steps_per_period))
        return out, [r for r in out if x_l - 1e-9 <= r.min_x and r.max_x <= x_u + 1e-9]

    found, inside = ranges(orbits)
    if th.verdict is Verdict.EXISTS and not inside:
        fine = find_orbits(
            params,
            1,
            equilibrium_guesses(params),
            steps_per_period=retry_steps,
            segments_per_period=128,
        )
        more, inside = ranges(fine)
        found += [r for r in more if r in inside]
    X, V = np.meshgrid(np.linspace(*x_range, grid), np.linspace(*v_range, grid))
    pulled = scan(params, X, V, periods).fraction(Fate.PULL_IN)
    return Theorem21Check(
        params, th.verdict, x_l, x_u, tuple(found), inside[0] if inside else None, pulled
    )


@dataclass(frozen=True)
class FreePeriodCheck:
    """The lemma T >= pi at constant voltage (delta = c = 0) from rest: per (alpha, lambda),
    lambda over the SKNW19 voltage, the period of the motion (energy quadrature) and the
    engine's |P(0, 0)| with the forcing period set to it (0 if the period is right)."""

    alpha: np.ndarray
    lam: np.ndarray
    lam_over_sknw19: np.ndarray
    period: np.ndarray
    return_error: np.ndarray


def free_period_check(
    alphas, points: int, *, fractions=(0.02, 0.995), steps_per_period: int = 512
) -> FreePeriodCheck:
    """For each alpha, ``points`` voltages from fractions[0] to fractions[1] of SKNW19's
    lambda: the free period from ``bounds.free_period`` and the engine's return to rest."""
    rows = []
    for a in alphas:
        lam_top = math.sqrt(sknw19_lambda_squared(a))
        for frac in np.linspace(*fractions, points):
            lam = frac * lam_top
            period = free_period(a, lam)
            p = Params(alpha=a, Vd=lam, f=0.0, omega=2 * math.pi / period)
            res = scan(p, 0.0, 0.0, 1, steps_per_period=steps_per_period)
            rows.append((a, lam, lam / lam_top, period, float(np.hypot(res.x, res.v))))
    rows = np.array(rows)
    return FreePeriodCheck(*(rows[:, k] for k in range(5)))


@dataclass(frozen=True)
class PullInLemmaCheck:
    """The pull-in lemma per delta: its sufficient voltage, the simulated pull-in voltage from
    rest at c = 0 and at c = ``c_small``, Theorem 3.1's existence bound sqrt(A_alpha)/(1 +
    delta), and, just above the lemma's voltage (x 1.001), the pull-in fraction of a grid of
    x(0), x'(0) >= 0 and its latest exit period."""

    alpha: float
    omega: float
    c_small: float
    delta: np.ndarray
    lam_sufficient: np.ndarray
    lam_pull_in_c0: np.ndarray
    lam_pull_in_small_c: np.ndarray
    lam_existence: np.ndarray
    pull_in_fraction_above: np.ndarray
    latest_exit_period: np.ndarray


def pull_in_lemma_check(
    alpha: float,
    deltas,
    omega: float,
    *,
    c_small: float,
    periods: int,
    grid: int,
    check_periods: int = 5,
) -> PullInLemmaCheck:
    """The pull-in lemma lambda > sqrt(1 + alpha)/(1 - delta) for each delta: simulated pull-in
    voltages from rest (``pull_in_voltage`` up to the lemma's voltage, ``periods`` periods)
    and the lemma's conclusion on a ``grid`` x ``grid`` grid of [0, 0.9] x [0, 0.5] within
    ``check_periods`` periods."""
    rows = []
    X, V = np.meshgrid(np.linspace(0, 0.9, grid), np.linspace(0, 0.5, grid))
    for d in deltas:
        lam_suff = pull_in_sufficient_lambda(alpha, d)
        sim0 = pull_in_voltage(alpha, d, omega, 0.0, periods=periods, lam_max=lam_suff)
        sim1 = pull_in_voltage(alpha, d, omega, c_small, periods=periods, lam_max=lam_suff)
        p = Params.from_lambda_delta(alpha, 1.001 * lam_suff, d, omega)
        above = scan(p, X, V, check_periods)
        rows.append(
            (
                d,
                lam_suff,
                sim0,
                sim1,
                math.sqrt(a_alpha(alpha)) / (1 + d),
                above.fraction(Fate.PULL_IN),
                int(above.exit_period.max()),
            )
        )
    rows = np.array(rows)
    return PullInLemmaCheck(alpha, omega, c_small, *(rows[:, k] for k in range(7)))
