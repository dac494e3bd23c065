"""Early termination for long scans: ``scan_until_regular`` runs like ``scan`` but stops a start
as soon as it is regular enough that its fate and amplitude at the horizon are settled.

A stopped start keeps the fate BOUNDED and the amplitude max |x| reached so far. The kernel is
``scan``'s (``period_of_tile`` itself) plus the streamed WB sums, the quarter maxima and one
atan2 per period, no tangent: 1.02-1.05x scan's cost per period at N = 128, 1.2x at N = 64. A
start may stop at a checkpoint N of a ladder of steps 2^(1/4) from 200 periods
(``stop_ladder``) when

* min(dig_x, dig_rot) > STOP_DIGITS at N and at the checkpoint two below (N / sqrt 2): the
  REGULAR digits test with the same persistence in time as ``classify``'s (whose sqrt 2 ladder
  overshoots the first N where it holds by up to sqrt 2). 5.5 digits, not 6: early termination
  needs the fate at the horizon, not forever, and changed no fate in 31 000 stops;
* the resonance guard: the rotation number is not locked (within max(3 10^-dig_rot, 1e-9)) to
  a p/q with LOCK_Q[0] <= q <= LOCK_Q[1]. Sticky orbits near the 13/22, 10/17, 17/29, 23/39 and
  24/37 chains look regular for thousands of periods, then leak or grow (CALIBRATION.md section 6);
* the amplitude is converged. Off the low-order islands: each quarter of the N periods
  reaches within STOP_SPREAD of the max so far, and the N points of the rotation fill the
  circle to a largest gap (``birkhoff.max_gap``, at rot and rot +- 3 10^-dig_rot) of at most
  STOP_GAP: a near-resonant orbit (rot = m/q + eps, N q eps << 1) sits in q clumps that drift
  slowly, so its quarter maxima agree while its max still grows (0.687492 ~ 11/16 gained
  4.8e-4 after a stop at 336 periods); gap 0.011 keeps q >= 90 clumps only, whose
  largest deficit is ~8 (gap/2)^2 < 2.5e-4. On an island of a low-order chain (rot locked to
  m/q, q < LOCK_Q[0]: the 3T, 5T, 7T, 8T islands, 30 % of the stops) its own rotation about
  the island centre is unknown here: the quarters must agree within ISLAND_SPREAD and must not
  rise or fall monotonically (a drift). ISLAND_SPREAD is 1e-5: at 5e-5 two of the 157 816
  stops of the 500 x 500 grid were sticky chaotic orbits at the 5T chain (rotation 3/5, 7.3
  digits, MEGNO rising past 5 after 4000 periods) whose amplitude still grew by 1.5e-3 and
  1.8e-3.

Measured on Fig. 3's domain at 5000 periods, against ``scan`` (trajectory-periods):

    grid       rule                     saving   stopped   worst |d amp|   fates changed
    100 x 100  CALIBRATION.md section 6      3.12x     6206       5.8e-4           0
    200 x 200  CALIBRATION.md section 6      3.12x    25153       7.3e-4           0
    100 x 100  island spread 5e-5       3.27x     6202       3.2e-4           0
    200 x 200  island spread 5e-5       3.27x    25075       4.2e-4           0
    500 x 500  island spread 5e-5       3.26x   157816       1.8e-3           0 (2 > 1e-3)
    500 x 500  island spread 3e-5       3.10x                1.5e-3           0 (1 > 1e-3)
    500 x 500  this module's defaults   2.73x                5.4e-4           0
    500 x 500  defaults, 5e-6           2.53x                5.4e-4           0

(N = 64 for the 500 x 500 rows, 128 for the others.)
In wall time, on a shared 2-core machine (``compare_early_termination``, scan and this run
back to back), with island spread 5e-5: 2.9-3.3x on 100 x 100 and 2.7-2.9x on 200 x 200 at
N = 128, 3.19x on 500 x 500 at N = 64; repeated runs of one scan vary by 10-20 % there. A
looser gap test fails on the large grid: ``gap=0.015`` let one start stop 3e-2 short of its
amplitude on 500 x 500.

``compare_early_termination`` measures the ratio in wall time on any grid.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .._memory import check_memory
from ..fates import Fate
from ..integrate.ensemble import ScanResult, exits_and_amplitudes, scan
from ..integrate.kernels import TILE
from ..integrate.schemes import DEFAULT_SCHEME, DEFAULT_STEPS_PER_PERIOD
from ..model import Params
from ._common import (
    drive,
    prepare,
    require_conservative,
    work,
)
from .birkhoff import check_horizons, weight_table_bytes, weight_tables
from .kernels import birkhoff_kernel

STOP_DIGITS = 5.5  # 5 changed a fate at 5000 periods on 100 x 100 (CALIBRATION.md M5), 5.5 none
PERSIST = 0b101  # the digits test at N and at the checkpoint two below (bits: 0 = this one)
STOP_SPREAD = 2e-4  # the quarters' max |x| within this of the max (with the gap test)
STOP_GAP = 0.011  # the largest gap of the N rotation points (a clumped orbit waits)
ISLAND_SPREAD = 1e-5  # the quarters' agreement on the low-order islands (no gap test there)
LOCK_Q = (10, 60)  # the resonance guard's denominators; below LOCK_Q[0]: islands
LOCK_TOLERANCE = (3.0, 1e-9)  # locked: |rot - p/q| < max(3 10^-dig_rot, 1e-9)
STOP_MIN = 200  # no stop before this many periods
STOP_RATIO = 2**0.25  # the stop ladder's step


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
    digits=STOP_DIGITS,
    spread=STOP_SPREAD,
    lock_q=LOCK_Q,
    persist=PERSIST,
    gap=STOP_GAP,
    island_spread=ISLAND_SPREAD,
    island_trend=True,
    trend=False,
    gap_uncertainty=LOCK_TOLERANCE[0],
    island_digits=None,
) -> np.ndarray:
    """The stop rule as the kernel's array (``kernels.may_stop``): the digits threshold and its
    persistence bits, the quarter spread, the resonance guard's (q_lo, q_hi) (None: off), the
    largest rotation gap (0: off), on islands their spread, trend test and digits (default: as
    elsewhere), and a trend test off the islands."""
    q_lo, q_hi = lock_q if lock_q is not None else (10**9, 0)
    return np.array([
        digits, spread, q_lo, q_hi, *LOCK_TOLERANCE, STOP_MIN, persist, gap, island_spread,
        float(island_trend), gap_uncertainty, float(trend),
        digits if island_digits is None else island_digits,
    ], dtype=float)  # fmt: skip


def stop_ladder(periods: int, first: int = STOP_MIN, ratio: float = STOP_RATIO) -> np.ndarray:
    """The checkpoints a start may stop at: even horizons first * ratio^k below ``periods``."""
    out, h = [], float(first)
    while round(h / 2) * 2 < periods:
        out.append(round(h / 2) * 2)
        h *= ratio
    return np.array(sorted(set(out)), dtype=np.int64)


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
    **rule,
) -> RegularStops:
    """``scan`` that stops each start once it is regular at a checkpoint (module docstring).


    Parameters
    ----------
    params : Params
        The model; c must be 0.
    x0, v0 : array_like
        Initial conditions, broadcast to one shape.
    periods : int
        The horizon. The checkpoints' weight tables grow with it: a horizon whose tables and
        per-start sums would not fit in memory is refused up front (a ValueError).
    horizons : list of int, optional
        The checkpoints a start may stop at (default ``stop_ladder(periods)``).
    steps_per_period, scheme, pull_in_x, escape_x, progress, center, chunk
        As for ``classify``.
    **rule
        The stop rule's settings, those of ``criteria`` (defaults: the module's constants);
        e.g. ``digits=6.0``, ``lock_q=None`` (no resonance guard), ``gap=0`` (no gap test).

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
    n, nh = starts.x.size, hz.size
    check_memory(  # before any table: the weights, and per start and checkpoint two sums of 4
        weight_table_bytes(hz) + 8.0 * n * (8 * nh + 7),
        f"periods = {periods}" if horizons is None else f"horizons up to {int(hz.max())}",
        f"the weight tables and per-start sums of {nh} checkpoints ({n} starts)",
        "use a shorter horizon or fewer starts",
    )
    wtab, wsum = weight_tables(hz)
    acc = np.zeros((n, nh, 4))
    qmax = np.zeros((n, nh, 4))
    history = np.zeros(n, dtype=np.int64)
    stop = np.full(n, -1, dtype=np.int64)
    info = np.full((n, 7), np.nan)
    crit = criteria(**rule)
    tab, model, rule = starts.packed
    N = starts.tab.steps

    def call(active, k, done):
        birkhoff_kernel(
            starts.x, starts.v, starts.amp, starts.fate, starts.when, starts.th, acc, None,
            None, qmax, history, stop, info, active, k, done, N, tab, model, rule, TILE,
            starts.center_pair, hz // 2, wtab, wsum, crit,
        )  # fmt: skip

    running = lambda: (starts.fate == 0) & (stop < 0)  # noqa: E731
    drive(call, running, periods, N, progress, "scan", chunk, boundaries=hz)
    fate = starts.fate
    exit_period, amp = exits_and_amplitudes(fate, starts.when, starts.amp, N)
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
    """``compare_early_termination``'s report: wall and CPU times (NaN for a reference given
    without) and trajectory-periods of the plain scan and of ``scan_until_regular``, their
    ratios, how many starts were stopped, the stopped
    starts whose full-horizon fate is not BOUNDED (must be 0), the worst amplitude difference of
    a stopped start and how many exceed ``tolerance``, and whether every start not stopped
    has exactly scan's fate, exit period and amplitude."""

    starts: int
    periods: int
    scan_seconds: float
    early_seconds: float
    scan_cpu_seconds: float
    early_cpu_seconds: float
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
    def cpu_ratio(self) -> float:
        """CPU time (all threads) of the scan over that of the early scan: the wall ratio of an
        unloaded machine, steadier than the wall ratio on a shared one."""
        return self.scan_cpu_seconds / self.early_cpu_seconds

    @property
    def period_ratio(self) -> float:
        return self.scan_periods / self.early_periods

    def as_table(self) -> dict[str, list]:
        """The comparison as one table row, without the (machine-dependent) times."""
        row = {
            "starts": self.starts,
            "periods": self.periods,
            "stopped": self.stopped,
            "scan_trajectory_periods": self.scan_periods,
            "early_trajectory_periods": self.early_periods,
            "period_ratio": self.period_ratio,
            "wrong_fates": self.wrong_fates,
            "worst_amplitude_difference": self.worst_amplitude,
            "tolerance": self.tolerance,
            "over_tolerance": self.over_tolerance,
            "others_identical": int(self.others_identical),
        }
        return {k: [v] for k, v in row.items()}

    def summary(self) -> str:
        return (
            f"{self.starts} starts x {self.periods} periods: wall {self.scan_seconds:.1f} s / "
            f"{self.early_seconds:.1f} s = {self.wall_ratio:.2f}x (CPU {self.cpu_ratio:.2f}x), "
            f"periods {self.period_ratio:.2f}x; {self.stopped} stopped, {self.wrong_fates} with "
            f"another fate at the horizon, worst |amplitude difference| {self.worst_amplitude:.2e} "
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
    its wall time ``reference_seconds`` replaces the plain scan; ``options`` go to
    ``scan_until_regular`` (``steps_per_period`` and ``scheme`` to the scan too). Run both on
    the same machine at the same load: on a shared one the CPU ratio is the steadier number."""
    X, V = np.meshgrid(np.linspace(*x_range, grid), np.linspace(*v_range, grid))
    scan_options = {k: v for k, v in options.items() if k in ("steps_per_period", "scheme")}
    scan_cpu = math.nan
    if reference is None:
        started, cpu = time.perf_counter(), time.process_time()
        reference = scan(params, X, V, periods, progress=False, **scan_options)
        reference_seconds = time.perf_counter() - started
        scan_cpu = time.process_time() - cpu
    elif reference_seconds is None:
        raise ValueError("reference_seconds is needed with a reference scan (its wall time)")
    if reference.fate.shape != X.shape or reference.periods != periods:
        raise ValueError("reference is not a scan of this grid over these periods")
    started, cpu = time.perf_counter(), time.process_time()
    early = scan_until_regular(params, X, V, periods, progress=False, **options)
    early_seconds = time.perf_counter() - started
    early_cpu = time.process_time() - cpu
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
        float(scan_cpu),
        float(early_cpu),
        work(reference.fate, reference.exit_period, periods),
        r.work_periods,
        int(st.sum()),
        int(np.sum(st & (reference.fate != Fate.BOUNDED))),
        float(diff.max()) if diff.size else 0.0,
        int(np.sum(diff > tolerance)),
        float(tolerance),
        bool(same),
    )
