"""Flows, stroboscopic maps and ensembles of the model (paper eq. 4.1).

The integrator
--------------
A fixed step h = T/N (``steps_per_period`` = N) lands exactly on the section t = kT. The vector
field is split into A: x' = v, v' = -c v, t' = 1 (a damped drift, solved exactly:
x += v (1 - e^{-c tau})/c, v *= e^{-c tau}) and B: v' = -h(x) + V(t)^2/(1 - x)^2 at frozen t
(a kick). Both are exact flows, B is a kick and [B,[B,[B,A]]] = 0, so the Runge-Kutta-Nystrom
splittings apply unchanged. The default ``"bm4"`` is Blanes & Moan's SRKN_6^b (J. Comput. Appl.
Math. 142 (2002) 313; order 4, 6 force evaluations a step, an error constant far below the
Yoshida/Forest-Ruth composition); ``"verlet"`` (Stormer-Verlet, order 2) is kept as a check.

Why not RK4: the composition of a kick (det 1) and a damped drift (det e^{-c tau}) is
conformally symplectic, so the numerical map contracts area by exactly e^{-cT} per period,
as the flow does (Liouville), and at c = 0 it is exactly area preserving and, with the forcing
even in t, exactly time reversible. RK4 instead adds an O(h^4) numerical damping or
anti-damping that would compete with the c ~ 1e-5 at which the paper's nT orbits die, and would
slowly destroy the invariant curves of the c = 0 sections.

The kick times in a period are the same for every trajectory and period, so V(t)^2 is
tabulated once per scan; the inner loop runs over a tile of trajectories, branch-free, and is
vectorised by LLVM. Trajectories whose fate is known are dropped at the end of each period.

Fates (``Fate``)
----------------
PULL_IN once x >= pull_in_x, ESCAPED once x <= escape_x with v <= 0 (``model.fate_thresholds``
proves or validates both), checked at every step; BOUNDED when neither happened within the
horizon. The amplitude of a trajectory is max |x(t)| over the step times t = k h of its run,
up to the step at which its fate was decided.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numba import njit, prange
from tqdm.auto import tqdm

from .model import Params, fate_thresholds, force, force_derivative

DEFAULT_STEPS_PER_PERIOD = 128
MIN_STEPS_PER_PERIOD = 8
TILE = 128
# work (trajectory-steps) above which scan shows a progress bar by default
PROGRESS_WORK = 2e9


class Fate(IntEnum):
    """Outcome of a trajectory. BOUNDED: no pull-in or escape within the horizon."""

    BOUNDED = 0
    PULL_IN = 1
    ESCAPED = 2


# Symmetric splittings: kick coefficients b (s + 1 of them, b[0] = b[s]) around s drifts a.
_BM_B = (0.0792036964311957, 0.353172906049774, -0.0420650803577195)
_BM_A = (0.209515106613362, -0.143851773179818)
SCHEMES = {
    "bm4": (
        (*_BM_B, 1.0 - 2.0 * sum(_BM_B), *_BM_B[::-1]),
        (*_BM_A, 0.5 - sum(_BM_A), 0.5 - sum(_BM_A), *_BM_A[::-1]),
    ),
    "verlet": ((0.5, 0.5), (1.0,)),
}
SCHEME_ORDER = {"bm4": 4, "verlet": 2}


@dataclass(frozen=True)
class Tables:
    """One period of a splitting scheme, tabulated.

    The period is K(kick0_w at t = 0), then pairs i = 0 .. N s - 1: drift (drift_g, drift_e)[i % s]
    followed by a kick of weight kick_w[i] with V^2 = kick_V2[i]. The last kick of each step
    is merged with the first kick of the next (both at t = k h); the period's last kick is not,
    so the state after it lies on the section t = T.
    """

    stages: int
    kick0_w: float
    kick0_V2: float
    kick_w: np.ndarray
    kick_V2: np.ndarray
    drift_g: np.ndarray
    drift_e: np.ndarray

    def packed(self) -> tuple:
        """The tables as the tuple the kernels take."""
        return (
            self.kick0_w,
            self.kick0_V2,
            self.kick_w,
            self.kick_V2,
            self.drift_g,
            self.drift_e,
            self.stages,
        )

    def segment(self, k0: int, k1: int) -> Tables:
        """Steps k0 .. k1 - 1 of the period as tables of their own: the flow map from t = k0 h
        to t = k1 h (0 <= k0 < k1 <= N), for multiple shooting."""
        s = self.stages
        n = self.kick_w.size // s
        if not 0 <= k0 < k1 <= n:
            raise ValueError(f"segment ({k0}, {k1}) is out of range: 0 <= k0 < k1 <= {n}")
        kick_w = self.kick_w[k0 * s : k1 * s].copy()
        if k1 < n:  # undo the merge with the next step's first kick
            kick_w[-1] -= self.kick0_w
        start_V2 = self.kick0_V2 if k0 == 0 else float(self.kick_V2[k0 * s - 1])
        return Tables(
            s,
            self.kick0_w,
            start_V2,
            kick_w,
            self.kick_V2[k0 * s : k1 * s].copy(),
            self.drift_g,
            self.drift_e,
        )


def tables(params: Params, steps_per_period: int, scheme: str = "bm4") -> Tables:
    """Tabulate ``scheme`` for one period of ``params`` with N = ``steps_per_period`` steps."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme = {scheme!r} is unknown: choose one of {sorted(SCHEMES)}")
    n = _check_int("steps_per_period", steps_per_period, MIN_STEPS_PER_PERIOD)
    b, a = (np.asarray(z, dtype=float) for z in SCHEMES[scheme])
    s = a.size
    h = params.period / n
    tau = a * h
    if params.c == 0:
        drift_g = tau.copy()
    else:
        drift_g = -np.expm1(-params.c * tau) / params.c
    drift_e = np.exp(-params.c * tau)
    step = np.repeat(np.arange(n), s)
    stage = np.tile(np.arange(s), n)
    phase = (step + np.cumsum(a)[stage]) / n  # kick time / T
    w = b[stage + 1] * h
    merged = (stage == s - 1) & (step < n - 1)
    w[merged] += b[0] * h
    V2 = (params.Vd + params.f * np.cos(2.0 * np.pi * phase)) ** 2
    return Tables(s, b[0] * h, (params.Vd + params.f) ** 2, w, V2, drift_g, drift_e)


