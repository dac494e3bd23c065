"""Early termination for long scans: ``scan_until_regular`` runs like ``scan`` but stops a start
as soon as it is regular enough that its fate and amplitude at the full horizon are known.

A stopped start keeps the fate BOUNDED and the amplitude max |x| reached so far. The stop rule
is REPORT.md section 6's digits-only rule (no tangent: the kernel is ``scan``'s plus the WB
sums, ~1.05x its cost per period), at a checkpoint N of the ladder (steps of ~sqrt 2 from 200
periods, below the horizon):

* min(dig_x, dig_rot) > STOP_DIGITS at N and at the previous checkpoint (the REGULAR digits
  test; MEGNO would double the cost per period and changes no fate at the horizon);
* the quarter-amplitude test: the largest |x| of each quarter of the N periods is within
  STOP_SPREAD of the max so far. Orbits near high-order chains fill their torus slowly (one at
  rotation number 24/37 kept its max|x| from 250 to 2000 periods, then gained 1.05e-3 by
  4000); the quarters expose it. Without the test the worst amplitude error on 100 x 100 was
  2.0e-3, with it 5.8e-4;
* the resonance guard: the rotation number is not locked (within max(3 10^-dig_rot, 1e-9)) to a
  p/q with LOCK_Q[0] <= q <= LOCK_Q[1]. Sticky orbits near the 13/22, 10/17, 17/29, 23/39 and
  24/37 chains look regular for thousands of periods (MEGNO < 2, 6-7 digits), then leak or
  grow; without the guard 2 of 6294 stopped starts of the 100 x 100 grid pulled in before
  2 x 10^4 periods.

On the 100 x 100 grid of Fig. 3 at 5000 periods (REPORT.md, M7) this rule saved 3.1x in
trajectory-periods, changed no fate at 5000 periods and gave a worst amplitude error of 5.8e-4.
``compare_early_termination`` measures the savings in wall time on any grid.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..fates import Fate
from ..integrate.ensemble import ScanResult, scan
from ..integrate.kernels import TILE
from ..integrate.schemes import DEFAULT_SCHEME, DEFAULT_STEPS_PER_PERIOD
from ..model import Params
from ._common import drive, exit_periods, prepare, require_conservative, work
from .birkhoff import check_horizons, ladder, weight_tables
from .classify import DIGITS_REGULAR
from .kernels import early_kernel

STOP_DIGITS = DIGITS_REGULAR  # 5 or 5.5 digits change fates at 5000 periods (REPORT.md, M5)
STOP_SPREAD = 1e-4  # quarter maxima within this of the max: worst error 5.8e-4 on 100 x 100
LOCK_Q = (10, 60)  # the resonance guard's denominators
LOCK_TOLERANCE = (3.0, 1e-9)  # locked: |rot - p/q| < max(3 10^-dig_rot, 1e-9)
STOP_MIN = 200  # no stop before this many periods


@dataclass(frozen=True)
class RegularStops:
    """What ``scan_until_regular`` returns: ``result`` is the ``ScanResult`` (a stopped start is
    BOUNDED, with the amplitude so far and its section state at the stop), ``stop_period``
    the period each start was stopped at (-1: integrated to the horizon or its fate), and at
    the stop its ``digits`` (min(dig_x, dig_rot)), ``rotation`` number and quarter ``spread``
    (NaN where not stopped), and the four quarters' max |x| (``quarters``, shape +
    (4,)). ``horizons`` are the checkpoints a stop could happen at."""

    result: ScanResult
    stop_period: np.ndarray
    digits: np.ndarray
    rotation: np.ndarray
    spread: np.ndarray
    quarters: np.ndarray
    horizons: np.ndarray

    @property
    def stopped(self) -> np.ndarray:
        return self.stop_period > 0

    @property
    def saving(self) -> float:
        """Trajectory-periods of the full scan over those integrated here."""
        r = self.result
        return work(r.fate, r.exit_period, r.periods) / max(1, r.work_periods)


def criteria(
    digits,
    spread,
    lock_q,
    persist,
    gap=0.0,
    island_spread=None,
    island_trend=False,
    trend=False,
    gap_uncertainty=3.0,
) -> np.ndarray:
    """The stop rule as the kernel's array (``kernels.may_stop``)."""
    q_lo, q_hi = lock_q if lock_q is not None else (10**9, 0)
    return np.array([
        digits, spread, q_lo, q_hi, *LOCK_TOLERANCE, STOP_MIN, persist, gap,
        spread if island_spread is None else island_spread, float(island_trend), gap_uncertainty,
        float(trend),
    ], dtype=float)  # fmt: skip