def _check_int(name: str, value, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} = {value} is out of range: it must be >= {minimum}")
    return int(value)


@njit(cache=True, inline="always")
def _kick_drift_pairs(xl, vl, amp, code, when, m, step0, tab, model):
    """Advance lanes 0..m-1 of (xl, vl) by one period; label fates at every step end.

    tab = Tables.packed(), model = (alpha, cubic, pull_in_x, escape_x)."""
    kick0_w, kick0_V2, kick_w, kick_V2, drift_g, drift_e, s = tab
    alpha, cubic, x_pull, x_esc = model
    for j in range(m):
        vl[j] += kick0_w * force(xl[j], kick0_V2, alpha, cubic)
    for i in range(kick_w.size):
        st = i % s
        g = drift_g[st]
        e = drift_e[st]
        w = kick_w[i]
        V2 = kick_V2[i]
        if st == s - 1:
            stepno = float(step0 + i // s + 1)
            for j in range(m):
                xj = xl[j] + g * vl[j]
                vj = vl[j] * e
                alive = code[j] == 0.0
                amp[j] = max(amp[j], abs(xj)) if alive else amp[j]
                newc = 1.0 if xj >= x_pull else (2.0 if (xj <= x_esc and vj <= 0.0) else 0.0)
                hit = alive and newc != 0.0
                code[j] = newc if hit else code[j]
                when[j] = stepno if hit else when[j]
                xl[j] = xj
                vl[j] = vj + w * force(xj, V2, alpha, cubic)
        else:
            for j in range(m):
                xj = xl[j] + g * vl[j]
                xl[j] = xj
                vl[j] = vl[j] * e + w * force(xj, V2, alpha, cubic)


@njit(parallel=True, cache=True)
def _scan_kernel(
    x, v, amp, fate, when, active, n_periods, period0, steps, tab, model, tile, record
):
    """Advance the trajectories ``active`` by n_periods, in place, tile by tile in parallel.

    x, v hold section states; a trajectory that dies keeps its last section state. ``record``
    (n, periods + 1, 2), if not empty, receives every section state of the alive trajectories.
    """
    n_active = active.size
    n_tiles = (n_active + tile - 1) // tile
    for t in prange(n_tiles):
        lo = t * tile
        m = min(n_active, lo + tile) - lo
        idx = active[lo : lo + m].copy()
        xl = np.empty(m)
        vl = np.empty(m)
        al = np.empty(m)
        # float lanes keep the labelling loop vectorisable (codes and step numbers are exact)
        code = np.zeros(m)
        wl = np.zeros(m)
        for j in range(m):
            xl[j] = x[idx[j]]
            vl[j] = v[idx[j]]
            al[j] = amp[idx[j]]
        for p in range(n_periods):
            if m == 0:
                break
            step0 = (period0 + p) * steps
            _kick_drift_pairs(xl, vl, al, code, wl, m, step0, tab, model)
            k = 0
            for j in range(m):
                gi = idx[j]
                amp[gi] = al[j]
                if code[j] != 0.0:
                    fate[gi] = np.int8(code[j])
                    when[gi] = np.int64(wl[j])
                else:
                    x[gi] = xl[j]
                    v[gi] = vl[j]
                    if record.shape[0] > 0:
                        record[gi, period0 + p + 1, 0] = xl[j]
                        record[gi, period0 + p + 1, 1] = vl[j]
                    idx[k] = gi
                    xl[k] = xl[j]
                    vl[k] = vl[j]
                    al[k] = al[j]
                    code[k] = 0.0
                    wl[k] = 0.0
                    k += 1
            m = k


@njit(cache=True)
def _map_jacobian_kernel(x, v, n_periods, tab, model, path):
    """P^n(x, v) and its Jacobian: the tangent map of the splitting, i.e. the same splitting
    applied to the variational equations. Returns (x, v, J, fate code). ``path``, if not
    empty (n_periods * N + 1 rows), receives (x, v) at t = 0 and at every step end (v is
    then completed by the half kick that the splitting merges into the next step)."""
    kick0_w, kick0_V2, kick_w, kick_V2, drift_g, drift_e, s = tab
    alpha, cubic, x_pull, x_esc = model
    j00, j01, j10, j11 = 1.0, 0.0, 0.0, 1.0
    record = path.size > 0
    if record:
        path[0, 0] = x
        path[0, 1] = v
    k = 0
    for _ in range(n_periods):
        dfx = force_derivative(x, kick0_V2, alpha, cubic)
        v += kick0_w * force(x, kick0_V2, alpha, cubic)
        j10 += kick0_w * dfx * j00
        j11 += kick0_w * dfx * j01
        for i in range(kick_w.size):
            st = i % s
            g = drift_g[st]
            e = drift_e[st]
            x += g * v
            v *= e
            j00 += g * j10
            j01 += g * j11
            j10 *= e
            j11 *= e
            if st == s - 1:
                if record:
                    k += 1
                    path[k, 0] = x
                    path[k, 1] = v + kick0_w * force(x, kick_V2[i], alpha, cubic)
                if x >= x_pull:
                    return x, v, np.array([[j00, j01], [j10, j11]]), 1
                if x <= x_esc and v <= 0.0:
                    return x, v, np.array([[j00, j01], [j10, j11]]), 2
            w = kick_w[i]
            dfx = force_derivative(x, kick_V2[i], alpha, cubic)
            v += w * force(x, kick_V2[i], alpha, cubic)
            j10 += w * dfx * j00
            j11 += w * dfx * j01
    return x, v, np.array([[j00, j01], [j10, j11]]), 0


@dataclass(frozen=True)
class ScanResult:
    """Per initial condition (arrays shaped like x0):

    fate: ``Fate`` codes (int8). exit_period: the period n >= 1 in which the fate was decided
    (0: decided at t = 0; -1: BOUNDED). amplitude: max |x| over the step times up to then.
    x, v: the last section state, at t = periods T for BOUNDED, else at (exit_period - 1) T.
    """

    params: Params
    periods: int
    steps_per_period: int
    scheme: str
    pull_in_x: float
    escape_x: float
    fate: np.ndarray
    exit_period: np.ndarray
    amplitude: np.ndarray
    x: np.ndarray
    v: np.ndarray

    def fraction(self, fate: Fate) -> float:
        """Fraction of the initial conditions with this fate."""
        return float(np.mean(self.fate == fate))

    @property
    def bounded_fraction(self) -> float:
        return self.fraction(Fate.BOUNDED)


def _initial_conditions(x0, v0) -> tuple[np.ndarray, np.ndarray]:
    try:
        x0, v0 = np.broadcast_arrays(np.asarray(x0, dtype=float), np.asarray(v0, dtype=float))
    except ValueError as err:
        raise ValueError(f"x0 and v0 must have broadcastable shapes: {err}") from None
    if x0.size == 0:
        raise ValueError("x0 and v0 are empty: give at least one initial condition")
    for name, z in (("x0", x0), ("v0", v0)):
        bad = ~np.isfinite(z)
        if bad.any():
            raise ValueError(
                f"{name} holds {bad.sum()} non-finite value(s), first at index "
                f"{np.unravel_index(np.argmax(bad), z.shape)}: all must be finite"
            )
    if (x0 >= 1).any():
        raise ValueError(f"x0 = {x0.max()} is out of range: x0 < 1 (the fixed plate is at x = 1)")
    return x0, v0


def _thresholds(params: Params, pull_in_x, escape_x) -> tuple[float, float]:
    auto_pull, auto_esc = fate_thresholds(params)
    pull_in_x = auto_pull if pull_in_x is None else float(pull_in_x)
    escape_x = auto_esc if escape_x is None else float(escape_x)
    if not 0 < pull_in_x < 1:
        raise ValueError(f"pull_in_x = {pull_in_x} is out of range: 0 < pull_in_x < 1")
    if not escape_x < 0:
        raise ValueError(f"escape_x = {escape_x} is out of range: escape_x < 0 (or -inf)")
    return pull_in_x, escape_x


def _run(
    params,
    x0,
    v0,
    periods,
    steps_per_period,
    scheme,
    pull_in_x,
    escape_x,
    progress,
    record_orbits,
    *,
    chunk=None,
    after_chunk=None,
    desc="scan",
):
    """The ensemble loop behind scan, section_orbits and basins: chunks of periods (default
    sized for the progress bar); ``after_chunk(done, x, v, fate)``, if given, runs before the
    first chunk and after each, and may end trajectories by giving them a fate code >= 3.
    Returns (ScanResult, record, when, lane-periods integrated)."""
    if not isinstance(params, Params):
        raise TypeError(f"params must be a pullin.Params, got {type(params).__name__}")
    periods = _check_int("periods", periods, 1)
    tab = tables(params, steps_per_period, scheme)
    pull_in_x, escape_x = _thresholds(params, pull_in_x, escape_x)
    x0, v0 = _initial_conditions(x0, v0)
    shape = x0.shape
    x = x0.ravel().copy()
    v = v0.ravel().copy()
    n = x.size
    amp = np.abs(x)
    fate = np.zeros(n, dtype=np.int8)
    fate[x >= pull_in_x] = Fate.PULL_IN
    fate[(fate == 0) & (x <= escape_x) & (v <= 0)] = Fate.ESCAPED
    when = np.zeros(n, dtype=np.int64)
    record = np.empty((n if record_orbits else 0, periods + 1, 2))
    if record_orbits:
        record[:, 0, 0], record[:, 0, 1] = x, v
    work = float(n) * periods * steps_per_period
    show = work > PROGRESS_WORK if progress is None else bool(progress)
    # chunks of periods: the progress bar moves and finished trajectories leave the ensemble
    chunk = chunk or max(1, min(periods, int(2e8 // (n * steps_per_period))))
    packed = tab.packed()
    model = (params.alpha, params.cubic, pull_in_x, escape_x)
    done = lane_periods = 0
    if after_chunk is not None:
        after_chunk(0, x, v, fate)
    with tqdm(total=periods, unit="period", disable=not show, desc=desc, leave=False) as bar:
        while done < periods:
            k = min(chunk, periods - done)
            active = np.flatnonzero(fate == 0)
            if active.size == 0:
                bar.update(periods - done)
                break
            lane_periods += active.size * k
            _scan_kernel(
                x,
                v,
                amp,
                fate,
                when,
                active,
                k,
                done,
                steps_per_period,
                packed,
                model,
                TILE,
                record,
            )
            done += k
            if after_chunk is not None:
                after_chunk(done, x, v, fate)
            bar.update(k)
    exit_period = np.where(fate == 0, -1, (when + steps_per_period - 1) // steps_per_period)
    result = ScanResult(
        params,
        periods,
        steps_per_period,
        scheme,
        pull_in_x,
        escape_x,
        fate.reshape(shape),
        exit_period.reshape(shape),
        amp.reshape(shape),
        x.reshape(shape),
        v.reshape(shape),
    )
    return result, record, when, lane_periods


def scan(
    params: Params,
    x0,
    v0,
    periods: int,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    scheme: str = "bm4",
    pull_in_x: float | None = None,
    escape_x: float | None = None,
    progress: bool | None = None,
) -> ScanResult:
    """Integrate every initial condition (x0, v0) (broadcast arrays, any shape) over ``periods``
    forcing periods, in parallel, and return each one's fate, exit period, amplitude and last
    section state (``ScanResult``). Thresholds default to ``model.fate_thresholds(params)``;
    ``progress`` (None: only for long scans) shows a tqdm bar."""
    return _run(
        params, x0, v0, periods, steps_per_period, scheme, pull_in_x, escape_x, progress, False
    )[0]


@dataclass(frozen=True)
class Orbit:
    """An orbit of the stroboscopic map: ``points`` (k + 1, 2) are the section states
    (x, v) at t = 0, T, ..., kT up to the last one before its fate was decided."""

    points: np.ndarray
    fate: Fate
    exit_period: int


def section_orbits(params: Params, x0, v0, periods: int, **options) -> list[Orbit]:
    """Orbits of P from a handful of initial conditions (1-d arrays), for section plots.
    ``options`` are those of ``scan``."""
    x0 = np.atleast_1d(np.asarray(x0, dtype=float))
    v0 = np.atleast_1d(np.asarray(v0, dtype=float))
    if x0.ndim != 1 or v0.ndim != 1:
        raise ValueError("section_orbits takes 1-d arrays x0 and v0")
    res, record, _, _ = _run(
        params,
        x0,
        v0,
        periods,
        options.pop("steps_per_period", DEFAULT_STEPS_PER_PERIOD),
        options.pop("scheme", "bm4"),
        options.pop("pull_in_x", None),
        options.pop("escape_x", None),
        options.pop("progress", None),
        True,
    )
    if options:
        raise TypeError(f"section_orbits got unknown option(s) {sorted(options)}")
    orbits = []
    for i in range(record.shape[0]):
        fate = Fate(int(res.fate.flat[i]))
        last = periods if fate == Fate.BOUNDED else max(int(res.exit_period.flat[i]) - 1, 0)
        orbits.append(Orbit(record[i, : last + 1].copy(), fate, int(res.exit_period.flat[i])))
    return orbits


def stroboscopic_map(params: Params, x, v, n: int = 1, **options):
    """P^n on arrays of points: returns (x_n, v_n, fate). Points that pull in or escape keep
    their last section state and carry the fate that says so. ``options`` as for ``scan``."""
    res = scan(params, x, v, n, **options)
    return res.x, res.v, res.fate


def segment_jacobian(params: Params, tab: Tables, x: float, v: float, *, path: bool = False):
    """The flow map of the table segment ``tab`` (``Tables.segment``) and its Jacobian at
    (x, v), and with ``path`` the states at its step ends (first row: (x, v)); raises
    ``ValueError`` if the trajectory pulls in or escapes on the way."""
    pull_in_x, escape_x = _thresholds(params, None, None)
    model = (params.alpha, params.cubic, pull_in_x, escape_x)
    rows = np.empty((tab.kick_w.size // tab.stages + 1 if path else 0, 2))
    xn, vn, jac, code = _map_jacobian_kernel(float(x), float(v), 1, tab.packed(), model, rows)
    if code != 0:
        raise ValueError(f"the flow from ({x}, {v}) {Fate(code).name} within the segment")
    return (np.array([xn, vn]), jac, rows) if path else (np.array([xn, vn]), jac)


def map_jacobian(
    params: Params,
    x: float,
    v: float,
    n: int = 1,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    scheme: str = "bm4",
    pull_in_x: float | None = None,
    escape_x: float | None = None,
):
    """P^n(x, v) and the 2x2 Jacobian DP^n (variational equations, same scheme and step).

    Returns ((x_n, v_n), J). Raises ``ValueError`` when the trajectory pulls in or escapes
    before t = nT, where P^n is undefined. det J = exp(-c n T) to round-off (Liouville)."""
    n = _check_int("n", n, 1)
    (x0,), (v0,) = _initial_conditions([x], [v])
    tab = tables(params, steps_per_period, scheme)
    pull_in_x, escape_x = _thresholds(params, pull_in_x, escape_x)
    model = (params.alpha, params.cubic, pull_in_x, escape_x)
    xn, vn, jac, code = _map_jacobian_kernel(
        float(x0), float(v0), n, tab.packed(), model, np.empty((0, 2))
    )
    if code != 0:
        raise ValueError(
            f"P^{n} is undefined at (x, v) = ({x}, {v}): the trajectory "
            f"{Fate(code).name} before t = {n} T"
        )
    return np.array([xn, vn]), jac


def trajectory(
    params: Params,
    x: float,
    v: float,
    periods: int = 1,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    scheme: str = "bm4",
):
    """The state at t = 0 and at every step end t = k h, h = T/N, over ``periods`` periods
    from (x, v): returns (t, x(t), v(t)) up to the step at which the trajectory pulls in or
    escapes. Meant for the extrema and norms of periodic solutions (the amplitude lemmas);
    an extremum between two steps is missed by at most h^2 max|x''| / 8."""
    periods = _check_int("periods", periods, 1)
    (x0,), (v0,) = _initial_conditions([x], [v])
    tab = tables(params, steps_per_period, scheme)
    pull_in_x, escape_x = _thresholds(params, None, None)
    model = (params.alpha, params.cubic, pull_in_x, escape_x)
    path = np.full((periods * steps_per_period + 1, 2), np.nan)
    _map_jacobian_kernel(float(x0), float(v0), periods, tab.packed(), model, path)
    last = int(np.flatnonzero(np.isfinite(path[:, 0]))[-1])
    t = np.arange(last + 1) * (params.period / steps_per_period)
    return t, path[: last + 1, 0].copy(), path[: last + 1, 1].copy()