def stop_ladder(periods: int) -> np.ndarray:
    """The checkpoints a start may stop at: the classification ladder below the horizon,
    from STOP_MIN."""
    hz = ladder(periods)
    return hz[(hz < periods) & (hz >= STOP_MIN)]


def scan_until_regular(
    params: Params,
    x0,
    v0,
    periods: int,
    *,
    horizons=None,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    scheme: str = DEFAULT_SCHEME,
    pull_in_x: float | None = None,
    escape_x: float | None = None,
    center=None,
    progress: bool | None = None,
    chunk: int | None = None,
    digits: float = STOP_DIGITS,
    spread: float = STOP_SPREAD,
    lock_q: tuple[int, int] | None = LOCK_Q,
    persist: int = 0b11,
    **rule_options,
) -> RegularStops:
    """``scan`` that stops each start once it is regular at a checkpoint (module docstring).


    Parameters
    ----------
    params : Params
        The model; c must be 0.
    x0, v0 : array_like
        Initial conditions, broadcast to one shape.
    periods : int
        The horizon.
    horizons : list of int, optional
        The checkpoints a start may stop at (default ``stop_ladder(periods)``).
    steps_per_period, scheme, pull_in_x, escape_x, progress, center, chunk
        As for ``classify``.
    digits, spread, lock_q
        The stop rule's thresholds (defaults: STOP_DIGITS, STOP_SPREAD, LOCK_Q; ``lock_q``
        None switches the resonance guard off).

    Returns
    -------
    RegularStops
        The ``ScanResult`` (``work_periods``: the trajectory-periods integrated, exactly) and
        which starts were stopped, when.
    """
    require_conservative(params, "scan_until_regular")
    starts, periods = prepare(
        params, x0, v0, periods, steps_per_period, scheme, pull_in_x, escape_x, center
    )
    hz = stop_ladder(periods) if horizons is None else check_horizons(horizons)
    if hz.size == 0:
        hz = np.array([periods + 2], dtype=np.int64)  # no stop possible: a checkpoint past the end
    wtab, wsum = weight_tables(hz)
    n, nh = starts.x.size, hz.size
    acc = np.zeros((n, nh, 4))
    qmax = np.zeros((n, nh, 4))
    history = np.zeros(n, dtype=np.int64)
    stop = np.full(n, -1, dtype=np.int64)
    info = np.full((n, 7), np.nan)
    crit = criteria(digits, spread, lock_q, persist, **rule_options)
    tab, model, rule = starts.packed
    N = starts.tab.steps

    def call(active, k, done):
        early_kernel(
            starts.x, starts.v, starts.amp, starts.fate, starts.when, starts.th, acc, qmax,
            history, stop, info, active, k, done, N, tab, model, rule, TILE,
            (float(starts.center[0]), float(starts.center[1])), hz // 2, wtab, wsum, crit,
        )  # fmt: skip

    drive(call, lambda: (starts.fate == 0) & (stop < 0), periods, N, progress, "scan", chunk)
    fate = starts.fate
    exit_period = exit_periods(fate, starts.when, N)
    amp = np.where(fate == Fate.PULL_IN, np.maximum(starts.amp, 1.0), starts.amp)
    shape = starts.shape
    result = ScanResult(
        params,
        periods,
        N,
        scheme,
        starts.rule,
        fate.reshape(shape),
        exit_period.reshape(shape),
        amp.reshape(shape),
        starts.x.reshape(shape),
        starts.v.reshape(shape),
        work(fate, exit_period, periods, stop),
    )
    return RegularStops(
        result,
        stop.reshape(shape),
        *(info[:, o].reshape(shape) for o in range(3)),
        info[:, 3:].reshape((*shape, 4)),
        hz,
    )


@dataclass(frozen=True)
class EarlyTerminationCheck:
    """``compare_early_termination``'s report: wall times and trajectory-periods of the plain
    scan and of ``scan_until_regular``, their ratios, how many starts were stopped, the stopped
    starts whose full-horizon fate is not BOUNDED (must be 0), the worst amplitude difference of
    a stopped start and how many exceed ``tolerance``, and whether every start not stopped
    has exactly scan's fate, exit period and amplitude."""

    starts: int
    periods: int
    scan_seconds: float
    early_seconds: float
    scan_periods: int
    early_periods: int
    stopped: int
    wrong_fates: int
    worst_amplitude: float
    over_tolerance: int
    tolerance: float
    others_identical: bool

    @property
    def wall_ratio(self) -> float:
        return self.scan_seconds / self.early_seconds

    @property
    def period_ratio(self) -> float:
        return self.scan_periods / self.early_periods

    def summary(self) -> str:
        return (
            f"{self.starts} starts x {self.periods} periods: wall {self.scan_seconds:.1f} s / "
            f"{self.early_seconds:.1f} s = {self.wall_ratio:.2f}x, periods "
            f"{self.period_ratio:.2f}x; {self.stopped} stopped, {self.wrong_fates} with another "
            f"fate at the horizon, worst |amplitude difference| {self.worst_amplitude:.2e} "
            f"({self.over_tolerance} over {self.tolerance:g}); the others identical: "
            f"{self.others_identical}"
        )


def compare_early_termination(
    params: Params,
    grid: int,
    periods: int,
    *,
    x_range=(-0.4, 0.55),
    v_range=(-0.4, 0.4),
    reference: ScanResult | None = None,
    reference_seconds: float | None = None,
    tolerance: float = 1e-3,
    **options,
) -> EarlyTerminationCheck:
    """Time ``scan`` and ``scan_until_regular`` on a ``grid`` x ``grid`` grid of (x_range,
    v_range) (notebook 04's meshgrid) over ``periods`` and compare their pictures.

    ``reference`` (a ``scan`` of that grid, e.g. notebook 04's cached 500 x 500 x 5000 map) with
    its wall time ``reference_seconds`` replaces the plain scan; ``options`` go to both
    (``steps_per_period``, ``scheme``, ...)."""
    X, V = np.meshgrid(np.linspace(*x_range, grid), np.linspace(*v_range, grid))
    scan_options = {k: v for k, v in options.items() if k in ("steps_per_period", "scheme")}
    if reference is None:
        started = time.perf_counter()
        reference = scan(params, X, V, periods, progress=False, **scan_options)
        reference_seconds = time.perf_counter() - started
    elif reference_seconds is None:
        raise ValueError("reference_seconds is needed with a reference scan (its wall time)")
    if reference.fate.shape != X.shape or reference.periods != periods:
        raise ValueError("reference is not a scan of this grid over these periods")
    started = time.perf_counter()
    early = scan_until_regular(params, X, V, periods, progress=False, **options)
    early_seconds = time.perf_counter() - started
    r, st = early.result, early.stopped
    diff = np.abs(r.amplitude - reference.amplitude)[st]
    same = (
        np.array_equal(r.fate[~st], reference.fate[~st])
        and np.array_equal(r.exit_period[~st], reference.exit_period[~st])
        and np.array_equal(r.amplitude[~st], reference.amplitude[~st])
    )
    return EarlyTerminationCheck(
        int(X.size),
        int(periods),
        float(reference_seconds),
        float(early_seconds),
        work(reference.fate, reference.exit_period, periods),
        r.work_periods,
        int(st.sum()),
        int(np.sum(st & (reference.fate != Fate.BOUNDED))),
        float(diff.max()) if diff.size else 0.0,
        int(np.sum(diff > tolerance)),
        float(tolerance),
        bool(same),
    )
